// Deck-motion limits from the quasi-static DI check (core/deck_limits.hpp; [FERRIER12] eqs 4-15).
//
// Geometry R of tests/unit/test_quasistatic.cpp, symmetric: contacts (+-1.5, +-1.0) m from the
// CG's foot point, the mains the rear pair, CG height h = 1.25 m, m = 2000 kg, mu = 0.6, side
// area 10 m^2 with Cd = 1, centre of pressure h_cp = 2.0 m above the deck.
// Hand values without wind:
//   roll (turnover over the side edge y = +-1.0, half track b = 1.0): atan(b / h) = atan(0.8)
//     = 38.6598 deg both ways;
//   slide: the load leans by the deck angle, so |F_xy| / F_z = tan(phi) = mu: atan(0.6)
//     = 30.9638 deg, for roll and pitch alike;
//   pitchback (bow up, over the mains' hinge, PBD = 1.5 m): atan(1.5 / 1.25) = 50.1944 deg.
// With 30 kn of wind from starboard: F_w = 0.5 * 1.225 * 1 * 10 * (30 * 1852 / 3600)^2
//   = 1458.90 N towards port, W = 2000 * 9.80665 = 19613.3 N. Moment balance about the
//   starboard edge: W (h sin phi - b cos phi) = F_w h_cp, i.e.
//   phi = atan(b / h) + asin(F_w h_cp / (W sqrt(h^2 + b^2))) = 38.6598 + 5.3320 deg starboard
//   down, and 38.6598 - 5.3320 deg port down (the wind helps it over). Slide, starboard down:
//   W sin phi - F_w = mu W cos phi, phi = atan(mu) + asin((F_w / W) / sqrt(1 + mu^2)).
// Tolerance 1e-7 rad: the bisection stops within 1e-9 rad of the crossing; the margins are
// closed-form, so nothing else separates the two sides but rounding.
#include <gtest/gtest.h>

#include <cmath>

#include "core/deck_limits.hpp"

using namespace dicamp::core;

namespace {

constexpr double kTol = 1e-7;

QuasiStaticParams rectangle() {
  QuasiStaticParams p;
  p.mass_kg = 2000.0;
  p.cg_height_m = 1.25;
  p.contacts = {{"fl", {1.5, -1.0}}, {"fr", {1.5, 1.0}}, {"rl", {-1.5, -1.0}}, {"rr", {-1.5, 1.0}}};
  p.main_left_D = {-1.5, -1.0};
  p.main_right_D = {-1.5, 1.0};
  p.cp_height_m = 2.0;
  p.lateral_area_m2 = 10.0;
  p.drag_coefficient = 1.0;
  p.gear_stiffness_n_m = 1e5;
  p.mu = 0.6;
  return p;
}

QuasiStaticOperation wind(double kn, double from_deg) {
  QuasiStaticOperation op;
  op.wind_speed_m_s = kn * 1852.0 / 3600.0;
  op.wind_from_rad = from_deg * kPi / 180.0;
  return op;
}

double limit(const QuasiStaticParams& p, const QuasiStaticOperation& op, int ray,
             DeckLimitMode mode) {
  const DeckLimit l = mode_limit(p, footprint_geometry(p), op, kDeckLimitRays[ray], mode);
  EXPECT_TRUE(l.found);
  return l.angle_rad;
}

}  // namespace

TEST(DeckLimits, CalmRollLimitIsTheTipOverAngleAndSlideIsAtanMu) {
  const QuasiStaticParams p = rectangle();
  const QuasiStaticOperation calm;
  for (int ray : {0, 1}) {  // starboard down, port down
    EXPECT_NEAR(limit(p, calm, ray, DeckLimitMode::turnover), std::atan(1.0 / 1.25), kTol);
    EXPECT_NEAR(limit(p, calm, ray, DeckLimitMode::slide), std::atan(0.6), kTol);
  }
  const DeckLimitSet s = deck_limit_set(p, calm);
  // Slide comes first (30.96 < 38.66 deg): the governing roll limit.
  EXPECT_EQ(s.governing[0].mode, DeckLimitMode::slide);
  EXPECT_NEAR(s.governing[0].angle_rad, std::atan(0.6), kTol);
  // With a grippy deck the tip-over angle governs.
  QuasiStaticParams grip = p;
  grip.mu = 2.0;
  const DeckLimitSet g = deck_limit_set(grip, calm);
  EXPECT_EQ(g.governing[0].mode, DeckLimitMode::turnover);
  EXPECT_NEAR(g.governing[0].angle_rad, std::atan(0.8), kTol);
  EXPECT_NEAR(g.governing[1].angle_rad, std::atan(0.8), kTol);
}

TEST(DeckLimits, PitchLimitFromThePitchbackDistance) {
  const QuasiStaticParams p = rectangle();
  const QuasiStaticOperation calm;
  EXPECT_NEAR(limit(p, calm, 2, DeckLimitMode::pitchback), std::atan(1.5 / 1.25), kTol);
  EXPECT_NEAR(limit(p, calm, 2, DeckLimitMode::slide), std::atan(0.6), kTol);
  // Bow down: over the front pair, also 1.5 m ahead of the CG.
  EXPECT_NEAR(limit(p, calm, 3, DeckLimitMode::turnover), std::atan(1.5 / 1.25), kTol);
  // A tricycle's mains 0.4 m behind the CG at h = 1.6 m: atan(0.25) = 14.0362 deg.
  QuasiStaticParams t = p;
  t.cg_height_m = 1.6;
  t.contacts = {{"nose", {2.0, 0.0}}, {"main_left", {-0.4, -1.8}}, {"main_right", {-0.4, 1.8}}};
  t.main_left_D = {-0.4, -1.8};
  t.main_right_D = {-0.4, 1.8};
  EXPECT_NEAR(limit(t, calm, 2, DeckLimitMode::pitchback), std::atan(0.4 / 1.6), kTol);
}

TEST(DeckLimits, BeamWindShiftsTheRollLimitsByTheMoment) {
  const QuasiStaticParams p = rectangle();
  const QuasiStaticOperation op = wind(30.0, 90.0);  // from starboard, pushes to port
  const double v = 30.0 * 1852.0 / 3600.0;
  const double fw = 0.5 * 1.225 * 1.0 * 10.0 * v * v, w = 2000.0 * 9.80665;
  const double h = 1.25, b = 1.0, hcp = 2.0, mu = 0.6;
  const double shift = std::asin(fw * hcp / (w * std::hypot(h, b)));
  EXPECT_NEAR(shift * 180.0 / kPi, 5.3320, 5e-4);  // the header's hand value
  EXPECT_NEAR(limit(p, op, 0, DeckLimitMode::turnover), std::atan(b / h) + shift, kTol);
  EXPECT_NEAR(limit(p, op, 1, DeckLimitMode::turnover), std::atan(b / h) - shift, kTol);
  const double slide_shift = std::asin(fw / w / std::sqrt(1.0 + mu * mu));
  EXPECT_NEAR(limit(p, op, 0, DeckLimitMode::slide), std::atan(mu) + slide_shift, kTol);
  EXPECT_NEAR(limit(p, op, 1, DeckLimitMode::slide), std::atan(mu) - slide_shift, kTol);
  // Mirrored wind, mirrored limits.
  const QuasiStaticOperation port = wind(30.0, 270.0);
  EXPECT_NEAR(limit(p, port, 1, DeckLimitMode::turnover), std::atan(b / h) + shift, kTol);
}

TEST(DeckLimits, WindThatAloneOverturnsGivesZeroAndBoundaryIsClosed) {
  QuasiStaticParams p = rectangle();
  p.lateral_area_m2 = 400.0;  // 58 kN at 30 kn: more than mu W = 11.8 kN on a level deck
  const DeckLimit l = mode_limit(p, footprint_geometry(p), wind(30.0, 90.0), kDeckLimitRays[0],
                                 DeckLimitMode::slide);
  EXPECT_TRUE(l.found);
  EXPECT_EQ(l.angle_rad, 0.0);
  // Calm boundary of the symmetric aircraft: atan(mu) on every ray (slide governs everywhere,
  // the tip angles being larger), so the boundary is a circle of that radius.
  const auto boundary = deck_limit_boundary(rectangle(), QuasiStaticOperation{}, 36);
  ASSERT_EQ(boundary.size(), 36u);
  for (const DeckLimit& d : boundary) {
    EXPECT_TRUE(d.found);
    EXPECT_EQ(d.mode, DeckLimitMode::slide);
    // On a ray (phi, theta) = t (cos a, sin a) the deck's tilt is acos(cos phi cos theta) and
    // slide starts at tilt = atan(mu): close to, not exactly, t for oblique rays (at 45 deg,
    // cos^2(t / sqrt 2) = cos(30.96 deg) gives t = 31.27 deg, 0.31 deg above); 0.5 deg bounds it.
    EXPECT_NEAR(d.angle_rad, std::atan(0.6), 0.5 * kPi / 180.0);
  }
}
