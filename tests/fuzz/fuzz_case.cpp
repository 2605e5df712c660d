// libFuzzer target: case files through load_case_file() and prepare_case()
// (campaign/config/case_config.cpp), as `dicamp simulate` reads them.
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(case_file)
