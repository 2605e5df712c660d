// `dicamp quasistatic`: the quasi-static DI check (core/quasistatic.hpp) of a case file's
// aircraft, placement, deck friction and ship motion; minimum margins and their time series.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "campaign/cli/cli.hpp"
#include "campaign/cli/cli_deck_limits.hpp"
#include "campaign/cli/param_flags.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/config/case_overrides.hpp"
#include "campaign/config/motion_setup.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/record_output.hpp"
#include "core/error.hpp"
#include "core/quasistatic.hpp"
#include "core/validation.hpp"

namespace po = boost::program_options;

namespace dicamp::campaign {
namespace {

// The quasi-static check's gear-layout error (two stations named main*, one each side of the
// CG) at the aircraft file's line: the name of a station off the centreline that is not named
// main* (too few mains) or of the third main, else the attach_m of the main nearer the
// centreline (both on one side).
std::string gear_layout_error(const CaseSpec& spec, const std::string& what) {
  const std::string of = " (aircraft file of " + spec.path + ")";
  try {
    const TomlDocument doc = TomlDocument::parse_file(spec.aircraft_file);
    const auto tables = doc.root().table_array("station");
    const auto& st = spec.aircraft->stations;
    if (tables.size() != st.size() || st.empty()) return spec.aircraft_file + ": " + what + of;
    std::vector<std::size_t> mains;
    for (std::size_t i = 0; i < st.size(); ++i)
      if (st[i].name.rfind("main", 0) == 0) mains.push_back(i);
    std::size_t at = 0;
    std::string key = "name";
    if (mains.size() > 2) {
      at = mains[2];
    } else if (mains.size() < 2) {
      for (std::size_t i = st.size(); i-- > 0;)
        if (st[i].name.rfind("main", 0) != 0 &&
            std::abs(core::station_geometry(st[i], 0.0).axle_A.y()) > 1e-9)
          at = i;
    } else {
      const auto y = [&](std::size_t i) {
        return std::abs(core::station_geometry(st[i], 0.0).axle_A.y());
      };
      at = y(mains[0]) <= y(mains[1]) ? mains[0] : mains[1];
      key = "attach_m";
    }
    tables[at].fail(key, what);
  } catch (const InputError& e) {
    return e.what() + of;
  }
}

using core::rad2deg;

Record margins_record(const core::QuasiStaticSeries& r,
                      const std::vector<core::MotionSample>& motion) {
  Record rec;
  auto column = [&](const std::string& name, const std::string& unit, auto&& value) {
    rec.add(name, unit);
    auto& c = rec.columns.back();
    c.reserve(r.t.size());
    for (std::size_t i = 0; i < r.t.size(); ++i) c.push_back(value(i));
  };
  auto deg = [](const std::vector<double>& v) {
    return [&v](std::size_t i) { return rad2deg(v[i]); };
  };
  auto raw = [](const std::vector<double>& v) { return [&v](std::size_t i) { return v[i]; }; };
  column("time_s", "s", raw(r.t));
  column("roll_deg", "deg", [&](std::size_t i) { return rad2deg(motion[i].q[core::kRoll]); });
  column("pitch_deg", "deg", [&](std::size_t i) { return rad2deg(motion[i].q[core::kPitch]); });
  column("turnover_margin_deg", "deg", deg(r.turnover_margin_rad));
  column("turnover_right_margin_deg", "deg", deg(r.turnover_right_margin_rad));
  column("turnover_left_margin_deg", "deg", deg(r.turnover_left_margin_rad));
  column("pitchback_margin_deg", "deg", deg(r.pitchback_margin_rad));
  column("slide_margin", "1", raw(r.slide_margin));
  column("slide_ratio", "1", raw(r.slide_ratio));
  column("normal_load_factor", "1", raw(r.normal_load_factor));
  column("body_x_n", "N", raw(r.body_x_n));
  column("body_y_n", "N", raw(r.body_y_n));
  column("body_z_n", "N", raw(r.body_z_n));
  column("level_x_n", "N", raw(r.level_x_n));
  column("level_y_n", "N", raw(r.level_y_n));
  column("level_z_n", "N", raw(r.level_z_n));
  column("wind_y_n", "N", raw(r.wind_y_n));
  column("fmg_right_wind_n", "N", raw(r.fmg_right_wind_n));
  column("fmg_right_inertia_n", "N", raw(r.fmg_right_inertia_n));
  column("roll_wind_deg", "deg", deg(r.roll_wind_rad));
  column("roll_inertia_deg", "deg", deg(r.roll_inertia_rad));
  column("roll_total_deg", "deg", deg(r.roll_total_rad));
  return rec;
}

void print_minimum(const char* what, const core::MarginMinimum& m, double scale) {
  std::printf("  %-28s %12.4f %12.3f %10zu", what, m.value * scale, m.t,
              m.samples_at_or_below_zero);
  if (m.samples_at_or_below_zero > 0)
    std::printf(" %12.3f\n", m.first_t_at_or_below_zero);
  else
    std::printf(" %12s\n", "-");
}

po::options_description quasistatic_options() {
  po::options_description opts(
      "dicamp quasistatic: quasi-static dynamic-interface check of a case (the aircraft as a "
      "rigid\n"
      "extension of the ship): turnover, pitchback and slide margins over the case's ship motion,\n"
      "sampled at its output_rate_hz from t = 0 (no ramp: there is no transient to suppress).\n"
      "Margins <= 0 mean turnover / pitchback / slide (README \"Quasi-static DI check\").\n\n"
      "With --limits DIR also the static deck-motion limits (roll, pitch and their combined\n"
      "boundary at which turnover, pitchback or slide begins) over a grid of relative winds:\n"
      "DIR/deck_limits.csv, DIR/deck_boundary.csv, DIR/deck_limits.svg.\n\n"
      "usage: dicamp quasistatic case.toml [--duration-s s] [--out margins.csv|.h5]\n"
      "                          [--wind-speed-kn V --wind-dir-deg D --lateral-area-m2 A]\n"
      "                          [--limits DIR [--limits-wind-max-kn V] [--limits-wind-step-kn S]\n"
      "                           [--limits-dir-step-deg D] [--limits-rays N]]\n\n"
      "options");
  opts.add_options()("help,h", "this help")("case", po::value<std::string>(), "case file (TOML)")(
      "out", po::value<std::string>(), "margins time series, .csv or .h5")(
      "limits", po::value<std::string>(), "folder for the static deck-motion limits");
  // Their descriptions (campaign/config/case_overrides.hpp, core/quasistatic.hpp) with the
  // rules of the case and aircraft files.
  po::options_description check_opts("over the case and its aircraft file");
  FlagOptions flag_options(check_opts);
  double duration_s = 0.0;
  describe_duration_override(flag_options, duration_s);
  core::QuasiStaticWindInputs wind;
  describe(flag_options, wind);
  core::DeckLimitInputs limits;
  describe(flag_options, limits);
  opts.add(check_opts);
  return opts;
}

// The wind over the deck and the aircraft's wind areas.
struct WindSetup {
  double wind_kn = 0.0;
  double wind_dir_deg = 0.0;
  core::QuasiStaticAero aero;
  bool has_aero = false;  // the aircraft file has an [aero] area
};

// Defaults from the case and the aircraft file: the apparent wind over the deck (true wind of
// the case's [wind] plus the ship's speed) on the aircraft's [aero] side and frontal areas;
// the flags override.
WindSetup wind_from_flags(const po::variables_map& vm, const CaseSpec& spec) {
  WindSetup w;
  core::QuasiStaticAero& aero = w.aero;
  const core::Vec3 air = [&] {
    const double c = std::cos(spec.sim.wind.from_rad), s = std::sin(spec.sim.wind.from_rad);
    return core::Vec3(-spec.sim.wind.speed_m_s * c - spec.sim.ship_speed_m_s,
                      -spec.sim.wind.speed_m_s * s, 0.0);
  }();
  const core::AeroParams& fuselage = spec.aircraft->aero;
  w.has_aero = fuselage.side_area_m2 > 0 || fuselage.frontal_area_m2 > 0;
  core::QuasiStaticWindInputs in;
  in.wind_speed_kn = core::ms2knots(std::hypot(air.x(), air.y()));
  in.wind_dir_deg = core::rad2deg(std::atan2(-air.y(), -air.x()));
  in.lateral_area_m2 = fuselage.side_area_m2;
  in.frontal_area_m2 = fuselage.frontal_area_m2;
  in.drag_coefficient = w.has_aero ? fuselage.cd_side : 1.0;
  const FlagValues flags(vm);
  describe(flags, in);
  w.wind_kn = in.wind_speed_kn;
  w.wind_dir_deg = in.wind_dir_deg;
  aero.lateral_area_m2 = in.lateral_area_m2;
  aero.frontal_area_m2 = in.frontal_area_m2;
  if (vm.count("cp-height-m")) aero.cp_height_m = in.cp_height_m;
  // The dynamic model's coefficients per area unless one is given for both.
  aero.drag_coefficient = in.drag_coefficient;
  aero.frontal_drag_coefficient =
      vm.count("drag-coefficient") || !w.has_aero ? aero.drag_coefficient : fuselage.cd_frontal;
  if (w.wind_kn > 0 && !(aero.lateral_area_m2 > 0))
    throw InputError("--wind-speed-kn " + core::number_text(w.wind_kn) +
                     ": needs --lateral-area-m2 (the aircraft file carries no [aero] side area)");
  return w;
}

core::QuasiStaticParams checked_params(const po::variables_map& vm, const CaseSpec& spec,
                                       const WindSetup& w) {
  // The gear layout comes from the aircraft file: its errors name that file too.
  core::QuasiStaticParams params = [&] {
    try {
      return core::quasistatic_params(*spec.aircraft, w.aero, spec.sim.deck.friction.mu_static);
    } catch (const InputError& e) {
      throw InputError(gear_layout_error(spec, e.what()));
    }
  }();
  if (!vm.count("cp-height-m") && w.has_aero)
    params.cp_height_m =
        params.cg_height_m - spec.aircraft->aero.center_of_pressure_A.z();  // z down
  if (auto e = core::validate(params))
    throw InputError(spec.aircraft_file + ": quasi-static parameters: " + *e);
  return params;
}

// The sample times and the ship motion at them (the fixed pose for a fixed ship).
struct MotionSeries {
  std::vector<double> t;
  std::vector<core::MotionSample> motion;
};

MotionSeries sample_motion(const po::variables_map& vm, const CaseSpec& spec, double duration) {
  const double rate = spec.sim.output_rate_hz;
  // The series is held in memory: at most kMaxSamples samples (a 1e6 s case at 10 Hz).
  constexpr double kMaxSamples = 1e7;
  if (!(duration * rate <= kMaxSamples))
    throw InputError(
        std::string(vm.count("duration-s") ? "--duration-s" : spec.path + ": case.duration_s") +
        " = " + core::number_text(duration) + " s at output_rate_hz = " + core::number_text(rate) +
        ": more than " + core::number_text(kMaxSamples) +
        " quasi-static samples (shorten it or lower the rate)");
  const auto n = static_cast<std::size_t>(std::llround(duration * rate)) + 1;
  MotionSeries m{std::vector<double>(n), std::vector<core::MotionSample>(n, spec.fixed_pose)};
  for (std::size_t i = 0; i < n; ++i) m.t[i] = static_cast<double>(i) / rate;
  if (!spec.fixed_ship) {
    const core::BuiltMotion built = build_motion(spec.motion, spec.ship);
    core::MotionEvaluator eval(built.source);
    for (std::size_t i = 0; i < n; ++i) m.motion[i] = eval(m.t[i]);
  }
  return m;
}

void print_summary(const CaseSpec& spec, const core::QuasiStaticParams& params,
                   const core::QuasiStaticOperation& op, const WindSetup& w,
                   const core::FootprintGeometry& g, const core::QuasiStaticSeries& r,
                   std::size_t n, double duration) {
  const double rate = spec.sim.output_rate_hz;
  std::printf(
      "quasi-static check, case %s: %s at (%.2f, %.2f) m, yaw %.1f deg, mu %.2f, wind %.1f kn from "
      "%.1f deg\n",
      spec.name.c_str(), spec.aircraft->name.c_str(), op.placement.x_S, op.placement.y_S,
      rad2deg(op.placement.yaw_rad), params.mu, w.wind_kn, w.wind_dir_deg);
  std::printf(
      "footprint: CG height %.3f m, TOR %.2f deg, TOL %.2f deg, PBD %.3f m (pitchback angle %.2f "
      "deg), "
      "track %.3f m, K %.4g N/m\n",
      params.cg_height_m, rad2deg(g.tor_rad), rad2deg(g.tol_rad), g.pbd_m,
      rad2deg(g.pitchback_angle_rad), g.track_m, params.gear_stiffness_n_m);
  std::printf(
      "wind areas: side %.3g m^2 (Cd %.4g), frontal %.3g m^2 (Cd %.4g), centre of pressure %.3f m "
      "above the deck\n",
      params.lateral_area_m2, params.drag_coefficient, params.frontal_area_m2,
      params.frontal_drag_coefficient.value_or(params.drag_coefficient), params.cp_height_m);
  std::printf("%zu samples, %.1f s at %.4g Hz\n", n, duration, rate);
  std::printf("  %-28s %12s %12s %10s %12s\n", "margin", "min", "at t (s)", "n <= 0", "first (s)");
  const double to_deg = 180.0 / core::kPi;
  print_minimum("turnover (deg)", r.summary.turnover, to_deg);
  print_minimum("turnover right (deg)", r.summary.turnover_right, to_deg);
  print_minimum("turnover left (deg)", r.summary.turnover_left, to_deg);
  print_minimum("pitchback (deg)", r.summary.pitchback, to_deg);
  print_minimum("slide (mu - ratio)", r.summary.slide, 1.0);
}

void write_margins(const std::string& path, const CaseSpec& spec,
                   const core::QuasiStaticParams& params, const WindSetup& w,
                   const core::FootprintGeometry& g, const core::QuasiStaticSeries& r,
                   const std::vector<core::MotionSample>& motion) {
  Record rec = margins_record(r, motion);
  rec.attributes = {
      {"dicamp_version", DICAMP_VERSION},
      {"case", spec.path},
      {"aircraft", spec.aircraft->name},
      {"ship", spec.ship.name},
      {"method", "quasi-static DI check ([FERRIER12] eqs 4-15)"},
      {"wind_speed_kn", core::number_text(w.wind_kn)},
      {"wind_dir_deg", core::number_text(w.wind_dir_deg)},
      {"drag_coefficient", core::number_text(params.drag_coefficient)},
      {"frontal_drag_coefficient",
       core::number_text(params.frontal_drag_coefficient.value_or(params.drag_coefficient))},
      {"lateral_area_m2", core::number_text(params.lateral_area_m2)},
      {"frontal_area_m2", core::number_text(params.frontal_area_m2)},
      {"cp_height_m", core::number_text(params.cp_height_m)},
      {"cg_height_m", core::number_text(params.cg_height_m)},
      {"tor_deg", core::number_text(rad2deg(g.tor_rad))},
      {"tol_deg", core::number_text(rad2deg(g.tol_rad))},
      {"pbd_m", core::number_text(g.pbd_m)},
      {"gear_stiffness_n_m", core::number_text(params.gear_stiffness_n_m)},
      {"mu", core::number_text(params.mu)}};
  write_record(path, rec);
}

}  // namespace

int cmd_quasistatic(const std::vector<std::string>& args) {
  const po::options_description opts = quasistatic_options();
  const auto parsed = parse_subcommand(opts, args, "case", "a case file", "quasistatic");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (vm.count("out")) (void)record_format_for(vm["out"].as<std::string>(), "--out");

  CaseSpec spec = load_case_file(vm["case"].as<std::string>());
  double duration = spec.sim.duration_s;
  const FlagValues flags(vm);
  describe_duration_override(flags, duration);
  core::DeckLimitInputs limits;
  describe(flags, limits);
  const WindSetup wind = wind_from_flags(vm, spec);
  const core::QuasiStaticParams params = checked_params(vm, spec, wind);
  core::QuasiStaticOperation op;
  op.placement = spec.sim.placement;
  op.deck_z_S = spec.sim.deck.z_S;
  op.wind_speed_m_s = core::knots2ms(wind.wind_kn);
  op.wind_from_rad = core::deg2rad(wind.wind_dir_deg);

  const MotionSeries m = sample_motion(vm, spec, duration);
  const core::QuasiStaticSeries r = core::quasistatic_series(params, op, m.t, m.motion);
  const core::FootprintGeometry g = core::footprint_geometry(params);
  print_summary(spec, params, op, wind, g, r, m.t.size(), duration);
  if (vm.count("out"))
    write_margins(vm["out"].as<std::string>(), spec, params, wind, g, r, m.motion);
  if (vm.count("limits"))
    write_deck_limits(vm["limits"].as<std::string>(), spec, params, op, limits);
  return kExitOk;
}

}  // namespace dicamp::campaign
