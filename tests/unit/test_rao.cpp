// RAOs: encounter frequency, regular-wave response, table interpolation and symmetry, and the
// long-wave limits of the parametric (Jensen, Mansour & Olsen 2004) model.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

TEST(Encounter, HandValuesHeadBeamFollowing) {
  // omega = 0.6 rad/s; we = w + w^2 U cos(h)/g with g = 9.80665, U in m/s (15 kn = 7.7167 m/s).
  const double w = 0.6;
  struct Row {
    double kn, head, beam, follow;
  };
  const Row rows[] = {{0, 0.6, 0.6, 0.6},
                      {15, 0.8832771639652685, 0.6, 0.3167228360347315},
                      {30, 1.166554327930537, 0.6, 0.03344567206946303}};
  for (const auto& r : rows) {
    const double u = knots2ms(r.kn);
    EXPECT_NEAR(encounter_frequency(w, u, 0.0), r.head, 1e-12);
    EXPECT_NEAR(encounter_frequency(w, u, deg2rad(90)), r.beam, 1e-12);
    EXPECT_NEAR(encounter_frequency(w, u, kPi), r.follow, 1e-12);
  }
  // Following seas overtaken by the ship: negative encounter frequency.
  EXPECT_LT(encounter_frequency(1.2, knots2ms(30), kPi), 0.0);
}

namespace {

RaoTable small_table() {
  RaoTable t;
  t.omega = {0.3, 0.6, 0.9};
  t.heading = {0.0, deg2rad(90), kPi};
  t.speed = {0.0};
  t.values.resize(3 * 3 * 6);
  for (std::size_t ih = 0; ih < 3; ++ih)
    for (std::size_t iw = 0; iw < 3; ++iw)
      for (int d = 0; d < 6; ++d)
        t.at(0, ih, iw, d) =
            std::polar(0.1 + 0.05 * d + 0.2 * iw + 0.1 * ih, 0.3 * d - 0.7 * iw + ih);
  return t;
}

}  // namespace

TEST(Rao, RegularWaveGivesRaoTimesAmplitudeAndTablePhase) {
  const RaoTable tab = small_table();
  ASSERT_FALSE(validate(tab).has_value());
  const double a = 1.7, eps = 0.4, u = knots2ms(15);
  const double heading = deg2rad(90);
  const WaveComponent wave{0.6, encounter_frequency(0.6, u, heading), a, eps, heading};
  const auto h = ship_response(
      {wave}, [&](double w, double hd, double s) { return interpolate(tab, w, hd, s); }, u);
  const HarmonicSource src(h, 0.005);
  MotionEvaluator table_eval(std::make_shared<HarmonicSource>(h, 0.005));
  for (double t : {0.0, 1.3, 17.25, 503.9}) {
    const MotionSample direct = src.evaluate_exact(t);
    const MotionSample tabled = table_eval(t);
    for (int d = 0; d < 6; ++d) {
      const Complex r = tab.at(0, 1, 1, d);
      const double expect = std::abs(r) * a * std::cos(wave.omega_e * t + eps + std::arg(r));
      EXPECT_NEAR(direct.q[d], expect, 1e-9) << d;  // issue tolerance 1e-9
      // Quintic Hermite with we*h = 0.003: interpolation error ~ (we h)^6/46080 << 1e-9.
      EXPECT_NEAR(tabled.q[d], expect, 1e-9) << d;
    }
  }
}

TEST(Rao, InterpolationIsExactAtNodesAndBlendsAmplitudeBetween) {
  const RaoTable tab = small_table();
  const Rao6 at_node = interpolate(tab, 0.9, kPi, 0.0);
  for (int d = 0; d < 6; ++d) EXPECT_NEAR(std::abs(at_node[d] - tab.at(0, 2, 2, d)), 0.0, 1e-14);
  const Rao6 mid = interpolate(tab, 0.45, 0.0, 0.0);
  for (int d = 0; d < 6; ++d)
    EXPECT_NEAR(std::abs(mid[d]),
                0.5 * (std::abs(tab.at(0, 0, 0, d)) + std::abs(tab.at(0, 0, 1, d))), 1e-14);
}

TEST(Rao, PortStarboardSymmetry60vs300) {
  const RaoTable tab = small_table();
  HullParams hull;
  for (double w : {0.4, 0.62, 0.8, 1.1}) {
    for (int which = 0; which < 2; ++which) {
      const Rao6 a = which ? parametric_rao(hull, w, deg2rad(60), knots2ms(15))
                           : interpolate(tab, w, deg2rad(60), knots2ms(15));
      const Rao6 b = which ? parametric_rao(hull, w, deg2rad(300), knots2ms(15))
                           : interpolate(tab, w, deg2rad(300), knots2ms(15));
      for (int d : {kSurge, kHeave, kPitch}) EXPECT_NEAR(std::abs(a[d] - b[d]), 0.0, 1e-12) << d;
      for (int d : {kSway, kRoll, kYaw}) EXPECT_NEAR(std::abs(a[d] + b[d]), 0.0, 1e-12) << d;
    }
  }
}

TEST(Rao, ValidateRejectsNonIncreasingFrequencies) {
  RaoTable tab = small_table();
  tab.omega = {0.3, 0.3, 0.9};
  ASSERT_TRUE(validate(tab).has_value());
  EXPECT_NE(validate(tab)->find("omega_rad_s[1]"), std::string::npos);
}

TEST(ParametricRao, LongWaveLimits) {
  const HullParams hull;
  ASSERT_FALSE(validate(hull).has_value()) << *validate(hull);
  // Very long waves: the ship contours the surface. Heave (z down) -> -zeta, pitch -> wave slope
  // i k cos(h), surge/sway -> water-particle displacement. 1% tolerance: at w = 0.05 rad/s the
  // O(kT, kL) corrections are ~1e-3.
  const double w = 0.05, k = w * w / kGravity;
  for (double hdeg : {0.0, 45.0, 135.0, 180.0}) {
    const double h = deg2rad(hdeg);
    const Rao6 r = parametric_rao(hull, w, h, 0.0);
    EXPECT_NEAR(std::abs(r[kHeave] + 1.0), 0.0, 0.01) << hdeg;
    EXPECT_NEAR(std::abs(r[kPitch] - Complex(0, k * std::cos(h))), 0.0, 0.01 * k) << hdeg;
    EXPECT_NEAR(std::abs(r[kSurge] - Complex(0, std::cos(h))), 0.0, 0.01) << hdeg;
  }
}

TEST(ParametricRao, FrigateResponsesArePlausible) {
  const HullParams hull;  // defaults = the 3,200 t frigate of configs/ships/frigate_3200t.toml
  const double tn = roll_natural_period(hull);
  EXPECT_GT(tn, 8.0);
  EXPECT_LT(tn, 14.0);
  // Beam seas at roll resonance: roll RAO well above the wave slope k (dynamic amplification),
  // but bounded by damping (a frigate rolls < ~1.5 deg per cm of... i.e. < 30 deg/m here).
  const double w4 = kTwoPi / tn;
  const Rao6 r = parametric_rao(hull, w4, deg2rad(90), 0.0);
  const double k = w4 * w4 / kGravity;
  EXPECT_GT(std::abs(r[kRoll]), 2.0 * k);
  EXPECT_LT(rad2deg(std::abs(r[kRoll])), 30.0);
  // Short head waves: heave and pitch die out.
  const Rao6 s = parametric_rao(hull, 2.5, 0.0, knots2ms(15));
  EXPECT_LT(std::abs(s[kHeave]), 0.05);
}
