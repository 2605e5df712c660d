// Single-degree-of-freedom drop tests of the oleo, integrated with the project's dopri54.
// A mass m lands with sink speed v0 on the strut (no tire), gravity on:
//   m s'' = m g - F(s, s', F_N),   s(0) = 0, s'(0) = v0.
// References:
//  * linear spring, no damping: the closed-form solution of m s'' = m g - k s,
//    s(t) = s_eq (1 - cos wt) + (v0/w) sin wt, s_eq = m g / k, w = sqrt(k/m); so
//    s_peak = s_eq + sqrt(s_eq^2 + (v0/w)^2) at t_peak = (pi/2 + atan2(s_eq, v0/w)) / w.
//  * gas spring with damping, relief valve and friction: the work-energy theorem up to the
//    first stroke reversal, 1/2 m v0^2 + m g s_peak = integral_0^s_peak F ds
//    = W_gas(s_peak) (closed form of the polytropic law) + dissipated work (damping + friction,
//    integrated along the trajectory).
// The acceptance of the drop-test spec is 0.5 %; each test also holds the result to its own,
// much smaller numerical error budget, stated where it is checked.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/integrator.hpp"
#include "core/oleo.hpp"
#include "core/types.hpp"
#include "tests/support/sample_oleo.hpp"

namespace dicamp::core {
namespace {

constexpr double kSpecTolerance = 0.005;   // 0.5 %, the drop-test acceptance
constexpr double kMass = 2000.0;           // kg on one main-gear strut
constexpr double kSinkSpeed = 3.0;         // m/s (~10 ft/s, a hard deck landing)
constexpr double kBearingNormal = 2000.0;  // N, a constant side load on the bearings
constexpr double kSampleDt = 1e-5;         // s between dense-output samples

// State: stroke s, velocity v, dissipated work E (J).
using DropState = Eigen::Matrix<double, 3, 1>;

struct Sample {
  double t;
  DropState x;
};

// Integrates the drop to the first stroke reversal and returns the dense-output samples.
std::vector<Sample> drop(const OleoParams& oleo) {
  IntegratorOptions options;
  options.rel_tol = 1e-10;
  options.abs_tol = 1e-12;
  // Per-component abs_tol scale: metres, m/s, and joules of a ~1e4 J event.
  OdeSolver<3> solver(options, DropState(1.0, 1.0, 1e4));
  auto rhs = [&](double, const DropState& x, DropState& dx) {
    const OleoForces f = oleo_force(oleo, x[0], x[1], kBearingNormal);
    dx[0] = x[1];
    dx[1] = kGravity - f.total / kMass;
    dx[2] = (f.damping + f.friction) * x[1];
  };
  auto after_step = [](double, DropState& x) {
    return x[1] < 0.0 ? StepAction::stop : StepAction::proceed;
  };
  std::vector<Sample> samples{{0.0, DropState(0.0, kSinkSpeed, 0.0)}};
  auto output = [&](double t, const DropState& x) { samples.push_back({t, x}); };
  DropState x = samples.front().x;
  const IntegrationStats stats = solver.integrate(rhs, after_step, output, 0.0, 2.0, x, kSampleDt);
  EXPECT_EQ(stats.termination, Termination::stopped_by_model) << stats.reason;
  return samples;
}

// Index of the sample with the largest stroke (the first peak: the run stops just after it).
std::size_t peak_index(const std::vector<Sample>& samples) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].x[0] > samples[best].x[0]) best = i;
  }
  return best;
}

TEST(OleoDrop, LinearSpringPeakStrokeAndTimeMatchTheClosedForm) {
  OleoParams oleo;
  oleo.stroke_max_m = 0.4;
  oleo.spring_model = OleoSpringModel::linear;
  oleo.linear_stiffness_n_m = 4e5;
  oleo.extension_stiffness_n_m = 4e5;  // same slope: the transition cubic is the line itself
  oleo.transition_m = 1e-3;
  oleo.seal_friction_n = 0.0;
  ASSERT_EQ(validate(oleo), std::nullopt);

  const std::vector<Sample> samples = drop(oleo);
  const std::size_t i = peak_index(samples);
  ASSERT_GT(i, 0u);
  ASSERT_LT(i + 1, samples.size());
  // Parabola through the three samples around the maximum: its vertex locates the peak to
  // ~dt^2 |s'''| / |s''| ~ 1e-11 s (s''' = -w^2 v vanishes at the peak), far below the budget.
  const double sm = samples[i - 1].x[0], s0 = samples[i].x[0], sp = samples[i + 1].x[0];
  const double curvature = sm - 2.0 * s0 + sp;
  const double t_peak = samples[i].t + 0.5 * kSampleDt * (sm - sp) / curvature;
  const double s_peak = s0 - (sm - sp) * (sm - sp) / (8.0 * curvature);

  const double w = std::sqrt(4e5 / kMass);
  const double s_eq = kMass * kGravity / 4e5;
  const double expected_peak = s_eq + std::hypot(s_eq, kSinkSpeed / w);
  const double expected_time = (0.5 * std::numbers::pi + std::atan2(s_eq, kSinkSpeed / w)) / w;
  const double peak_error = std::abs(s_peak / expected_peak - 1.0);
  const double time_error = std::abs(t_peak / expected_time - 1.0);
  RecordProperty("peak_stroke_m", ::testing::PrintToString(s_peak));
  RecordProperty("peak_stroke_rel_error", ::testing::PrintToString(peak_error));
  RecordProperty("time_to_peak_rel_error", ::testing::PrintToString(time_error));
  EXPECT_LT(peak_error, kSpecTolerance);
  EXPECT_LT(time_error, kSpecTolerance);
  // Budget: rel_tol 1e-10 over ~100 steps with dense output O(h^5) leaves ~1e-9 on the stroke.
  // The vertex time is where the velocity vanishes, off by dv / s'' with dv ~ rel_tol v0 and
  // s'' ~ 43 m/s^2: ~1e-11 s. 1e-8 relative bounds both with a wide margin.
  EXPECT_LT(peak_error, 1e-8);
  EXPECT_LT(time_error, 1e-8);
}

// Closed-form work of the gas spring from a to b (0 < a < b <= stroke_max_m):
// integral A (p0 (V0/(V0 - A s))^n - p_atm) ds = p0 V0^n / (n - 1) [(V0 - A s)^(1-n)] - p_atm A s.
double gas_work(const OleoParams& p, double a, double b) {
  const double n = p.polytropic_exponent, v0 = p.gas_volume_m3, area = p.piston_area_m2;
  const double c = p.precharge_pressure_pa * std::pow(v0, n) / (n - 1.0);
  return c * (std::pow(v0 - area * b, 1.0 - n) - std::pow(v0 - area * a, 1.0 - n)) -
         p.atmospheric_pressure_pa * area * (b - a);
}

TEST(OleoDrop, GasSpringWithDampingBalancesEnergyAtPeakStroke) {
  const OleoParams oleo = test::sample_drop_oleo();
  ASSERT_EQ(validate(oleo), std::nullopt);
  const std::vector<Sample> samples = drop(oleo);
  const Sample& peak = samples[peak_index(samples)];
  const double s_peak = peak.x[0];
  ASSERT_GT(s_peak, oleo.transition_m);
  ASSERT_LT(s_peak, oleo.stroke_max_m);  // no bottoming: the closed form below holds

  // The test must exercise the relief valve: at impact the spring (13.2 kN) plus the orifice
  // (50.55 kN) exceed the crack force plus the open-valve term, 50 kN + 3e3 * 3 m/s.
  OleoParams no_relief = oleo;
  no_relief.compression_damping.relief.enabled = false;
  const OleoForces at_impact = oleo_force(oleo, 0.0, kSinkSpeed, kBearingNormal);
  EXPECT_LT(at_impact.damping, oleo_damping_force(no_relief, kSinkSpeed, at_impact.spring));

  // Spring work: inside the transition band [0, d] the curve is a cubic, which 2-point
  // Gauss-Legendre integrates exactly; beyond it, the polytropic law's closed form.
  const double d = oleo.transition_m;
  const double g = 0.5 * d / std::sqrt(3.0);
  const double band_work =
      0.5 * d * (oleo_spring_force(oleo, 0.5 * d - g) + oleo_spring_force(oleo, 0.5 * d + g));
  const double spring_work = band_work + gas_work(oleo, d, s_peak);
  const double dissipated = peak.x[2];

  const double input = 0.5 * kMass * kSinkSpeed * kSinkSpeed + kMass * kGravity * s_peak;
  const double absorbed = spring_work + dissipated;
  const double balance_error = std::abs(absorbed / input - 1.0);
  RecordProperty("peak_stroke_m", ::testing::PrintToString(s_peak));
  RecordProperty("dissipated_fraction", ::testing::PrintToString(dissipated / input));
  RecordProperty("energy_balance_rel_error", ::testing::PrintToString(balance_error));
  EXPECT_GT(dissipated, 0.3 * input);  // damping does real work here, not a token amount
  EXPECT_LT(balance_error, kSpecTolerance);
  // Budget: the balance residual is exactly the kinetic energy 1/2 m v^2 left at the sample,
  // and the nearest sample is within dt/2 of v = 0: v <= s'' dt / 2 ~ 5e-4 m/s, i.e. ~1e-8 of
  // the ~1.4e4 J input; integration at rel_tol 1e-10 adds ~1e-8. 1e-6 keeps a margin of 50.
  EXPECT_LT(balance_error, 1e-6);
  EXPECT_NEAR(absorbed + 0.5 * kMass * peak.x[1] * peak.x[1], input, 1e-6 * input);
}

TEST(OleoDrop, StaticStrokeIsAnEquilibrium) {
  // Started at oleo_static_stroke(m g) at rest, nothing moves: damping and friction vanish at
  // v = 0 and the spring carries the weight. Over 1 s the stroke may drift only by the
  // equilibrium residual (~1e-14 stroke_max_m of Newton tolerance) times k/m t^2: ~1e-12 m.
  const OleoParams oleo = test::sample_drop_oleo();
  const double s_static = oleo_static_stroke(oleo, kMass * kGravity);
  IntegratorOptions options;
  options.rel_tol = 1e-10;
  options.abs_tol = 1e-14;
  OdeSolver<2> solver(options);
  Eigen::Vector2d x(s_static, 0.0);
  auto rhs = [&](double, const Eigen::Vector2d& z, Eigen::Vector2d& dz) {
    dz[0] = z[1];
    dz[1] = kGravity - oleo_force(oleo, z[0], z[1], kBearingNormal).total / kMass;
  };
  solver.integrate(rhs, 0.0, 1.0, x);
  EXPECT_NEAR(x[0], s_static, 1e-10);
  EXPECT_NEAR(x[1], 0.0, 1e-9);
}

}  // namespace
}  // namespace dicamp::core
