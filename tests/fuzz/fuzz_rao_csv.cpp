// libFuzzer target: RAO table CSVs through read_rao_csv() (campaign/io/motion_io.cpp) and
// interpolation in the table read.
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(rao_csv)
