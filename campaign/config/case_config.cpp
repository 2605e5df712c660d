#include "campaign/config/case_config.hpp"

#include <cmath>
#include <cstdio>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/motion_setup.hpp"
#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"
#include "core/validation.hpp"

namespace dicamp::campaign {
namespace {

using namespace dicamp::core;
namespace rg = dicamp::campaign::ranges;

enum class OnOff { on, off };
constexpr std::array<std::pair<std::string_view, OnOff>, 2> kOnOffNames{
    {{"on", OnOff::on}, {"off", OnOff::off}}};

constexpr std::array<std::pair<std::string_view, MotionKind>, 3> kMotionKindNames{
    {{"seaway", MotionKind::seaway},
     {"measured", MotionKind::measured},
     {"sinusoidal", MotionKind::sinusoidal}}};

// core::kMaxWaveOmega (no ship-motion sea has periods below 0.2 s) keeps the motion evaluator's
// automatic node interval (0.25 / highest encounter frequency, core/ship_motion.hpp) above
// ~1e-4 s even at 60 kn, so that its 64-bit node index t / h of any run stays exact; unbounded, a
// tiny period or a huge omega_max_rad_s overflowed it. The reader checks it per key first, to
// name the key; validate(SeawayParams) holds it for every caller.
// The smallest node interval a case may set (0 = automatic), for the same reason.
constexpr double kMinNodeInterval = 1e-5;

void read_seaway(const TomlTableReader& m, SeawayParams& sw, const ShipModel&) {
  const auto table = builtin_sea_states();
  const bool named = m.has("sea_state");
  if (named) {  // the table's Hs and Tp, which hs_m / tp_s below may still override
    const std::string name = m.required_string("sea_state");
    const SeaState* ss = find_sea_state(table, name);
    if (!ss)
      m.fail("sea_state", "\"" + name + "\": unknown sea state (valid values are " +
                              sea_state_names(table) + ")");
    sw.spectrum.hs_m = ss->hs_m;
    sw.spectrum.tp_s = ss->tp_s;
  }
  read_described(m, sw.spectrum);
  if (!named && sw.spectrum.kind != SpectrumKind::pierson_moskowitz) {
    (void)m.required_double("hs_m", rg::wave_height_m());  // "missing required key" when absent
    if (!m.has("tp_s") && !m.has("tz_s") && !m.has("t1_s"))
      m.fail("tp_s", "missing required key (or tz_s / t1_s)");
  }
  if (m.has("tz_s"))
    sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::tz,
                                        m.required_double("tz_s", rg::wave_period_s()));
  if (m.has("t1_s"))
    sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::t1,
                                        m.required_double("t1_s", rg::wave_period_s()));
  if (sw.spectrum.kind == SpectrumKind::pierson_moskowitz)
    sw.spectrum = pierson_moskowitz_from_wind(
        knots2ms(m.required_double("wind_speed_kn", rg::wind_speed_kn())));
  read_described(m, sw);
  if (!(sw.omega_max > 0)) {  // the spectrum's own upper frequency, as discretize_seaway() takes it
    const double hi = WaveSpectrum(sw.spectrum).energy_quantile(0.999);
    if (!(hi <= kMaxWaveOmega)) {
      const char* key = m.has("t1_s")   ? "t1_s"
                        : m.has("tz_s") ? "tz_s"
                        : m.has("tp_s") ? "tp_s"
                                        : "wind_speed_kn";
      char text[32];
      std::snprintf(text, sizeof text, "%.3g", hi);
      m.fail(key, std::string("the spectrum's 99.9 % energy frequency is ") + text +
                      " rad/s, above " + number_text(kMaxWaveOmega) +
                      " rad/s: not a ship-motion sea (or set omega_max_rad_s)");
    }
  }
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
  if (c.motion.node_interval_s > 0 && c.motion.node_interval_s < kMinNodeInterval)
    m.fail("node_interval_s", "must be 0 (automatic) or in [1e-05, 1]");
  switch (c.motion.kind) {
    case MotionKind::seaway:
      read_seaway(m, c.motion.seaway, c.ship);
      break;
    case MotionKind::measured:
      c.motion.measured_file = m.existing_file("file");
      break;
    case MotionKind::sinusoidal:
      for (int d = 0; d < 6; ++d) {
        const auto t = m.optional_table(kDofNames[d]);
        if (!t) continue;
        auto& s = c.motion.sinusoids[static_cast<std::size_t>(d)];
        s.amplitude =
            d < 3 ? t->required_double("amplitude_m", rg::motion_amplitude_m())
                  : deg2rad(t->required_double("amplitude_deg", rg::motion_amplitude_deg()));
        s.period_s = t->required_double("period_s", rg::motion_period_s());
        s.phase_rad = deg2rad(t->optional_double("phase_deg", 0.0, rg::phase_deg()));
        t->finish();
      }
      break;
  }
  m.finish();
}

void read_solver(const TomlTableReader& s, SimulationOptions& o, const AircraftModel& model) {
  TomlParams params(s);
  describe_solver(params, o);
  // -1 is unlimited; 0 steps would end every case before it starts.
  if (o.integrator.max_steps == 0) s.fail("max_steps", "must be -1 (unlimited) or in [1, 1e+12]");
  // DOF subsets: freeze = ["aircraft_x", "aircraft_y", "aircraft_z", "aircraft_roll",
  // "aircraft_pitch", "aircraft_yaw", "aircraft_translation", "aircraft_rotation",
  // "stations", "station:<name>"]
  for (const std::string& f : s.string_array("freeze")) {
    static constexpr std::array<std::string_view, 6> axes{"aircraft_x",     "aircraft_y",
                                                          "aircraft_z",     "aircraft_roll",
                                                          "aircraft_pitch", "aircraft_yaw"};
    bool known = false;
    for (int k = 0; k < 6; ++k) {
      if (f != axes[static_cast<std::size_t>(k)]) continue;
      (k < 3 ? o.dofs.translation[static_cast<std::size_t>(k)]
             : o.dofs.rotation[static_cast<std::size_t>(k - 3)]) = false;
      known = true;
    }
    if (f == "aircraft_translation") {
      o.dofs.translation = {false, false, false};
      known = true;
    }
    if (f == "aircraft_rotation") {
      o.dofs.rotation = {false, false, false};
      known = true;
    }
    if (f == "stations") {
      o.dofs.station = {false, false, false};
      known = true;
    }
    if (f.rfind("station:", 0) == 0) {
      const std::string name = f.substr(8);
      for (std::size_t i = 0; i < model.stations.size(); ++i)
        if (model.stations[i].name == name) {
          o.dofs.station[i] = false;
          known = true;
        }
      if (!known) s.fail("freeze", "\"" + f + "\": no station named " + name);
    }
    if (!known)
      s.fail("freeze", "\"" + f +
                           "\": unknown DOF (valid: aircraft_x/y/z/roll/pitch/yaw, "
                           "aircraft_translation, aircraft_rotation, stations, station:<name>)");
  }
  if (auto e = validate(o.integrator)) s.fail("rel_tol", *e);
  s.finish();
}

constexpr std::array<std::pair<std::string_view, RotorMode>, 3> kRotorModeNames{
    {{"stopped", RotorMode::stopped},
     {"turning", RotorMode::turning},
     {"descent", RotorMode::descent}}};

enum class SwivelSetting { as_fitted, aligned, misaligned };
constexpr std::array<std::pair<std::string_view, SwivelSetting>, 3> kSwivelSettingNames{
    {{"as_fitted", SwivelSetting::as_fitted},
     {"aligned", SwivelSetting::aligned},
     {"misaligned", SwivelSetting::misaligned}}};

constexpr std::array<std::pair<std::string_view, LashingMode>, 3> kLashingModeNames{
    {{"slack", LashingMode::slack},
     {"pretensioned", LashingMode::pretensioned},
     {"active", LashingMode::active}}};

bool find_aircraft_point(const AircraftModel& m, const std::string& name, Vec3& out) {
  for (const auto& p : m.points)
    if (p.name == name) {
      out = p.position;
      return true;
    }
  if (name.rfind("gear:", 0) == 0) {  // gear restraint: the axle of a station at full extension
    for (const auto& s : m.stations)
      if (s.name == name.substr(5)) {
        out = station_geometry(s, 0.0).axle_A;
        return true;
      }
  }
  if (name == "probe" && m.probe.fitted) {
    out = m.probe.tip_A;
    return true;
  }
  return false;
}

// The `aircraft_point` key of a lashing or clearance: a [[point]] of the aircraft file, a gear
// axle or the probe, or an error at that key.
Vec3 required_aircraft_point(const TomlTableReader& t, const CaseSpec& c) {
  const std::string name = t.required_string("aircraft_point");
  Vec3 p;
  if (!find_aircraft_point(*c.aircraft, name, p))
    t.fail("aircraft_point", "no such [[point]] in the aircraft file " + c.aircraft_file +
                                 " (or gear:<station>, probe)");
  return p;
}

// Configuration keys that change the aircraft for this case: weight and CG, servicing, swivel.
void read_operation_aircraft(const TomlTableReader& op, AircraftModel& a) {
  if (op.has("mass_kg")) {
    const double m = op.required_double("mass_kg", rg::mass_kg());
    a.inertia_A *= m / a.mass_kg;  // same radii of gyration
    a.mass_kg = m;
  }
  if (op.has("cg_offset_m")) {
    // Moving the CG by d moves every point's position relative to it by -d.
    const auto d = op.double_array("cg_offset_m", 3, rg::cg_offset_m());
    const Vec3 off(d[0], d[1], d[2]);
    for (auto& s : a.stations) s.attach_A -= off;
    a.probe.tip_A -= off;
    a.rotor.hub_A -= off;
    a.aero.center_of_pressure_A -= off;
    for (auto& p : a.points) p.position -= off;
  }
  const double tire = op.optional_double("tire_servicing", 1.0, Rule::range(0.5, 1.5));
  const double oleo = op.optional_double("oleo_servicing", 1.0, Rule::range(0.5, 1.5));
  for (auto& s : a.stations) {
    for (int k = 0; k < s.tire.stage_count; ++k) {
      auto& st = s.tire.stages[static_cast<std::size_t>(k)];
      st.k1 *= tire;
      st.k2 *= tire;
      st.k3 *= tire;
    }
    s.oleo.precharge_pressure_pa *= oleo;  // under/over-serviced pre-charge
  }
  const SwivelSetting sw =
      op.optional_enum("swivel", SwivelSetting::as_fitted, kSwivelSettingNames);
  const double angle =
      deg2rad(op.optional_double("swivel_angle_deg", 90.0, Rule::range(-180.0, 180.0)));
  for (auto& s : a.stations) {
    if (s.swivel != Swivel::free_castor || sw == SwivelSetting::as_fitted) continue;
    s.swivel = Swivel::locked;
    s.swivel_angle_rad = sw == SwivelSetting::aligned ? 0.0 : angle;
  }
  if (auto e = validate(a)) op.fail("mass_kg", *e);
  // A CG moved out of the gear's footprint: the aircraft could not stand.
  if (op.has("cg_offset_m"))
    if (auto p = footprint_problem(a)) op.fail("cg_offset_m", p->message);
}

void read_securing(const TomlTableReader& t, CaseSpec& c) {
  auto& o = c.sim;
  if (t.has("probe")) {
    const std::string state = t.required_string("probe");
    if (state != "engaged" && state != "free")
      t.fail("probe", "\"" + state + "\": unknown value (valid values are engaged, free)");
    o.probe.engaged = state == "engaged";
    if (o.probe.engaged && !c.aircraft->probe.fitted)
      t.fail("probe", "the aircraft file " + c.aircraft_file + " has no [probe]");
  }
  o.probe.preload_n = t.optional_double("probe_preload_n", 0.0, rg::force_or_zero_n());
  o.probe.traverse_speed_m_s = t.optional_double("traverse_speed_m_s", 0.0, Rule::range(-2.0, 2.0));
  for (const auto& l : t.table_array("lashing")) {
    LashingParams lp;
    lp.name = l.required_name("name");
    lp.aircraft_A = required_aircraft_point(l, c);
    if (l.has("deck_point")) {
      const std::string dp = l.required_string("deck_point");
      bool found = false;
      for (const auto& [n, p] : c.ship.points)
        if (n == dp) {
          lp.deck_S = p;
          found = true;
        }
      if (!found) l.fail("deck_point", "no such [[deck.point]] in the ship file " + c.ship_file);
    } else {
      const auto v = l.double_array("deck_m", 3, rg::ship_coordinate_m());
      lp.deck_S = Vec3(v[0], v[1], v[2]);
    }
    lp.mode = l.optional_enum("mode", LashingMode::slack, kLashingModeNames);
    lp.stiffness_n_m = l.required_double("stiffness_n_m", rg::stiffness_n_m());
    lp.damping_n_s_m = l.optional_double("damping_n_s_m", 0.0, rg::damping_n_s_m());
    lp.slack_m = l.optional_double("slack_m", 0.0, rg::slack_m());
    lp.pretension_n = l.optional_double("pretension_n", 0.0, rg::force_or_zero_n());
    if (lp.mode != LashingMode::slack && !(lp.pretension_n > 0))
      l.fail("pretension_n", "must be > 0 for a pretensioned or active lashing");
    if (lp.mode != LashingMode::slack && lp.slack_m > 0)
      l.fail("slack_m", "contradicts mode = \"" + std::string(l.optional_string("mode", "")) +
                            "\" (a pretensioned lashing has no slack)");
    for (const auto& prev : o.lashings)
      if (prev.name == lp.name) l.fail("name", "\"" + lp.name + "\": duplicate lashing name");
    l.finish();
    o.lashings.push_back(lp);
  }
  if (o.lashings.size() > static_cast<std::size_t>(kMaxLashings))
    t.fail("lashing", "at most 8 lashings");
  t.finish();
}

// [case]: the name, the aircraft and ship files (or their texts already read) and the
// described [case] keys.
void read_case_table(const TomlTableReader& root, const ResolvedFiles& resolved, CaseSpec& c) {
  const TomlTableReader cs = root.required_table("case");
  // A campaign names its cases "<campaign>/<id>": '/' is allowed here, and the length holds
  // a campaign name, the '/' and the 16-digit id.
  c.name = cs.optional_name("name", "case", kMaxNameLength + 17, true);
  if (resolved.aircraft) {
    (void)cs.required_string("aircraft");
    c.aircraft_file = resolved.aircraft_path;
    c.aircraft = load_aircraft_config_text(*resolved.aircraft, resolved.aircraft_path);
  } else {
    c.aircraft_file = cs.existing_file("aircraft");
    c.aircraft = load_aircraft_config(c.aircraft_file);
  }
  if (resolved.ship) {
    (void)cs.required_string("ship");
    c.ship_file = resolved.ship_path;
    c.ship = load_ship_config_text(*resolved.ship, resolved.ship_path);
  } else {
    c.ship_file = cs.existing_file("ship");
    c.ship = load_ship_config(c.ship_file);
  }
  TomlParams case_params(cs);
  describe_case_table(case_params, c);
  cs.finish();
}

// The wind of the [motion] table's named sea state (0 without one); [wind] may override it.
double sea_state_wind_kn(const TomlTableReader& root) {
  double wind_default_kn = 0.0;
  if (const auto mt = root.optional_table("motion")) {
    if (mt->has("sea_state")) {
      if (const SeaState* ss =
              find_sea_state(builtin_sea_states(), mt->optional_string("sea_state", "")))
        wind_default_kn = ms2knots(ss->wind_speed_m_s);
    }
  }
  return wind_default_kn;
}

// [operation]: the aircraft's configuration for this case, rotor, placement and deck friction.
void read_operation(const TomlTableReader& op, CaseSpec& c, AircraftModel& aircraft) {
  auto& o = c.sim;
  read_operation_aircraft(op, aircraft);
  o.rotor.mode = op.optional_enum("rotor", RotorMode::stopped, kRotorModeNames);
  if (o.rotor.mode != RotorMode::stopped && !aircraft.rotor.fitted)
    op.fail("rotor", "the aircraft file " + c.aircraft_file + " has no [rotor]");
  TomlParams operation_params(op);
  describe_operation(operation_params, o);
  if (op.has("position")) {
    const std::string name = op.required_string("position");
    bool found = false;
    for (const auto& [n, xy] : c.ship.positions)
      if (n == name) {
        o.placement.x_S = xy.x();
        o.placement.y_S = xy.y();
        found = true;
      }
    if (!found)
      op.fail("position", "no such position in [deck.positions] of the ship file " + c.ship_file);
  }
  o.brakes_on = op.optional_enum("brakes", OnOff::on, kOnOffNames) == OnOff::on;
  o.deck.friction = deck_friction(op.optional_enum("surface", DeckSurface::dry, kDeckSurfaceNames));
  o.deck.friction.mu_static = op.optional_double(
      "mu_static", o.deck.friction.mu_static, Rule{.min = 0.0, .max = 3.0, .min_exclusive = true});
  o.deck.friction.mu_dynamic = op.optional_double(
      "mu_dynamic", std::min(o.deck.friction.mu_dynamic, o.deck.friction.mu_static),
      Rule{.min = 0.0, .max = 3.0, .min_exclusive = true});
  if (o.deck.friction.mu_dynamic > o.deck.friction.mu_static)
    op.fail("mu_dynamic", "must not exceed mu_static");
  if (op.has("position_m")) {
    const auto p = op.double_array("position_m", 2, rg::ship_coordinate_m());
    o.placement.x_S = p[0];
    o.placement.y_S = p[1];
  }
  op.finish();
}

// The true wind: the sea state's, from the waves' heading, unless [wind] says otherwise.
void read_wind(const TomlTableReader& root, CaseSpec& c, double wind_default_kn) {
  auto& o = c.sim;
  const double wave_heading =
      c.fixed_ship || c.motion.kind != MotionKind::seaway ? 0.0 : c.motion.seaway.heading_rad;
  o.wind.speed_m_s = knots2ms(wind_default_kn);
  o.wind.from_rad = wave_heading;
  if (const auto w = root.optional_table("wind")) {
    o.wind.speed_m_s =
        knots2ms(w->optional_double("speed_kn", wind_default_kn, Rule::range(0.0, 150.0)));
    // Direction relative to the waves (developing seas: aligned; the probe study adds +-30 deg).
    o.wind.from_rad =
        wave_heading + deg2rad(w->optional_double("offset_deg", 0.0, Rule::range(-180.0, 180.0)));
    w->finish();
  }
}

void read_clearances(const TomlTableReader& root, CaseSpec& c) {
  for (const auto& cl : root.table_array("clearance")) {
    ClearancePair cp;
    cp.name = cl.required_name("name");
    cp.aircraft_A = required_aircraft_point(cl, c);
    const std::string obj = cl.required_string("ship_object");
    bool found = false;
    for (const auto& ob : c.ship.objects)
      if (ob.name == obj) {
        cp.object_a_S = ob.a;
        cp.object_b_S = ob.b;
        found = true;
      }
    if (!found) cl.fail("ship_object", "no such [[deck.object]] in the ship file " + c.ship_file);
    cl.finish();
    c.sim.clearances.push_back(cp);
  }
}

void read_output(const TomlTableReader& out, CaseSpec& c) {
  c.channels = out.optional_string("channels", "*");
  c.peak_window_s = out.optional_double("peak_window_s", 0.0, rg::peak_window_s());
  c.peak_channels = out.optional_string("peak_channels", "");
  // Which channels exist is known once the model is built: the CLI names these lines then.
  auto where = [&](const char* key) {
    return out.has(key)
               ? out.file() + ":" + std::to_string(out.line_of(key)) + ": " + out.dotted(key)
               : std::string();
  };
  c.channels_where = where("channels");
  c.peak_channels_where = where("peak_channels");
  if (c.peak_window_s > 0 && c.peak_channels.empty())
    out.fail("peak_channels", "missing: peak_window_s needs the channels whose peaks it frames");
  out.finish();
}

}  // namespace

CaseSpec read_case(const TomlTableReader& root, const ResolvedFiles& resolved) {
  CaseSpec c;
  c.path = root.file();
  read_case_table(root, resolved, c);
  auto& o = c.sim;
  o.deck.z_S = c.ship.landing_spot_S.z();
  o.placement.x_S = c.ship.landing_spot_S.x();
  o.placement.y_S = c.ship.landing_spot_S.y();
  const double wind_default_kn = sea_state_wind_kn(root);
  AircraftModel aircraft = *c.aircraft;
  if (const auto op = root.optional_table("operation")) read_operation(*op, c, aircraft);
  c.aircraft = std::make_shared<AircraftModel>(std::move(aircraft));
  read_motion(root.required_table("motion"), c);
  if (!c.fixed_ship && c.motion.kind == MotionKind::seaway)
    o.ship_speed_m_s = c.motion.seaway.speed_m_s;
  read_wind(root, c, wind_default_kn);
  if (const auto sec = root.optional_table("securing")) read_securing(*sec, c);
  read_clearances(root, c);
  if (const auto s = root.optional_table("solver")) read_solver(*s, o, *c.aircraft);
  if (const auto out = root.optional_table("output")) read_output(*out, c);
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
  p.simulation =
      std::make_unique<core::Simulation>(spec.aircraft, spec.sim, p.motion.source, spec.fixed_pose);
  return p;
}

}  // namespace dicamp::campaign
