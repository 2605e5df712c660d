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

#include <memory>
#include <string>

#include "core/aircraft.hpp"
#include "core/physical_ranges.hpp"
#include "core/ship_model.hpp"
#include "core/simulation.hpp"

namespace dicamp::campaign {

class TomlTableReader;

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

// A campaign case's aircraft and ship files as resolved by its levels, in memory: when given,
// they stand for the files the [case] aircraft/ship keys name (the keys are read, their values
// not opened). `*_path` names the text in errors and is where its relative paths start from
// (beside the file it was resolved from).
struct ResolvedFiles {
  const std::string* aircraft = nullptr;
  std::string aircraft_path;
  const std::string* ship = nullptr;
  std::string ship_path;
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
