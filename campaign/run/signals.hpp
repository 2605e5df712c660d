// The stop of a run: SIGINT/SIGTERM, or the first campaign-fatal error (an output or store
// write error), both raise g_stop; the case threads, the dispatcher and MPI poll it.
#pragma once

#include <signal.h>

#include <atomic>
#include <mutex>
#include <string>

namespace dicamp::campaign::run_detail {

// Raised by a signal handler (which can only store to a lock-free atomic) or by FatalStop.
inline std::atomic<bool> g_stop{false};
inline std::atomic<int> g_signal{0};

// Installs the stop handler for SIGINT and SIGTERM for the life of the run, and clears g_stop.
struct SignalGuard {
  struct sigaction old_int {
  }, old_term{};
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

// The first campaign-fatal error of a run (output or store cannot be written): raising it
// stops the run like a signal (running cases are abandoned), and the run reports it and exits 1.
class FatalStop {
 public:
  void raise(const std::string& what);
  std::string what() const;

 private:
  mutable std::mutex m_;
  std::string what_;
};

}  // namespace dicamp::campaign::run_detail
