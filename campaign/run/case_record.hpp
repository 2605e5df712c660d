// The case of a result file as data (/case, README "HDF5 layout"): built from the plan's case
// and its resolved case file, so that post needs no TOML to know a case's operating point.
#pragma once

#include "campaign/io/result_schema.hpp"

namespace dicamp::campaign {

struct CampaignPlan;
struct PlannedCase;

namespace run_detail {

result_schema::ResultCase case_record(const CampaignPlan& plan, const PlannedCase& c);

}  // namespace run_detail
}  // namespace dicamp::campaign
