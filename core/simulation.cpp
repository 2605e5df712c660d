#include "core/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

namespace dicamp::core {
namespace {
using namespace state_index;

// Per-component absolute-tolerance scales: the error norm compares like with like (metres,
// radians, newtons of tire force).
State tolerance_scale() {
  State s = State::Ones();
  s.segment<4>(kQuat).setConstant(0.1);       // rad-equivalent
  s.segment<3>(kOmega).setConstant(0.1);
  s.segment<2 * kMaxWheels>(kTire).setConstant(1e3);  // N
  return s;
}

Vec3 euler_zyx(const Mat3& R) {
  // R = Rz(yaw) Ry(pitch) Rx(roll)
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
              std::atan2(R(1, 0), R(0, 0)));
}

}  // namespace

std::optional<std::string> validate(const SimulationOptions& o) {
  std::ostringstream os;
  if (auto e = validate(o.integrator)) return "integrator." + *e;
  if (!(o.duration_s > 0)) os << "duration_s = " << o.duration_s << ": must be > 0";
  else if (!(o.output_rate_hz > 0)) os << "output_rate_hz = " << o.output_rate_hz << ": must be > 0";
  else if (!(o.ramp_s >= 0)) os << "ramp_s = " << o.ramp_s << ": must be >= 0";
  else if (auto e2 = validate(o.deck.friction)) return "deck." + *e2;
  else return std::nullopt;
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
  prepare_context(ctx_);
  build_channels();
}

void Simulation::build_channels() {
  auto& c = channels_;
  idx_.ship = c.size();
  for (int d = 0; d < 6; ++d)
    c.add(std::string("ship.") + kDofNames[d] + (d < 3 ? "_m" : "_deg"), d < 3 ? "m" : "deg");
  idx_.aircraft = c.size();
  for (const char* n : {"x_rel_m", "y_rel_m", "z_rel_m"}) c.add(std::string("aircraft.") + n, "m");
  for (const char* n : {"roll_rel_deg", "pitch_rel_deg", "yaw_rel_deg"}) c.add(std::string("aircraft.") + n, "deg");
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
      const std::string t = "tire." + w;
      c.add(t + ".fz", "N");
      c.add(t + ".fx", "N");
      c.add(t + ".fy", "N");
      c.add(t + ".deflection", "m");
      c.add(t + ".sliding", "1");
    }
  }
  idx_.tires_fz_total = c.add("tires.fz_total", "N");
}

State Simulation::initial_state() const {
  State x = static_equilibrium(ctx_, options_.placement);
  return x;
}

void Simulation::channel_values(double t, const State& x, std::span<double> out) {
  State dx;
  Evaluation ev;
  evaluate_dynamics(ctx_, t, x, dx, &ev);
  const MotionSample ship = ship_motion_at(ctx_, t);
  int k = idx_.ship;
  for (int d = 0; d < 6; ++d) out[k++] = d < 3 ? ship.q[d] : rad2deg(ship.q[d]);
  const Vec3 r_S = ev.ship.R_ES.transpose() * (x.segment<3>(kPosition) - ev.ship.p_E);
  const Vec3 rel = r_S - initial_S_;
  k = idx_.aircraft;
  for (int a = 0; a < 3; ++a) out[k++] = rel[a];
  const Vec3 e = euler_zyx(ev.ship.R_ES.transpose() * ev.R_EA);
  for (int a = 0; a < 3; ++a) out[k++] = rad2deg(a == 2 ? e[a] - options_.placement.yaw_rad : e[a]);
  // Slide = movement of the footprint (centroid of the tire contact points) over the deck, as
  // Dynaface judges sliding from the change in tire contact position: leaning on the gear moves
  // the CG but not the footprint.
  Vec3 footprint = Vec3::Zero();
  int n_wheels = 0;
  for (std::size_t i = 0; i < model_->stations.size(); ++i)
    for (int j = 0; j < model_->stations[i].wheels; ++j, ++n_wheels) footprint += ev.stations[i].wheels[j].contact_S;
  footprint /= std::max(n_wheels, 1);
  if (!footprint_set_) {
    initial_footprint_S_ = footprint;
    footprint_set_ = true;
  }
  out[idx_.slide] = std::hypot(footprint.x() - initial_footprint_S_.x(), footprint.y() - initial_footprint_S_.y());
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
  for (std::size_t i = 0; i < model_->stations.size(); ++i) {
    for (int j = 0; j < model_->stations[i].wheels; ++j) {
      const WheelState& w = ev.stations[i].wheels[j];
      out[k++] = w.fz;
      out[k++] = w.fx_wheel;
      out[k++] = w.fy_wheel;
      out[k++] = w.deflection;
      out[k++] = w.sliding ? 1.0 : 0.0;
      fz_total += w.fz;
    }
  }
  out[idx_.tires_fz_total] = fz_total;
}

SimulationSummary Simulation::run_from(State x, ChannelSink* sink) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimulationSummary summary;
  const int nc = channels_.size();
  summary.stats.assign(static_cast<std::size_t>(nc), ChannelStats{});
  std::vector<double> values(static_cast<std::size_t>(nc));
  const double t0 = 0.0;
  const double t1 = (motion_source_ ? options_.ramp_s : 0.0) + options_.duration_s;
  const double stats_from = motion_source_ ? options_.ramp_s : 0.0;
  {
    // Deck position of the CG at the start: slide and relative motion are measured from it.
    const ShipKinematics K0 = ship_kinematics(ship_motion_at(ctx_, t0));
    initial_S_ = K0.R_ES.transpose() * (x.segment<3>(kPosition) - K0.p_E);
    footprint_set_ = false;
    std::vector<double> scratch(static_cast<std::size_t>(nc));
    channel_values(t0, x, scratch);  // sets the initial footprint
  }
  std::vector<bool> lifted(wheel_names_.size(), false), slid(wheel_names_.size(), false);
  bool slide_reported = false;

  auto rhs = [this](double t, const State& s, State& d) { evaluate_dynamics(ctx_, t, s, d); };
  auto output = [&](double t, const State& s) {
    channel_values(t, s, values);
    if (sink) sink->on_sample(t, values);
    if (t < stats_from - 1e-12) return;
    for (int c = 0; c < nc; ++c) summary.stats[static_cast<std::size_t>(c)].add(t, values[static_cast<std::size_t>(c)]);
    if (!slide_reported && values[static_cast<std::size_t>(idx_.slide)] > options_.slide_threshold_m) {
      slide_reported = true;
      std::ostringstream os;
      os << "CG moved " << values[static_cast<std::size_t>(idx_.slide)] << " m over the deck";
      summary.events.push_back({"first_slide", t, os.str()});
    }
    for (std::size_t w = 0; w < wheel_names_.size(); ++w) {
      const std::size_t base = static_cast<std::size_t>(idx_.wheel) + 5 * w;
      if (!lifted[w] && values[base] == 0.0) {
        lifted[w] = true;
        summary.events.push_back({"lift_off", t, wheel_names_[w]});
      }
      if (!slid[w] && values[base + 4] > 0.5) {
        slid[w] = true;
        summary.events.push_back({"tire_slide", t, wheel_names_[w]});
      }
    }
  };
  OdeSolver<kSize> solver(options_.integrator, tolerance_scale());
  summary.integration = solver.integrate(rhs, NoAfterStep{}, output, t0, t1, x,
                                         1.0 / options_.output_rate_hz);
  summary.final_state = x;
  summary.simulated_s = summary.integration.t_end - t0;
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

}  // namespace dicamp::core
