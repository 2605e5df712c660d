#include "core/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/event_monitor.hpp"
#include "core/validation.hpp"

namespace dicamp::core {
namespace {
using namespace state_index;

constexpr int kWheelChannels = detail::kEventWheelChannels;  // per wheel, as the events read them

// Per-component absolute-tolerance scales: abs_tol is a displacement (m), and each state's
// scale is what moves a gear contact point by that much. Velocities: the error lasts about
// 1/omega of the aircraft-on-gear mode (4-6 Hz, omega ~ 30 1/s), so 10 m/s per m is 3x inside
// it; body rates the same over a 1 m lever (the gear arms are 1.5-5 m); attitude over a 10 m
// lever; tire forces through 1e5 N/m, below the softest tire's 2.5e5 N/m (helo_10t). Before
// revision 6 rates were held to 1e-7 rad/s and tire forces to 1e-3 N, so steps were set by
// their zero crossings: 25% more steps, peaks no closer (tests/validation/
// test_campaign_accuracy.cpp).
State tolerance_scale() {
  State s = State::Ones();
  s.segment<4>(kQuat).setConstant(0.1);  // rad, over a 10 m lever
  s.segment<3>(kVelocity).setConstant(10.0);
  s.segment<3>(kOmega).setConstant(10.0);
  s.segment<kMaxStations>(kStationRate).setConstant(10.0);
  s.segment<2 * kMaxWheels>(kTire).setConstant(1e5);  // N
  return s;
}

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

}  // namespace

std::optional<FieldProblem> relation_problem(const IntegratorOptions& o) {
  if (!(o.h_max >= o.h_min))
    return FieldProblem{"h_max_s", o.h_max, "must be >= h_min_s = " + number_text(o.h_min)};
  return std::nullopt;
}

std::optional<std::string> validate(const SimulationOptions& o) {
  std::ostringstream os;
  if (auto e = validate(o.integrator)) return "integrator." + *e;
  if (!(o.duration_s > 0))
    os << "duration_s = " << number_text(o.duration_s) << ": must be > 0";
  else if (!(o.output_rate_hz > 0))
    os << "output_rate_hz = " << number_text(o.output_rate_hz) << ": must be > 0";
  else if (!(o.ramp_s >= 0))
    os << "ramp_s = " << number_text(o.ramp_s) << ": must be >= 0";
  else if (!(o.max_wall_s > 0))
    os << "max_wall_s = " << number_text(o.max_wall_s) << ": must be > 0";
  else if (auto e2 = validate(o.deck.friction))
    return "deck." + *e2;
  else if (o.lashings.size() > static_cast<std::size_t>(kMaxLashings))
    os << "lashings: at most " << kMaxLashings;
  else if (!(o.initial_height_m >= 0))
    os << "initial_height_m = " << number_text(o.initial_height_m) << ": must be >= 0";
  else if (o.rotor.mode == RotorMode::descent && !(o.rotor.decay_time_s > 0))
    os << "rotor.decay_time_s = " << number_text(o.rotor.decay_time_s) << ": must be > 0";
  else
    return std::nullopt;
  return os.str();
}

Simulation::Simulation(std::shared_ptr<const AircraftModel> model, SimulationOptions options,
                       std::shared_ptr<const MotionSource> motion, MotionSample fixed_ship)
    : model_(std::move(model)), options_(std::move(options)), motion_source_(std::move(motion)) {
  if (motion_source_) motion_ = std::make_unique<MotionEvaluator>(motion_source_);
  ctx_.model = model_.get();
  ctx_.deck = options_.deck;
  ctx_.dofs = options_.dofs;
  ctx_.brakes_on = options_.brakes_on;
  ctx_.motion = motion_.get();
  ctx_.fixed_ship = fixed_ship;
  ctx_.ramp_s = motion_source_ ? options_.ramp_s : 0.0;
  ctx_.probe = options_.probe;
  ctx_.lashings = options_.lashings;
  ctx_.rotor = options_.rotor;
  ctx_.massless_stations = options_.massless_stations;
  // Air velocity over the deck in the frame moving with the ship: true wind from `from_rad`
  // relative to the bow, plus the headwind of the ship's own speed.
  const double c = std::cos(options_.wind.from_rad), s = std::sin(options_.wind.from_rad);
  ctx_.air_velocity_E = Vec3(-options_.wind.speed_m_s * c - options_.ship_speed_m_s,
                             -options_.wind.speed_m_s * s, 0.0);
  prepare_context(ctx_);
  double x_max = -1e300;
  for (std::size_t i = 0; i < model_->stations.size(); ++i) {
    if (model_->stations[i].attach_A.x() > x_max) {
      x_max = model_->stations[i].attach_A.x();
      nose_station_ = static_cast<int>(i);
    }
  }
  if (model_->stations.size() < 2) nose_station_ = -1;
  build_channels();
}

void Simulation::build_channels() {
  auto& c = channels_;
  idx_.ship = c.size();
  for (int d = 0; d < 6; ++d)
    c.add(std::string("ship.") + kDofNames[d] + (d < 3 ? "_m" : "_deg"), d < 3 ? "m" : "deg");
  idx_.aircraft = c.size();
  for (const char* n : {"x_rel_m", "y_rel_m", "z_rel_m"}) c.add(std::string("aircraft.") + n, "m");
  for (const char* n : {"roll_rel_deg", "pitch_rel_deg", "yaw_rel_deg"})
    c.add(std::string("aircraft.") + n, "deg");
  idx_.slide = c.add("aircraft.slide_distance", "m");
  idx_.station = c.size();
  for (const auto& s : model_->stations) {
    const std::string g = "gear." + s.name;
    c.add(g + ".stroke", "m");
    c.add(g + ".stroke_rate", "m/s");
    c.add(g + ".oleo.force", "N");
    c.add(g + ".oleo.spring", "N");
    c.add(g + ".oleo.damping", "N");
    c.add(g + ".oleo.friction", "N");
  }
  idx_.wheel = c.size();
  for (const auto& s : model_->stations) {
    for (int j = 0; j < s.wheels; ++j) {
      const std::string w = s.wheels == 1 ? s.name : s.name + (j == 0 ? "_port" : "_stbd");
      wheel_names_.push_back(w);
      lateral_stiffness_.push_back(s.tire.lateral_stiffness_n_m);
      const std::string t = "tire." + w;
      c.add(t + ".fz", "N");
      c.add(t + ".fx", "N");
      c.add(t + ".fy", "N");
      c.add(t + ".deflection", "m");
      c.add(t + ".lateral_deflection", "m");
      c.add(t + ".sliding", "1");
    }
  }
  idx_.tires_fz_total = c.add("tires.fz_total", "N");
  // Total force of the ship on the aircraft (tires and securing devices), ship axes: the
  // dynamic counterpart of the quasi-static load at the CG.
  for (const char* n : {"fx", "fy", "fz"}) c.add(std::string("reaction.") + n, "N");
  idx_.probe = c.size();
  if (model_->probe.fitted && options_.probe.engaged) {
    for (const char* n : {"fx", "fy", "fz", "radial", "vertical"})
      c.add(std::string("probe.") + n, "N");
    for (const char* n : {"dx", "dy", "dz"}) c.add(std::string("probe.") + n, "m");
  }
  idx_.lashing = c.size();
  for (const auto& l : options_.lashings) {
    const std::string n = "lashing." + l.name;
    c.add(n + ".tension", "N");
    c.add(n + ".length", "m");
    for (const char* a : {"fx", "fy", "fz", "radial", "vertical"}) c.add(n + "." + a, "N");
  }
  idx_.aero = c.size();
  for (const char* n : {"fx", "fy", "fz"}) c.add(std::string("aero.drag.") + n, "N");
  c.add("aero.apparent_wind", "m/s");
  c.add("rotor.thrust_fraction", "1");
  idx_.clearance = c.size();
  for (const auto& cp : options_.clearances) c.add("clearance." + cp.name, "m");
}

void Simulation::resolve_securing(const State& x) {
  // The probe's anchor lies under its tip, offset in the deck plane so that the probe carries
  // its static deck-plane share (zero on a level deck) at x; vertically it holds the preload.
  if (model_->probe.fitted && ctx_.probe.engaged) {
    const Vec3 offset(probe_inplane_S_.x() / model_->probe.radial_stiffness_n_m,
                      probe_inplane_S_.y() / model_->probe.radial_stiffness_n_m, 0.0);
    ctx_.probe.anchor_S = probe_tip_S(ctx_, 0.0, x) + offset;
  }
  for (auto& l : ctx_.lashings) {
    const double len = lashing_length(ctx_, 0.0, x, l);
    switch (l.mode) {
      case LashingMode::slack:
        l.rest_length_m = len + l.slack_m;
        break;
      case LashingMode::pretensioned:
        l.rest_length_m = len - l.pretension_n / l.stiffness_n_m;
        break;
      case LashingMode::active:
        l.rest_length_m = len;
        break;
    }
  }
}

bool Simulation::over_budget() {
  const auto now = std::chrono::steady_clock::now();
  if (!budget_started_) {
    budget_start_ = now;
    budget_started_ = true;
  }
  return std::chrono::duration<double>(now - budget_start_).count() > options_.max_wall_s;
}

void Simulation::use_settle_cache(std::shared_ptr<SettleCache> cache,
                                  std::string configuration_key) {
  settle_cache_ = std::move(cache);
  configuration_key_ = std::move(configuration_key);
}

State Simulation::initial_state() {
  (void)over_budget();  // starts the clock
  ctx_.touchdown_time = -1.0;
  SettledStart start;
  if (settle_cache_) {
    const std::string key = settle_key();
    if (auto known = settle_cache_->find(key)) {
      start = std::move(*known);
    } else {
      start = settled_start();
      if (!over_budget()) settle_cache_->insert(key, start);  // never a start cut short
    }
  } else {
    start = settled_start();
  }
  ctx_.probe = start.probe;
  ctx_.lashings = start.lashings;
  probe_inplane_S_ = start.probe_inplane_S;
  State x = start.x;
  if (options_.initial_height_m > 0.0) {
    // Landing: gear extended, tires unloaded, above the resting pose, sinking.
    x.segment<kMaxStations>(kStation).setZero();
    x[kPosition + 2] -= options_.initial_height_m;
    x[kVelocity + 2] = options_.sink_speed_m_s;
    x.segment<2 * kMaxWheels>(kTire).setZero();  // airborne: no tire deformation
  }
  return x;
}

std::string Simulation::settle_key() {
  // What the settle reads besides the configuration: the air over the deck (the sea state's
  // wind, the waves' heading, the ship's speed) and the ship at t = 0. The ramp-in makes that
  // sample zero, but zeros with the seaway's signs (0 x q): they are kept, exact if stricter
  // than the reference campaign needs (README "Benchmarks", bench_setup).
  std::string key = configuration_key_;
  key.push_back('\0');
  const MotionSample m = ship_motion_at(ctx_, 0.0);
  KeyWriter w(key);
  w.add(ctx_.air_velocity_E).add(ctx_.ramp_s).add(m.wave).add(m.wave_rate);
  w.add(m.q).add(m.qd).add(m.qdd);
  return key;
}

SettledStart Simulation::settled_start() {
  // Statics on the deck at its t = 0 pose (heeled and trimmed for a fixed ship): normal loads,
  // strokes and attitude, then the deck-plane shares of the weight (probe and tires).
  State x = static_equilibrium(ctx_, options_.placement);
  probe_inplane_S_ = inplane_loads(ctx_, x).probe_S;
  resolve_securing(x);
  bool pretensioned = model_->probe.fitted && ctx_.probe.engaged && ctx_.probe.preload_n != 0.0;
  for (const auto& l : ctx_.lashings) pretensioned = pretensioned || l.mode != LashingMode::slack;
  const bool heeled = gravity_S(ctx_).head<2>().norm() > 1e-9 * kGravity;
  if (pretensioned || heeled) settle(x);
  return {x, ctx_.probe, ctx_.lashings, probe_inplane_S_};
}

bool Simulation::settle(State& x) {
  // Settle on the still deck (ship at rest in its t = 0 pose) and re-resolve: the pretensions
  // and the moments of the deck-plane loads (which the statics refer to the CG height) move the
  // equilibrium, which in turn changes the pretensions. Stiff lashings converge slowly (they
  // dominate the horizontal stiffness), so repeat until every pretension holds to 1e-5.
  DynamicsContext still = ctx_;
  DynamicsWorkspace still_ws = ws_;  // the settle's own warm starts, from where the run's stand
  still.motion = nullptr;
  still.fixed_ship = ship_motion_at(ctx_, 0.0);
  still.fixed_ship.qd.setZero();
  still.fixed_ship.qdd.setZero();
  still.fixed_ship.wave_rate = 0.0;
  for (int pass = 0; pass < 40; ++pass) {
    still.probe = ctx_.probe;
    still.lashings = ctx_.lashings;
    OdeSolver<kSize> solver(options_.integrator, tolerance_scale());
    auto rhs = [&still, &still_ws](double t, const State& s, State& d) {
      evaluate_dynamics(still, still_ws, t, s, d);
    };
    // Over the budget: stop settling; run_from() then ends the case with wall_time.
    bool out_of_time = false;
    auto budget = [&](double, State&) {
      out_of_time = out_of_time || over_budget();
      return out_of_time ? StepAction::stop : StepAction::proceed;
    };
    solver.integrate(rhs, budget, NoOutput{}, 0.0, 2.0, x, 0.0);
    if (out_of_time) return false;
    x.segment<3>(kVelocity).setZero();
    x.segment<3>(kOmega).setZero();
    x.segment<kMaxStations>(kStationRate).setZero();
    double worst = 0.0;
    for (const auto& l : ctx_.lashings) {
      if (l.mode == LashingMode::slack) continue;
      const double len = lashing_length(ctx_, 0.0, x, l);
      worst =
          std::max(worst, std::abs(lashing_tension(l, len, 0.0) - l.pretension_n) / l.pretension_n);
    }
    resolve_securing(x);
    if (worst < 1e-5 && pass > 0) break;
  }
  return true;
}

void Simulation::channel_values(double t, const State& x, std::span<double> out) {
  Evaluation fresh;
  const bool at_step_end = t == end_t_ && x == end_x_;
  if (!at_step_end) {
    ++output_evaluations_;
    State dx;
    evaluate_dynamics(ctx_, ws_, t, x, dx, &fresh);
  }
  const Evaluation& ev = at_step_end ? end_ev_ : fresh;
  const MotionSample ship = ship_pose_rate_at(ctx_, t);
  int k = idx_.ship;
  for (int d = 0; d < 6; ++d) out[k++] = d < 3 ? ship.q[d] : rad2deg(ship.q[d]);
  const Vec3 r_S = ev.ship.R_ES.transpose() * (x.segment<3>(kPosition) - ev.ship.p_E);
  const Vec3 rel = r_S - initial_S_;
  k = idx_.aircraft;
  for (int a = 0; a < 3; ++a) out[k++] = rel[a];
  const Vec3 e = euler_from_rotation(ev.ship.R_ES.transpose() * ev.R_EA);
  for (int a = 0; a < 3; ++a) out[k++] = rad2deg(a == 2 ? e[a] - options_.placement.yaw_rad : e[a]);
  // Slide = movement of the footprint (centroid of the tire contact points) over the deck, as
  // Dynaface judges sliding from the change in tire contact position: leaning on the gear moves
  // the CG but not the footprint.
  Vec3 footprint = Vec3::Zero();
  int n_wheels = 0;
  for (std::size_t i = 0; i < model_->stations.size(); ++i)
    for (int j = 0; j < model_->stations[i].wheels; ++j, ++n_wheels)
      footprint += ev.stations[i].wheels[j].contact_S;
  footprint /= std::max(n_wheels, 1);
  if (!footprint_set_) {
    initial_footprint_S_ = footprint;
    footprint_set_ = true;
  }
  out[idx_.slide] = std::hypot(footprint.x() - initial_footprint_S_.x(),
                               footprint.y() - initial_footprint_S_.y());
  k = idx_.station;
  for (std::size_t i = 0; i < model_->stations.size(); ++i) {
    const StationState& s = ev.stations[i];
    out[k++] = s.stroke;
    out[k++] = s.stroke_rate;
    out[k++] = s.oleo.total;
    out[k++] = s.oleo.spring;
    out[k++] = s.oleo.damping;
    out[k++] = s.oleo.friction;
  }
  k = idx_.wheel;
  double fz_total = 0;
  std::size_t wi = 0;
  for (std::size_t i = 0; i < model_->stations.size(); ++i) {
    for (int j = 0; j < model_->stations[i].wheels; ++j, ++wi) {
      const WheelState& w = ev.stations[i].wheels[j];
      out[k++] = w.fz;
      out[k++] = w.fx_wheel;
      out[k++] = w.fy_wheel;
      out[k++] = w.deflection;
      out[k++] = lateral_stiffness_[wi] > 0 ? w.fy_wheel / lateral_stiffness_[wi] : 0.0;
      out[k++] = w.sliding ? 1.0 : 0.0;
      fz_total += w.fz;
    }
  }
  out[idx_.tires_fz_total] = fz_total;
  {
    Vec3 reaction = ev.securing_force_E;
    for (std::size_t i = 0; i < model_->stations.size(); ++i)
      for (int j = 0; j < model_->stations[i].wheels; ++j)
        reaction += ev.stations[i].wheels[j].force_E;
    const Vec3 r_S = ev.ship.R_ES.transpose() * reaction;
    for (int a = 0; a < 3; ++a) out[static_cast<std::size_t>(idx_.tires_fz_total + 1 + a)] = r_S[a];
  }
  securing_channel_values(ev, x, out);
}

// The probe, lashing, aero/rotor and clearance channels of an evaluation.
void Simulation::securing_channel_values(const Evaluation& ev, const State& x,
                                         std::span<double> out) const {
  int k = idx_.probe;
  if (model_->probe.fitted && options_.probe.engaged) {
    for (int a = 0; a < 3; ++a) out[k++] = ev.probe.force_S[a];
    out[k++] = ev.probe.radial;
    out[k++] = ev.probe.vertical;
    for (int a = 0; a < 3; ++a) out[k++] = ev.probe_deflection_S[a];
  }
  k = idx_.lashing;
  for (std::size_t l = 0; l < options_.lashings.size(); ++l) {
    out[k++] = ev.lashing_tension[l];
    out[k++] = ev.lashing_length[l];
    const Vec3& f = ev.lashing_force_S[l];
    for (int a = 0; a < 3; ++a) out[k++] = f[a];
    out[k++] = std::hypot(f.x(), f.y());
    out[k++] = f.z();  // z down: > 0 holds the aircraft down
  }
  k = idx_.aero;
  for (int a = 0; a < 3; ++a) out[k++] = ev.aero_force_A[a];
  out[k++] = ev.air_velocity_A.norm();
  out[k++] = ev.rotor_thrust_fraction;
  k = idx_.clearance;
  for (const auto& cp : options_.clearances) {
    const Vec3 p_S = ev.ship.R_ES.transpose() *
                     (x.segment<3>(kPosition) + ev.R_EA * cp.aircraft_A - ev.ship.p_E);
    out[k++] = point_segment_distance(p_S, cp.object_a_S, cp.object_b_S);
  }
}

SimulationSummary Simulation::run_from(State x, ChannelSink* sink) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationSummary summary;
  // Nothing of an earlier run's last step is read by this one's outputs.
  end_t_ = std::numeric_limits<double>::quiet_NaN();
  output_evaluations_ = 0;
  const int nc = channels_.size();
  summary.stats.assign(static_cast<std::size_t>(nc), ChannelStats{});
  std::vector<double> values(static_cast<std::size_t>(nc));
  const double t0 = 0.0;
  const double t1 = (motion_source_ ? options_.ramp_s : 0.0) + options_.duration_s;
  const double stats_from = motion_source_ ? options_.ramp_s : 0.0;
  summary.stats_from_s = stats_from;
  {
    // Deck position of the CG and footprint at the start: slide and relative motion are
    // measured from them.
    const ShipKinematics K0 = ship_kinematics(ship_motion_at(ctx_, t0));
    initial_S_ = K0.R_ES.transpose() * (x.segment<3>(kPosition) - K0.p_E);
    footprint_set_ = false;
    channel_values(t0, x, values);
  }
  const bool descent = model_->rotor.fitted && ctx_.rotor.mode == RotorMode::descent;
  detail::EventMonitor events({model_.get(), &options_, &channels_, &wheel_names_, idx_.wheel,
                               idx_.slide, idx_.aircraft + 3, nose_station_, stats_from, descent},
                              values);

  auto rhs = [this](double t, const State& s, State& d, auto... step_end) {
    if constexpr (sizeof...(step_end) > 0) {
      // A fresh record, as channel_values() would start from (the securing force accumulates).
      std::destroy_at(&end_ev_);
      std::construct_at(&end_ev_);
      evaluate_dynamics(ctx_, ws_, t, s, d, &end_ev_);
      end_t_ = t, end_x_ = s;
    } else {
      evaluate_dynamics(ctx_, ws_, t, s, d);
    }
  };
  auto output = [&](double t, const State& s) {
    channel_values(t, s, values);
    if (sink) sink->on_sample(t, values);
    events.on_sample(t, values, summary);
  };
  // The wall clock is read every 64 accepted steps (a step costs microseconds, a clock read
  // tens of nanoseconds: the budget is overrun by well under a millisecond).
  bool out_of_time = over_budget();
  std::int64_t steps = 0;
  bool sink_stopped = false;
  auto after_step = [&](double t, State& s) {
    if (!events.stop_reason.empty()) return StepAction::stop;
    if (sink && sink->stop_requested()) {
      sink_stopped = true;
      return StepAction::stop;
    }
    if ((++steps & 63) == 0 && over_budget()) out_of_time = true;
    if (out_of_time) return StepAction::stop;
    if (descent && ctx_.touchdown_time < 0.0 && any_wheel_in_contact(ctx_, t, s)) {
      ctx_.touchdown_time = t;  // the rotor thrust starts to decay: the derivative changes
      return StepAction::state_changed;
    }
    return StepAction::proceed;
  };
  OdeSolver<kSize> solver(options_.integrator, tolerance_scale());
  summary.integration = out_of_time ? IntegrationStats{}
                                    : solver.integrate(rhs, after_step, output, t0, t1, x,
                                                       1.0 / options_.output_rate_hz);
  finish_summary(summary, out_of_time, events.stop_reason, t0, t1);
  if (sink_stopped && summary.integration.termination == Termination::stopped_by_model) {
    summary.integration.termination = Termination::completed;  // the sink's record is complete
    summary.integration.reason =
        "record ended by the sink at t = " + number_text(summary.integration.t_end) + " s";
  }
  summary.final_state = x;
  summary.output_evaluations = output_evaluations_;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

void Simulation::finish_summary(SimulationSummary& summary, bool out_of_time,
                                const std::string& stop_reason, double t0, double t1) const {
  if (out_of_time) {
    auto& in = summary.integration;
    if (in.steps_accepted == 0) in.t_end = t0;
    in.termination = Termination::wall_time;
    in.reason = "time budget: max_wall_s = " + number_text(options_.max_wall_s) +
                " s of wall-clock time used up at t = " + number_text(in.t_end) + " s of " +
                number_text(t1) + " s ([solver] max_wall_s)";
  } else if (summary.integration.termination == Termination::stopped_by_model) {
    summary.stop_reason = stop_reason;
    summary.integration.reason =
        stop_reason + " at t = " + number_text(summary.integration.t_end) + " s";
  }
  summary.simulated_s = summary.integration.t_end - t0;
}

}  // namespace dicamp::core
