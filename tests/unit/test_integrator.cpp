// One test battery for every integrator (STYLE.md 4, after Drake's integrator tests): order of
// accuracy, exactness on polynomials, energy drift, dense output, non-smooth right-hand sides,
// failure terminations and zero heap allocation. Every reference is an analytic solution.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/integrator.hpp"
#include "tests/support/count_allocations.hpp"

namespace dicamp::core {
namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;
using Vec2 = Eigen::Matrix<double, 2, 1>;

// Uniform steps of h for both methods: dopri54 is pinned by h_max and tolerances so loose that
// no step is rejected, so the step sequence is the same as rk4's and orders can be compared.
IntegratorOptions pinned_step(Integrator method, double h) {
  IntegratorOptions o;
  o.method = method;
  o.rk4_step = h;
  o.h_initial = h;
  o.h_max = h;
  o.rel_tol = 1.0;
  o.abs_tol = 1e6;
  return o;
}

int method_order(Integrator method) { return method == Integrator::dopri54 ? 5 : 4; }

// Smooth, nonlinear, non-autonomous test system with a closed-form solution:
//   y1' = y1 cos t   -> y1 = exp(sin t)
//   y2' = -2 t y2^2  -> y2 = 1 / (1 + t^2)
void smooth_rhs(double t, const Vec2& y, Vec2& dy) {
  dy[0] = y[0] * std::cos(t);
  dy[1] = -2.0 * t * y[1] * y[1];
}
Vec2 smooth_exact(double t) { return Vec2(std::exp(std::sin(t)), 1.0 / (1.0 + t * t)); }

// Global error at t = 2 of the smooth system with n uniform steps.
double smooth_error(Integrator method, int n) {
  const double t1 = 2.0;
  OdeSolver<2> solver(pinned_step(method, t1 / n));
  Vec2 y = smooth_exact(0.0);
  const IntegrationStats stats = solver.integrate(smooth_rhs, 0.0, t1, y);
  EXPECT_EQ(stats.termination, Termination::completed);
  EXPECT_EQ(stats.steps_accepted, n);
  EXPECT_EQ(stats.steps_rejected, 0);
  return (y - smooth_exact(t1)).norm();
}

class IntegratorBattery : public ::testing::TestWithParam<Integrator> {};

}  // namespace

// Test names and failure messages print the method by name.
void PrintTo(Integrator method, std::ostream* os) { *os << integrator_name(method); }

namespace {

TEST_P(IntegratorBattery, ObservedOrderOfAccuracyMatchesTheMethod) {
  const Integrator method = GetParam();
  // Halving h divides the global error by 2^p. dopri54 approaches its order 5 from above on
  // this problem (p = 5.8, 5.5, 5.3 for n = 10..80), so the asymptotic pair n = 40/80 is held
  // to +-0.3, which still separates order 4 from 5; the coarser pair must not fall below.
  const double e20 = smooth_error(method, 20);
  const double e40 = smooth_error(method, 40);
  const double e80 = smooth_error(method, 80);
  const double p_coarse = std::log2(e20 / e40);
  const double p_fine = std::log2(e40 / e80);
  RecordProperty("observed_order", ::testing::PrintToString(p_fine));
  EXPECT_NEAR(p_fine, method_order(method), 0.3) << "errors " << e40 << " " << e80;
  EXPECT_GT(p_coarse, method_order(method) - 0.3) << "errors " << e20 << " " << e40;
}

TEST_P(IntegratorBattery, IntegratesItsPolynomialQuadratureExactly) {
  const Integrator method = GetParam();
  // x' = p(t) reduces a Runge-Kutta step to its quadrature rule b: dopri54's 5th-order weights
  // are exact for degree <= 4, rk4's (Simpson's rule) for degree <= 3. Degree 4 below for
  // dopri54, degree 3 for rk4; the error is pure rounding, bounded by ~100 steps x 1e-15.
  const int degree = method == Integrator::dopri54 ? 4 : 3;
  const std::array<double, 5> c{1.0, 2.0, -3.0, 4.0, -5.0};
  auto rhs = [&](double t, const Vec1&, Vec1& dx) {
    double p = 0.0;
    for (int i = degree; i >= 0; --i) p = p * t + c[i];
    dx[0] = p;
  };
  auto exact = [&](double t) {
    double x = 0.0;
    for (int i = degree; i >= 0; --i) x = x * t + c[i] / (i + 1);
    return x * t;
  };
  IntegratorOptions o;
  o.method = method;
  o.rk4_step = 0.013;  // not a divisor of the interval: rk4 picks its own uniform step
  OdeSolver<1> solver(o);
  Vec1 x(0.0);
  const IntegrationStats stats = solver.integrate(rhs, 0.0, 1.5, x);
  ASSERT_EQ(stats.termination, Termination::completed);
  EXPECT_NEAR(x[0], exact(1.5), 1e-13);
}

TEST(IntegratorRk4, QuarticQuadratureErrorIsSimpsonsRule) {
  // rk4 on x' = t^4 is Simpson's rule, whose error on each step of length h is exactly
  // h^5 * f''''/2880 = h^5/120. Only rounding (~1e-15) separates the two.
  IntegratorOptions o;
  o.method = Integrator::rk4;
  o.rk4_step = 0.1;
  OdeSolver<1> solver(o);
  Vec1 x(0.0);
  solver.integrate([](double t, const Vec1&, Vec1& dx) { dx[0] = t * t * t * t; }, 0.0, 1.0, x);
  const double h = 0.1;
  EXPECT_NEAR(x[0] - 0.2, 10 * std::pow(h, 5) / 120.0, 1e-15);
}

TEST_P(IntegratorBattery, EnergyDriftOnAHarmonicOscillatorIsBounded) {
  const Integrator method = GetParam();
  // x'' = -x, energy E = (x^2 + v^2)/2 = 1/2, 100 periods.
  auto rhs = [](double, const Vec2& z, Vec2& dz) {
    dz[0] = z[1];
    dz[1] = -z[0];
  };
  auto energy_error = [&](double t1, IntegrationStats* stats_out) {
    IntegratorOptions o;
    o.method = method;
    o.rel_tol = 1e-8;
    o.abs_tol = 1e-10;
    o.h_max = 1.0;
    o.rk4_step = 0.05;
    OdeSolver<2> solver(o);
    Vec2 z(1.0, 0.0);
    *stats_out = solver.integrate(rhs, 0.0, t1, z);
    return 0.5 * z.squaredNorm() / 0.5 - 1.0;
  };
  const double period = 2.0 * std::numbers::pi;
  IntegrationStats s1, s2;
  const double drift1 = energy_error(100 * period, &s1);
  const double drift2 = energy_error(200 * period, &s2);
  RecordProperty("relative_energy_drift_100_periods", ::testing::PrintToString(drift1));
  if (method == Integrator::rk4) {
    // On a linear system rk4 is x_{n+1} = R(hA) x_n, a scaled rotation: E_n = |R(ih)|^(2n) E_0
    // exactly, R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24. Only rounding (n * 1e-16) is left.
    const auto predicted = [](const IntegrationStats& s, double t1) {
      const double h = t1 / static_cast<double>(s.steps_accepted);
      const double re = 1.0 - h * h / 2.0 + h * h * h * h / 24.0;
      const double im = h - h * h * h / 6.0;
      return std::pow(re * re + im * im, static_cast<double>(s.steps_accepted)) - 1.0;
    };
    EXPECT_NEAR(drift1, predicted(s1, 100 * period), 1e-11);
    EXPECT_NEAR(drift2, predicted(s2, 200 * period), 1e-11);
  } else {
    // An accepted step has RMS error norm <= 1, so its 4th-order estimate moves |z| = 1 by at
    // most sqrt(2) (abs_tol + rel_tol); dE/E = 2 dz/z; the propagated 5th-order solution is more
    // accurate than its estimate. Summed over all steps that bounds the drift.
    const double bound =
        static_cast<double>(s1.steps_accepted) * 2.0 * std::sqrt(2.0) * (1e-8 + 1e-10);
    EXPECT_LT(std::abs(drift1), bound);
  }
  // Drift must be secular (linear in time), not growing: twice the time, twice the drift.
  // +-10 % allows for the periodic variation of the step sizes along the orbit.
  EXPECT_NEAR(drift2 / drift1, 2.0, 0.2);
}

TEST_P(IntegratorBattery, DenseOutputConvergesAtTheOrderOfTheMethod) {
  const Integrator method = GetParam();
  // Outputs every h/7 fall inside steps. Interpolation error is local: O(h^5) for dopri5's
  // continuous extension (order 4), O(h^4) for rk4's cubic Hermite; added to the global error
  // of the step points, the output error converges at the method's order (5, resp. 4). A wrong
  // dense coefficient drops dopri54 to order <= 4, caught by the -0.4 margin.
  auto max_output_error = [&](int n) {
    const double t1 = 2.0;
    const double h = t1 / n;
    OdeSolver<2> solver(pinned_step(method, h));
    Vec2 y = smooth_exact(0.0);
    double worst = 0.0;
    int calls = 0;
    auto output = [&](double t, const Vec2& yt) {
      worst = std::max(worst, (yt - smooth_exact(t)).norm());
      ++calls;
    };
    solver.integrate(smooth_rhs, NoAfterStep{}, output, 0.0, t1, y, h / 7.0);
    EXPECT_EQ(calls, 7 * n);
    return worst;
  };
  const double e20 = max_output_error(20);
  const double e40 = max_output_error(40);
  EXPECT_GT(std::log2(e20 / e40), method_order(method) - 0.4) << e20 << " " << e40;
}

TEST_P(IntegratorBattery, OutputTimesAreExactMultiplesAndDoNotChangeTheSteps) {
  const Integrator method = GetParam();
  IntegratorOptions o;
  o.method = method;
  o.land_on_outputs = false;  // dopri54's landing on outputs: IntegratorDopri54.StepsLand...
  OdeSolver<2> solver(o);
  Vec2 y_plain = smooth_exact(0.0);
  const IntegrationStats plain = solver.integrate(smooth_rhs, 0.0, 2.0, y_plain);

  std::vector<double> times;
  Vec2 last_output = Vec2::Zero();
  auto output = [&](double t, const Vec2& y) {
    times.push_back(t);
    last_output = y;
  };
  Vec2 y = smooth_exact(0.0);
  const double dt = 0.01;
  const IntegrationStats with_output =
      solver.integrate(smooth_rhs, NoAfterStep{}, output, 0.0, 2.0, y, dt);
  // Dense output must not shorten steps: same steps, bit-identical end state.
  EXPECT_EQ(with_output.steps_accepted, plain.steps_accepted);
  EXPECT_EQ(with_output.rhs_evaluations, plain.rhs_evaluations);
  EXPECT_EQ(y, y_plain);
  ASSERT_EQ(times.size(), 200u);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_DOUBLE_EQ(times[k], static_cast<double>(k + 1) * dt);
  }
  EXPECT_EQ(times.back(), 2.0);
  EXPECT_EQ(last_output, y);  // the output at t1 is the end state itself, not an interpolant
}

TEST_P(IntegratorBattery, OutputTimesAreWholeMultiplesWhateverTheStartTime) {
  // A case resumed at t0 = 0.123 (or at an output instant, t0 = 0.1) must sample the same grid
  // as the unbroken run: 0.15, 0.2, ... and never t0 itself.
  IntegratorOptions o;
  o.method = GetParam();
  OdeSolver<2> solver(o);
  for (double t0 : {0.123, 0.1}) {
    std::vector<double> times;
    Vec2 y = smooth_exact(t0);
    solver.integrate(
        smooth_rhs, NoAfterStep{}, [&](double t, const Vec2&) { times.push_back(t); }, t0, 1.0, y,
        0.05);
    ASSERT_EQ(times.size(), 18u) << t0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      EXPECT_DOUBLE_EQ(times[k], static_cast<double>(k + 3) * 0.05) << t0;
    }
  }
}

// x'' = -k(x) x with k = 1 for x > 0 and k = 100 for x < 0: the jerk jumps at every crossing.
// Started at x = 0, v = 1 the solution is a sequence of half sines: amplitude 1 and half-period
// pi above zero, amplitude 0.1 and half-period pi/10 below.
Vec2 stiffness_jump_exact(double t) {
  const double cycle = std::numbers::pi + std::numbers::pi / 10.0;
  const double tau = std::fmod(t, cycle);
  if (tau < std::numbers::pi) return Vec2(std::sin(tau), std::cos(tau));
  const double u = tau - std::numbers::pi;
  return Vec2(-0.1 * std::sin(10.0 * u), -std::cos(10.0 * u));
}

TEST_P(IntegratorBattery, RecoversFromAStiffnessJumpAtEveryCrossing) {
  const Integrator method = GetParam();
  auto rhs = [](double, const Vec2& z, Vec2& dz) {
    const double k = z[0] > 0.0 ? 1.0 : 100.0;
    dz[0] = z[1];
    dz[1] = -k * z[0];
  };
  IntegratorOptions o;
  o.method = method;
  o.rel_tol = 1e-8;
  o.abs_tol = 1e-10;
  o.h_max = 0.1;
  o.rk4_step = 1e-3;
  OdeSolver<2> solver(o);
  Vec2 z(0.0, 1.0);
  double worst = 0.0;
  auto output = [&](double t, const Vec2& zt) {
    worst = std::max(worst, (zt - stiffness_jump_exact(t)).cwiseAbs().maxCoeff());
  };
  const double t1 = 20.0;  // 11 crossings
  const IntegrationStats stats = solver.integrate(rhs, NoAfterStep{}, output, 0.0, t1, z, 0.01);
  ASSERT_EQ(stats.termination, Termination::completed) << stats.reason;
  RecordProperty("max_error", ::testing::PrintToString(worst));
  RecordProperty("rejected", ::testing::PrintToString(stats.steps_rejected));
  constexpr int kCrossings = 11;
  if (method == Integrator::dopri54) {
    // A step across the kink has an error ~ jump * h^2..3 while the controller assumes h^5, so
    // each rejection shrinks h by only err^0.17 / 0.9 ~ 2-5: from ~1e-2 s to the ~5e-4 s a
    // crossing needs takes about 6 rejections. 10 per crossing bounds that with PI transients.
    EXPECT_LE(stats.steps_rejected, 10 * kCrossings);
    // Every accepted step moves the unit-amplitude state by at most sqrt(2) (abs_tol + rel_tol)
    // of error (RMS norm <= 1), and the oscillator neither amplifies nor damps errors: the sum
    // over the steps bounds the global error.
    EXPECT_LT(worst, static_cast<double>(stats.steps_accepted) * std::sqrt(2.0) * (1e-8 + 1e-10));
  } else {
    EXPECT_EQ(stats.steps_rejected, 0);
    // rk4's velocity update is Simpson's rule on the acceleration, which has a kink of
    // slope jump 99 |v| = 99 at a crossing; Simpson's error on a kink at any point of the step is
    // at most jump * h^2 / 72. Summed over the crossings (the smooth parts add ~1e-12).
    EXPECT_LT(worst, kCrossings * 99.0 * 1e-6 / 72.0);
  }
}

// Bouncing ball on a damped contact spring (unit mass): x'' = -g in flight; x'' = -g - k x - c v
// while x < 0. The contact force jumps from 0 to -c v at touchdown: the right-hand side itself is
// discontinuous. Closed form per phase; the contact exit time is found by bisection on it.
class BouncingBall {
 public:
  static constexpr double g = 9.81, k = 1e4, c = 20.0;

  explicit BouncingBall(double t_end) {
    double t = 0.0;
    Phase flight{0.0, 0.0, false, 1.0, 0.0};
    flight.t_end = std::sqrt(2.0 / g);
    phases_.push_back(flight);
    t = flight.t_end;
    double v = -g * flight.t_end;
    while (t < t_end) {
      Phase contact{t, 0.0, true, 0.0, v};
      const double duration = contact_exit(v);
      contact.t_end = t + duration;
      phases_.push_back(contact);
      t = contact.t_end;
      v = contact_state(v, duration)[1];
      Phase up{t, t + 2.0 * v / g, false, 0.0, v};
      phases_.push_back(up);
      t = up.t_end;
      v = -v;
    }
  }

  Vec2 state(double t) const {
    for (const Phase& p : phases_) {
      if (t <= p.t_end) {
        const double tau = t - p.t_start;
        if (p.contact) return contact_state(p.v0, tau);
        return Vec2(p.x0 + p.v0 * tau - 0.5 * g * tau * tau, p.v0 - g * tau);
      }
    }
    return Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  }

  int crossings_before(double t) const {
    int n = 0;
    for (const Phase& p : phases_) n += (p.contact && p.t_start < t) + (p.contact && p.t_end < t);
    return n;
  }

  // Largest jump of the acceleration at a crossing, c |v| at touchdown.
  double max_acceleration_jump() const { return c * g * std::sqrt(2.0 / g); }

 private:
  struct Phase {
    double t_start, t_end;
    bool contact;
    double x0, v0;
  };

  static Vec2 contact_state(double v_in, double tau) {
    const double sigma = c / 2.0;
    const double wd = std::sqrt(k - sigma * sigma);
    const double a = g / k;  // x starts at 0 around the equilibrium -g/k
    const double b = (v_in + sigma * a) / wd;
    const double e = std::exp(-sigma * tau);
    const double cs = std::cos(wd * tau), sn = std::sin(wd * tau);
    return Vec2(-g / k + e * (a * cs + b * sn),
                e * ((-sigma * a + wd * b) * cs + (-sigma * b - wd * a) * sn));
  }

  static double contact_exit(double v_in) {
    const double wd = std::sqrt(k - c * c / 4.0);
    double lo = 1e-9, hi = lo;
    while (contact_state(v_in, hi)[0] < 0.0) {
      lo = hi;
      hi += 0.01 / wd;
      // Slow impacts never leave the sticky contact: they settle at x = -g/k.
      if (hi > 1.0) return std::numeric_limits<double>::infinity();
    }
    for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
      const double mid = 0.5 * (lo + hi);
      (contact_state(v_in, mid)[0] < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  std::vector<Phase> phases_;
};

TEST_P(IntegratorBattery, RecoversFromADiscontinuousContactForce) {
  const Integrator method = GetParam();
  auto rhs = [](double, const Vec2& z, Vec2& dz) {
    dz[0] = z[1];
    dz[1] = -BouncingBall::g;
    if (z[0] < 0.0) dz[1] -= BouncingBall::k * z[0] + BouncingBall::c * z[1];
  };
  const double t1 = 2.0;  // 3 bounces
  const BouncingBall reference(t1);
  IntegratorOptions o;
  o.method = method;
  o.rel_tol = 1e-8;
  o.abs_tol = 1e-10;
  o.rk4_step = 1e-4;
  OdeSolver<2> solver(o);
  Vec2 z(1.0, 0.0);
  double worst = 0.0;
  auto output = [&](double t, const Vec2& zt) {
    worst = std::max(worst, std::abs(zt[0] - reference.state(t)[0]));
  };
  const IntegrationStats stats = solver.integrate(rhs, NoAfterStep{}, output, 0.0, t1, z, 1e-3);
  ASSERT_EQ(stats.termination, Termination::completed) << stats.reason;
  const int crossings = reference.crossings_before(t1);
  RecordProperty("max_position_error_m", ::testing::PrintToString(worst));
  RecordProperty("rejected", ::testing::PrintToString(stats.steps_rejected));
  if (method == Integrator::dopri54) {
    // Without event location the controller creeps up on each jump: steps that cross it are
    // rejected, the shrink per rejection is only err^0.17 / 0.9 (it assumes err ~ h^5) and the
    // next accepted step stops short of the jump again; ~15-20 rejections take h from 1e-2 s to
    // the ~1e-7 s that crosses a jump of c |v| ~ 90 m/s^2 within tolerance. 25 per crossing
    // bounds it; what matters is that it is a bound, not a stall.
    EXPECT_LE(stats.steps_rejected, 25 * crossings);
    // Each accepted step adds at most sqrt(2) (abs_tol + rel_tol |z|) of error, |z| <= 4.5.
    EXPECT_LT(worst,
              static_cast<double>(stats.steps_accepted) * std::sqrt(2.0) * (1e-10 + 1e-8 * 4.5));
  } else {
    // Fixed-step rk4 loses its order at a jump: a step function integrated with Simpson's
    // weights (1/6, 2/3, 1/6) is off by at most 1/3 of jump * h in velocity, and that grows
    // into position over the remaining time (< t1). The bound is that first-order estimate; the
    // test proves rk4 still finishes and stays within it, i.e. nothing worse than the known order
    // loss happens.
    EXPECT_EQ(stats.steps_rejected, 0);
    const double bound = crossings * reference.max_acceleration_jump() * 1e-4 / 3.0 * t1;
    EXPECT_LT(worst, bound);
  }
}

TEST_P(IntegratorBattery, StateChangedByAfterStepInvalidatesTheStoredDerivative) {
  const Integrator method = GetParam();
  // x' = v, v' = 0; after_step reverses v once (a discrete update, like re-anchoring a tire).
  // The solution is piecewise linear, which both methods integrate exactly, so any stale
  // derivative carried across the update would show as an error far above rounding.
  auto rhs = [](double, const Vec2& z, Vec2& dz) {
    dz[0] = z[1];
    dz[1] = 0.0;
  };
  double t_reverse = -1.0;
  auto after_step = [&](double t, Vec2& z) {
    if (t_reverse < 0.0 && t >= 1.0) {
      t_reverse = t;
      z[1] = -z[1];
      return StepAction::state_changed;
    }
    return StepAction::proceed;
  };
  IntegratorOptions o;
  o.method = method;
  o.h_initial = 0.03;
  OdeSolver<2> solver(o);
  Vec2 z(0.0, 1.0);
  const IntegrationStats stats = solver.integrate(rhs, after_step, NoOutput{}, 0.0, 2.0, z, 0.0);
  ASSERT_EQ(stats.termination, Termination::completed);
  ASSERT_GE(t_reverse, 1.0);
  EXPECT_NEAR(z[0], t_reverse - (2.0 - t_reverse), 1e-13);
}

TEST_P(IntegratorBattery, StopRequestFromTheModelEndsTheRun) {
  const Integrator method = GetParam();
  IntegratorOptions o;
  o.method = method;
  OdeSolver<1> solver(o);
  Vec1 x(1.0);
  auto rhs = [](double, const Vec1& y, Vec1& dy) { dy = -y; };
  auto limit = [](double, Vec1& y) { return y[0] < 0.5 ? StepAction::stop : StepAction::proceed; };
  const IntegrationStats stats = solver.integrate(rhs, limit, NoOutput{}, 0.0, 10.0, x, 0.0);
  EXPECT_EQ(stats.termination, Termination::stopped_by_model);
  EXPECT_LT(x[0], 0.5);
  EXPECT_GT(stats.t_end, std::log(2.0));  // x = exp(-t) first drops below 0.5 after ln 2
  EXPECT_LT(stats.t_end, std::log(2.0) + 0.06);
  EXPECT_NE(stats.reason.find("stopped by the model"), std::string::npos);
}

TEST_P(IntegratorBattery, NanInTheDerivativeEndsTheRunAtTheLastFiniteState) {
  const Integrator method = GetParam();
  IntegratorOptions o;
  o.method = method;
  OdeSolver<1> solver(o);
  Vec1 x(1.0);
  auto rhs = [](double t, const Vec1& y, Vec1& dy) {
    dy[0] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : -y[0];
  };
  const IntegrationStats stats = solver.integrate(rhs, 0.0, 1.0, x);
  EXPECT_EQ(stats.termination, Termination::diverged_nan);
  // x is left at the last point where both x and x' were finite, t <= 0.5. dopri54 retries with
  // smaller steps down to h_min, so it gets as close as the step sizes allow; rk4 stops at the
  // start of the first step that reaches past 0.5.
  EXPECT_LE(stats.t_end, 0.5);
  EXPECT_GE(stats.t_end, method == Integrator::rk4 ? 0.5 - o.rk4_step : 0.5 - 1e-6);
  EXPECT_NEAR(x[0], std::exp(-stats.t_end), 1e-6);
  EXPECT_NE(stats.reason.find("non-finite"), std::string::npos);
}

TEST_P(IntegratorBattery, NanInTheInitialStateEndsTheRunBeforeAnyStep) {
  IntegratorOptions o;
  o.method = GetParam();
  OdeSolver<1> solver(o);
  Vec1 x(std::numeric_limits<double>::quiet_NaN());
  const IntegrationStats stats =
      solver.integrate([](double, const Vec1& y, Vec1& dy) { dy = -y; }, 3.0, 4.0, x);
  EXPECT_EQ(stats.termination, Termination::diverged_nan);
  EXPECT_EQ(stats.t_end, 3.0);
  EXPECT_EQ(stats.steps_accepted, 0);
}

TEST_P(IntegratorBattery, StepUnderflowAtAFiniteTimeBlowUp) {
  if (GetParam() == Integrator::rk4) GTEST_SKIP() << "rk4 has a fixed step: no step control";
  // y' = y^2, y(0) = 1: y = 1/(1 - t) blows up at t = 1. Relative error control needs steps
  // ~ (1 - t), so h falls below h_min = 1e-10 with y still finite. The numerical solution
  // lags the exact one by the accumulated relative error (~rel_tol = 1e-6), which moves its
  // blow-up time by the same relative amount: t_end within 1e-5 of 1, y huge.
  IntegratorOptions o;
  o.method = GetParam();
  OdeSolver<1> solver(o);
  Vec1 y(1.0);
  const IntegrationStats stats =
      solver.integrate([](double, const Vec1& x, Vec1& dx) { dx[0] = x[0] * x[0]; }, 0.0, 2.0, y);
  EXPECT_EQ(stats.termination, Termination::step_underflow) << stats.reason;
  EXPECT_NEAR(stats.t_end, 1.0, 1e-5);
  EXPECT_GT(y[0], 1e6);
  EXPECT_TRUE(std::isfinite(y[0]));
  EXPECT_NE(stats.reason.find("h_min"), std::string::npos);
}

TEST_P(IntegratorBattery, MaxStepsEndsTheRun) {
  IntegratorOptions o;
  o.method = GetParam();
  o.max_steps = 10;
  o.h_max = 1e-3;
  OdeSolver<1> solver(o);
  Vec1 x(1.0);
  const IntegrationStats stats =
      solver.integrate([](double, const Vec1& y, Vec1& dy) { dy = -y; }, 0.0, 1.0, x);
  EXPECT_EQ(stats.termination, Termination::max_steps);
  EXPECT_EQ(stats.steps_accepted + stats.steps_rejected, 10);
}

// A chain of 15 unit masses and springs, the size class of the case solver's state.
constexpr int kChain = 15;
using ChainState = Eigen::Matrix<double, 2 * kChain, 1>;
void chain_rhs(double, const ChainState& z, ChainState& dz) {
  for (int i = 0; i < kChain; ++i) {
    const double left = i > 0 ? z[i - 1] : 0.0;
    const double right = i + 1 < kChain ? z[i + 1] : 0.0;
    dz[i] = z[kChain + i];
    dz[kChain + i] = left - 2.0 * z[i] + right;
  }
}

TEST_P(IntegratorBattery, IntegrateAllocatesNothingAfterConstruction) {
  IntegratorOptions o;
  o.method = GetParam();
  OdeSolver<2 * kChain> solver(o);
  ChainState z = ChainState::Zero();
  z[0] = 1.0;
  std::array<double, 1000> samples{};
  std::size_t n = 0;
  auto output = [&](double, const ChainState& zt) { samples[n++ % samples.size()] = zt[0]; };
  auto after_step = [](double, ChainState& zt) {
    return zt[0] > 10.0 ? StepAction::stop : StepAction::proceed;
  };
  const test::AllocationCounter allocations;
  const IntegrationStats stats = solver.integrate(chain_rhs, after_step, output, 0.0, 5.0, z, 0.01);
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_EQ(stats.termination, Termination::completed);
  EXPECT_GT(stats.steps_accepted, 10);
  EXPECT_EQ(n, 500u);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, IntegratorBattery,
                         ::testing::Values(Integrator::dopri54, Integrator::rk4),
                         [](const ::testing::TestParamInfo<Integrator>& info) {
                           return std::string(integrator_name(info.param));
                         });

TEST(IntegratorDopri54, ErrorFollowsTheToleranceInASweep) {
  // Tolerance proportionality: each decade of tolerance buys about a decade of global error,
  // and the step count grows like tol^(-1/5). The observed order from (steps, error) pairs of
  // the sweep is the method's order 5; +-0.6 because adaptive steps do not scale exactly.
  std::vector<double> errors, steps;
  for (double tol : {1e-6, 1e-8, 1e-10}) {
    IntegratorOptions o;
    o.rel_tol = tol;
    o.abs_tol = tol;
    o.h_max = 1.0;
    OdeSolver<2> solver(o);
    Vec2 y = smooth_exact(0.0);
    const IntegrationStats stats = solver.integrate(smooth_rhs, 0.0, 10.0, y);
    ASSERT_EQ(stats.termination, Termination::completed);
    errors.push_back((y - smooth_exact(10.0)).norm());
    steps.push_back(static_cast<double>(stats.steps_accepted));
    EXPECT_LT(errors.back(), 100.0 * tol);
  }
  const double order = -std::log(errors[2] / errors[0]) / std::log(steps[2] / steps[0]);
  RecordProperty("observed_order", ::testing::PrintToString(order));
  EXPECT_NEAR(order, 5.0, 0.6);
}

// dopri54 with land_on_outputs (the default): a step held at h_max = dt ends on the outputs
// (after one short step that puts the grid on them), and each such output is the step's end
// point, bit for bit the state of the evaluation the rhs saw tagged StepEnd, so it may reuse
// that evaluation; the outputs stay at exact multiples and the error within the tolerance's
// bound. Without landing every output falls inside a step.
TEST(IntegratorDopri54, StepsLandOnOutputsAndTheOutputIsTheStepEndEvaluation) {
  for (bool land : {true, false}) {
    SCOPED_TRACE(land ? "landing" : "no landing");
    IntegratorOptions o;
    o.rel_tol = 1e-5;
    o.abs_tol = 1e-7;
    o.h_initial = 0.013;  // off the output grid at the start
    o.h_max = 0.05;
    o.land_on_outputs = land;
    OdeSolver<2> solver(o);
    double end_t = -1.0;
    Vec2 end_y = Vec2::Zero();
    int step_end_calls = 0;
    auto rhs = [&](double t, const Vec2& y, Vec2& dy, auto... step_end) {
      smooth_rhs(t, y, dy);
      if constexpr (sizeof...(step_end) > 0) end_t = t, end_y = y, ++step_end_calls;
    };
    int at_step_end = 0, outputs = 0;
    double worst = 0.0;
    auto output = [&](double t, const Vec2& y) {
      ++outputs;
      if (t == end_t && y == end_y) ++at_step_end;
      EXPECT_DOUBLE_EQ(t, outputs * 0.05);
      worst = std::max(worst, (y - smooth_exact(t)).cwiseAbs().maxCoeff());
    };
    Vec2 y = smooth_exact(0.0);
    const IntegrationStats stats = solver.integrate(rhs, NoAfterStep{}, output, 0.0, 10.0, y, 0.05);
    ASSERT_EQ(stats.termination, Termination::completed) << stats.reason;
    EXPECT_EQ(outputs, 200);
    EXPECT_EQ(step_end_calls, stats.steps_accepted + stats.steps_rejected);
    if (land) {
      // All but the outputs before the grid is reached (the first steps grow from 0.013 s).
      EXPECT_GE(at_step_end, 195);
    } else {
      EXPECT_LE(at_step_end, 1);  // t1 itself is a step's end
    }
    // Each accepted step adds at most sqrt(2) (abs_tol + rel_tol |y|) of local error, |y| <= e.
    EXPECT_LT(worst, static_cast<double>(stats.steps_accepted) * std::sqrt(2.0) * (1e-7 + 3e-5));
  }
}

TEST(IntegratorNames, OneTableServesParsingHelpAndErrors) {
  EXPECT_EQ(parse_integrator("dopri54"), Integrator::dopri54);
  EXPECT_EQ(parse_integrator("rk4"), Integrator::rk4);
  EXPECT_EQ(parse_integrator("RK4"), std::nullopt);
  EXPECT_EQ(parse_integrator("euler"), std::nullopt);
  EXPECT_EQ(integrator_choices(), "dopri54, rk4");
  for (const auto& [name, method] : kIntegratorNames) {
    EXPECT_EQ(integrator_name(method), name);
    EXPECT_EQ(parse_integrator(name), method);
  }
  EXPECT_EQ(termination_name(Termination::step_underflow), "step_underflow");
}

TEST(IntegratorOptionsValidation, NamesFieldValueAndRule) {
  EXPECT_EQ(validate(IntegratorOptions{}), std::nullopt);
  IntegratorOptions o;
  o.rel_tol = -1.0;
  EXPECT_EQ(validate(o), "rel_tol = -1: must be in [1e-13, 1] (double precision)");
  o = {};
  o.h_max = 1e-12;
  EXPECT_EQ(validate(o), "h_max = 1e-12: must be >= h_min = 1e-10");
  o = {};
  o.abs_tol = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate(o), "abs_tol = nan: must be finite");
  o = {};
  o.max_steps = 0;
  EXPECT_EQ(validate(o), "max_steps = 0: must be -1 (unlimited) or > 0");
  o = {};
  o.rk4_step = 0.0;
  EXPECT_EQ(validate(o), "rk4_step = 0: must be > 0");
  o = {};
  o.fac_min = 1.5;
  EXPECT_TRUE(validate(o).has_value());
  EXPECT_THROW(OdeSolver<1>{o}, InputError);
  EXPECT_THROW(OdeSolver<1>(IntegratorOptions{}, Vec1(0.0)), InputError);
}

TEST(IntegratorInterval, BackwardOrNonFiniteIntervalsAreInputErrors) {
  OdeSolver<1> solver{IntegratorOptions{}};
  Vec1 x(1.0);
  auto rhs = [](double, const Vec1& y, Vec1& dy) { dy = -y; };
  EXPECT_THROW(solver.integrate(rhs, 1.0, 0.0, x), InputError);
  EXPECT_THROW(solver.integrate(rhs, 0.0, std::numeric_limits<double>::infinity(), x), InputError);
  EXPECT_THROW(solver.integrate(rhs, NoAfterStep{}, NoOutput{}, 0.0, 1.0, x, -0.1), InputError);
  const IntegrationStats empty = solver.integrate(rhs, 2.0, 2.0, x);
  EXPECT_EQ(empty.termination, Termination::completed);
  EXPECT_EQ(empty.steps_accepted, 0);
  EXPECT_EQ(x[0], 1.0);
}

}  // namespace
}  // namespace dicamp::core
