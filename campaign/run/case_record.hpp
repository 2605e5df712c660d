// The case of a result file as data (/case, README "HDF5 layout"): built from the plan's case,
// its resolved case file and the parameters its reader read, so that post needs no TOML to know
// a case's operating point.
#pragma once

#include "campaign/io/result_schema.hpp"

namespace dicamp::campaign {

struct CampaignPlan;
struct CaseSpec;
struct PlannedCase;

namespace run_detail {

// The plan's facts of the case, its operating point and its parameters as `spec`'s reader read
// them (CaseSpec::parameters, defaults included).
result_schema::ResultCase case_record(const CampaignPlan& plan, const PlannedCase& c,
                                      const CaseSpec& spec);

}  // namespace run_detail
}  // namespace dicamp::campaign
