// Quasi-static DI check (core/quasistatic.hpp; [FERRIER12] eqs 4-15).
//
// Test geometry T (tricycle), deck axes from the CG's foot point, x forward, y starboard:
//   nose (2.0, 0.0), main_left (-0.4, -1.8), main_right (-0.4, 1.8); CG height h = 1.6 m;
//   m = 2000 kg, K = 1e5 N/m, mu = 0.6.
// Hand calculation:
//   right tip line main_right -> nose: d = (2.4, -1.8), |d| = 3.0 (a 3-4-5 triangle);
//   TODR = |d x (0 - main_right)| / |d| = |2.4 * (-1.8) - (-1.8) * 0.4| / 3 = 3.6 / 3 = 1.2 m;
//   TOR = atan(1.2 / 1.6) = atan(0.75) = 36.8699 deg; TOL the same by symmetry.
//   PBD = CGx - MGx = 0 - (-0.4) = 0.4 m; pitchback angle atan(0.4 / 1.6) = 14.0362 deg.
//   Track 3.6 m, b = 1.8 m. Static heel 10 deg: Y = m g sin 10 = 2000 * 9.80665 * 0.173648
//   = 3405.81 N; eq 9 F_RMG = Y h / track = 3405.81 * 1.6 / 3.6 = 1513.695 N;
//   eq 11 droll = atan(1513.695 / (1e5 * 1.8)) = atan(0.0084094) = 0.481813 deg.
// Geometry R (rectangle): contacts (+-1.5, +-1.0), mains the rear pair, h = 1.25 m:
//   TOR = atan(1.0 / 1.25) = 38.6598 deg; PBD = 1.5 m.
// Wind (eq 6): A = 10 m^2 = 107.639 ft^2, 30 kn from starboard:
//   eq 6: 3.5 * 107.639 * (30/100)^2 = 33.9063 lbf = 150.823 N;
//   SI with Cd = 1: 0.5 * 1.225 * 1 * 10 * (30 * 0.514444)^2 = 1458.90 N, towards port;
//   eq 7 with h_cp = 2.0 m: F_RMG = -1458.90 * 2.0 / 3.6 = -810.500 N.
// Tolerances: the margins are closed-form, so "exactly zero" is checked to 1e-12 rad (a few ulp
// of the trigonometry); hand values to the 6 digits quoted above.
#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "campaign/config/aircraft_config.hpp"
#include "core/error.hpp"
#include "core/quasistatic.hpp"

using namespace dicamp::core;

namespace {

QuasiStaticParams tricycle() {
  QuasiStaticParams p;
  p.mass_kg = 2000.0;
  p.cg_height_m = 1.6;
  p.contacts = {{"nose", {2.0, 0.0}}, {"main_left", {-0.4, -1.8}}, {"main_right", {-0.4, 1.8}}};
  p.main_left_D = {-0.4, -1.8};
  p.main_right_D = {-0.4, 1.8};
  p.cp_height_m = 2.0;
  p.lateral_area_m2 = 10.0;
  p.gear_stiffness_n_m = 1e5;
  p.mu = 0.6;
  return p;
}

QuasiStaticParams rectangle() {
  QuasiStaticParams p = tricycle();
  p.cg_height_m = 1.25;
  p.contacts = {{"fl", {1.5, -1.0}}, {"fr", {1.5, 1.0}}, {"rl", {-1.5, -1.0}}, {"rr", {-1.5, 1.0}}};
  p.main_left_D = {-1.5, -1.0};
  p.main_right_D = {-1.5, 1.0};
  return p;
}

MotionSample heel(double roll_rad, double pitch_rad = 0.0) {
  MotionSample m;
  m.q[kRoll] = roll_rad;
  m.q[kPitch] = pitch_rad;
  return m;
}

QuasiStaticSample at(const QuasiStaticParams& p, const MotionSample& m,
                     QuasiStaticOperation op = {}) {
  return quasistatic_sample(p, footprint_geometry(p), op, m);
}

QuasiStaticOperation wind(double kn, double from_deg) {
  QuasiStaticOperation op;
  op.wind_speed_m_s = knots2ms(kn);
  op.wind_from_rad = deg2rad(from_deg);
  return op;
}

}  // namespace

TEST(QuasiStaticGeometry, HandComputedTorTolPbd) {
  const auto p = tricycle();
  ASSERT_FALSE(validate(p)) << *validate(p);
  const FootprintGeometry g = footprint_geometry(p);
  EXPECT_NEAR(rad2deg(g.tor_rad), 36.8699, 1e-4);
  EXPECT_NEAR(rad2deg(g.tol_rad), 36.8699, 1e-4);
  EXPECT_NEAR(g.pbd_m, 0.4, 1e-12);
  EXPECT_NEAR(rad2deg(g.pitchback_angle_rad), 14.0362, 1e-4);
  EXPECT_NEAR(g.track_m, 3.6, 1e-12);
  ASSERT_EQ(g.tip_lines.size(), 2u);  // the hinge (rear) edge is pitchback's
  for (const auto& t : g.tip_lines) EXPECT_NEAR(t.tod_m, 1.2, 1e-12);

  const FootprintGeometry r = footprint_geometry(rectangle());
  EXPECT_NEAR(rad2deg(r.tor_rad), 38.6598, 1e-4);
  EXPECT_NEAR(r.pbd_m, 1.5, 1e-12);
  EXPECT_EQ(r.tip_lines.size(), 3u);  // right, left and the front edge
}

TEST(QuasiStaticGeometry, TwinWheelOnAnEdgeDoesNotSplitIt) {
  auto p = tricycle();
  p.contacts.push_back({"nose_mid", {0.8, 0.9}});  // on the right tip line (midpoint)
  const FootprintGeometry g = footprint_geometry(p);
  EXPECT_EQ(g.tip_lines.size(), 2u);
  EXPECT_NEAR(g.tor_rad, footprint_geometry(tricycle()).tor_rad, 1e-12);
}

TEST(QuasiStaticTurnover, LevelDeckMarginIsTheTurnoverAngle) {
  const auto s = at(rectangle(), heel(0.0));
  EXPECT_NEAR(s.turnover_right_margin_rad, std::atan(1.0 / 1.25), 1e-14);
  EXPECT_NEAR(s.turnover_left_margin_rad, std::atan(1.0 / 1.25), 1e-14);
  EXPECT_NEAR(s.normal_load_factor, 1.0, 1e-14);
  EXPECT_NEAR(s.slide_margin, 0.6, 1e-14);
}

TEST(QuasiStaticTurnover, MarginCrossesZeroAtHeelEqualToTor) {
  const auto p = rectangle();
  const double tor = footprint_geometry(p).tor_rad;
  EXPECT_NEAR(at(p, heel(tor)).turnover_margin_rad, 0.0, 1e-12);
  EXPECT_NEAR(at(p, heel(tor)).turnover_right_margin_rad, 0.0, 1e-12);
  EXPECT_GT(at(p, heel(tor - 1e-3)).turnover_margin_rad, 0.0);
  EXPECT_LT(at(p, heel(tor + 1e-3)).turnover_margin_rad, 0.0);
  // Below TOR the margin is TOR minus the heel.
  EXPECT_NEAR(at(p, heel(deg2rad(20.0))).turnover_margin_rad, tor - deg2rad(20.0), 1e-12);
}

TEST(QuasiStaticTurnover, SlantedTipLineOfATricycle) {
  // Yaw the aircraft so that its right tip line runs along the ship's x axis: the line's outward
  // normal (0.6, 0.8) in deck axes becomes ship +y, so a pure roll heel acts square to it.
  const auto p = tricycle();
  QuasiStaticOperation op;
  op.placement.yaw_rad = std::atan2(0.6, 0.8);
  const double tor = footprint_geometry(p).tor_rad;
  EXPECT_NEAR(at(p, heel(tor), op).turnover_right_margin_rad, 0.0, 1e-12);
  EXPECT_LT(at(p, heel(tor + 1e-3), op).turnover_margin_rad, 0.0);
  // Unyawed, the same heel acts on the line at an angle: less severe, margin still positive.
  EXPECT_GT(at(p, heel(tor)).turnover_margin_rad, 0.0);
}

TEST(QuasiStaticTurnover, LateralDeckAccelerationActsLikeHeel) {
  const auto p = rectangle();
  const double tor = footprint_geometry(p).tor_rad;
  MotionSample m;
  m.qdd[kSway] = -kGravity * std::tan(tor);  // inertial force m g tan(TOR) to starboard
  EXPECT_NEAR(at(p, m).turnover_right_margin_rad, 0.0, 1e-12);
  EXPECT_NEAR(at(p, m).slide_ratio, std::tan(tor), 1e-12);
}

TEST(QuasiStaticTurnover, LiftOffIsNegativeMargin) {
  MotionSample m;
  m.qdd[kHeave] = 1.2 * kGravity;  // deck dropping faster than gravity
  const auto s = at(tricycle(), m);
  EXPECT_LT(s.turnover_margin_rad, 0.0);
  EXPECT_LT(s.slide_margin, 0.0);
  EXPECT_NEAR(s.slide_ratio, kMaxSlideRatio, 0.0);
  EXPECT_NEAR(s.normal_load_factor, -0.2, 1e-12);
  // Leaning aft while lifting off: the side lines lean inwards, still every margin is negative.
  m.qdd[kSurge] = 0.5 * kGravity;
  const auto a = at(tricycle(), m);
  EXPECT_LT(a.turnover_right_margin_rad, 0.0);
  EXPECT_LT(a.turnover_left_margin_rad, 0.0);
  EXPECT_LT(a.pitchback_margin_rad, 0.0);
}

TEST(QuasiStaticPitchback, MarginCrossesZeroAtTrimEqualToPitchbackAngle) {
  const auto p = tricycle();
  const double pba = footprint_geometry(p).pitchback_angle_rad;
  EXPECT_NEAR(at(p, heel(0.0)).pitchback_margin_rad, pba, 1e-14);
  EXPECT_NEAR(at(p, heel(0.0, pba)).pitchback_margin_rad, 0.0, 1e-12);  // bow up: load goes aft
  EXPECT_LT(at(p, heel(0.0, pba + 1e-3)).pitchback_margin_rad, 0.0);
  EXPECT_GT(at(p, heel(0.0, -pba)).pitchback_margin_rad, 2 * pba - 1e-12);
}

TEST(QuasiStaticSlide, MarginZeroWhenTanHeelEqualsMu) {
  const auto p = rectangle();
  EXPECT_NEAR(at(p, heel(std::atan(p.mu))).slide_margin, 0.0, 1e-12);
  EXPECT_GT(at(p, heel(std::atan(p.mu) - 1e-3)).slide_margin, 0.0);
  EXPECT_LT(at(p, heel(std::atan(p.mu) + 1e-3)).slide_margin, 0.0);
  EXPECT_NEAR(at(p, heel(0.3)).slide_ratio, std::tan(0.3), 1e-12);
}

TEST(QuasiStaticWind, Eq6AndTheSiForm) {
  auto p = tricycle();
  p.drag_coefficient = kEq6DragCoefficient;
  EXPECT_NEAR(at(p, heel(0.0), wind(30.0, 90.0)).wind_D.y(), -150.823, 150.823 * 2e-6);
  p.drag_coefficient = 1.0;
  const auto s = at(p, heel(0.0), wind(30.0, 90.0));
  EXPECT_NEAR(s.wind_D.y(), -1458.90, 0.01);
  EXPECT_NEAR(s.wind_D.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.fmg_right_wind_n, -810.500, 1e-3);                        // eq 7
  EXPECT_NEAR(s.roll_wind_rad, std::atan(-810.500 / (1e5 * 1.8)), 1e-8);  // eq 8
  // From the bow the lateral force vanishes; the frontal area (extension) pushes aft.
  p.frontal_area_m2 = 4.0;
  const auto b = at(p, heel(0.0), wind(30.0, 0.0));
  EXPECT_NEAR(b.wind_D.y(), 0.0, 1e-9);
  EXPECT_NEAR(b.wind_D.x(), -1458.90 * 0.4, 0.01);
  // Wind from starboard lowers the left (port) turnover margin, raises the right one.
  const auto calm = at(p, heel(0.0));
  EXPECT_LT(s.turnover_left_margin_rad, calm.turnover_left_margin_rad);
  EXPECT_GT(s.turnover_right_margin_rad, calm.turnover_right_margin_rad);
}

TEST(QuasiStaticWind, ConstantMatchesTheImperialFormula) {
  // 3.5 lbf/ft^2 at 100 kn over the SI dynamic pressure at 100 kn (header comment).
  const double lbf = 4.4482216152605, ft2 = 0.09290304;
  const double cd = 3.5 * lbf / ft2 / (0.5 * kAirDensity * std::pow(knots2ms(100.0), 2));
  EXPECT_NEAR(kEq6DragCoefficient, cd, 1e-8);
}

TEST(QuasiStaticRoll, HandComputedIncrementalRoll) {
  const auto s = at(tricycle(), heel(deg2rad(10.0)));
  EXPECT_NEAR(s.body_D.y(), 3405.81, 0.01);
  EXPECT_NEAR(s.fmg_right_inertia_n, 1513.695, 1e-3);        // eq 9
  EXPECT_NEAR(rad2deg(s.roll_inertia_rad), 0.481813, 1e-6);  // eq 11
  EXPECT_NEAR(s.roll_total_rad, s.roll_inertia_rad, 0.0);    // eq 12, no wind
  // Eq 5: in level axes a static heel leaves only the weight, vertical.
  EXPECT_NEAR(s.level.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.level.z(), 2000.0 * kGravity, 1e-9);
}

TEST(QuasiStaticSymmetry, PortAndStarboardMirror) {
  const auto p = tricycle();
  for (double phi : {0.05, 0.2, 0.5}) {
    const auto sp = at(p, heel(phi), wind(25.0, 60.0));
    const auto sm = at(p, heel(-phi), wind(25.0, -60.0));
    EXPECT_NEAR(sp.turnover_margin_rad, sm.turnover_margin_rad, 1e-12);
    EXPECT_NEAR(sp.turnover_right_margin_rad, sm.turnover_left_margin_rad, 1e-12);
    EXPECT_NEAR(sp.turnover_left_margin_rad, sm.turnover_right_margin_rad, 1e-12);
    EXPECT_NEAR(sp.pitchback_margin_rad, sm.pitchback_margin_rad, 1e-12);
    EXPECT_NEAR(sp.slide_margin, sm.slide_margin, 1e-12);
    EXPECT_NEAR(sp.roll_total_rad, -sm.roll_total_rad, 1e-12);
    EXPECT_NEAR(sp.fmg_right_inertia_n, -sm.fmg_right_inertia_n, 1e-9);
  }
}

TEST(QuasiStaticSeriesTest, MinimaAndTheirTimes) {
  // Heel growing 1 deg per second from 0 to 50 deg: turnover at TOR = 38.66 deg (first sample
  // at or below zero: t = 39), slide at atan(0.6) = 30.96 deg (t = 31), minima at t = 50.
  const auto p = rectangle();
  std::vector<double> t;
  std::vector<MotionSample> m;
  for (int i = 0; i <= 50; ++i) {
    t.push_back(i);
    m.push_back(heel(deg2rad(i)));
  }
  const auto r = quasistatic_series(p, {}, t, m);
  ASSERT_EQ(r.turnover_margin_rad.size(), 51u);
  EXPECT_NEAR(r.summary.turnover.value, footprint_geometry(p).tor_rad - deg2rad(50.0), 1e-12);
  EXPECT_EQ(r.summary.turnover.t, 50.0);
  EXPECT_EQ(r.summary.turnover.first_t_at_or_below_zero, 39.0);
  EXPECT_EQ(r.summary.turnover.samples_at_or_below_zero, 12u);
  EXPECT_EQ(r.summary.slide.first_t_at_or_below_zero, 31.0);
  EXPECT_EQ(r.summary.pitchback.samples_at_or_below_zero, 0u);
  EXPECT_EQ(r.summary.turnover_left.t, 0.0);  // the port margin only grows
  EXPECT_THROW(quasistatic_series(p, {}, t, std::span(m).first(3)), std::invalid_argument);
  auto bad = p;
  bad.mu = -1.0;
  EXPECT_THROW(quasistatic_series(bad, {}, t, m), dicamp::InputError);
}

TEST(QuasiStaticValidation, ErrorsNameTheField) {
  auto msg = [](QuasiStaticParams p) { return validate(p).value_or("valid"); };
  auto p = tricycle();
  p.cg_height_m = -1.0;
  EXPECT_EQ(msg(p), "cg_height_m = -1: must be > 0");
  p = tricycle();
  p.mu = 0.0;
  EXPECT_EQ(msg(p), "mu = 0: must be > 0");
  p = tricycle();
  p.gear_stiffness_n_m = NAN;
  EXPECT_EQ(msg(p), "gear_stiffness_n_m = nan: must be finite");
  p = tricycle();
  p.contacts.pop_back();
  EXPECT_EQ(msg(p), "contacts: at least 3 contact points are required (got 2)");
  p = tricycle();
  p.contacts[0].r_D = {-1.0, 0.0};  // nose moved behind the CG
  EXPECT_NE(msg(p).find("contacts: the CG's foot point is not inside the footprint"),
            std::string::npos)
      << msg(p);
  p = tricycle();
  std::swap(p.main_left_D, p.main_right_D);
  EXPECT_NE(msg(p).find("main_right_D.y = -1.8: must be > main_left_D.y"), std::string::npos)
      << msg(p);
  p = tricycle();
  p.lateral_area_m2 = -2.0;
  EXPECT_EQ(msg(p), "lateral_area_m2 = -2: must be >= 0");
  QuasiStaticOperation op;
  op.wind_speed_m_s = -3.0;
  EXPECT_EQ(validate(op).value_or("valid"), "wind_speed_m_s = -3: must be >= 0");
}

TEST(QuasiStaticParamsFromModel, ReferenceHelicopter) {
  const auto model = dicamp::campaign::load_aircraft_config(std::string(DICAMP_SOURCE_DIR) +
                                                            "/configs/aircraft/helo_10t.toml");
  QuasiStaticAero aero;
  aero.lateral_area_m2 = 30.0;
  const QuasiStaticParams p = quasistatic_params(*model, aero, 0.8);
  ASSERT_FALSE(validate(p)) << *validate(p);
  EXPECT_EQ(p.contacts.size(), 4u);  // twin nose wheels + two mains
  EXPECT_EQ(p.mass_kg, 10000.0);
  // attach 0.80 + extended 0.85 - static stroke (~0.22) + loaded radius (~0.33): ~1.75 m.
  EXPECT_GT(p.cg_height_m, 1.6);
  EXPECT_LT(p.cg_height_m, 1.9);
  EXPECT_EQ(p.cp_height_m, p.cg_height_m);
  const FootprintGeometry g = footprint_geometry(p);
  EXPECT_NEAR(g.track_m, 3.1, 0.02);  // mains at y = +-1.55 (small static attitude)
  EXPECT_NEAR(g.pbd_m, 1.1, 0.05);    // mains 1.1 m behind the CG
  EXPECT_NEAR(g.tor_rad, g.tol_rad, 1e-6);
  // Oleo in series with the tire, whose stiffness at ~35 mm is 9e5 + 3 * 1.5e8 * 0.035^2
  // = 1.45e6 N/m: the series value lies below that.
  EXPECT_GT(p.gear_stiffness_n_m, 5e4);
  EXPECT_LT(p.gear_stiffness_n_m, 1.45e6);

  auto renamed = *model;
  renamed.stations[1].name = "left_gear";
  EXPECT_THROW(quasistatic_params(renamed, aero, 0.8), dicamp::InputError);
}
