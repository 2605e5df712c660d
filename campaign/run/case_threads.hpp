// The case threads of one process: a queue of case ids fed by the process's main thread, the
// TBB threads that run them, and their reports back to the main thread.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "campaign/run/campaign_run.hpp"

namespace dicamp::campaign::run_detail {

// The planned case with this id, or null (plan.cases is sorted by id).
const PlannedCase* find_case(const CampaignPlan& plan, const std::string& id);

// --jobs: 0 = all cores.
int resolve_jobs(int jobs);

// What a case thread reports to its process's main thread.
struct Report {
  enum Kind { finished, cancelled, output_error, unstarted } kind = finished;
  std::string id;
  CaseOutcome o;     // finished
  std::string what;  // output_error
};

// The ids waiting for this process's case threads, and their reports. Only the main thread
// talks to the store (rank 0) and to MPI (every rank), so the case threads need no lock on
// either, MPI_THREAD_FUNNELED is enough, and rank 0 runs cases like any other rank.
class CaseQueue {
 public:
  void add(const std::vector<std::string>& ids);
  void close();
  // A stop: closes, and returns the ids no thread has started (their rows go back to pending).
  std::vector<std::string> close_and_take_waiting();
  // The next id, or none once closed and empty, or stopping. The wait wakes every 50 ms: a
  // signal handler sets g_stop but cannot notify.
  std::optional<std::string> take();
  void post(Report r);
  std::vector<Report> drain();
  std::size_t waiting() const;
  std::size_t busy() const;
  // How many ids to ask for: none while at least `jobs` wait, else up to 2 x jobs in hand, so
  // that ids come in chunks of at least `jobs` and a thread never waits on a round trip.
  std::size_t wanted(int jobs) const;

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::string> ids_;
  std::vector<Report> reports_;
  int busy_ = 0;
  bool closed_ = false;
};

// `jobs` TBB threads taking cases from `q` until it is closed and empty (or a stop), started on
// a thread of their own so that the main thread stays free for the store and MPI.
class CaseThreads {
 public:
  CaseThreads(const CampaignPlan& plan, const std::string& out, CaseQueue& q, int jobs);
  // Normally the queue is closed and empty by now; on the way out of an exception the ids
  // still waiting are dropped (their rows stay running: the next run resets them), so that the
  // threads end instead of waiting for ids that will not come.
  ~CaseThreads();
  CaseThreads(const CaseThreads&) = delete;
  CaseThreads& operator=(const CaseThreads&) = delete;
  bool done() const { return done_.load(); }

 private:
  CaseQueue& q_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Sleeps after a round with nothing to do: 0.1 ms, doubling to 5 ms, back to 0.1 ms after
// work. OpenMPI's blocking receive busy-polls a core; this poll costs ~nothing when idle.
class Backoff {
 public:
  void idle();
  void worked() { us_ = 100; }

 private:
  int us_ = 100;
};

}  // namespace dicamp::campaign::run_detail
