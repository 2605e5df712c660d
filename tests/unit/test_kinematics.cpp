// Deck-point kinematics: velocity and acceleration against finite differences of position.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/kinematics.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"

using namespace dicamp::core;

namespace {

// Large, non-small-angle motions on every DOF so the rotation terms matter.
std::shared_ptr<HarmonicSource> wild_motion() {
  std::array<Sinusoid, 6> s{};
  s[kSurge] = {0.8, 11.0, 0.1};
  s[kSway] = {1.1, 9.0, 0.7};
  s[kHeave] = {1.6, 7.5, 1.3};
  s[kRoll] = {deg2rad(14), 10.5, 0.2};
  s[kPitch] = {deg2rad(5), 6.8, 2.1};
  s[kYaw] = {deg2rad(4), 13.0, -0.5};
  return std::make_shared<HarmonicSource>(sinusoidal_motion(s));
}

}  // namespace

TEST(Kinematics, DeckPointDerivativesMatchFiniteDifferences) {
  auto src = wild_motion();
  const Vec3 r_S(-45.0, 6.0, -5.0);
  auto at = [&](double t) {
    return point_kinematics(ship_kinematics(src->evaluate_exact(t)), r_S);
  };
  const double h = 1e-4;
  for (double t : {0.0, 3.7, 12.2, 40.05}) {
    const PointKinematics c = at(t), m = at(t - h), p = at(t + h);
    const Vec3 v_fd = (p.p_E - m.p_E) / (2 * h);
    const Vec3 a_fd = (p.v_E - m.v_E) / (2 * h);
    // Central differences: truncation ~ h^2/6 |d3x/dt3| ~ 1e-9 relative; issue tolerance 1e-6.
    EXPECT_LT((v_fd - c.v_E).norm(), 1e-6 * c.v_E.norm()) << t;
    EXPECT_LT((a_fd - c.a_E).norm(), 1e-6 * c.a_E.norm()) << t;
    // Ship-axes forms are the same vectors rotated.
    const ShipKinematics k = ship_kinematics(src->evaluate_exact(t));
    EXPECT_LT((k.R_ES * c.v_S - c.v_E).norm(), 1e-12 * c.v_E.norm());
    EXPECT_LT((k.R_ES * c.a_S - c.a_E).norm(), 1e-12 * c.a_E.norm());
  }
}

TEST(Kinematics, AngularVelocityMatchesRotationDerivative) {
  auto src = wild_motion();
  const double h = 1e-5;
  for (double t : {1.0, 8.3}) {
    const ShipKinematics k = ship_kinematics(src->evaluate_exact(t));
    const Mat3 Rp = ship_kinematics(src->evaluate_exact(t + h)).R_ES;
    const Mat3 Rm = ship_kinematics(src->evaluate_exact(t - h)).R_ES;
    const Mat3 W = k.R_ES.transpose() * (Rp - Rm) / (2 * h);  // skew(w_S)
    EXPECT_NEAR(W(2, 1), k.w_S.x(), 1e-8);
    EXPECT_NEAR(W(0, 2), k.w_S.y(), 1e-8);
    EXPECT_NEAR(W(1, 0), k.w_S.z(), 1e-8);
    const Vec3 dw_fd = (ship_kinematics(src->evaluate_exact(t + h)).w_S -
                        ship_kinematics(src->evaluate_exact(t - h)).w_S) /
                       (2 * h);
    EXPECT_LT((dw_fd - k.dw_S).norm(), 1e-6 * k.dw_S.norm());
  }
}

TEST(MotionTable, QuinticHermiteIsExactForQuinticsAcrossSegments) {
  // A sampled source tabulates spline values; instead check the evaluator on a harmonic source at
  // a fine interval against the direct sum (C2 continuity at nodes included).
  auto src = wild_motion();
  MotionEvaluator ev(std::make_shared<HarmonicSource>(src->harmonics(), 0.02), 64);
  for (double t = 0; t < 30; t += 0.0137) {
    const MotionSample a = ev(t), b = src->evaluate_exact(t);
    // (we h)^6/46080 with we ~ 0.9 rad/s, h = 0.02: ~1e-16 of the amplitude; 1e-10 absolute.
    EXPECT_NEAR((a.q - b.q).norm(), 0.0, 1e-10);
    EXPECT_NEAR((a.qdd - b.qdd).norm(), 0.0, 1e-7);
  }
  EXPECT_GT(ev.refills(), 5);  // the 64-node window was refilled along the way
}

namespace {
// Bit for bit, not within a tolerance: the equations of motion read the lean queries, and
// results must not move when they replace the full ones.
void expect_same_bits(const Vec6& a, const Vec6& b) {
  for (int d = 0; d < 6; ++d)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[d]), std::bit_cast<std::uint64_t>(b[d])) << d;
}
}  // namespace

TEST(MotionTable, PoseRateIsTheFullQueryBitForBitAcrossRepeatsAndRefills) {
  // pose_rate repeats operator()'s arithmetic for q and qd and remembers its last query: a
  // repeated time (its memo), a jump far ahead and back (two refills, which must forget it) give
  // the full query's bits, and the accelerations and wave it leaves out are zero.
  auto src = std::make_shared<HarmonicSource>(wild_motion()->harmonics(), 0.02);
  MotionEvaluator full(src, 64), lean(src, 64);
  std::vector<double> times;
  for (double t = 0; t < 30; t += 0.0137) times.insert(times.end(), {t, t});
  times.insert(times.end(), {25.0, 5.0, 5.0, 25.0});
  for (double t : times) {
    const MotionSample a = full(t), b = lean.pose_rate(t);
    expect_same_bits(a.q, b.q);
    expect_same_bits(a.qd, b.qd);
    EXPECT_EQ(b.qdd, Vec6::Zero());
    EXPECT_EQ(b.wave, 0.0);
  }
  EXPECT_EQ(full.refills(), lean.refills());
  EXPECT_GT(lean.refills(), 5);
}

TEST(Kinematics, PoseKinematicsAreTheFullKinematicsBitForBit) {
  auto src = wild_motion();
  for (double t = 0; t < 20; t += 0.73) {
    const MotionSample m = src->evaluate_exact(t);
    const ShipKinematics a = ship_kinematics(m), b = ship_pose_kinematics(m);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(std::bit_cast<std::uint64_t>(a.R_ES(r, c)),
                  std::bit_cast<std::uint64_t>(b.R_ES(r, c)));
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.p_E[k]), std::bit_cast<std::uint64_t>(b.p_E[k]));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.v_E[k]), std::bit_cast<std::uint64_t>(b.v_E[k]));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(a.w_S[k]), std::bit_cast<std::uint64_t>(b.w_S[k]));
    }
    EXPECT_EQ(b.a_E, Vec3::Zero());
    EXPECT_EQ(b.dw_S, Vec3::Zero());
  }
}

TEST(MotionTable, MeasuredRecordSplineInterpolatesSamples) {
  std::vector<double> t;
  std::array<std::vector<double>, 6> d;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.1 * i;
    t.push_back(ti);
    for (int k = 0; k < 6; ++k) d[k].push_back(std::sin(0.7 * ti + k));
  }
  MotionEvaluator ev(std::make_shared<SampledSource>(t, d));
  for (int i = 20; i < 380; i += 7) {
    const MotionSample s = ev(t[i]);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(s.q[k], d[k][i], 1e-12);
  }
  // Between samples, velocity and acceleration of the C2 spline approximate the smooth signal.
  const MotionSample s = ev(20.05);
  EXPECT_NEAR(s.qd[0], 0.7 * std::cos(0.7 * 20.05), 1e-4);
  EXPECT_NEAR(s.qdd[0], -0.49 * std::sin(0.7 * 20.05), 1e-3);
}

TEST(Kinematics, EulerAnglesRoundTripThroughTheRotation) {
  for (double r : {-0.7, 0.0, 0.3})
    for (double p : {-1.2, 0.1, 0.9})
      for (double y : {-2.5, 0.4, 3.0}) {
        const Vec3 e = euler_from_rotation(rotation_from_euler(r, p, y));
        EXPECT_NEAR(e.x(), r, 1e-12);
        EXPECT_NEAR(e.y(), p, 1e-12);
        EXPECT_NEAR(e.z(), y, 1e-12);
      }
}
