// Time integrators for the case solver, behind one interface (STYLE.md 3): Dormand-Prince 5(4)
// with FSAL, PI step-size control and Hairer's 4th-order dense output; and classical RK4 with a
// uniform step and cubic Hermite dense output. Both work on a fixed-size Eigen state so the step
// loop never touches the heap.
//
// References: Hairer, Norsett, Wanner, "Solving Ordinary Differential Equations I", 2nd ed.,
// II.4-II.6 (tableau, error norm, PI controller of dopri5.f, continuous extension contd5);
// Gustafsson, "Control theoretic techniques for stepsize selection", ACM TOMS 17 (1991).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/error.hpp"
#include "core/output_clock.hpp"

namespace dicamp::core {

enum class Integrator { dopri54, rk4 };

// The one table of integrator names: parsing, --help text and the "valid values" error read it.
inline constexpr std::array<std::pair<std::string_view, Integrator>, 2> kIntegratorNames{{
    {"dopri54", Integrator::dopri54},
    {"rk4", Integrator::rk4},
}};

std::optional<Integrator> parse_integrator(std::string_view name);
std::string_view integrator_name(Integrator method);
// "dopri54, rk4", for help text and "integrator = 'x': valid values are dopri54, rk4".
std::string integrator_choices();

struct IntegratorOptions {
  Integrator method = Integrator::dopri54;
  // dopri54 accepts a step when the RMS over i of
  //   err_i / (abs_tol * scale_i + rel_tol * max(|x_i|, |x_new_i|))
  // is <= 1; scale_i is the per-component scale given to OdeSolver (e.g. 1 for metres, 1e-3 for
  // radians when abs_tol is meant in millimetres).
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  double h_initial = 1e-3;      // s, clamped into [h_min, h_max]
  double h_min = 1e-10;         // s; a step that must go below it ends the run (step_underflow)
  double h_max = 0.05;          // s
  double rk4_step = 1e-3;       // s; rk4 uses the largest uniform step <= this that lands on t1
  std::int64_t max_steps = -1;  // attempted steps (accepted + rejected); -1 = unlimited
  // PI controller of dopri5.f: h_new = h * clamp(safety * err^-(0.2 - 0.75 beta) * err_old^beta,
  // fac_min, fac_max). beta > 0 damps the step-size oscillation seen after kinks.
  double safety = 0.9;
  double fac_min = 0.2;
  double fac_max = 10.0;
  double pi_beta = 0.04;
  // dopri54 shortens a step to end on an output time where that saves evaluations (see
  // OdeSolver::landing_time); false keeps every step the controller's and interpolates all outputs.
  bool land_on_outputs = true;
};

// Names the first field that breaks its rule: "rel_tol = -1: must be > 0".
std::optional<std::string> validate(const IntegratorOptions& options);

// wall_time: the caller's wall-clock budget ran out (Simulation's max_wall_s; the integrator
// itself never sets it).
enum class Termination {
  completed,
  diverged_nan,
  step_underflow,
  max_steps,
  stopped_by_model,
  wall_time
};

inline constexpr std::array<std::pair<std::string_view, Termination>, 6> kTerminationNames{{
    {"completed", Termination::completed},
    {"diverged_nan", Termination::diverged_nan},
    {"step_underflow", Termination::step_underflow},
    {"max_steps", Termination::max_steps},
    {"stopped_by_model", Termination::stopped_by_model},
    {"wall_time", Termination::wall_time},
}};
std::string_view termination_name(Termination termination);

struct IntegrationStats {
  Termination termination = Termination::completed;
  // Time of the state left in x: for a failed run, the last point where the state and its
  // derivative were both finite.
  double t_end = 0.0;
  std::int64_t steps_accepted = 0;
  std::int64_t steps_rejected = 0;
  std::int64_t rhs_evaluations = 0;
  double h_min_used = 0.0;  // s, over accepted steps; 0 when none
  double h_max_used = 0.0;  // s
  std::string reason;       // empty when completed; built only when the run ends otherwise
};

// What the after_step callback tells the driver.
enum class StepAction {
  proceed,        // keep the derivative already evaluated at the new point (FSAL)
  state_changed,  // after_step changed x (a discrete update): re-evaluate the derivative
  stop,           // end the run with Termination::stopped_by_model
};

struct NoAfterStep {
  template <class State>
  StepAction operator()(double /*t*/, State& /*x*/) const {
    return StepAction::proceed;
  }
};

// Tag of the evaluation at a dopri54 trial step's end point (the FSAL stage): an rhs that also
// accepts rhs(t, x, dxdt, StepEnd{}) is called so there, and an output landing on that point
// (the same t, the same x bit for bit) may reuse what that evaluation computed.
struct StepEnd {};

struct NoOutput {
  template <class State>
  void operator()(double /*t*/, const State& /*x*/) const {}
};

namespace integrator_detail {

// Messages are built out of line: the templates stay small and the hot loop never formats.
std::string nonfinite_reason(double t, bool step_control);
std::string underflow_reason(double t, double h_min, double error_norm);
std::string max_steps_reason(double t, std::int64_t max_steps);
std::string stopped_reason(double t);
void check_interval(double t0, double t1, double output_dt);  // throws InputError

// Dormand-Prince 5(4) tableau (Hairer-Norsett-Wanner I, table II.5.2), error coefficients
// e = b5 - b4, and the dense-output coefficients d of dopri5.f (continuous extension of order 4).
namespace dp {
inline constexpr double c2 = 1.0 / 5.0, c3 = 3.0 / 10.0, c4 = 4.0 / 5.0, c5 = 8.0 / 9.0;
inline constexpr double a21 = 1.0 / 5.0;
inline constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
inline constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
inline constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                        a54 = -212.0 / 729.0;
inline constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                        a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
inline constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                        a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
inline constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                        e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
inline constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                        d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                        d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
}  // namespace dp

}  // namespace integrator_detail

// Integrates x' = f(t, x) for a state of N doubles (N fixed at compile time). The object owns all
// stage storage, so integrate() allocates nothing except the reason text of a failed run. One
// solver per thread; the options are copied in and never change.
//
// Callbacks, all called synchronously:
//   rhs(double t, const State& x, State& dxdt)
//   after_step(double t, State& x) -> StepAction    after every accepted step, after the outputs
//                                                  of that step (limit checks, discrete updates)
//   output(double t, const State& x)               at k*output_dt in (t0, t1], from the
//                                                  dense output or a step's end point (dopri54
//                                                  with land_on_outputs: see landing_time)
template <int N>
class OdeSolver {
  static_assert(N > 0, "OdeSolver needs a compile-time state size");

 public:
  using State = Eigen::Matrix<double, N, 1>;

  // Throws InputError when validate(options) fails or a scale entry is not finite and > 0.
  explicit OdeSolver(const IntegratorOptions& options, const State& abs_tol_scale = State::Ones())
      : options_(options) {
    if (auto error = validate(options)) throw InputError(*error);
    for (int i = 0; i < N; ++i) {
      if (!(std::isfinite(abs_tol_scale[i]) && abs_tol_scale[i] > 0.0)) {
        throw InputError("abs_tol_scale[" + std::to_string(i) + "] must be finite and > 0");
      }
    }
    atol_ = options.abs_tol * abs_tol_scale;
  }

  const IntegratorOptions& options() const { return options_; }

  // Integrates from t0 to t1 (t1 >= t0), x holding the initial state on entry and the state at
  // stats.t_end on return. output_dt = 0 disables output.
  template <class Rhs, class AfterStep, class Output>
  IntegrationStats integrate(Rhs&& rhs, AfterStep&& after_step, Output&& output, double t0,
                             double t1, State& x, double output_dt) {
    integrator_detail::check_interval(t0, t1, output_dt);
    integrator_detail::OutputClock clock(t0, t1, output_dt);
    IntegrationStats stats;
    stats.t_end = t0;
    rhs(t0, std::as_const(x), k1_);
    stats.rhs_evaluations = 1;
    if (!x.allFinite() || !k1_.allFinite()) {
      finish(stats, Termination::diverged_nan, t0, integrator_detail::nonfinite_reason(t0, false));
    } else if (options_.method == Integrator::rk4) {
      run_rk4(rhs, after_step, output, t0, t1, x, clock, stats);
    } else {
      run_dopri(rhs, after_step, output, t0, t1, x, clock, stats, output_dt);
    }
    return stats;
  }

  template <class Rhs>
  IntegrationStats integrate(Rhs&& rhs, double t0, double t1, State& x) {
    return integrate(rhs, NoAfterStep{}, NoOutput{}, t0, t1, x, 0.0);
  }

 private:
  static void finish(IntegrationStats& stats, Termination termination, double t,
                     std::string reason = {}) {
    stats.termination = termination;
    stats.t_end = t;
    stats.reason = std::move(reason);
  }

  void record_step(IntegrationStats& stats, double h) {
    if (stats.steps_accepted == 0) stats.h_min_used = stats.h_max_used = h;
    stats.h_min_used = std::min(stats.h_min_used, h);
    stats.h_max_used = std::max(stats.h_max_used, h);
    ++stats.steps_accepted;
  }

  double error_norm(const State& x, double h) const {
    using namespace integrator_detail::dp;
    const auto err = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
    const auto scale = atol_.array() + options_.rel_tol * x.array().abs().max(x_new_.array().abs());
    return std::sqrt((err.array() / scale).square().sum() / N);
  }

  // Runs after_step on an accepted state; false when the run must end (stats already set).
  template <class Rhs, class AfterStep>
  bool after_accept(Rhs& rhs, AfterStep& after_step, double t, State& x, IntegrationStats& stats) {
    const StepAction action = after_step(t, x);
    if (action == StepAction::stop) {
      finish(stats, Termination::stopped_by_model, t, integrator_detail::stopped_reason(t));
      return false;
    }
    if (action == StepAction::state_changed) {
      rhs(t, std::as_const(x), k1_);
      ++stats.rhs_evaluations;
      if (!x.allFinite() || !k1_.allFinite()) {
        finish(stats, Termination::diverged_nan, t, integrator_detail::nonfinite_reason(t, false));
        return false;
      }
    }
    return true;
  }

  // The step's stages k2..k6, its solution x_new_ and the end-point derivative k7_ (the FSAL
  // stage, told apart by StepEnd where the rhs takes it) at t_new = t + h up to rounding.
  template <class Rhs>
  void dopri_stages(Rhs& rhs, double t, double h, double t_new, const State& x) {
    using namespace integrator_detail::dp;
    x_stage_ = x + h * (a21 * k1_);
    rhs(t + c2 * h, std::as_const(x_stage_), k2_);
    x_stage_ = x + h * (a31 * k1_ + a32 * k2_);
    rhs(t + c3 * h, std::as_const(x_stage_), k3_);
    x_stage_ = x + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
    rhs(t + c4 * h, std::as_const(x_stage_), k4_);
    x_stage_ = x + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
    rhs(t + c5 * h, std::as_const(x_stage_), k5_);
    x_stage_ = x + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
    rhs(t + h, std::as_const(x_stage_), k6_);
    x_new_ = x + h * (a71 * k1_ + a73 * k3_ + a74 * k4_ + a75 * k5_ + a76 * k6_);
    if constexpr (std::is_invocable_v<Rhs&, double, const State&, State&, StepEnd>)
      rhs(t_new, std::as_const(x_new_), k7_, StepEnd{});
    else
      rhs(t_new, std::as_const(x_new_), k7_);
  }

  template <class Rhs, class AfterStep, class Output>
  void run_dopri(Rhs& rhs, AfterStep& after_step, Output& output, double t0, double t1, State& x,
                 integrator_detail::OutputClock& clock, IntegrationStats& stats, double output_dt) {
    using namespace integrator_detail::dp;
    const IntegratorOptions& o = options_;
    const double expo1 = 0.2 - 0.75 * o.pi_beta;
    double t = t0;
    double h = std::clamp(o.h_initial, o.h_min, o.h_max);
    double err_old = 1e-4;
    bool previous_rejected = false;
    while (t < t1) {
      if (o.max_steps >= 0 && stats.steps_accepted + stats.steps_rejected >= o.max_steps) {
        return finish(stats, Termination::max_steps, t,
                      integrator_detail::max_steps_reason(t, o.max_steps));
      }
      // Stretching the last step by up to 1 % avoids a sliver of a step just before t1.
      const bool last = t + 1.01 * h >= t1;
      if (last) h = t1 - t;
      const double proposed = h;
      const double landing =
          last ? t1 : landing_time(clock, t, h, output_dt, !previous_rejected && err_old <= 0.8);
      if (!last && landing == landing) h = landing - t;

      const double t_new = last ? t1 : landing == landing ? landing : t + h;
      dopri_stages(rhs, t, h, t_new, x);
      stats.rhs_evaluations += 6;

      // A non-finite trial is treated as an infinitely bad step: the model may be fine closer to
      // the last good state (e.g. a gas spring driven past its singular stroke by a huge step).
      const bool finite = x_new_.allFinite() && k7_.allFinite();
      const double err = finite ? error_norm(x, h) : std::numeric_limits<double>::infinity();
      if (!(err <= 1.0)) {
        ++stats.steps_rejected;
        const double shrink =
            finite ? std::min(1.0 / o.fac_min, std::pow(err, expo1) / o.safety) : 1.0 / o.fac_min;
        double h_new = h / shrink;
        if (h_new < o.h_min) {
          if (h <= o.h_min && finite) {
            return finish(stats, Termination::step_underflow, t,
                          integrator_detail::underflow_reason(t, o.h_min, err));
          }
          if (h <= o.h_min) {
            return finish(stats, Termination::diverged_nan, t,
                          integrator_detail::nonfinite_reason(t, true));
          }
          h_new = o.h_min;  // one try at h_min before giving up
        }
        h = h_new;
        previous_rejected = true;
        continue;
      }

      double fac = std::pow(err, expo1) / std::pow(err_old, o.pi_beta);
      fac = std::clamp(fac / o.safety, 1.0 / o.fac_max, 1.0 / o.fac_min);
      double h_new = std::clamp(h / fac, o.h_min, o.h_max);
      // Growing right after a rejection invites another rejection (dopri5.f).
      if (previous_rejected) h_new = std::min(h_new, h);
      // A step shortened to land on an output says little about the next one: the proposal
      // it was cut from still stands (else a short landing step would hold the next ones short).
      else if (h < proposed)
        h_new = std::max(h_new, proposed);
      err_old = std::max(err, 1e-4);
      previous_rejected = false;

      if (clock.due(t_new)) emit_dopri_outputs(output, clock, t, t_new, h, x);
      x = x_new_;
      k1_ = k7_;  // FSAL
      record_step(stats, h);
      t = t_new;
      if (!after_accept(rhs, after_step, t, x, stats)) return;
      h = h_new;
    }
    return finish(stats, Termination::completed, t);
  }

  // Where the step of proposed length h from t should end instead: the latest output time
  // within reach, or NaN to keep h. A dopri step costs 6 evaluations and an output inside a step
  // one more (at the interpolated state), while an output on the step's end reuses the FSAL
  // evaluation; so a step ends on an output when that keeps at least 6/7 of its length, or
  // stretches it by at most kLandingStretch (never beyond h_max): the controller's safety
  // factor leaves the proposed step's error at ~0.6 of the tolerance, so the stretched one
  // still passes the error test nearly always, and the test still decides. Only while the
  // errors are that smooth (the last step accepted at <= 0.8): near a kink the error jumps and
  // a stretched step would be rejected (IntegratorBattery.RecoversFromAStiffnessJump...: 95
  // rejections over 11 kinks with this rule, 121 without it, 81 without landing).
  // When the step is held at h_max (the error would allow more) and h_max steps meet the
  // outputs in a fixed pattern (dt within 6/7 of a whole number of h_max), it lands on any
  // output it covers: one short step puts the grid back on the outputs, and every step after
  // it lands whole.
  double landing_time(const integrator_detail::OutputClock& clock, double t, double h,
                      double output_dt, bool may_stretch) const {
    if (!options_.land_on_outputs || !(output_dt > 0.0))
      return std::numeric_limits<double>::quiet_NaN();
    const double reach = may_stretch ? std::min(kLandingStretch * h, options_.h_max) : h;
    const double t_out = clock.last_due_by(t + reach);
    // Not onto an output a rounding error away: that step would be a sliver.
    if (!(t_out - t > 1e-6 * h)) return std::numeric_limits<double>::quiet_NaN();
    constexpr double kKeep = 6.0 / 7.0;
    if (t_out - t >= kKeep * h) return t_out;
    const double per_output = std::ceil(output_dt / options_.h_max - 1e-9);
    const bool pinned = h == options_.h_max && output_dt >= kKeep * per_output * options_.h_max;
    return pinned ? t_out : std::numeric_limits<double>::quiet_NaN();
  }

  // 1.15: the fewest instructions per simulated second on the SS5 probe case at the reference
  // campaign's tolerances (1.10: +2%, 1.20: +1.2%, 1.30: +3.7%, with 4x and 8x the rejections;
  // measured before the smoothness rule above, which costs +2%).
  static constexpr double kLandingStretch = 1.15;

  // Outputs due in (t, t_new]: the step's end point itself, or interpolate(t_out) filling x_out_.
  template <class Output, class Interpolate>
  void emit_outputs(Output& output, integrator_detail::OutputClock& clock, double t_new,
                    Interpolate&& interpolate) {
    for (; clock.due(t_new); clock.advance()) {
      const double t_out = clock.time();
      if (t_out >= t_new) {
        output(t_new, std::as_const(x_new_));
      } else {
        interpolate(t_out);
        output(t_out, std::as_const(x_out_));
      }
    }
  }

  // Hairer's continuous extension (dopri5.f, contd5) of the step from (t, x) of length h.
  template <class Output>
  void emit_dopri_outputs(Output& output, integrator_detail::OutputClock& clock, double t,
                          double t_new, double h, const State& x) {
    using namespace integrator_detail::dp;
    dense_diff_ = x_new_ - x;
    dense_bspl_ = h * k1_ - dense_diff_;
    dense_r4_ = dense_diff_ - h * k7_ - dense_bspl_;
    dense_r5_ = h * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
    emit_outputs(output, clock, t_new, [&](double t_out) {
      const double theta = (t_out - t) / h;
      const double theta1 = 1.0 - theta;
      x_out_ = x + theta * (dense_diff_ +
                            theta1 * (dense_bspl_ + theta * (dense_r4_ + theta1 * dense_r5_)));
    });
  }

  template <class Rhs, class AfterStep, class Output>
  void run_rk4(Rhs& rhs, AfterStep& after_step, Output& output, double t0, double t1, State& x,
               integrator_detail::OutputClock& clock, IntegrationStats& stats) {
    const IntegratorOptions& o = options_;
    if (t1 <= t0) return finish(stats, Termination::completed, t0);
    // A uniform step that lands exactly on t1 keeps the order tests clean and t exact.
    const auto n = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil((t1 - t0) / o.rk4_step - 1e-9)));
    const double h = (t1 - t0) / static_cast<double>(n);
    double t = t0;
    for (std::int64_t i = 0; i < n; ++i) {
      if (o.max_steps >= 0 && stats.steps_accepted >= o.max_steps) {
        return finish(stats, Termination::max_steps, t,
                      integrator_detail::max_steps_reason(t, o.max_steps));
      }
      const double t_new = (i + 1 == n) ? t1 : t0 + static_cast<double>(i + 1) * h;
      x_stage_ = x + (0.5 * h) * k1_;
      rhs(t + 0.5 * h, std::as_const(x_stage_), k2_);
      x_stage_ = x + (0.5 * h) * k2_;
      rhs(t + 0.5 * h, std::as_const(x_stage_), k3_);
      x_stage_ = x + h * k3_;
      rhs(t + h, std::as_const(x_stage_), k4_);
      x_new_ = x + (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
      // The end-point derivative is the next step's k1; the Hermite output gets it for free.
      rhs(t_new, std::as_const(x_new_), k7_);
      stats.rhs_evaluations += 4;
      if (!x_new_.allFinite() || !k7_.allFinite()) {
        return finish(stats, Termination::diverged_nan, t,
                      integrator_detail::nonfinite_reason(t, false));
      }
      emit_outputs(output, clock, t_new, [&](double t_out) {
        // Cubic Hermite on (x, k1) and (x_new, k7): O(h^4), the order of rk4 itself.
        const double u = (t_out - t) / h;
        const double u2 = u * u, u3 = u2 * u;
        x_out_ = (2.0 * u3 - 3.0 * u2 + 1.0) * x + ((u3 - 2.0 * u2 + u) * h) * k1_ +
                 (3.0 * u2 - 2.0 * u3) * x_new_ + ((u3 - u2) * h) * k7_;
      });
      x = x_new_;
      k1_ = k7_;
      record_step(stats, h);
      t = t_new;
      if (!after_accept(rhs, after_step, t, x, stats)) return;
    }
    return finish(stats, Termination::completed, t);
  }

  IntegratorOptions options_;
  State atol_;
  State k1_, k2_, k3_, k4_, k5_, k6_, k7_;
  State x_stage_, x_new_, x_out_;
  State dense_diff_, dense_bspl_, dense_r4_, dense_r5_;
};

}  // namespace dicamp::core
