// libFuzzer target: rainflow input CSVs through `dicamp rainflow FILE --column <last column>
// --matrix M` (campaign/cli/cli_post.cpp on read_numeric_csv(), campaign/io/csv_io.cpp).
// Build and run: scripts/fuzz (README "Fuzzing").
#include "tests/fuzz/fuzz_entry.hpp"

DICAMP_FUZZ_TARGET(rainflow_csv)
