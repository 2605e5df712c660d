// Relative wind over the deck (postproc/wind_over_deck.hpp) against hand values of the wind
// triangle ([BOWDITCH]): head wind, crosswind and tail wind of 0, 15 and 30 kn on a ship
// making 15 kn.
//   head wind V from 0 deg: V + 15 kn from 0 deg (15, 30, 45 kn);
//   crosswind V from 90 deg (starboard): sqrt(V^2 + 15^2) from atan(V / 15) (15 kn from 0,
//     21.2132 kn from 45 deg, 33.5410 kn from 63.4349 deg); from 270 deg the mirror (360 - a);
//   tail wind V from 180 deg: |15 - V| from 0 deg while the ship outruns it (15 kn from 0, calm,
//     15 kn from 180 deg at V = 30).
// Tolerance 1e-12 (relative, kn and deg): closed forms, rounding only.
#include <gtest/gtest.h>

#include <cmath>

#include "postproc/envelope.hpp"
#include "postproc/wind_over_deck.hpp"

namespace pp = dicamp::postproc;

namespace {

void expect_wind(double vt, double from, double ship, double speed, double dir) {
  const pp::RelativeWind r = pp::relative_wind(vt, from, ship);
  EXPECT_NEAR(r.speed, speed, 1e-12 * (1 + speed)) << vt << " kn from " << from;
  EXPECT_NEAR(r.from_deg, dir, 1e-10) << vt << " kn from " << from;
}

}  // namespace

TEST(RelativeWind, HeadCrossAndTailWindAgainstHandValues) {
  const double u = 15.0;
  for (double v : {0.0, 15.0, 30.0}) expect_wind(v, 0.0, u, v + u, 0.0);
  expect_wind(0.0, 90.0, u, 15.0, 0.0);
  expect_wind(15.0, 90.0, u, 21.213203435596427, 45.0);
  expect_wind(30.0, 90.0, u, 33.54101966249685, 63.43494882292201);
  expect_wind(30.0, 270.0, u, 33.54101966249685, 360.0 - 63.43494882292201);
  expect_wind(0.0, 180.0, u, 15.0, 0.0);
  expect_wind(15.0, 180.0, u, 0.0, 0.0);  // calm over the deck: no direction, 0 by convention
  expect_wind(30.0, 180.0, u, 15.0, 180.0);
  // Stopped ship: the relative wind is the true wind, any direction wrapped into [0, 360).
  expect_wind(20.0, -30.0, 0.0, 20.0, 330.0);
  expect_wind(20.0, 390.0, 0.0, 20.0, 30.0);
}

TEST(RelativeWind, CompassDirectionsToBowRelative) {
  EXPECT_DOUBLE_EQ(pp::wind_from_bow_deg(270.0, 180.0), 90.0);  // westerly, ship heading south
  EXPECT_DOUBLE_EQ(pp::wind_from_bow_deg(10.0, 350.0), 20.0);
  EXPECT_DOUBLE_EQ(pp::wind_from_bow_deg(350.0, 10.0), 340.0);
}

TEST(MarginEnvelope, WorstMarginPerCellWithMirroringAndVerdicts) {
  const pp::HeadingGrid dirs{30.0, true};
  const pp::SpeedGrid speeds{0.0, 10.0, 3};
  const double nan = std::nan("");
  const std::vector<pp::MarginRecord> recs{
      {30.0, 10.0, 2.0}, {31.0, 12.0, -1.0},  // cell (30, 10) and its mirror (330, 10): -1
      {0.0, 0.0, 5.0},   {180.0, 20.0, 0.0},  // 0 is within the limit
      {90.0, 20.0, nan},                      // no result: never allowed
      {90.0, 40.0, 1.0},                      // off the speed grid
  };
  const pp::MarginEnvelope m = pp::margin_envelope(recs, dirs, speeds);
  EXPECT_EQ(m.ignored, 1u);
  EXPECT_EQ(m.at(1, 1), -1.0);
  EXPECT_EQ(m.at(11, 1), -1.0);
  EXPECT_EQ(m.at(0, 0), 5.0);
  EXPECT_EQ(m.at(6, 2), 0.0);
  EXPECT_TRUE(std::isinf(m.at(3, 2)) && m.at(3, 2) < 0);
  EXPECT_TRUE(std::isinf(m.at(9, 2)));
  EXPECT_TRUE(std::isnan(m.at(2, 0)));
  const pp::OperatingEnvelope v = pp::verdicts_of(m);
  EXPECT_EQ(v.at(1, 1), pp::Verdict::forbidden);
  EXPECT_EQ(v.at(0, 0), pp::Verdict::allowed);
  EXPECT_EQ(v.at(6, 2), pp::Verdict::allowed);
  EXPECT_EQ(v.at(3, 2), pp::Verdict::forbidden);
  EXPECT_EQ(v.at(2, 0), pp::Verdict::unknown);
}
