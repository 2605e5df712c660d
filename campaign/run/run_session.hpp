// The start and end of a run that owns the store, the same for one process and for MPI rank 0.
#pragma once

#include <cstdint>
#include <string>

#include "campaign/io/campaign_store.hpp"
#include "campaign/run/progress.hpp"
#include "campaign/run/signals.hpp"

namespace dicamp::campaign::run_detail {

// <out>/cases: OutputError when it cannot be made.
void create_output_folder(const std::string& out);

// The run record closed with its outcome (a store error there becomes the run's fatal error)
// and the one-line summary printed; `where` is appended to it (" on 4 ranks").
StoreCounts close_run(CampaignStore& store, std::int64_t run, FatalStop& fatal,
                      const Progress& progress, Clock::time_point t0, const std::string& where);

// The end of a run stopped by an output or store write error: what, and how to go on. Returns 1.
int report_fatal(const std::string& what, const std::string& out);

}  // namespace dicamp::campaign::run_detail
