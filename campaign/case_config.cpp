#include "campaign/case_config.hpp"

#include <cmath>

#include "campaign/aircraft_config.hpp"
#include "campaign/toml_reader.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

using namespace dicamp::core;

enum class OnOff { on, off };
constexpr std::array<std::pair<std::string_view, OnOff>, 2> kOnOffNames{{{"on", OnOff::on}, {"off", OnOff::off}}};

constexpr std::array<std::pair<std::string_view, MotionKind>, 3> kMotionKindNames{{
    {"seaway", MotionKind::seaway}, {"measured", MotionKind::measured},
    {"sinusoidal", MotionKind::sinusoidal}}};

void read_seaway(const TomlTableReader& m, SeawayParams& sw, const ShipConfig&) {
  sw.spectrum.kind = m.optional_enum("spectrum", SpectrumKind::bretschneider, kSpectrumNames);
  const auto table = builtin_sea_states();
  if (m.has("sea_state")) {
    const std::string name = m.required_string("sea_state");
    const SeaState* ss = find_sea_state(table, name);
    if (!ss) m.fail("sea_state", "\"" + name + "\": unknown sea state (valid values are " + sea_state_names(table) + ")");
    sw.spectrum.hs_m = ss->hs_m;
    sw.spectrum.tp_s = ss->tp_s;
  } else if (sw.spectrum.kind != SpectrumKind::pierson_moskowitz) {
    sw.spectrum.hs_m = m.required_double("hs_m", Rule::positive());
    if (!m.has("tp_s") && !m.has("tz_s") && !m.has("t1_s")) m.fail("tp_s", "missing required key (or tz_s / t1_s)");
  }
  sw.spectrum.hs_m = m.optional_double("hs_m", sw.spectrum.hs_m, Rule::positive());
  sw.spectrum.gamma = m.optional_double("gamma", 3.3, Rule::range(1.0, 20.0));
  sw.spectrum.sigma_a = m.optional_double("sigma_a", 0.07, Rule::positive());
  sw.spectrum.sigma_b = m.optional_double("sigma_b", 0.09, Rule::positive());
  sw.spectrum.tp_s = m.optional_double("tp_s", sw.spectrum.tp_s, Rule::positive());
  if (m.has("tz_s")) sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::tz, m.required_double("tz_s", Rule::positive()));
  if (m.has("t1_s")) sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::t1, m.required_double("t1_s", Rule::positive()));
  if (sw.spectrum.kind == SpectrumKind::pierson_moskowitz)
    sw.spectrum = pierson_moskowitz_from_wind(knots2ms(m.required_double("wind_speed_kn", Rule::positive())));
  sw.heading_rad = deg2rad(m.required_double("heading_deg", Rule::range(-360, 360)));
  sw.speed_m_s = knots2ms(m.optional_double("speed_kn", 0.0, Rule::range(0, 60)));
  sw.spreading_s = m.optional_double("spreading_s", 0.0, Rule::non_negative());
  sw.components = static_cast<int>(m.optional_int64("components", 200, Rule::range(1, 100000)));
  sw.binning = m.optional_enum("binning", FrequencyBinning::equal_energy, kBinningNames);
  sw.omega_min = m.optional_double("omega_min_rad_s", 0.0, Rule::non_negative());
  sw.omega_max = m.optional_double("omega_max_rad_s", 0.0, Rule::non_negative());
  if (auto e = validate(sw)) m.fail("heading_deg", *e);
}

void read_motion(const TomlTableReader& m, CaseSpec& c) {
  const std::string kind = m.required_string("kind");
  if (kind == "fixed") {
    c.fixed_ship = true;
    c.fixed_pose.q[kRoll] = deg2rad(m.optional_double("roll_deg", 0.0, Rule::range(-60, 60)));
    c.fixed_pose.q[kPitch] = deg2rad(m.optional_double("pitch_deg", 0.0, Rule::range(-30, 30)));
    m.finish();
    return;
  }
  c.motion.kind = m.required_enum("kind", kMotionKindNames);
  c.motion.node_interval_s = m.optional_double("node_interval_s", 0.0, Rule::range(0.0, 1.0));
  switch (c.motion.kind) {
    case MotionKind::seaway: read_seaway(m, c.motion.seaway, c.ship); break;
    case MotionKind::measured: c.motion.measured_file = m.path_relative_to_file("file"); break;
    case MotionKind::sinusoidal:
      for (int d = 0; d < 6; ++d) {
        const auto t = m.optional_table(kDofNames[d]);
        if (!t) continue;
        auto& s = c.motion.sinusoids[static_cast<std::size_t>(d)];
        s.amplitude = d < 3 ? t->required_double("amplitude_m") : deg2rad(t->required_double("amplitude_deg"));
        s.period_s = t->required_double("period_s", Rule::positive());
        s.phase_rad = deg2rad(t->optional_double("phase_deg", 0.0));
        t->finish();
      }
      break;
  }
  m.finish();
}

void read_solver(const TomlTableReader& s, SimulationOptions& o, const AircraftModel& model) {
  auto& in = o.integrator;
  in.method = s.optional_enum("integrator", Integrator::dopri54, kIntegratorNames);
  in.rel_tol = s.optional_double("rel_tol", 1e-6, Rule::range(1e-14, 1e-1));
  in.abs_tol = s.optional_double("abs_tol", 1e-8, Rule::range(1e-16, 1e-1));
  in.h_initial = s.optional_double("h_initial_s", 1e-3, Rule::positive());
  in.h_min = s.optional_double("h_min_s", 1e-10, Rule::positive());
  in.h_max = s.optional_double("h_max_s", 0.05, Rule::positive());
  in.rk4_step = s.optional_double("rk4_step_s", 1e-3, Rule::positive());
  in.max_steps = s.optional_int64("max_steps", -1);
  // DOF subsets: freeze = ["aircraft_x", "aircraft_y", "aircraft_z", "aircraft_roll",
  // "aircraft_pitch", "aircraft_yaw", "aircraft_translation", "aircraft_rotation",
  // "stations", "station:<name>"]
  for (const std::string& f : s.string_array("freeze")) {
    static constexpr std::array<std::string_view, 6> axes{"aircraft_x", "aircraft_y", "aircraft_z",
                                                          "aircraft_roll", "aircraft_pitch", "aircraft_yaw"};
    bool known = false;
    for (int k = 0; k < 6; ++k) {
      if (f != axes[static_cast<std::size_t>(k)]) continue;
      (k < 3 ? o.dofs.translation[static_cast<std::size_t>(k)] : o.dofs.rotation[static_cast<std::size_t>(k - 3)]) = false;
      known = true;
    }
    if (f == "aircraft_translation") { o.dofs.translation = {false, false, false}; known = true; }
    if (f == "aircraft_rotation") { o.dofs.rotation = {false, false, false}; known = true; }
    if (f == "stations") { o.dofs.station = {false, false, false}; known = true; }
    if (f.rfind("station:", 0) == 0) {
      const std::string name = f.substr(8);
      for (std::size_t i = 0; i < model.stations.size(); ++i)
        if (model.stations[i].name == name) { o.dofs.station[i] = false; known = true; }
      if (!known) s.fail("freeze", "\"" + f + "\": no station named " + name);
    }
    if (!known)
      s.fail("freeze", "\"" + f + "\": unknown DOF (valid: aircraft_x/y/z/roll/pitch/yaw, "
                       "aircraft_translation, aircraft_rotation, stations, station:<name>)");
  }
  if (auto e = validate(in)) s.fail("rel_tol", *e);
  s.finish();
}

}  // namespace

CaseSpec read_case(const TomlTableReader& root) {
  CaseSpec c;
  c.path = root.file();
  const TomlTableReader cs = root.required_table("case");
  c.name = cs.optional_string("name", "case");
  c.aircraft_file = cs.path_relative_to_file("aircraft");
  c.ship_file = cs.path_relative_to_file("ship");
  c.aircraft = load_aircraft_config(c.aircraft_file);
  c.ship = load_ship_config(c.ship_file);
  auto& o = c.sim;
  o.duration_s = cs.required_double("duration_s", Rule::positive());
  o.ramp_s = cs.optional_double("ramp_s", 20.0, Rule::non_negative());
  o.output_rate_hz = cs.optional_double("output_rate_hz", 20.0, Rule{.min = 0.1, .max = 10000.0});
  const auto seed = cs.optional_int64("seed", 1, Rule::non_negative());
  c.motion.seaway.seed = static_cast<std::uint64_t>(seed);
  cs.finish();

  o.deck.z_S = c.ship.landing_spot_S.z();
  o.placement.x_S = c.ship.landing_spot_S.x();
  o.placement.y_S = c.ship.landing_spot_S.y();
  if (const auto op = root.optional_table("operation")) {
    o.brakes_on = op->optional_enum("brakes", OnOff::on, kOnOffNames) == OnOff::on;
    o.deck.friction = deck_friction(op->optional_enum("surface", DeckSurface::dry, kDeckSurfaceNames));
    o.deck.friction.mu_static = op->optional_double("mu_static", o.deck.friction.mu_static, Rule{.min = 0.0, .max = 3.0, .min_exclusive = true});
    o.deck.friction.mu_dynamic = op->optional_double("mu_dynamic", std::min(o.deck.friction.mu_dynamic, o.deck.friction.mu_static), Rule{.min = 0.0, .max = 3.0, .min_exclusive = true});
    if (o.deck.friction.mu_dynamic > o.deck.friction.mu_static) op->fail("mu_dynamic", "must not exceed mu_static");
    o.placement.yaw_rad = deg2rad(op->optional_double("yaw_deg", 0.0, Rule::range(-180, 180)));
    if (op->has("position_m")) {
      const auto p = op->double_array("position_m", 2);
      o.placement.x_S = p[0];
      o.placement.y_S = p[1];
    }
    o.slide_threshold_m = op->optional_double("slide_threshold_m", 0.05, Rule::positive());
    op->finish();
  }
  read_motion(root.required_table("motion"), c);
  if (const auto s = root.optional_table("solver")) read_solver(*s, o, *c.aircraft);
  if (const auto out = root.optional_table("output")) {
    c.channels = out->optional_string("channels", "*");
    out->finish();
  }
  if (auto e = validate(o)) root.fail("case", *e);
  return c;
}

CaseSpec load_case_file(const std::string& path) {
  const TomlDocument doc = TomlDocument::parse_file(path);
  const TomlTableReader root = doc.root();
  CaseSpec c = read_case(root);
  root.finish();
  return c;
}

PreparedCase prepare_case(const CaseSpec& spec) {
  PreparedCase p;
  if (!spec.fixed_ship) p.motion = build_motion(spec.motion, spec.ship);
  p.simulation = std::make_unique<core::Simulation>(spec.aircraft, spec.sim, p.motion.source,
                                                    spec.fixed_pose);
  return p;
}

}  // namespace dicamp::campaign
