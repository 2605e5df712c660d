// The ship model in core (core/ship_model.hpp): its RAO lookup and the motion built from a spec,
// without any file.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/ship_model.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

namespace {

RaoTable one_level_table() {
  RaoTable t;
  t.omega = {0.3, 0.6, 0.9};
  t.heading = {0.0, deg2rad(90), kPi};
  t.speed = {0.0};
  t.values.resize(3 * 3 * 6);
  for (std::size_t ih = 0; ih < 3; ++ih)
    for (std::size_t iw = 0; iw < 3; ++iw)
      for (int d = 0; d < 6; ++d)
        t.at(0, ih, iw, d) = std::polar(0.1 + 0.05 * d + 0.2 * iw + 0.1 * ih, 0.3 * d - iw);
  return t;
}

MotionSpec beam_sea() {
  MotionSpec spec;
  spec.seaway.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
  spec.seaway.heading_rad = deg2rad(90);
  spec.seaway.speed_m_s = knots2ms(10);
  spec.seaway.components = 40;
  return spec;
}

void expect_same(const Rao6& a, const Rao6& b) {
  for (int d = 0; d < 6; ++d) EXPECT_EQ(a[d], b[d]) << kDofNames[d];
}

}  // namespace

TEST(ShipModel, ParametricShipLooksUpItsHull) {
  ShipModel ship;
  ship.hull.gm_m = 1.4;
  const RaoFunction rao = rao_function(ship);
  for (const double w : {0.3, 0.7, 1.2})
    for (const double h : {0.0, deg2rad(60), deg2rad(135)})
      expect_same(rao(w, h, 5.0), parametric_rao(ship.hull, w, h, 5.0));
}

TEST(ShipModel, TableShipLooksUpItsTable) {
  ShipModel ship;
  ship.rao = std::make_shared<RaoTable>(one_level_table());
  ASSERT_FALSE(validate(*ship.rao).has_value());
  const RaoFunction rao = rao_function(ship);
  for (const double w : {0.3, 0.45, 0.8})
    for (const double h : {0.0, deg2rad(50), deg2rad(200)})
      expect_same(rao(w, h, 0.0), interpolate(*ship.rao, w, h, 0.0));
}

TEST(ShipModel, SinusoidalMotionHasTheGivenAmplitudeAndPeriod) {
  MotionSpec spec;
  spec.kind = MotionKind::sinusoidal;
  spec.sinusoids[kRoll] = {deg2rad(4.0), 10.0, 0.3};
  const BuiltMotion m = build_ship_motion(spec, ShipModel{});
  ASSERT_EQ(m.harmonics.size(), 1u);
  EXPECT_DOUBLE_EQ(m.harmonics[0].omega_e, kTwoPi / 10.0);
  MotionEvaluator eval(m.source);
  double peak = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const MotionSample s = eval(0.01 * i);
    peak = std::max(peak, std::abs(s.q[kRoll]));
    EXPECT_EQ(s.q[kHeave], 0.0);
  }
  EXPECT_NEAR(peak, deg2rad(4.0), 1e-6);
}

TEST(ShipModel, SeawayLinearisesQuadraticRollDampingForItsSeaState) {
  ShipModel ship;
  ship.hull.roll_quadratic_damping = 2e8;
  const MotionSpec spec = beam_sea();
  const BuiltMotion m = build_ship_motion(spec, ship);
  const auto waves = discretize_seaway(spec.seaway);
  ShipModel linear = ship;
  linear.hull = linearise_roll_damping(ship.hull, waves, spec.seaway.speed_m_s);
  ASSERT_GT(linear.hull.roll_linearised_damping, 0.0);
  const auto expected = ship_response(waves, rao_function(linear), spec.seaway.speed_m_s);
  const auto undamped = ship_response(waves, rao_function(ship), spec.seaway.speed_m_s);
  ASSERT_EQ(m.harmonics.size(), expected.size());
  double roll = 0.0, undamped_roll = 0.0;  // the damping is felt: less roll than without it
  for (std::size_t i = 0; i < expected.size(); ++i) {
    roll += std::norm(m.harmonics[i].amp[1 + kRoll]);
    undamped_roll += std::norm(undamped[i].amp[1 + kRoll]);
  }
  EXPECT_LT(roll, 0.99 * undamped_roll);
  for (std::size_t i = 0; i < expected.size(); ++i)
    for (int c = 0; c < kMotionChannels; ++c)
      EXPECT_EQ(m.harmonics[i].amp[c], expected[i].amp[c]) << i << " " << c;
}

TEST(ShipModel, SeawayOutsideItsRulesIsAnInputError) {
  MotionSpec spec = beam_sea();
  spec.seaway.components = 0;
  EXPECT_THROW((void)build_ship_motion(spec, ShipModel{}), dicamp::InputError);
}

TEST(ShipModel, MeasuredRecordIsTheSourceAsGiven) {
  MotionSpec spec;
  spec.kind = MotionKind::measured;
  MeasuredMotion rec;
  for (int i = 0; i < 5; ++i) {
    rec.t.push_back(2.0 + 0.5 * i);
    for (int d = 0; d < 6; ++d) rec.dofs[d].push_back(d == kHeave ? 0.1 * i : 0.0);
  }
  const BuiltMotion m = build_ship_motion(spec, ShipModel{}, rec);
  EXPECT_TRUE(m.harmonics.empty());
  EXPECT_EQ(m.source->t_begin(), 2.0);
  EXPECT_EQ(m.source->t_end(), 4.0);
  MotionEvaluator eval(m.source);
  EXPECT_NEAR(eval(3.0).q[kHeave], 0.2, 1e-9);
}
