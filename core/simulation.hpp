// One case of the aircraft-on-deck model: static equilibrium (settled with the securing devices'
// pretensions), integration with the adaptive (or fixed-step) integrator, output channels at a
// fixed rate from the dense output, running statistics, limit checks and events. A Simulation is
// the per-case workspace (not thread-safe); the model and the motion source it refers to are
// immutable and may be shared between threads.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/channels.hpp"
#include "core/dynamics.hpp"
#include "core/integrator.hpp"
#include "core/name_table.hpp"
#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/settle_cache.hpp"

namespace dicamp::core {

struct WindSetup {
  double speed_m_s = 0.0;  // true wind
  double from_rad = 0.0;   // direction it blows FROM, relative to the ship's bow (90 = starboard)
};

// Minimum distance between an airframe point and a ship object (a segment; a point when a = b).
struct ClearancePair {
  std::string name;  // channel clearance.<name>
  Vec3 aircraft_A = Vec3::Zero();
  Vec3 object_a_S = Vec3::Zero(), object_b_S = Vec3::Zero();
};

// Revision of the solver's results: bumped whenever a change makes the same case file give
// different results (physics, numerics, defaults). Campaign case ids include it, so results of
// an older revision are never mixed into a resumed campaign: its cases are planned anew.
//   2: force-element stations by default, unsprung weight at the axle, tire release 50 ms.
//   3: parametric roll excited at the wave frequency (strip Froude-Krylov), waterplane-shaped
//      heave/pitch averaging, whole-aircraft CG at the origin, one drag law, statics on the
//      heeled deck, pitchback only after nose contact.
//   4: a campaign case's id (and so its wave seed) hashes its parameters as read, defaults
//      included, not its TOML text: every campaign's ids and random phases change (a case
//      file's own results do not), and cases that differed only in spelling are one case.
//   5: cheaper force-element stations (block-diagonal mass solve, force balance to 1e-6 of the
//      oleo's spring force instead of 1e-9) and a ship-motion node every 0.5 / omega_max
//      instead of 0.25: every result moves by round-off to ~1e-4 relative (below the campaign
//      tolerance); the reference campaign runs at rel_tol 1e-4.
//   6: the error norm's absolute scales in like units (velocities and body rates to 1e-5 m/s
//      and rad/s instead of 1e-6 and 1e-7, tire forces to 0.1 N instead of 1e-3 N: 25% fewer
//      steps), and a case-file table left out logs its defaults (as one spelt out at them
//      does), so every campaign's ids and wave seeds change.
//   7: dopri54 steps end on output times where that saves evaluations (the output reuses the
//      step's end-point evaluation), and ship-motion nodes lie up to 0.3 s apart instead of
//      0.1 s: results move within the integration error; every campaign's ids change.
inline constexpr int kModelRevision = 7;

// Time budget of a case (README "Time budget"): a case ends with Termination::wall_time after
// this much wall-clock time (settling included), and with Termination::max_steps after this
// many attempted steps (a simulation's default for [solver] max_steps; IntegratorOptions used
// on its own stays unlimited). 1e8 steps is ~10^4 times a 600 s case at the default
// tolerances; one hour is ~100 times its wall time.
inline constexpr double kDefaultMaxWallS = 3600.0;
inline constexpr std::int64_t kDefaultMaxSteps = 100'000'000;

struct SimulationOptions {
  IntegratorOptions integrator{.max_steps = kDefaultMaxSteps};
  double duration_s = 600.0;     // after the ramp-in
  double output_rate_hz = 20.0;  // channel sampling rate
  double ramp_s = 20.0;          // ship motion fades in smoothly; statistics start after it
  DofMask dofs;
  bool brakes_on = true;
  DeckParams deck;
  Placement placement;
  double slide_threshold_m = 0.05;  // footprint movement over the deck that counts as a slide
  // Securing, rotor and wind.
  ProbeEngagement probe;
  std::vector<LashingParams> lashings;
  RotorSetup rotor;
  WindSetup wind;
  double ship_speed_m_s = 0.0;  // mean speed: adds -U x to the air velocity over the deck
  // Landing: start this far above the resting height, sinking at this speed, gear extended.
  double initial_height_m = 0.0;
  double sink_speed_m_s = 0.0;
  std::vector<ClearancePair> clearances;
  bool stop_on_limit = false;            // end the case at the first limit exceedance
  bool massless_stations = true;         // stations as force elements (see DynamicsContext)
  double max_wall_s = kDefaultMaxWallS;  // wall-clock budget of initial_state() + run (s)
};

std::optional<std::string> validate(const SimulationOptions& o);

inline constexpr NameTable<bool, 2> kStationModelNames{
    {{"unsprung_mass", false}, {"massless", true}}};

// The rule over two of the [solver] keys, named at h_max_s (so a reader reports it at that
// key's line): h_max_s >= h_min_s.
std::optional<FieldProblem> relation_problem(const IntegratorOptions& o);

// The [solver] table's described keys (core/param.hpp); its `freeze` list, names checked
// against the aircraft's stations, is described in campaign/config/case_motion_params.hpp.
template <class V>
void describe_solver(V& v, SimulationOptions& o) {
  IntegratorOptions& in = o.integrator;
  v.choice({"integrator", "time integrator"}, in.method, kIntegratorNames);
  // 1e-13: the smallest validate(IntegratorOptions) takes (below, double precision cannot hold
  // the step's error to it).
  v.number({"rel_tol", "relative error tolerance per step", Rule::range(1e-13, 1e-1)}, in.rel_tol);
  v.number({"abs_tol", "absolute error tolerance per step", Rule::range(1e-16, 1e-1)}, in.abs_tol);
  v.number({"h_initial_s", "first step, clamped into [h_min_s, h_max_s]", ranges::h_initial_s()},
           in.h_initial);
  v.number(
      {"h_min_s", "a step that must go below it ends the case (step_underflow)", ranges::h_min_s()},
      in.h_min);
  v.number({"h_max_s", "largest step", ranges::h_max_s()}, in.h_max);
  v.number({"rk4_step_s", "rk4: the largest uniform step <= this", ranges::rk4_step_s()},
           in.rk4_step);
  v.integer({"max_steps", "time budget in attempted steps (-1 = unlimited, 0 not allowed)",
             ranges::max_steps()},
            in.max_steps);
  v.number(
      {"max_wall_s", "time budget in wall-clock seconds, settling included", ranges::max_wall_s()},
      o.max_wall_s);
  v.choice({"station_model", "stations as force elements (massless) or with their own mass"},
           o.massless_stations, kStationModelNames);
}

struct Event {
  std::string name;  // first_slide, tire_slide, lift_off, turnover, pitchback, touchdown,
                     // limit_exceeded
  double t = 0.0;
  std::string detail;  // which wheel or channel, by how much
};

struct SimulationSummary {
  IntegrationStats integration;
  std::vector<ChannelStats> stats;  // per channel, from t >= stats_from_s
  double stats_from_s = 0.0;        // ramp_s with ship motion, else 0
  std::vector<Event> events;
  State final_state = State::Zero();  // state at integration.t_end (warm starts, checks)
  double simulated_s = 0.0;
  // Output samples that evaluated the equations of motion themselves (the others are a step's
  // end point and read its evaluation); integration.rhs_evaluations counts the steps' own.
  std::int64_t output_evaluations = 0;
  double wall_s = 0.0;
  std::string stop_reason;  // limit or blow-up that ended the case early
  double real_time_factor() const { return wall_s > 0 ? simulated_s / wall_s : 0.0; }
  bool completed() const { return integration.termination == Termination::completed; }
};

// Receives every output sample (all channels, registry order).
class ChannelSink {
 public:
  virtual ~ChannelSink() = default;
  virtual void on_sample(double t, std::span<const double> values) = 0;
  // Asked after every accepted step: true ends the run there as completed (the record is long
  // enough: campaign.record_length), with the samples of that step already delivered.
  virtual bool stop_requested() const { return false; }
};

class Simulation {
 public:
  // motion: null for a fixed ship at `fixed_ship` (drop tests, static heel and trim).
  Simulation(std::shared_ptr<const AircraftModel> model, SimulationOptions options,
             std::shared_ptr<const MotionSource> motion, MotionSample fixed_ship = {});

  const ChannelRegistry& channels() const { return channels_; }
  const DynamicsContext& context() const { return ctx_; }
  // The warm starts the run's evaluations left (copy it to evaluate as the run would next).
  const DynamicsWorkspace& workspace() const { return ws_; }
  const SimulationOptions& options() const { return options_; }
  // Static equilibrium on the deck at its t = 0 pose, then (with pretensioned lashings, an
  // engaged probe with preload, or a heeled/trimmed deck) settled on the still deck with the
  // anchors and rest lengths re-resolved, so the pretensions hold at rest.
  State initial_state();
  // Settle through `cache` (core/settle_cache.hpp): `configuration_key` must hold every input of
  // the settle the simulation cannot see in its own options (the aircraft model's content, every
  // option's value); the simulation appends the bits of the air velocity, the ramp and the
  // ship's sample at t = 0 itself, so a case shares a start only where all of them agree.
  void use_settle_cache(std::shared_ptr<SettleCache> cache, std::string configuration_key);

  // The wall-clock budget (max_wall_s) counts from the first of initial_state() / run_from().
  SimulationSummary run(ChannelSink* sink = nullptr) { return run_from(initial_state(), sink); }
  SimulationSummary run_from(State x0, ChannelSink* sink);
  // Channel values at (t, x), registry order.
  void channel_values(double t, const State& x, std::span<double> out);

 private:
  void build_channels();
  void securing_channel_values(const Evaluation& ev, const State& x, std::span<double> out) const;
  void resolve_securing(const State& x);
  SettledStart settled_start();
  std::string settle_key();
  bool settle(State& x);  // false when the wall-clock budget ran out
  std::shared_ptr<SettleCache> settle_cache_;
  std::string configuration_key_;
  // Starts the budget clock if not started; true once max_wall_s has passed.
  bool over_budget();
  // Termination reason of a run stopped by the budget or by the model.
  void finish_summary(SimulationSummary& summary, bool out_of_time, const std::string& stop_reason,
                      double t0, double t1) const;
  std::chrono::steady_clock::time_point budget_start_{};
  bool budget_started_ = false;
  std::shared_ptr<const AircraftModel> model_;
  SimulationOptions options_;
  std::shared_ptr<const MotionSource> motion_source_;
  std::unique_ptr<MotionEvaluator> motion_;
  DynamicsContext ctx_;
  // The evaluation at the latest step end point (StepEnd): an output landing there reads it.
  Evaluation end_ev_;
  State end_x_ = State::Constant(std::numeric_limits<double>::quiet_NaN());
  double end_t_ = std::numeric_limits<double>::quiet_NaN();
  std::int64_t output_evaluations_ = 0;
  DynamicsWorkspace ws_;  // shared by the integration and the output samples, as they alternate
  ChannelRegistry channels_;
  struct Index {
    int ship = -1, aircraft = -1, slide = -1, station = -1, wheel = -1, tires_fz_total = -1;
    int probe = -1, lashing = -1, aero = -1, clearance = -1;
  } idx_;
  std::vector<std::string> wheel_names_;
  std::vector<double> lateral_stiffness_;  // per wheel, for the lateral deflection channel
  int nose_station_ = -1;                  // forward-most station: pitchback = it lifts off
  Vec3 probe_inplane_S_ = Vec3::Zero();    // probe's static deck-plane share (inplane_loads)
  Vec3 initial_S_ = Vec3::Zero();
  Vec3 initial_footprint_S_ = Vec3::Zero();
  bool footprint_set_ = false;
};

}  // namespace dicamp::core
