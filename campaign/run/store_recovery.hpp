// What a run starts from: the store synced with the plan, temporaries of a killed run removed,
// the results an interrupted run (or a run whose store was lost) left in place adopted, the
// rest of its cases reset to pending.
#pragma once

#include <string>
#include <vector>

#include "campaign/io/campaign_store.hpp"
#include "campaign/run/campaign_run.hpp"

namespace dicamp::campaign::run_detail {

// The same for one process and for MPI rank 0: the pending cases in plan order.
struct PendingWork {
  std::vector<std::string> ids;
  StoreCounts before;
  std::string reset_note;  // " (n reset from an interrupted run)" or ""
};

PendingWork prepare_pending(CampaignStore& store, const CampaignPlan& plan,
                            const RunOptions& options);

}  // namespace dicamp::campaign::run_detail
