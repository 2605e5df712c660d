#include "campaign/cli/cli.hpp"

#include <array>
#include <boost/program_options.hpp>
#include <exception>
#include <iomanip>
#include <iostream>
#include <string_view>

#include "campaign/config/param_reference.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {

int cmd_config_reference(const std::vector<std::string>& args) {
  namespace po = boost::program_options;
  po::options_description opts(
      "dicamp config-reference: the configuration reference generated from the parameter\n"
      "descriptions (docs/config-reference.md is this output).\n\noptions");
  opts.add_options()("help,h", "this help");
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).run(), vm);
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return kExitOk;
  }
  std::cout << config_reference_markdown();
  return kExitOk;
}

namespace {

struct Subcommand {
  std::string_view name;
  std::string_view summary;
  int (*run)(const std::vector<std::string>&);
};

// The single table of subcommands: it serves dispatch, `dicamp --help` and the
// "valid subcommands are ..." error.
constexpr std::array kSubcommands{
    Subcommand{"seaway", "synthesize a 6-DOF ship-motion record for a sea state, heading, speed",
               &cmd_seaway},
    Subcommand{"simulate",
               "run one case file: aircraft on the moving deck, peaks, events, time series",
               &cmd_simulate},
    Subcommand{
        "quasistatic",
        "quasi-static DI check of a case: turnover, pitchback, slide margins over the motion",
        &cmd_quasistatic},
    Subcommand{"plan",
               "expand a campaign file: counts, weights, simulated hours, run-time estimate",
               &cmd_plan},
    Subcommand{"run", "run or resume a campaign into an output folder (TBB, MPI, SQLite, HDF5)",
               &cmd_run},
    Subcommand{"status", "report a campaign output folder", &cmd_status},
    Subcommand{"rainflow", "rainflow-count one signal of a CSV/HDF5 record: cycle table and matrix",
               &cmd_rainflow},
    Subcommand{"post",
               "post-process a campaign: weighted spectra, damage and life, polars, envelopes",
               &cmd_post},
    Subcommand{"report", "one self-contained HTML report of a post-processed campaign",
               &cmd_report},
    Subcommand{"compare",
               "two post-processed campaigns side by side: damage ratios, polars, "
               "envelope changes",
               &cmd_compare},
    Subcommand{"config-reference",
               "print the configuration reference (every described key, unit, "
               "default, rule) as Markdown",
               &cmd_config_reference},
};

void print_usage(std::ostream& os) {
  os << "usage: dicamp <subcommand> [options]\n"
        "       dicamp --version | --help\n\n"
        "dicamp: helicopter/ship dynamic interface campaign engine.\n\nsubcommands:\n";
  for (const auto& s : kSubcommands)
    os << "  " << std::left << std::setw(12) << std::string(s.name) << s.summary << "\n";
  os << "\n`dicamp <subcommand> --help` describes each one.\n"
        "Exit codes: 0 ok, 1 run-time failure, 2 bad input or usage.\n";
}

}  // namespace

void reject_empty_values(const boost::program_options::options_description& opts,
                         const boost::program_options::variables_map& vm) {
  for (const auto& [name, value] : vm) {
    if (value.defaulted()) continue;
    // A switch (--no-calibrate) is stored as an empty string too: only options taking a value.
    const auto* option = opts.find_nothrow(name, false);
    if (option == nullptr || option->semantic()->max_tokens() == 0) continue;
    const auto* s = boost::any_cast<std::string>(&value.value());
    if (s != nullptr && s->empty())
      throw InputError("--" + name +
                       ": must not be empty (a file or folder name, or a value, is required)");
  }
}

std::optional<boost::program_options::variables_map> parse_subcommand(
    const boost::program_options::options_description& opts, const std::vector<std::string>& args,
    const char* positional, const char* what, const char* subcommand, const char* more_positional) {
  namespace po = boost::program_options;
  po::positional_options_description pos;
  pos.add(positional, 1);
  if (more_positional) pos.add(more_positional, -1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).positional(pos).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return std::nullopt;
  }
  if (!vm.count(positional))
    throw InputError(std::string(what) + " is required (see `dicamp " + subcommand + " --help`)");
  if (vm[positional].as<std::string>().empty())
    throw InputError(std::string(what) + " is required: the name given is empty");
  reject_empty_values(opts, vm);
  return vm;
}

int run_cli(int argc, char** argv) {
  if (argc < 2) {
    print_usage(std::cerr);
    return kExitBadInput;
  }
  const std::string_view first = argv[1];
  if (first == "--help" || first == "-h") {
    print_usage(std::cout);
    return kExitOk;
  }
  if (first == "--version") {
    std::cout << "dicamp " << DICAMP_VERSION << " (commit " << DICAMP_GIT_COMMIT << ")\n";
    return kExitOk;
  }
  for (const auto& s : kSubcommands) {
    if (s.name != first) continue;
    std::vector<std::string> args(argv + 2, argv + argc);
    try {
      return s.run(args);
    } catch (const boost::program_options::error& e) {
      std::cerr << "dicamp " << s.name << ": " << e.what() << " (see `dicamp " << s.name
                << " --help`)\n";
      return kExitBadInput;
    } catch (const InputError& e) {
      std::cerr << "dicamp " << s.name << ": error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "dicamp " << s.name << ": failed: " << e.what() << "\n";
      return kExitRunFailure;
    }
  }
  std::cerr << "dicamp: unknown subcommand '" << first << "'; valid subcommands are:";
  for (const auto& s : kSubcommands) std::cerr << " " << s.name;
  std::cerr << "\n";
  return kExitBadInput;
}

}  // namespace dicamp::campaign
