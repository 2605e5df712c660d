// Progress of a run on stderr: a live line on a terminal, a log line a minute otherwise.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <ctime>
#include <mutex>
#include <thread>

namespace dicamp::campaign::run_detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// This thread's CPU time (s): what a case or the dispatcher costs, whatever else the machine runs.
inline double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class Progress {
 public:
  Progress(std::int64_t total, std::int64_t done_before);
  ~Progress() { stop(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  void count(bool ok) { (ok ? done_ : failed_).fetch_add(1); }
  void stop();
  std::int64_t done() const { return done_.load(); }
  std::int64_t failed() const { return failed_.load(); }

 private:
  void print();
  void loop();
  std::int64_t total_, base_;
  bool tty_;
  Clock::time_point t0_;
  std::atomic<std::int64_t> done_{0}, failed_{0};
  std::mutex m_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace dicamp::campaign::run_detail
