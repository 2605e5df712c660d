#include "campaign/cli/cli.hpp"

int main(int argc, char** argv) { return dicamp::campaign::run_cli(argc, argv); }
