// Rank 0 (or the single process): the store, the ids handed out, and the main loop that feeds
// its own case threads and serves the other ranks.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "campaign/io/campaign_store.hpp"
#include "campaign/run/case_threads.hpp"
#include "campaign/run/progress.hpp"
#include "campaign/run/signals.hpp"

namespace dicamp::campaign::run_detail {

// Hands out the pending ids in plan order and records what comes back, with grouped store
// commits: the rows of one hand-out are marked running in one transaction, and the finished
// cases go in one transaction per tick (at most 50 ms or 256 reports), not one per case.
class Dispatcher {
 public:
  Dispatcher(CampaignStore& store, const std::string& out, const std::vector<std::string>& ids,
             FatalStop& fatal, Progress& progress)
      : store_(store), out_(out), ids_(ids), fatal_(fatal), progress_(progress) {}

  bool exhausted() const { return next_ >= ids_.size(); }

  // Up to n ids: each one's older result file removed first (a result file found beside a
  // running row was then renamed into place by this very attempt, so adopt_interrupted may
  // trust it), then their rows marked running in one transaction.
  std::vector<std::string> hand_out(std::size_t n);
  void record(std::vector<Report>&& reports);
  // A failed commit stops the run; its rows stay running, and the next run adopts the result
  // files (adopt_interrupted) or resets them.
  void commit(bool force);
  // Cases per second from the first hand-out to the last report: what rank 0 sustained.
  std::string rate_text() const;

 private:
  CampaignStore& store_;
  const std::string& out_;
  const std::vector<std::string>& ids_;
  FatalStop& fatal_;
  Progress& progress_;
  std::size_t next_ = 0;
  std::vector<FinishedCase> finished_;
  std::vector<std::string> back_;
  Clock::time_point first_{}, first_out_{}, last_in_{};
};

// Other ranks, as rank 0 sees them (MPI; none in a single process).
class Remotes {
 public:
  virtual ~Remotes() = default;
  // Answers every request that has arrived; true if there was any.
  virtual bool serve(Dispatcher& d) = 0;
  virtual bool all_done() const = 0;
};

// Rank 0's (or the single process's) main loop: its own case threads fed from the dispatcher
// like any other rank's, the other ranks served, commits grouped; until every id is handed
// out and every rank and thread has reported.
void dispatch(Dispatcher& d, const CampaignPlan& plan, const std::string& out, int jobs,
              Remotes* remotes);

}  // namespace dicamp::campaign::run_detail
