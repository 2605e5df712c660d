// One simulation case: the case file (configs/cases/*.toml) that `dicamp simulate` runs and that
// the campaign planner generates, resolved into the core structs.
//
//   [case]      name, aircraft, ship (paths relative to the case file), duration_s, ramp_s,
//               output_rate_hz, seed
//   [operation] brakes = "on"|"off", surface = "dry"|"wet"|"oily", yaw_deg, position_m = [x, y]
//   [motion]    kind = "seaway"|"measured"|"sinusoidal"|"fixed" and its keys (README)
//   [solver]    integrator, rel_tol, abs_tol, h_initial_s, h_min_s, h_max_s, rk4_step_s, freeze
//   [output]    channels = "gear.*,tire.*" (time series to keep)
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>

#include "campaign/config/parameter_log.hpp"
#include "core/aircraft.hpp"
#include "core/physical_ranges.hpp"
#include "core/ship_model.hpp"
#include "core/simulation.hpp"

namespace dicamp::campaign {

class TomlTableReader;
class TomlOverlay;

struct CaseSpec {
  std::string path;  // the case file (or a description of where the case came from)
  std::string name;
  std::string aircraft_file, ship_file;
  std::shared_ptr<const core::AircraftModel> aircraft;
  core::ShipModel ship;
  core::MotionSpec motion;
  bool fixed_ship = false;
  core::MotionSample fixed_pose;  // kind = "fixed": static heel and trim
  core::SimulationOptions sim;
  std::string channels = "*";  // time-series selection
  // Keep only the window of this length around the peak of each of these channels (Dynaface
  // practice: the 40 s around a peak event); 0 = whole record.
  double peak_window_s = 0.0;
  std::string peak_channels;
  // "file:line: output.channels" (and peak_channels) where the case file sets them, "" if not:
  // a pattern that matches no channel of the model is said at that line.
  std::string channels_where, peak_channels_where;
  // Every value read, defaults included (parameter_log.hpp), where the reader kept a log (a
  // campaign's case: /case/parameters).
  ParameterLog parameters;
};

// Described keys (core/param.hpp) of the [case] table besides name, aircraft and ship.
template <class V>
void describe_case_table(V& v, CaseSpec& c) {
  namespace rg = core::ranges;
  v.number({"duration_s", "simulated time after the ramp-in", rg::duration_s(), core::kRequired},
           c.sim.duration_s);
  v.number(
      {"ramp_s", "ship motion fades in over this time; statistics start after it", rg::ramp_s()},
      c.sim.ramp_s);
  v.number({"output_rate_hz", "channel sampling rate", core::Rule{.min = 0.1, .max = 10000.0}},
           c.sim.output_rate_hz);
  // 2^62: the wave seeds a campaign derives are below it (derive_wave_seed).
  v.integer({"seed", "random-phase seed of the seaway (a campaign derives it)",
             core::Rule::range(0.0, 0x1p62)},
            c.motion.seaway.seed);
}

// Described keys of the [operation] table that set the simulation directly (the aircraft's
// weight, CG, servicing and swivel, the deck friction and the position are read by hand).
template <class V>
void describe_operation(V& v, core::SimulationOptions& o) {
  namespace rg = core::ranges;
  v.number({"thrust_fraction", "rotor thrust / weight (descent: before touchdown; turning: steady)",
            core::Rule::range(0.0, 1.5)},
           o.rotor.thrust_fraction);
  v.number({"thrust_decay_s", "descent: thrust decay after the first wheel contact",
            rg::time_constant_s()},
           o.rotor.decay_time_s);
  v.number({"initial_height_m", "landing: start this far above the resting height", rg::height_m()},
           o.initial_height_m);
  v.number({"sink_speed_m_s", "landing: sink speed at the start", core::Rule::range(-10.0, 10.0)},
           o.sink_speed_m_s);
  v.flag({"stop_on_limit", "end the case at the first limit exceedance"}, o.stop_on_limit);
  v.number({"yaw_deg", "aircraft alignment relative to the ship centreline",
            core::Rule::range(-180.0, 180.0), false, core::KeyUnit::deg},
           o.placement.yaw_rad);
  v.number({"slide_threshold_m", "footprint movement over the deck that counts as a slide",
            rg::slide_threshold_m()},
           o.slide_threshold_m);
}

// The [operation] keys that change the aircraft for this case: weight and CG, servicing, swivel.
enum class SwivelSetting { as_fitted, aligned, misaligned };
inline constexpr std::array<std::pair<std::string_view, SwivelSetting>, 3> kSwivelSettingNames{
    {{"as_fitted", SwivelSetting::as_fitted},
     {"aligned", SwivelSetting::aligned},
     {"misaligned", SwivelSetting::misaligned}}};
struct OperationAircraft {
  double mass_kg = 0.0;  // the reader starts from the aircraft file's
  core::Vec3 cg_offset = core::Vec3::Zero();
  double tire_servicing = 1.0, oleo_servicing = 1.0;
  SwivelSetting swivel = SwivelSetting::as_fitted;
  double swivel_angle_rad = core::deg2rad(90.0);
};
template <class V>
void describe(V& v, OperationAircraft& a) {
  namespace rg = core::ranges;
  v.number({"mass_kg", "this case's weight (inertia scaled: same radii of gyration)", rg::mass_kg(),
            false, core::KeyUnit::si, "the aircraft file's mass_kg"},
           a.mass_kg);
  v.numbers({"cg_offset_m", "CG moved by this from the aircraft file's (aircraft axes)",
             rg::cg_offset_m()},
            core::coordinates(a.cg_offset));
  v.number({"tire_servicing", "tire stiffness factor (under- or over-inflated)",
            core::Rule::range(0.5, 1.5)},
           a.tire_servicing);
  v.number({"oleo_servicing", "oleo pre-charge pressure factor", core::Rule::range(0.5, 1.5)},
           a.oleo_servicing);
  v.choice({"swivel", "free-castoring wheels: as fitted, locked aligned, or locked at an angle"},
           a.swivel, kSwivelSettingNames);
  v.number({"swivel_angle_deg", "swivel = \"misaligned\": the locked wheels' angle",
            core::Rule::range(-180.0, 180.0), false, core::KeyUnit::deg},
           a.swivel_angle_rad);
}

// The [operation] keys that place the aircraft on the deck and set the deck.
enum class OnOff { on, off };
inline constexpr std::array<std::pair<std::string_view, OnOff>, 2> kOnOffNames{
    {{"on", OnOff::on}, {"off", OnOff::off}}};
inline constexpr std::array<std::pair<std::string_view, core::RotorMode>, 3> kRotorModeNames{
    {{"stopped", core::RotorMode::stopped},
     {"turning", core::RotorMode::turning},
     {"descent", core::RotorMode::descent}}};
struct OperationDeck {
  core::RotorMode rotor = core::RotorMode::stopped;
  std::string position;                        // "" = the landing spot
  std::array<double, 2> position_m{0.0, 0.0};  // the reader starts from the landing spot
  OnOff brakes = OnOff::on;
  core::DeckSurface surface = core::DeckSurface::dry;
  core::DeckFriction friction;  // the reader starts from the surface's
};
template <class V>
void describe(V& v, OperationDeck& d) {
  namespace rg = core::ranges;
  v.choice({"rotor", "rotor state (turning or descent need the aircraft's [rotor])"}, d.rotor,
           kRotorModeNames);
  v.text({"position",
          "a named position of the ship file's [deck.positions] (dla, traverse...)",
          {},
          false,
          core::KeyUnit::si,
          "the landing spot"},
         d.position);
  v.numbers({"position_m", "aircraft CG over this deck point (x, y ship axes); wins over position",
             rg::ship_coordinate_m(), false, core::KeyUnit::si, "the landing spot"},
            d.position_m);
  v.choice({"brakes", "wheel brakes of the stations that have them"}, d.brakes, kOnOffNames);
  v.choice({"surface", "deck surface: sets the friction coefficients"}, d.surface,
           core::kDeckSurfaceNames);
  v.number({"mu_static", "static tire-deck friction coefficient",
            core::Rule{.min = 0.0, .max = 3.0, .min_exclusive = true}, false, core::KeyUnit::si,
            "the surface's"},
           d.friction.mu_static);
  v.number({"mu_dynamic", "sliding friction coefficient (at most mu_static)",
            core::Rule{.min = 0.0, .max = 3.0, .min_exclusive = true}, false, core::KeyUnit::si,
            "the surface's, at most mu_static"},
           d.friction.mu_dynamic);
}

// [wind]: the true wind, by default the named sea state's, from the waves' heading.
struct WindSettings {
  double speed_m_s = 0.0;  // the reader starts from the sea state's
  double offset_rad = 0.0;
};
template <class V>
void describe(V& v, WindSettings& w) {
  v.number({"speed_kn", "true wind speed", core::Rule::range(0.0, 150.0), false, core::KeyUnit::kn,
            "the [motion] sea state's wind (0 without one)"},
           w.speed_m_s);
  v.number({"offset_deg", "wind direction relative to the waves' heading (probe study: +-30)",
            core::Rule::range(-180.0, 180.0), false, core::KeyUnit::deg},
           w.offset_rad);
}

// [securing]: the probe's hold and the traverse.
enum class ProbeHold { engaged, free };
inline constexpr std::array<std::pair<std::string_view, ProbeHold>, 2> kProbeHoldNames{
    {{"engaged", ProbeHold::engaged}, {"free", ProbeHold::free}}};
struct SecuringSettings {
  ProbeHold probe = ProbeHold::free;
  core::ProbeEngagement engagement;
};
template <class V>
void describe(V& v, SecuringSettings& s) {
  namespace rg = core::ranges;
  v.choice(
      {"probe", "engaged: the probe is held by the RSD or grid (needs the aircraft's [probe])"},
      s.probe, kProbeHoldNames);
  v.number({"probe_preload_n", "hold-down pull at zero deflection (RSD claw preload)",
            rg::force_or_zero_n()},
           s.engagement.preload_n);
  v.number({"traverse_speed_m_s", "anchor speed along the deck's x (traversing phase)",
            core::Rule::range(-2.0, 2.0)},
           s.engagement.traverse_speed_m_s);
}

// The end points of a [[securing.lashing]] (its other keys: describe(LashingParams)) and of a
// [[clearance]]: names of the aircraft file's points and the ship file's deck points.
struct LashingEnds {
  std::string aircraft_point;
  std::string deck_point;
  core::Vec3 deck_m = core::Vec3::Zero();
};
template <class V>
void describe(V& v, LashingEnds& e) {
  v.text({"aircraft_point",
          "a [[point]] of the aircraft file, gear:<station> or probe",
          {},
          core::kRequired},
         e.aircraft_point);
  v.text({"deck_point", "a [[deck.point]] of the ship file (or give deck_m)"}, e.deck_point);
  v.when(e.deck_point.empty(), "no deck_point", [&] {
    v.numbers({"deck_m", "deck end, ship axes", core::ranges::ship_coordinate_m(), core::kRequired},
              core::coordinates(e.deck_m));
  });
}
struct ClearanceSpec {
  std::string name, aircraft_point, ship_object;
};
template <class V>
void describe(V& v, ClearanceSpec& c) {
  v.name({"name", "the clearance's name in channels (clearance.<name>)", {}, core::kRequired},
         c.name);
  v.text({"aircraft_point",
          "a [[point]] of the aircraft file, gear:<station> or probe",
          {},
          core::kRequired},
         c.aircraft_point);
  v.text({"ship_object", "a [[deck.object]] of the ship file", {}, core::kRequired}, c.ship_object);
}

// [output]: which time series a case keeps.
template <class V>
void describe_output(V& v, CaseSpec& c) {
  v.text({"channels", "time series to keep: comma-separated globs (\"gear.*,tire.*\")"},
         c.channels);
  v.number({"peak_window_s", "keep only this window around each peak of peak_channels (0: all)",
            core::ranges::peak_window_s()},
           c.peak_window_s);
  v.text({"peak_channels", "the channels whose peaks frame the windows (globs)"}, c.peak_channels);
}

// A campaign case's values over its aircraft and ship files (its levels' and phases'
// `aircraft_file.`/`ship_file.` keys, toml_overlay.hpp): read where the reader reads those keys,
// the files themselves read as they are on disk.
struct CaseFileCache;
struct ResolvedFiles {
  std::shared_ptr<const TomlOverlay> aircraft, ship;  // or none
  CaseFileCache* cache = nullptr;                     // optional: files read once for many cases
};

// The aircraft and ship files a reader of many cases reads once (the planner reads a campaign's
// thousands of cases over a handful of files), by path and text; their values re-enter each
// case's parameter log. Not thread-safe: one per reader.
struct CaseFileCache {
  template <class Model>
  struct Read {
    Model model;
    ParameterLog log;
  };
  template <class Model>
  // By path, text and overlay signature (toml_overlay.hpp), '\0'-separated.
  using ByText = std::map<std::string, Read<Model>, std::less<>>;
  ByText<std::shared_ptr<const core::AircraftModel>> aircraft;
  ByText<core::ShipModel> ship;
};

CaseSpec read_case(const TomlTableReader& root, const ResolvedFiles& resolved = {});
CaseSpec load_case_file(const std::string& path);

// The motion source and the configured Simulation for a case.
struct PreparedCase {
  core::BuiltMotion motion;
  std::unique_ptr<core::Simulation> simulation;
};
PreparedCase prepare_case(const CaseSpec& spec);

}  // namespace dicamp::campaign
