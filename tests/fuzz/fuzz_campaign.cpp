// libFuzzer target: campaign files through plan_campaign() (campaign/plan/campaign_plan.cpp), which
// also reads the template's aircraft and ship files and validates a covering set of cases.
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(campaign)
