// Static heel and trim (issue 11, "Static heel"): a case on a fixed ship at a constant heel of
// 6 deg and trim of 3 deg starts at rest on the heeled deck and stays there.
// - Probe engaged: the run completes, the probe carries the deck-plane weight component (statics
//   of a rigid body on an inclined plane, derived by hand below) and the total reaction of the
//   ship on the aircraft (tires + probe) equals -m g in ship axes.
// - Unsecured on a dry deck (mu 0.8, far above tan 6.7 deg): the tire loads stay at their settled
//   values (peak within 5%).
// Before the fix the start was the LEVEL static pose placed in earth axes, 2.2 m off a deck
// pitched 3 deg at x = -42 m: the probe case blew up, the unsecured one dropped onto the deck
// (~7x the settled tire load).
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/config/aircraft_config.hpp"
#include "core/simulation.hpp"
#include "tests/support/reference_aircraft.hpp"
#include "tests/support/sample_rows.hpp"

using namespace dicamp::core;

namespace {

constexpr double kHeelDeg = 6.0, kTrimDeg = 3.0;  // deg: heel (starboard down), trim (bow up)

std::shared_ptr<AircraftModel> reference() { return dicamp::test::reference_helicopter(); }

SimulationOptions on_flight_deck() {
  SimulationOptions o;
  o.ramp_s = 0;
  o.duration_s = 10;
  o.output_rate_hz = 20;
  o.deck.z_S = -5.5;        // the frigate's flight deck, 42 m aft of the reference point: a 3 deg
  o.placement.x_S = -42.0;  // trim puts it 2.2 m above its level height
  o.deck.friction = deck_friction(DeckSurface::dry);
  return o;
}

MotionSample heel() {
  MotionSample m;
  m.q[dicamp::core::kRoll] = deg2rad(kHeelDeg);
  m.q[dicamp::core::kPitch] = deg2rad(kTrimDeg);
  return m;
}

// Gravity in ship axes by hand: R_ES = Rz(yaw) Ry(pitch) Rx(roll), so g_S = R_ES^T (0, 0, g) =
// g (-sin(pitch), sin(roll) cos(pitch), cos(roll) cos(pitch)).
Vec3 gravity_by_hand() {
  const double r = deg2rad(kHeelDeg), p = deg2rad(kTrimDeg);
  return kGravity * Vec3(-std::sin(p), std::sin(r) * std::cos(p), std::cos(r) * std::cos(p));
}

}  // namespace

TEST(StaticHeel, ProbeCarriesTheDeckPlaneWeightAndTheReactionIsMinusMg) {
  auto model = reference();
  SimulationOptions o = on_flight_deck();
  o.probe.engaged = true;
  o.probe.preload_n = 5000;
  Simulation sim(model, o, nullptr, heel());
  dicamp::test::SampleRows rows;
  const auto s = sim.run(&rows);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  for (const auto& e : s.events)
    ADD_FAILURE() << "event " << e.name << " at " << e.t << ": " << e.detail;

  const double m = model->mass_kg;
  const Vec3 weight_S = m * gravity_by_hand();
  const int fx = sim.channels().find("probe.fx"), fy = sim.channels().find("probe.fy");
  const int rx = sim.channels().find("reaction.fx");
  ASSERT_GE(fx, 0);
  ASSERT_GE(rx, 0);
  // By hand: the probe holds the whole deck-plane weight share, -m g_S (x, y): 5,134 N forward
  // (the trim pulls the aircraft aft) and 10,240 N to port (the heel pulls it to starboard).
  // dicamp's choice (core/dynamics.hpp inplane_loads): an engaged probe takes the static
  // deck-plane load and the tires only the couple that balances its yaw moment. Issue tolerance
  // 1% of that load, at every output sample: the start is at rest, so nothing moves the load.
  const Vec2 expected = -weight_S.head<2>();
  for (std::size_t k = 0; k < rows.rows.size(); ++k) {
    const Vec2 probe(rows.rows[k][static_cast<std::size_t>(fx)],
                     rows.rows[k][static_cast<std::size_t>(fy)]);
    ASSERT_NEAR((probe - expected).norm(), 0.0, 0.01 * expected.norm())
        << "t = " << rows.times[k] << ": probe " << probe.transpose() << ", by hand "
        << expected.transpose();
  }
  // Total reaction (tires + probe, ship axes) = -m g_S at rest. Tolerance 1e-4 m g (10 N): the
  // residual acceleration of the settled state is set by the integrator tolerance (rel 1e-6 on
  // states whose scale is ~1 m and ~1e3 N for the tire forces: ~1e-3 N per tire component, and
  // the oleo friction that holds tiny residual offsets of ~1 mm/s rate); 1e-4 m g is 100x the
  // measured residual and 100x below the 1% the probe check uses.
  const std::size_t last = rows.rows.size() - 1;
  const Vec3 reaction(rows.rows[last][static_cast<std::size_t>(rx)],
                      rows.rows[last][static_cast<std::size_t>(rx + 1)],
                      rows.rows[last][static_cast<std::size_t>(rx + 2)]);
  EXPECT_NEAR((reaction + weight_S).norm(), 0.0, 1e-4 * m * kGravity)
      << "reaction " << reaction.transpose() << ", -m g_S " << (-weight_S).transpose();
  // And it stays where it was put: no slide, no rocking.
  EXPECT_LT(s.stats[static_cast<std::size_t>(sim.channels().find("aircraft.slide_distance"))].max,
            1e-3);
}

TEST(StaticHeel, UnsecuredOnADryDeckStaysAtItsSettledTireLoads) {
  auto model = reference();
  SimulationOptions o = on_flight_deck();
  Simulation sim(model, o, nullptr, heel());
  dicamp::test::SampleRows rows;
  const auto s = sim.run(&rows);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  const auto fz = sim.channels().select("tire.*.fz");
  ASSERT_EQ(fz.size(), 4u);
  double total0 = 0.0;
  for (int c : fz) {
    // Settled value: the first sample (the start is the settled state). Issue tolerance 5%.
    const double settled = rows.rows.front()[static_cast<std::size_t>(c)];
    const double peak = s.stats[static_cast<std::size_t>(c)].max;
    total0 += settled;
    EXPECT_GT(settled, 1000.0) << sim.channels()[c].name;
    EXPECT_LT(peak, 1.05 * settled)
        << sim.channels()[c].name << ": settled " << settled << ", peak " << peak;
  }
  // The normal share of the weight (by hand: m g cos(roll) cos(pitch)) is on the tires (0.1%:
  // the deck-plane friction forces act at the contact points, so the normal loads sum exactly).
  EXPECT_NEAR(total0, model->mass_kg * gravity_by_hand().z(), 1e-3 * model->mass_kg * kGravity);
  EXPECT_LT(s.stats[static_cast<std::size_t>(sim.channels().find("aircraft.slide_distance"))].max,
            1e-3);
  for (const auto& e : s.events)
    ADD_FAILURE() << "event " << e.name << " at " << e.t << ": " << e.detail;
}
