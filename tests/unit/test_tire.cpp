// Tire model (core/tire.hpp) against hand values and its own invariants.
#include <gtest/gtest.h>

#include <cmath>

#include "core/tire.hpp"

using namespace dicamp::core;

namespace {
TireParams two_stage() {
  TireParams p;
  p.stage_count = 2;
  p.stages[0] = {0.0, 8e5, 0.0, 1e8};
  p.stages[1] = {0.05, 2e6, 0.0, 0.0};
  p.vertical_damping_n_s_m = 0.0;
  return p;
}
const Vec2 kAlongX(1.0, 0.0);
}  // namespace

TEST(TireVertical, MultistageCubicIsContinuousAndItsEnergyIsTheIntegral) {
  const TireParams p = two_stage();
  ASSERT_FALSE(validate(p)) << *validate(p);
  // Hand value in stage 0: 8e5 * 0.02 + 1e8 * 0.02^3 = 16000 + 800.
  EXPECT_NEAR(tire_vertical_force(p, 0.02, 0.0), 16800.0, 1e-9);
  // Continuous at the stage break (force), stage 1 linear beyond.
  const double f_break = 8e5 * 0.05 + 1e8 * 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(tire_vertical_force(p, 0.05 - 1e-12, 0.0), f_break, 1e-3);
  EXPECT_NEAR(tire_vertical_force(p, 0.06, 0.0), f_break + 2e6 * 0.01, 1e-6);
  // Energy = integral of the force (midpoint rule with 1e5 cells: error ~1e-9 relative).
  double e = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) e += tire_vertical_force(p, (i + 0.5) * 0.08 / n, 0.0) * 0.08 / n;
  EXPECT_NEAR(tire_vertical_energy(p, 0.08), e, 1e-6 * e);
  // Static deflection inverts the curve.
  EXPECT_NEAR(tire_vertical_force(p, tire_static_deflection(p, 50000.0), 0.0), 50000.0, 1e-6);
  // No contact, no force; no adhesion when unloading fast.
  EXPECT_EQ(tire_vertical_force(p, -0.01, 0.0), 0.0);
  TireParams d = p;
  d.vertical_damping_n_s_m = 1e5;
  EXPECT_EQ(tire_vertical_force(d, 0.01, -1.0), 0.0);
}

TEST(TireVertical, DampingFadesInOverTheRampSoTouchdownHasNoJump) {
  TireParams p = two_stage();
  p.vertical_damping_n_s_m = 3000.0;
  p.damping_ramp_m = 0.002;
  EXPECT_NEAR(tire_vertical_force(p, 1e-9, 3.0), 0.0, 1e-3);  // touching at 3 m/s: ~0
  EXPECT_NEAR(tire_vertical_force(p, 0.004, 3.0), 8e5 * 0.004 + 1e8 * 6.4e-8 + 9000.0, 1e-6);
}

TEST(TireHorizontal, SticksElasticallySlidesOnTheFrictionCircleAndIsZeroInTheAir) {
  TireParams p = two_stage();
  p.longitudinal_stiffness_n_m = 4e5;
  p.lateral_stiffness_n_m = 3e5;
  p.longitudinal_damping_n_s_m = 0.0;
  p.lateral_damping_n_s_m = 0.0;
  const DeckFriction deck{0.8, 0.7, 0.02, 0.005};
  // Sticking, small force: df/dt = -K u in wheel axes.
  auto t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, Vec2(100, -50),
                           Vec2(0.01, 0.02), 1e4);
  EXPECT_NEAR(t.f_rate.x(), -4e5 * 0.01, 1e-9);
  EXPECT_NEAR(t.f_rate.y(), -3e5 * 0.02, 1e-9);
  EXPECT_FALSE(t.sliding);
  // On the circle (|f| = mu Fz), pushed outward: the outward rate vanishes (it slides), the
  // tangential part remains.
  const double fz = 1e4, lim = 0.7 * fz;  // dynamic mu at 1 m/s slip
  t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, Vec2(-lim, 0.0), Vec2(1.0, 0.0),
                      fz);
  EXPECT_NEAR(t.f_rate.x(), 0.0, 1e-6 * lim);
  EXPECT_TRUE(t.sliding);
  EXPECT_NEAR(t.force.norm(), lim, 1e-9);
  // Beyond a shrinking circle: relaxes back onto it.
  t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, Vec2(-2 * lim, 0.0), Vec2::Zero(),
                      fz);
  EXPECT_GT(t.f_rate.x(), 0.0);
  // Airborne: no force at all, deformation released.
  t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, Vec2(300, 200), Vec2(1, 1), 0.0);
  EXPECT_EQ(t.force.norm(), 0.0);
  EXPECT_NEAR(t.f_rate.x(), -300 / deck.release_s, 1e-9);
}

TEST(TireHorizontal, BrakesOffRollsFreelyAndFreeCastorHoldsNothing) {
  TireParams p = two_stage();
  p.rolling_resistance = 0.02;
  const DeckFriction deck{0.8, 0.7, 0.02, 0.005};
  // Brakes off: no longitudinal stiffness, rolling resistance opposes rolling.
  auto t = tire_horizontal(p, deck, WheelMode::free_rolling, kAlongX, 0.0, Vec2::Zero(),
                           Vec2(1.0, 0.0), 1e4);
  EXPECT_EQ(t.f_rate.x(), 0.0);
  EXPECT_NEAR(t.force.x(), -0.02 * 1e4 * std::tanh(1.0 / 0.05), 1e-9);
  // Free castor: neither direction stiff.
  t = tire_horizontal(p, deck, WheelMode::free_castor, kAlongX, 0.0, Vec2::Zero(), Vec2(0.0, 1.0),
                      1e4);
  EXPECT_EQ(t.f_rate.norm(), 0.0);
}

TEST(TireHorizontal, AnisotropicElementIsConservativeWhileTheWheelYaws) {
  // A braked wheel yawing at a constant rate over a fixed anchor (u = 0): the stored energy
  // 1/2 f^T K^-1 f changes only by the work of the returned yaw moment, dE/dt = -M psi'.
  TireParams p = two_stage();
  p.longitudinal_stiffness_n_m = 4e5;
  p.lateral_stiffness_n_m = 2e5;
  p.longitudinal_damping_n_s_m = p.lateral_damping_n_s_m = 0.0;
  const DeckFriction deck{2.5, 2.5, 0.02, 0.005};
  const double rate = 0.3, dt = 1e-5;
  Vec2 f(1500.0, -900.0);
  double psi = 0.2, work = 0.0;
  auto energy = [&](const Vec2& ff, double a) {
    const Vec2 ex(std::cos(a), std::sin(a)), ey(-std::sin(a), std::cos(a));
    return 0.5 * std::pow(ex.dot(ff), 2) / 4e5 + 0.5 * std::pow(ey.dot(ff), 2) / 2e5;
  };
  const double e0 = energy(f, psi);
  for (int i = 0; i < 10000; ++i) {  // RK2 (midpoint) over 0.1 s
    const auto a = tire_horizontal(p, deck, WheelMode::braked, Vec2(std::cos(psi), std::sin(psi)),
                                   rate, f, Vec2::Zero(), 1e5);
    const Vec2 fm = f + 0.5 * dt * a.f_rate;
    const double pm = psi + 0.5 * dt * rate;
    const auto b = tire_horizontal(p, deck, WheelMode::braked, Vec2(std::cos(pm), std::sin(pm)),
                                   rate, fm, Vec2::Zero(), 1e5);
    work += b.yaw_moment * rate * dt;
    f += dt * b.f_rate;
    psi += dt * rate;
  }
  // Second-order integration error ~1e-10 of the energy; 1e-7 relative.
  EXPECT_NEAR(energy(f, psi) - e0, -work, 1e-7 * e0);
  EXPECT_GT(std::abs(work), 1e-3 * e0) << "the test must exercise the anisotropy";
}

// Inside the elastic bound the friction law's exp is skipped (|f| <= 0.99 x 0.9 mu_dynamic Fz):
// on both sides of that cut, and at 0.9 mu_dynamic Fz itself where the Stribeck law still
// runs, the blend is exactly 0, so the rate is the sticking -K u bit for bit and the damped
// force is f plus the damping of that rate, whatever the slip speed (here 0 and 5 Stribeck
// speeds); beyond 0.9 mu Fz the blend starts.
TEST(TireHorizontal, InsideTheElasticBoundTheRateIsTheStickingOneAtAnySlipSpeed) {
  TireParams p = two_stage();
  p.longitudinal_stiffness_n_m = 4e5;
  p.lateral_stiffness_n_m = 3e5;
  p.longitudinal_damping_n_s_m = 800.0;
  p.lateral_damping_n_s_m = 600.0;
  const DeckFriction deck{0.8, 0.7, 0.02, 0.005};
  const double fz = 20000.0;
  for (double share : {0.5, 0.99 * 0.9 - 1e-12, 0.99 * 0.9 + 1e-12, 0.9}) {
    const Vec2 f(share * 0.7 * fz, 0.0);
    for (const Vec2& u : {Vec2(0.0, 0.0), Vec2(0.06, 0.08)}) {
      const TireHorizontal t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, f, u, fz);
      const Vec2 sticking(-4e5 * u.x(), -3e5 * u.y());
      EXPECT_EQ(t.f_rate, sticking) << share;
      EXPECT_EQ(t.force, Vec2(f.x() + 800.0 / 4e5 * sticking.x(), 600.0 / 3e5 * sticking.y()))
          << share;
      EXPECT_FALSE(t.sliding);
    }
  }
  // Past the bound at the slip speed where mu has fallen to mu_dynamic, the outward rate is
  // blended out: no longer the sticking rate.
  const Vec2 f(0.95 * 0.7 * fz, 0.0);
  const Vec2 u(-0.5, 0.0);  // pushes f outwards (rate -K u > 0 along f)
  const TireHorizontal t = tire_horizontal(p, deck, WheelMode::braked, kAlongX, 0.0, f, u, fz);
  EXPECT_LT(t.f_rate.x(), 4e5 * 0.5);
}
