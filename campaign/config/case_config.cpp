#include "campaign/config/case_config.hpp"

#include <cmath>
#include <map>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/case_motion_params.hpp"
#include "campaign/config/motion_setup.hpp"
#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/ship_config.hpp"
#include "campaign/config/toml_overlay.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/validation.hpp"

namespace dicamp::campaign {
namespace {

using namespace dicamp::core;
namespace rg = dicamp::campaign::ranges;

// core::kMaxWaveOmega (no ship-motion sea has periods below 0.2 s) keeps the motion evaluator's
// automatic node interval (0.25 / highest encounter frequency, core/ship_motion.hpp) above
// ~1e-4 s even at 60 kn, so that its 64-bit node index t / h of any run stays exact; unbounded, a
// tiny period or a huge omega_max_rad_s overflowed it. The reader checks it per key first, to
// name the key; validate(SeawayParams) holds it for every caller.
// The smallest node interval a case may set (0 = automatic), for the same reason.
constexpr double kMinNodeInterval = 1e-5;

// The spectrum's 99.9 % energy frequency, remembered per spectrum: the planner reads every case
// of a campaign, thousands over a handful of sea states, and the quantile costs ~2 ms.
double upper_energy_frequency(const SpectrumParams& p) { return known_energy_band(p).upper; }

void read_seaway(const TomlTableReader& m, SeawayParams& sw, const ShipModel&) {
  const auto table = builtin_sea_states();
  SeaStateName named;
  read_described(m, named);
  if (named.sea_state) {  // the table's Hs and Tp, which hs_m / tp_s below may still override
    const SeaState* ss = find_sea_state(table, *named.sea_state);
    if (!ss)
      m.fail("sea_state", "\"" + *named.sea_state + "\": unknown sea state (valid values are " +
                              sea_state_names(table) + ")");
    sw.spectrum.hs_m = ss->hs_m;
    sw.spectrum.tp_s = ss->tp_s;
  }
  read_described(m, sw.spectrum);
  // Without a named sea state, Hs and a period are required (a rule over several keys).
  if (!named.sea_state && sw.spectrum.kind != SpectrumKind::pierson_moskowitz) {
    (void)m.required_double("hs_m", rg::wave_height_m());  // "missing required key" when absent
    if (!m.has("tp_s") && !m.has("tz_s") && !m.has("t1_s"))
      m.fail("tp_s", "missing required key (or tz_s / t1_s)");
  }
  SeaPeriods periods;
  periods.from_wind = sw.spectrum.kind == SpectrumKind::pierson_moskowitz;
  read_described(m, periods);
  if (periods.tz_s) sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::tz, *periods.tz_s);
  if (periods.t1_s) sw.spectrum.tp_s = peak_period_from(sw.spectrum, PeriodKind::t1, *periods.t1_s);
  if (periods.from_wind) sw.spectrum = pierson_moskowitz_from_wind(periods.wind_speed_m_s);
  read_described(m, sw);
  if (!(sw.omega_max > 0)) {  // the spectrum's own upper frequency, as discretize_seaway() takes it
    const double hi = upper_energy_frequency(sw.spectrum);
    if (!(hi <= kMaxWaveOmega)) {
      const char* key = m.has("t1_s")   ? "t1_s"
                        : m.has("tz_s") ? "tz_s"
                        : m.has("tp_s") ? "tp_s"
                                        : "wind_speed_kn";
      m.fail(key, "the spectrum's 99.9 % energy frequency is " + significant_text(hi, 3) +
                      " rad/s, above " + number_text(kMaxWaveOmega) +
                      " rad/s: not a ship-motion sea (or set omega_max_rad_s)");
    }
  }
  if (auto f = relation_problem(sw)) m.fail(f->key, f->rule);
  // Unreachable: the described rules and the two checks above hold all of it.
  if (auto e = validate(sw, sw.omega_max > 0 ? sw.omega_max : upper_energy_frequency(sw.spectrum)))
    m.fail("heading_deg", *e);
}

void read_motion(const TomlTableReader& m, CaseSpec& c) {
  MotionKeys keys;
  read_described(m, keys);
  if (keys.kind == MotionTableKind::fixed) {
    c.fixed_ship = true;
    FixedPose pose;
    read_described(m, pose);
    c.fixed_pose.q[kRoll] = pose.roll_rad;
    c.fixed_pose.q[kPitch] = pose.pitch_rad;
    m.finish();
    return;
  }
  c.motion.kind = keys.kind == MotionTableKind::measured     ? MotionKind::measured
                  : keys.kind == MotionTableKind::sinusoidal ? MotionKind::sinusoidal
                                                             : MotionKind::seaway;
  c.motion.node_interval_s = keys.node_interval_s;
  if (c.motion.node_interval_s > 0 && c.motion.node_interval_s < kMinNodeInterval)
    m.fail("node_interval_s", "must be 0 (automatic) or in [1e-05, 1]");
  switch (c.motion.kind) {
    case MotionKind::seaway:
      read_seaway(m, c.motion.seaway, c.ship);
      break;
    case MotionKind::measured: {
      MeasuredMotionFile record;
      read_described(m, record);
      c.motion.measured_file = record.file;
      break;
    }
    case MotionKind::sinusoidal:
      for (int d = 0; d < 6; ++d) {
        const auto t = m.optional_table(kDofNames[d]);
        if (!t) continue;
        TomlParams in(*t);
        describe_sinusoid(in, c.motion.sinusoids[static_cast<std::size_t>(d)], d >= 3);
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
  // DOF subsets (SolverFreeze): which names exist is known once the aircraft is read.
  SolverFreeze frozen;
  read_described(s, frozen);
  for (const std::string& f : frozen.freeze.value_or(std::vector<std::string>{})) {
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
  if (auto f = relation_problem(o.integrator)) s.fail(f->key, f->rule);
  if (auto e = validate(o.integrator)) s.fail("rel_tol", *e);  // unreachable: the rules above
  s.finish();
}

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

// The `aircraft_point` of a lashing or clearance: a [[point]] of the aircraft file, a gear
// axle or the probe, or an error at that key.
Vec3 required_aircraft_point(const TomlTableReader& t, const std::string& name, const CaseSpec& c) {
  Vec3 p;
  if (!find_aircraft_point(*c.aircraft, name, p))
    t.fail("aircraft_point", "no such [[point]] in the aircraft file " + c.aircraft_file +
                                 " (or gear:<station>, probe)");
  return p;
}

// Configuration keys that change the aircraft for this case: weight and CG, servicing, swivel.
void read_operation_aircraft(const TomlTableReader& op, AircraftModel& a) {
  OperationAircraft set;
  set.mass_kg = a.mass_kg;
  read_described(op, set);
  a.inertia_A *= set.mass_kg / a.mass_kg;  // same radii of gyration (x 1 when not set)
  a.mass_kg = set.mass_kg;
  // Moving the CG by d moves every point's position relative to it by -d.
  const Vec3 off = set.cg_offset;
  for (auto& s : a.stations) s.attach_A -= off;
  a.probe.tip_A -= off;
  a.rotor.hub_A -= off;
  a.aero.center_of_pressure_A -= off;
  for (auto& p : a.points) p.position -= off;
  for (auto& s : a.stations) {
    for (int k = 0; k < s.tire.stage_count; ++k) {
      auto& st = s.tire.stages[static_cast<std::size_t>(k)];
      st.k1 *= set.tire_servicing;
      st.k2 *= set.tire_servicing;
      st.k3 *= set.tire_servicing;
    }
    s.oleo.precharge_pressure_pa *= set.oleo_servicing;  // under/over-serviced pre-charge
  }
  for (auto& s : a.stations) {
    if (s.swivel != Swivel::free_castor || set.swivel == SwivelSetting::as_fitted) continue;
    s.swivel = Swivel::locked;
    s.swivel_angle_rad = set.swivel == SwivelSetting::aligned ? 0.0 : set.swivel_angle_rad;
  }
  // The operation's factors against the file's other values, each named at the factor.
  for (const auto& s : a.stations)
    if (auto f = core::relation_problem(s.oleo))
      op.fail("oleo_servicing", "makes station '" + s.name + "': " + f->message());
  if (auto f = core::mass_problem(a)) op.fail(f->key, f->rule);
  if (auto e = validate(a)) op.fail("mass_kg", *e);  // unreachable: the rules above
  // A CG moved out of the gear's footprint: the aircraft could not stand.
  if (op.has("cg_offset_m"))
    if (auto p = footprint_problem(a)) op.fail("cg_offset_m", p->message);
}

// A lashing's deck end: a named deck point of the ship file, or coordinates.
Vec3 lashing_deck_end(const TomlTableReader& l, const LashingEnds& ends, const CaseSpec& c) {
  if (ends.deck_point.empty()) return ends.deck_m;
  for (const auto& [n, p] : c.ship.points)
    if (n == ends.deck_point) return p;
  l.fail("deck_point", "no such [[deck.point]] in the ship file " + c.ship_file);
}

void read_securing(const TomlTableReader& t, CaseSpec& c) {
  auto& o = c.sim;
  SecuringSettings set;
  set.probe = o.probe.engaged ? ProbeHold::engaged : ProbeHold::free;
  set.engagement = o.probe;
  read_described(t, set);
  o.probe = set.engagement;
  o.probe.engaged = set.probe == ProbeHold::engaged;
  if (o.probe.engaged && !c.aircraft->probe.fitted)
    t.fail("probe", "the aircraft file " + c.aircraft_file + " has no [probe]");
  for (const auto& l : t.table_array("lashing")) {
    LashingParams lp;
    read_described(l, lp);
    LashingEnds ends;
    read_described(l, ends);
    lp.aircraft_A = required_aircraft_point(l, ends.aircraft_point, c);
    lp.deck_S = lashing_deck_end(l, ends, c);
    if (lp.mode != LashingMode::slack && !(lp.pretension_n > 0))
      l.fail("pretension_n", "must be > 0 for a pretensioned or active lashing");
    if (lp.mode != LashingMode::slack && lp.slack_m > 0)
      l.fail("slack_m", "contradicts mode = \"" + std::string(name_of(kLashingModeNames, lp.mode)) +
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

// The case's parameter log for the aircraft or ship file it reads, their keys under `prefix`
// (the campaign's override prefixes: "aircraft_file.station[0].x_m").
LogTarget log_under(const TomlTableReader& t, const char* prefix) {
  return {t.log_target().log, t.log_target().prefix + prefix};
}

// An aircraft or ship file's model from its text (the cache's copy where the reader keeps one),
// its values logged under `prefix`.
template <class Model, class Load>
Model read_file_text(const TomlTableReader& cs, const char* prefix, const std::string& text,
                     const std::string& path, const std::shared_ptr<const TomlOverlay>& overlay,
                     CaseFileCache::ByText<Model>* cache, Load load) {
  LogTarget target = log_under(cs, prefix);
  if (!cache) return load(text, path, std::move(target), overlay);
  const std::string key = path + '\0' + text + '\0' + (overlay ? overlay->signature() : "");
  auto it = cache->find(key);
  if (it == cache->end()) {
    CaseFileCache::Read<Model> read;
    read.model = load(text, path, {&read.log, target.prefix}, overlay);
    it = cache->emplace(key, std::move(read)).first;
  }
  if (target.log) target.log->merge(it->second.log);
  return it->second.model;
}

std::shared_ptr<const AircraftModel> read_aircraft_file(const TomlTableReader& cs,
                                                        const std::string& path,
                                                        const ResolvedFiles& resolved) {
  return read_file_text(cs, "aircraft_file.", read_input_file(path), path, resolved.aircraft,
                        resolved.cache ? &resolved.cache->aircraft : nullptr,
                        load_aircraft_config_text);
}

ShipModel read_ship_file(const TomlTableReader& cs, const std::string& path,
                         const ResolvedFiles& resolved) {
  return read_file_text(cs, "ship_file.", read_input_file(path), path, resolved.ship,
                        resolved.cache ? &resolved.cache->ship : nullptr, load_ship_config_text);
}

// [case]: the name, the aircraft and ship files (with the campaign's values over them) and the
// described [case] keys.
void read_case_table(const TomlTableReader& root, const ResolvedFiles& resolved, CaseSpec& c) {
  const TomlTableReader cs = root.required_table("case");
  // A campaign names its cases "<campaign>/<id>": '/' is allowed here, and the length holds
  // a campaign name, the '/' and the 16-digit id.
  c.name = cs.optional_name("name", "case", kMaxNameLength + 17, true);
  c.aircraft_file = cs.existing_file("aircraft");
  c.aircraft = read_aircraft_file(cs, c.aircraft_file, resolved);
  c.ship_file = cs.existing_file("ship");
  c.ship = read_ship_file(cs, c.ship_file, resolved);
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
  OperationDeck deck;
  deck.position_m = {o.placement.x_S, o.placement.y_S};
  // The surface's coefficients are the defaults of mu_static and mu_dynamic: read it first.
  deck.surface = op.optional_enum("surface", DeckSurface::dry, kDeckSurfaceNames);
  const DeckFriction surface = deck_friction(deck.surface);
  deck.friction = surface;
  read_described(op, deck);
  if (!op.has("mu_dynamic"))
    deck.friction.mu_dynamic = std::min(surface.mu_dynamic, deck.friction.mu_static);
  o.rotor.mode = deck.rotor;
  if (o.rotor.mode != RotorMode::stopped && !aircraft.rotor.fitted)
    op.fail("rotor", "the aircraft file " + c.aircraft_file + " has no [rotor]");
  TomlParams operation_params(op);
  describe_operation(operation_params, o);
  if (!deck.position.empty()) {  // position_m, when given too, wins
    bool found = false;
    for (const auto& [n, xy] : c.ship.positions)
      if (n == deck.position) {
        if (!op.has("position_m")) deck.position_m = {xy.x(), xy.y()};
        found = true;
      }
    if (!found)
      op.fail("position", "no such position in [deck.positions] of the ship file " + c.ship_file);
  }
  o.placement.x_S = deck.position_m[0];
  o.placement.y_S = deck.position_m[1];
  o.brakes_on = deck.brakes == OnOff::on;
  o.deck.friction = deck.friction;
  if (o.deck.friction.mu_dynamic > o.deck.friction.mu_static)
    op.fail("mu_dynamic", "must not exceed mu_static");
  op.finish();
}

// The true wind: the sea state's, from the waves' heading, unless [wind] says otherwise.
void read_wind(const TomlTableReader& root, CaseSpec& c, double wind_default_kn) {
  auto& o = c.sim;
  const double wave_heading =
      c.fixed_ship || c.motion.kind != MotionKind::seaway ? 0.0 : c.motion.seaway.heading_rad;
  o.wind.speed_m_s = knots2ms(wind_default_kn);
  o.wind.from_rad = wave_heading;
  const TomlTableReader t = root.table_or_defaults("wind");
  WindSettings w;
  w.speed_m_s = o.wind.speed_m_s;
  read_described(t, w);
  t.finish();
  o.wind.speed_m_s = w.speed_m_s;
  // Direction relative to the waves (developing seas: aligned; the probe study adds +-30 deg).
  o.wind.from_rad = wave_heading + w.offset_rad;
}

void read_clearances(const TomlTableReader& root, CaseSpec& c) {
  for (const auto& cl : root.table_array("clearance")) {
    ClearanceSpec spec;
    read_described(cl, spec);
    ClearancePair cp;
    cp.name = spec.name;
    cp.aircraft_A = required_aircraft_point(cl, spec.aircraft_point, c);
    bool found = false;
    for (const auto& ob : c.ship.objects)
      if (ob.name == spec.ship_object) {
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
  TomlParams params(out);
  describe_output(params, c);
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
  read_operation(root.table_or_defaults("operation"), c, aircraft);
  c.aircraft = std::make_shared<AircraftModel>(std::move(aircraft));
  read_motion(root.required_table("motion"), c);
  if (!c.fixed_ship && c.motion.kind == MotionKind::seaway)
    o.ship_speed_m_s = c.motion.seaway.speed_m_s;
  read_wind(root, c, wind_default_kn);
  read_securing(root.table_or_defaults("securing"), c);
  read_clearances(root, c);
  read_solver(root.table_or_defaults("solver"), o, *c.aircraft);
  read_output(root.table_or_defaults("output"), c);
  if (auto e = validate(o)) root.fail("case", *e);  // unreachable: every rule is a key's above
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
