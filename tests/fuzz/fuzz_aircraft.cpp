// libFuzzer target: aircraft files through load_aircraft_config()
// (campaign/config/aircraft_config.cpp). Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(aircraft)
