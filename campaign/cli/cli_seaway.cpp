// `dicamp seaway`: the standalone driver of the seaway module (OpenFAST style): synthesize (or
// read, or build from sinusoids) a 6-DOF ship-motion record and write it, with statistics.
#include <algorithm>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <sstream>

#include "campaign/cli/cli.hpp"
#include "campaign/cli/param_flags.hpp"
#include "campaign/config/motion_setup.hpp"
#include "campaign/config/rao_formats.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/io/motion_io.hpp"
#include "campaign/io/record_output.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/landing_period.hpp"
#include "core/name_table.hpp"
#include "core/number_text.hpp"

namespace po = boost::program_options;
using namespace dicamp::core;

namespace dicamp::campaign {
namespace {

[[noreturn]] void bad_flag(const std::string& flag, const std::string& value,
                           const std::string& rule) {
  throw InputError("--" + flag + " " + value + ": " + rule);
}

template <class E, std::size_t K>
E parse_enum(const std::string& flag, const std::string& value, const NameTable<E, K>& names) {
  if (const auto e = find_by_name(names, value)) return *e;
  bad_flag(flag, value, "unknown value (valid values are " + joined_names(names) + ")");
}

std::string default_ship_file() {
  const std::string rel = "configs/ships/frigate_3200t.toml";
  if (std::filesystem::exists(rel)) return rel;
  return std::string(DICAMP_SOURCE_DIR) + "/" + rel;
}

void require_positive(const po::variables_map& vm, const std::string& flag) {
  if (vm.count(flag) && !(vm[flag].as<double>() > 0))
    bad_flag(flag, core::number_text(vm[flag].as<double>()), "must be > 0");
}

Sinusoid parse_sinusoid(const std::string& text, int& dof) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  dof = -1;
  for (int d = 0; d < 6; ++d)
    if (name == kDofNames[d]) dof = d;
  if (dof < 0 || colon == std::string::npos)
    bad_flag("sinusoid", text,
             "expected DOF:AMPLITUDE:PERIOD_S:PHASE_DEG with DOF one of surge, "
             "sway, heave, roll, pitch, yaw (amplitude in m or deg)");
  const auto v = parse_number_list("sinusoid", text.substr(colon + 1), ':');
  if (v.size() != 3 || !(v[1] > 0))
    bad_flag("sinusoid", text, "needs AMPLITUDE:PERIOD_S>0:PHASE_DEG");
  return {dof >= 3 ? deg2rad(v[0]) : v[0], v[1], deg2rad(v[2])};
}

double stddev(const std::vector<double>& x) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double s = 0;
  for (double v : x) s += (v - mean) * (v - mean);
  return std::sqrt(s / static_cast<double>(x.size()));
}

double zero_upcrossing_period(const std::vector<double>& x, double dt) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  int n = 0;
  for (std::size_t i = 1; i < x.size(); ++i) n += (x[i - 1] < mean && x[i] >= mean);
  return n > 0 ? dt * static_cast<double>(x.size() - 1) / n : 0.0;
}

po::options_description seaway_options() {
  po::options_description opts(
      "dicamp seaway: synthesize a 6-DOF ship-motion record (wave elevation at the reference\n"
      "point, surge/sway/heave, roll/pitch/yaw and optionally a deck point) and write it.\n\n"
      "usage: dicamp seaway --sea-state 5 --heading-deg 120 --speed-kn 15 --duration 600\n"
      "                     --rate 20 --seed 1 --out motion.csv|motion.h5 [--point x,y,z] "
      "[--stats]\n\n"
      "options");
  opts.add_options()("help,h", "this help")("sea-state", po::value<std::string>(),
                                            "sea state from the table (built-in: Table 1 of the "
                                            "probe study, 0-1, 2, 3, 4, 5)")(
      "sea-state-table", po::value<std::string>(),
      "TOML file with [[sea_state]] name, hs_m, tp_s, wind_speed_kn")(
      "tz-s", po::value<double>(),
      "zero-crossing period (s), converted to Tp for the spectrum shape")(
      "t1-s", po::value<double>(), "mean period T1 (s), converted to Tp")(
      "wind-speed-kn", po::value<double>(),
      "pierson_moskowitz: wind speed at 19.5 m (kn); "
      "default the sea state's wind")("seed", po::value<std::uint64_t>()->default_value(1),
                                      "random-phase seed")(
      "ship", po::value<std::string>(), "ship file (default configs/ships/frigate_3200t.toml)")(
      "rao", po::value<std::string>(),
      "RAO file (.csv, WAMIT .4, Capytaine .nc), overrides the ship's")(
      "rao-length-m", po::value<double>(), "WAMIT ULEN of a .4 --rao file (m)")(
      "measured", po::value<std::string>(), "use a measured motion CSV instead of synthesis")(
      "sinusoid", po::value<std::vector<std::string>>(),
      "DOF:AMPLITUDE:PERIOD_S:PHASE_DEG "
      "(repeatable) instead of synthesis")("duration-s", po::value<double>()->default_value(600.0),
                                           "record length (s)")(
      "rate-hz", po::value<double>()->default_value(20.0), "output sample rate (Hz)")(
      "point", po::value<std::string>(),
      "deck point x,y,z (m, ship axes from the reference point): "
      "adds its position, velocity and acceleration")("out", po::value<std::string>(),
                                                      "output file, .csv or .h5")(
      "stats", "print spectral and sampled statistics side by side")(
      "lpd-roll-deg", po::value<double>()->default_value(2.5), "energy index roll limit (deg)")(
      "lpd-pitch-deg", po::value<double>()->default_value(1.5), "energy index pitch limit (deg)")(
      "lpd-heave-rate", po::value<double>()->default_value(1.0),
      "energy index deck vertical velocity limit (m/s)")(
      "lpd-threshold", po::value<double>()->default_value(1.0),
      "quiescent when the index is at or below this")(
      "lpd-min-window-s", po::value<double>()->default_value(30.0), "minimum quiescent window (s)");
  // The seaway's own parameters: the flags of their descriptions (core/spectrum.hpp,
  // core/seaway.hpp), with the same rules and defaults as a case file's [motion] keys.
  MotionSpec defaults;
  SeawayParams& sw = defaults.seaway;
  po::options_description seaway_opts("seaway parameters (as the [motion] keys of a case file)");
  FlagOptions flag_options(seaway_opts);
  describe(flag_options, sw.spectrum);
  describe(flag_options, sw);
  opts.add(seaway_opts);
  return opts;
}

// The checks that need no file, before any file is read.
void check_output_flags(const po::variables_map& vm) {
  if (!vm.count("out") && !vm.count("stats"))
    throw InputError("--out or --stats is required (see `dicamp seaway --help`)");
  for (const char* f : {"tz-s", "t1-s", "duration-s", "rate-hz", "wind-speed-kn"})
    require_positive(vm, f);
  if (vm.count("out")) (void)record_format_for(vm["out"].as<std::string>(), "--out");
}

ShipModel ship_from_flags(const po::variables_map& vm) {
  ShipModel ship =
      load_ship_config(vm.count("ship") ? vm["ship"].as<std::string>() : default_ship_file());
  if (vm.count("rao")) {
    ship.rao_file = vm["rao"].as<std::string>();
    RaoFileOptions opt;
    if (vm.count("rao-length-m")) opt.wamit_ulen_m = vm["rao-length-m"].as<double>();
    ship.rao = std::make_shared<RaoTable>(read_rao_file(ship.rao_file, opt));
  }
  return ship;
}

// The synthesized seaway: a sea state from the table, then the explicit flags over it.
void seaway_from_flags(const po::variables_map& vm, SeawayParams& sw) {
  double wind_m_s = 0.0;
  const FlagValues flags(vm);
  std::vector<SeaState> table(builtin_sea_states().begin(), builtin_sea_states().end());
  if (vm.count("sea-state-table"))
    table = load_sea_state_table(vm["sea-state-table"].as<std::string>());
  if (vm.count("sea-state")) {
    const std::string name = vm["sea-state"].as<std::string>();
    const SeaState* ss = find_sea_state(table, name);
    if (!ss)
      bad_flag("sea-state", name,
               "unknown sea state (valid values are " + sea_state_names(table) + ")");
    sw.spectrum.hs_m = ss->hs_m;
    sw.spectrum.tp_s = ss->tp_s;
    wind_m_s = ss->wind_speed_m_s;
  }
  describe(flags, sw.spectrum);  // the sea state's Hs and Tp unless --hs-m / --tp-s
  if (!vm.count("sea-state") && !vm.count("hs-m") &&
      sw.spectrum.kind != SpectrumKind::pierson_moskowitz)
    throw InputError("--sea-state or --hs-m with --tp-s/--tz-s/--t1-s is required");
  if (vm.count("tz-s"))
    sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::tz, vm["tz-s"].as<double>());
  if (vm.count("t1-s"))
    sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::t1, vm["t1-s"].as<double>());
  if (vm.count("hs-m") && !vm.count("sea-state") && !vm.count("tp-s") && !vm.count("tz-s") &&
      !vm.count("t1-s"))
    throw InputError("--hs-m needs a period: --tp-s, --tz-s or --t1-s");
  if (sw.spectrum.kind == SpectrumKind::pierson_moskowitz) {
    if (vm.count("wind-speed-kn")) wind_m_s = knots2ms(vm["wind-speed-kn"].as<double>());
    if (!(wind_m_s > 0))
      throw InputError("--spectrum pierson_moskowitz needs --wind-speed-kn or --sea-state");
    sw.spectrum = pierson_moskowitz_from_wind(wind_m_s);
  }
  describe(flags, sw);
  sw.seed = vm["seed"].as<std::uint64_t>();
  if (auto f = relation_problem(sw)) fail_relation(*f);
  if (auto e = validate(sw)) throw InputError("seaway: " + *e);
}

MotionSpec motion_from_flags(const po::variables_map& vm) {
  MotionSpec spec;
  if (vm.count("measured")) {
    spec.kind = MotionKind::measured;
    spec.measured_file = vm["measured"].as<std::string>();
  } else if (vm.count("sinusoid")) {
    spec.kind = MotionKind::sinusoidal;
    for (const auto& s : vm["sinusoid"].as<std::vector<std::string>>()) {
      int dof;
      const Sinusoid sin = parse_sinusoid(s, dof);
      spec.sinusoids[dof] = sin;
    }
  } else {
    seaway_from_flags(vm, spec.seaway);
  }
  return spec;
}

EnergyIndexParams lpd_from_flags(const po::variables_map& vm) {
  EnergyIndexParams lpd;
  lpd.roll_limit_rad = deg2rad(vm["lpd-roll-deg"].as<double>());
  lpd.pitch_limit_rad = deg2rad(vm["lpd-pitch-deg"].as<double>());
  lpd.heave_rate_limit_m_s = vm["lpd-heave-rate"].as<double>();
  lpd.threshold = vm["lpd-threshold"].as<double>();
  lpd.min_window_s = vm["lpd-min-window-s"].as<double>();
  if (auto e = validate(lpd)) throw InputError("--lpd-*: " + *e);
  return lpd;
}

std::optional<Vec3> point_from_flags(const po::variables_map& vm) {
  if (!vm.count("point")) return std::nullopt;
  const auto v = parse_number_list("point", vm["point"].as<std::string>(), ',');
  if (v.size() != 3) bad_flag("point", vm["point"].as<std::string>(), "expected x,y,z in metres");
  return Vec3(v[0], v[1], v[2]);
}

// The record's sampling grid: from the record's start for a measured one, which must be long
// enough.
struct SampleGrid {
  double t0 = 0.0;
  double dt = 0.0;
  double duration = 0.0;
  std::size_t n = 0;
};

SampleGrid sample_grid(const po::variables_map& vm, const MotionSpec& spec,
                       const BuiltMotion& motion) {
  SampleGrid g;
  g.duration = vm["duration-s"].as<double>();
  g.dt = 1.0 / vm["rate-hz"].as<double>();
  g.t0 = spec.kind == MotionKind::measured ? motion.source->t_begin() : 0.0;
  if (spec.kind == MotionKind::measured && g.t0 + g.duration > motion.source->t_end() + 1e-9)
    bad_flag("duration-s", core::number_text(g.duration),
             "longer than the measured record (" +
                 core::number_text(motion.source->t_end() - g.t0) + " s)");
  g.n = static_cast<std::size_t>(std::floor(g.duration / g.dt + 1e-9)) + 1;
  return g;
}

// The record's attributes and (empty) columns: time, wave, the six DOFs, then the deck point's.
Record record_layout(const MotionSpec& spec, const ShipModel& ship, bool with_point) {
  const SeawayParams& sw = spec.seaway;
  Record rec;
  rec.attributes = {{"dicamp_version", DICAMP_VERSION},
                    {"ship", ship.name},
                    {"motion", spec.kind == MotionKind::seaway     ? "seaway"
                               : spec.kind == MotionKind::measured ? "measured"
                                                                   : "sinusoidal"}};
  if (spec.kind == MotionKind::seaway) {
    // Six significant digits: the records written so far carry them (a label, not data).
    const auto num = [](double v) { return core::significant_text(v, 6); };
    rec.attributes.emplace_back(
        "seaway", "hs_m=" + num(sw.spectrum.hs_m) + " tp_s=" + num(sw.spectrum.tp_s) +
                      " heading_deg=" + num(rad2deg(sw.heading_rad)) + " speed_kn=" +
                      num(ms2knots(sw.speed_m_s)) + " components=" + std::to_string(sw.components) +
                      " seed=" + std::to_string(sw.seed));
  }
  rec.add("time_s", "s");
  rec.add("wave_m", "m");
  for (int d = 0; d < 6; ++d)
    rec.add(std::string(kDofNames[d]) + (d < 3 ? "_m" : "_deg"), d < 3 ? "m" : "deg");
  if (with_point) {
    for (const char* a : {"x", "y", "z"}) rec.add(std::string("point_") + a + "_m", "m");
    rec.add("point_vz_m_s", "m/s");
    for (const char* a : {"x", "y", "z"}) rec.add(std::string("point_a") + a + "_m_s2", "m/s^2");
  }
  return rec;
}

// Fills the record's columns and returns the energy index at lpd_point (added as a column when
// a deck point was asked for).
std::vector<double> sample_record(Record& rec, const BuiltMotion& motion, const SampleGrid& g,
                                  const std::optional<Vec3>& point, const Vec3& lpd_point,
                                  const EnergyIndexParams& lpd) {
  MotionEvaluator eval(motion.source);
  const std::size_t n = g.n;
  std::vector<double> roll_rate, pitch_rate, vz, az;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = g.t0 + static_cast<double>(i) * g.dt;
    const MotionSample s = eval(t);
    std::size_t c = 0;
    rec.columns[c++].push_back(t);
    rec.columns[c++].push_back(s.wave);
    for (int d = 0; d < 6; ++d) rec.columns[c++].push_back(d < 3 ? s.q[d] : rad2deg(s.q[d]));
    const ShipKinematics k = ship_kinematics(s);
    const PointKinematics lp = point_kinematics(k, lpd_point);
    if (point) {
      for (int a = 0; a < 3; ++a) rec.columns[c++].push_back(lp.p_E[a]);
      rec.columns[c++].push_back(lp.v_E.z());
      for (int a = 0; a < 3; ++a) rec.columns[c++].push_back(lp.a_S[a]);
    }
    roll_rate.push_back(s.qd[kRoll]);
    pitch_rate.push_back(s.qd[kPitch]);
    vz.push_back(lp.v_E.z());
    az.push_back(lp.a_E.z());
  }
  std::vector<double> roll_rad(n), pitch_rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    roll_rad[i] = deg2rad(rec.columns[5][i]);
    pitch_rad[i] = deg2rad(rec.columns[6][i]);
  }
  const auto ei = energy_index(lpd, roll_rad, roll_rate, pitch_rad, pitch_rate, vz, az);
  if (point) {
    rec.add("energy_index", "1");
    rec.columns.back() = ei;
  }
  return ei;
}

void print_stats(const Record& rec, const BuiltMotion& motion, const SampleGrid& g,
                 const EnergyIndexParams& lpd, const Vec3& lpd_point,
                 const std::vector<double>& ei) {
  const auto windows = quiescent_windows(lpd, rec.columns[0], ei);
  const bool spectral = !motion.harmonics.empty();
  const ChannelMoments m = spectral ? spectral_moments(motion.harmonics) : ChannelMoments{};
  auto line = [&](const char* what, double spec_v, double sampled) {
    if (spectral)
      std::printf("  %-34s %12.4f %12.4f\n", what, spec_v, sampled);
    else
      std::printf("  %-34s %12s %12.4f\n", what, "-", sampled);
  };
  std::printf("seaway statistics (%zu samples, %.1f s):\n  %-34s %12s %12s\n", g.n, g.duration,
              "quantity", "spectral", "sampled");
  line("Hs at reference point (m)", 4 * std::sqrt(m.m0[0]), 4 * stddev(rec.columns[1]));
  line("Tz encountered (s)", m.m2[0] > 0 ? kTwoPi * std::sqrt(m.m0[0] / m.m2[0]) : 0.0,
       zero_upcrossing_period(rec.columns[1], g.dt));
  line("heave significant amplitude (m)", 2 * std::sqrt(m.m0[1 + kHeave]),
       2 * stddev(rec.columns[4]));
  line("roll significant amplitude (deg)", rad2deg(2 * std::sqrt(m.m0[1 + kRoll])),
       2 * stddev(rec.columns[5]));
  line("pitch significant amplitude (deg)", rad2deg(2 * std::sqrt(m.m0[1 + kPitch])),
       2 * stddev(rec.columns[6]));
  double quiet = 0;
  for (const auto& w : windows) quiet += w.t_end - w.t_start;
  std::printf(
      "  quiescent windows (EI <= %.2f for >= %.0f s at %.1f,%.1f,%.1f): %zu, %.0f s in all\n",
      lpd.threshold, lpd.min_window_s, lpd_point.x(), lpd_point.y(), lpd_point.z(), windows.size(),
      quiet);
}

}  // namespace

int cmd_seaway(const std::vector<std::string>& args) {
  const po::options_description opts = seaway_options();
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(opts).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return kExitOk;
  }
  reject_empty_values(opts, vm);
  check_output_flags(vm);
  const ShipModel ship = ship_from_flags(vm);
  const MotionSpec spec = motion_from_flags(vm);
  const EnergyIndexParams lpd = lpd_from_flags(vm);
  const std::optional<Vec3> point = point_from_flags(vm);

  const BuiltMotion motion = build_motion(spec, ship);
  const SampleGrid grid = sample_grid(vm, spec, motion);
  Record rec = record_layout(spec, ship, point.has_value());
  const Vec3 lpd_point = point.value_or(ship.landing_spot_S);
  const std::vector<double> ei = sample_record(rec, motion, grid, point, lpd_point, lpd);
  if (vm.count("out")) write_record(vm["out"].as<std::string>(), rec);
  if (vm.count("stats")) print_stats(rec, motion, grid, lpd, lpd_point, ei);
  return kExitOk;
}

}  // namespace dicamp::campaign
