// The thin `dicamp` command line: one table of subcommands, each a function that parses its own
// options with Boost.Program_options. Exit codes: 0 ok, 1 run-time failure, 2 bad input/usage.
#pragma once

#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <vector>

namespace dicamp::campaign {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailure = 1;
inline constexpr int kExitBadInput = 2;

int run_cli(int argc, char** argv);

// Parses a subcommand's options with one required positional argument (`positional` names both
// the option and, in `what`, the error: "a case file is required (see `dicamp simulate --help`)").
// Returns nullopt after printing the help for --help. `more_positional` (an option taking a
// vector of strings) receives any further positional arguments.
std::optional<boost::program_options::variables_map> parse_subcommand(
    const boost::program_options::options_description& opts, const std::vector<std::string>& args,
    const char* positional, const char* what, const char* subcommand,
    const char* more_positional = nullptr);

// An empty string given to any option (`--out ""`, `--list ""`, a positional "") is a usage
// error: InputError "--out: must not be empty". parse_subcommand() calls it.
void reject_empty_values(const boost::program_options::options_description& opts,
                         const boost::program_options::variables_map& vm);

// Subcommands (cli_*.cpp). Each receives the arguments after the subcommand name.
int cmd_seaway(const std::vector<std::string>& args);
int cmd_simulate(const std::vector<std::string>& args);
int cmd_quasistatic(const std::vector<std::string>& args);
int cmd_plan(const std::vector<std::string>& args);  // cli_campaign.cpp
int cmd_run(const std::vector<std::string>& args);
int cmd_status(const std::vector<std::string>& args);
int cmd_rainflow(const std::vector<std::string>& args);  // cli_rainflow.cpp
int cmd_post(const std::vector<std::string>& args);
int cmd_report(const std::vector<std::string>& args);
int cmd_compare(const std::vector<std::string>& args);           // cli_compare.cpp
int cmd_config_reference(const std::vector<std::string>& args);  // cli.cpp

}  // namespace dicamp::campaign
