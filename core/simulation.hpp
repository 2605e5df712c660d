// One case of the aircraft-on-deck model: static equilibrium, integration with the adaptive
// (or fixed-step) integrator, output channels at a fixed rate from the dense output, running
// statistics and events. A Simulation is the per-case workspace (not thread-safe); the model and
// the motion source it refers to are immutable and may be shared between threads.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/channels.hpp"
#include "core/dynamics.hpp"
#include "core/integrator.hpp"

namespace dicamp::core {

struct SimulationOptions {
  IntegratorOptions integrator;
  double duration_s = 600.0;      // after the ramp-in
  double output_rate_hz = 20.0;   // channel sampling rate
  double ramp_s = 20.0;           // ship motion fades in smoothly; statistics start after it
  DofMask dofs;
  bool brakes_on = true;
  DeckParams deck;
  Placement placement;
  double slide_threshold_m = 0.05;  // CG movement over the deck that counts as a slide
};

std::optional<std::string> validate(const SimulationOptions& o);

struct Event {
  std::string name;    // "first_slide", "lift_off", "tire_slide"
  double t = 0.0;
  std::string detail;  // which wheel, by how much
};

struct SimulationSummary {
  IntegrationStats integration;
  std::vector<ChannelStats> stats;  // per channel, from t >= ramp_s
  std::vector<Event> events;
  State final_state = State::Zero();  // state at integration.t_end (warm starts, checks)
  double simulated_s = 0.0;
  double wall_s = 0.0;
  double real_time_factor() const { return wall_s > 0 ? simulated_s / wall_s : 0.0; }
};

// Receives every output sample (all channels, registry order).
class ChannelSink {
 public:
  virtual ~ChannelSink() = default;
  virtual void on_sample(double t, std::span<const double> values) = 0;
};

class Simulation {
 public:
  // motion: null for a fixed ship at `fixed_ship` (drop tests, static checks).
  Simulation(std::shared_ptr<const AircraftModel> model, SimulationOptions options,
             std::shared_ptr<const MotionSource> motion, MotionSample fixed_ship = {});

  const ChannelRegistry& channels() const { return channels_; }
  const DynamicsContext& context() const { return ctx_; }
  const SimulationOptions& options() const { return options_; }
  State initial_state() const;

  SimulationSummary run(ChannelSink* sink = nullptr) { return run_from(initial_state(), sink); }
  SimulationSummary run_from(State x0, ChannelSink* sink);
  // Channel values at (t, x), registry order.
  void channel_values(double t, const State& x, std::span<double> out);

 private:
  void build_channels();
  std::shared_ptr<const AircraftModel> model_;
  SimulationOptions options_;
  std::shared_ptr<const MotionSource> motion_source_;
  std::unique_ptr<MotionEvaluator> motion_;
  DynamicsContext ctx_;
  ChannelRegistry channels_;
  struct Index {
    int ship = -1, aircraft = -1, slide = -1, station = -1, wheel = -1, tires_fz_total = -1;
  } idx_;
  std::vector<std::string> wheel_names_;
  Vec3 initial_S_ = Vec3::Zero();
  Vec3 initial_footprint_S_ = Vec3::Zero();
  bool footprint_set_ = false;
};

}  // namespace dicamp::core
