// libFuzzer target: measured motion CSVs through read_motion_csv() (campaign/io/motion_io.cpp),
// then the spline source and the evaluator that a measured case builds from them.
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(motion_csv)
