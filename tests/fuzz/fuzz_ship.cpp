// libFuzzer target: ship files through load_ship_config() (campaign/config/ship_config.cpp) and the
// RAO lookup built from them.
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(ship)
