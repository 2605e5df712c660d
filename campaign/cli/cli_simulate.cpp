// `dicamp simulate`: run one case file and print its summary (the solver's standalone driver).
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "campaign/cli/cli.hpp"
#include "campaign/cli/param_flags.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/case_overrides.hpp"
#include "campaign/io/record_output.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/validation.hpp"

namespace po = boost::program_options;

namespace dicamp::campaign {
namespace {

class SeriesSink : public core::ChannelSink {
 public:
  SeriesSink(Record& r, std::vector<int> idx) : rec_(r), idx_(std::move(idx)) {}
  void on_sample(double t, std::span<const double> v) override {
    rec_.columns[0].push_back(t);
    for (std::size_t k = 0; k < idx_.size(); ++k)
      rec_.columns[k + 1].push_back(v[static_cast<std::size_t>(idx_[k])]);
  }

 private:
  Record& rec_;
  std::vector<int> idx_;
};

// A channel pattern that selects nothing: said at the flag that gave it, else at the case
// file's line (`case.toml:37: output.channels = "x*": no channel matches`).
[[noreturn]] void no_channel_matches(const std::string& flag, bool from_flag,
                                     const std::string& where, const std::string& pattern) {
  const std::string shown = pattern.size() <= 60 ? pattern : pattern.substr(0, 60) + "...";
  const std::string rule = ": no channel matches (see --list-channels)";
  if (from_flag || where.empty()) throw InputError(flag + " '" + shown + "'" + rule);
  throw InputError(where + " = \"" + shown + "\"" + rule);
}

po::options_description simulate_options() {
  po::options_description opts(
      "dicamp simulate: run one case (aircraft on the moving deck) and print peaks, events and\n"
      "run time; optionally write the selected channels' time series.\n\n"
      "usage: dicamp simulate case.toml [--duration-s s] [--channels pattern] [--out "
      "case.h5|.csv]\n\n"
      "options");
  opts.add_options()("help,h", "this help")("case", po::value<std::string>(), "case file (TOML)")(
      "out", po::value<std::string>(), "time series output, .csv or .h5")(
      "list-channels", "print the available channels and exit");
  // The case file's values the flags override: their descriptions (campaign/config/
  // case_overrides.hpp), with the file's rules.
  po::options_description case_opts("over the case file");
  SimulateOverrides defaults;
  FlagOptions flag_options(case_opts);
  describe_simulate_overrides(flag_options, defaults);
  opts.add(case_opts);
  return opts;
}

// The flags over the case file's [case] duration and [output] keys.
void apply_flags(const po::variables_map& vm, CaseSpec& spec) {
  SimulateOverrides o{spec.sim.duration_s, spec.channels, spec.peak_window_s, spec.peak_channels};
  const FlagValues flags(vm);
  describe_simulate_overrides(flags, o);
  spec.sim.duration_s = o.duration_s;
  spec.channels = o.channels;
  spec.peak_window_s = o.peak_window_s;
  spec.peak_channels = o.peak_channel;
  if (spec.peak_window_s > 0 && spec.peak_channels.empty())
    throw InputError("--peak-window-s " + core::number_text(spec.peak_window_s) +
                     ": needs --peak-channel");
}

void print_summary(const CaseSpec& spec, const core::SimulationSummary& s,
                   const core::ChannelRegistry& reg, const std::vector<int>& selected) {
  const auto& in = s.integration;
  std::printf("case %s: %s at t = %.3f s (%s, %lld steps, %lld rejected, h %.2e..%.2e s)\n",
              spec.name.c_str(), std::string(core::termination_name(in.termination)).c_str(),
              in.t_end, std::string(core::integrator_name(spec.sim.integrator.method)).c_str(),
              static_cast<long long>(in.steps_accepted), static_cast<long long>(in.steps_rejected),
              in.h_min_used, in.h_max_used);
  std::printf("run time %.2f s, real-time factor %.1f (simulated %.1f s)\n", s.wall_s,
              s.real_time_factor(), s.simulated_s);
  std::printf("%-34s %14s %14s %14s %14s\n", "channel", "min", "max", "mean", "std");
  for (int i : selected) {
    const auto& st = s.stats[static_cast<std::size_t>(i)];
    if (st.count == 0) continue;
    std::printf("%-34s %14.6g %14.6g %14.6g %14.6g  %s\n", reg[i].name.c_str(), st.min, st.max,
                st.mean(), st.stddev(), reg[i].unit.c_str());
  }
  if (s.events.empty()) std::printf("events: none\n");
  for (const auto& e : s.events)
    std::printf("event %-12s t = %9.3f s  %s\n", e.name.c_str(), e.t, e.detail.c_str());
}

// The window around the peak (largest magnitude after the ramp-in) of each peak channel;
// the record holds the selected series, so a peak channel must be among them.
Record peak_windows(const Record& rec, const CaseSpec& spec, const core::SimulationSummary& s,
                    const core::ChannelRegistry& reg) {
  const std::vector<int> peaks =
      reg.select(spec.peak_channels);  // not empty: checked before the run
  Record windows;
  windows.attributes = rec.attributes;
  windows.add("window", "1");
  for (std::size_t c = 0; c < rec.names.size(); ++c) windows.add(rec.names[c], rec.units[c]);
  for (std::size_t w = 0; w < peaks.size(); ++w) {
    const auto& st = s.stats[static_cast<std::size_t>(peaks[w])];
    const double t_peak = std::abs(st.max) >= std::abs(st.min) ? st.t_max : st.t_min;
    // Six decimals (std::to_string's, which these records were written with): a label.
    windows.attributes.emplace_back("window_" + std::to_string(w),
                                    reg[peaks[w]].name + " peak " + core::fixed_text(st.peak(), 6) +
                                        " " + reg[peaks[w]].unit +
                                        " at t = " + core::fixed_text(t_peak, 6) + " s");
    const auto& time = rec.columns[0];
    for (std::size_t i = 0; i < time.size(); ++i) {
      if (std::abs(time[i] - t_peak) > 0.5 * spec.peak_window_s) continue;
      windows.columns[0].push_back(static_cast<double>(w));
      for (std::size_t c = 0; c < rec.columns.size(); ++c)
        windows.columns[c + 1].push_back(rec.columns[c][i]);
    }
  }
  return windows;
}

int termination_status(const core::IntegrationStats& in) {
  if (in.termination == core::Termination::completed) return kExitOk;
  // The time budget is no divergence: say which limit ended the case.
  if (in.termination == core::Termination::wall_time)
    std::fprintf(stderr, "dicamp simulate: case over its time budget: %s\n", in.reason.c_str());
  else
    std::fprintf(stderr, "dicamp simulate: case diverged: %s\n", in.reason.c_str());
  return kExitRunFailure;
}

}  // namespace

int cmd_simulate(const std::vector<std::string>& args) {
  const po::options_description opts = simulate_options();
  const auto parsed = parse_subcommand(opts, args, "case", "a case file", "simulate");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (vm.count("out")) (void)record_format_for(vm["out"].as<std::string>(), "--out");
  CaseSpec spec = load_case_file(vm["case"].as<std::string>());
  apply_flags(vm, spec);
  PreparedCase pc = prepare_case(spec);
  core::Simulation& sim = *pc.simulation;
  const auto& reg = sim.channels();
  if (vm.count("list-channels")) {
    for (const auto& c : reg.all()) std::cout << c.name << " [" << c.unit << "]\n";
    return kExitOk;
  }
  const std::vector<int> selected = reg.select(spec.channels);
  if (selected.empty())
    no_channel_matches("--channels", vm.count("channels") > 0, spec.channels_where, spec.channels);
  // Checked before the run, which may be long (the windows are cut after it).
  if (vm.count("out") && spec.peak_window_s > 0 && reg.select(spec.peak_channels).empty())
    no_channel_matches("--peak-channel", vm.count("peak-channel") > 0, spec.peak_channels_where,
                       spec.peak_channels);

  Record rec;
  rec.add("time_s", "s");
  for (int i : selected) rec.add(reg[i].name, reg[i].unit);
  rec.attributes = {{"dicamp_version", DICAMP_VERSION},
                    {"case", spec.path},
                    {"aircraft", spec.aircraft->name},
                    {"ship", spec.ship.name}};
  SeriesSink sink(rec, selected);
  const core::SimulationSummary s = sim.run(vm.count("out") ? &sink : nullptr);
  print_summary(spec, s, reg, selected);
  if (vm.count("out")) {
    const std::string out = vm["out"].as<std::string>();
    if (spec.peak_window_s <= 0)
      write_record(out, rec);
    else
      write_record(out, peak_windows(rec, spec, s, reg));
  }
  return termination_status(s.integration);
}

}  // namespace dicamp::campaign
