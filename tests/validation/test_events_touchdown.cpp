// Events (issue 11): a mains-first landing reports no "pitchback" at the first main-wheel contact
// (the nose gear is still in the air because it has not landed yet, not because it lifted off),
// while a real pitchback, the nose lifting off a deck that trims bow-up past the pitchback angle
// (atan(PBD / h) = atan(1.1 / 1.75) = 32 deg for the reference helicopter), is still reported.
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/config/aircraft_config.hpp"
#include "core/simulation.hpp"
#include "tests/support/reference_aircraft.hpp"
#include "tests/support/sample_rows.hpp"

using namespace dicamp::core;

namespace {

std::shared_ptr<AircraftModel> reference() { return dicamp::test::reference_helicopter(); }

int count(const SimulationSummary& s, const std::string& name) {
  int n = 0;
  for (const auto& e : s.events) n += e.name == name;
  return n;
}

}  // namespace

TEST(EventsTouchdown, MainsFirstLandingIsNoPitchback) {
  auto model = reference();
  SimulationOptions o;
  o.ramp_s = 0;
  o.duration_s = 3;
  o.output_rate_hz = 200;
  o.initial_height_m = 0.2;  // gear extended: the mains' larger static stroke touches them first
  o.sink_speed_m_s = 1.0;
  Simulation sim(model, o, nullptr);
  dicamp::test::SampleRows rows;
  const auto s = sim.run(&rows);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  // The premise: a sample with a main wheel on the deck and the nose still in the air.
  const int nose = sim.channels().find("tire.nose_port.fz");
  const int main = sim.channels().find("tire.main_left.fz");
  ASSERT_GE(nose, 0);
  bool mains_first = false, nose_landed = false;
  for (const auto& r : rows.rows) {
    mains_first = mains_first ||
                  (r[static_cast<std::size_t>(main)] > 0 && r[static_cast<std::size_t>(nose)] == 0);
    nose_landed = nose_landed || r[static_cast<std::size_t>(nose)] > 0;
  }
  ASSERT_TRUE(mains_first) << "the case must touch down on its mains first";
  ASSERT_TRUE(nose_landed) << "and then land its nose";
  EXPECT_EQ(count(s, "pitchback"), 0);
}

TEST(EventsTouchdown, NoseLiftingOffABowUpDeckIsAPitchback) {
  auto model = reference();
  // The ship trims slowly bow-up to 36 deg over 60 s (quasi-static: the C2 smoothstep's largest
  // pitch acceleration is 0.6 deg/s^2), past the 32 deg pitchback angle. Dry deck (mu 0.8 >
  // tan 36 deg = 0.73), brakes on: it tips back before it can slide.
  std::vector<double> t;
  std::array<std::vector<double>, 6> dofs;
  for (int k = 0; k <= 700; ++k) {
    const double tk = 0.1 * k, u = std::min(tk / 60.0, 1.0);
    t.push_back(tk);
    for (int d = 0; d < 6; ++d) dofs[static_cast<std::size_t>(d)].push_back(0.0);
    dofs[4].back() = deg2rad(36.0) * u * u * u * (10 - 15 * u + 6 * u * u);
  }
  auto motion = std::make_shared<SampledSource>(t, dofs);
  SimulationOptions o;
  o.ramp_s = 0;
  o.duration_s = 65;
  o.output_rate_hz = 20;
  o.deck.friction = deck_friction(DeckSurface::dry);
  o.stop_on_limit = false;
  Simulation sim(model, o, motion);
  const auto s = sim.run();
  ASSERT_EQ(count(s, "pitchback"), 1);
  double t_pb = 0.0;
  for (const auto& e : s.events)
    if (e.name == "pitchback") t_pb = e.t;
  // Deck pitch at the event: between the static pitchback angle and the 36 deg reached.
  const double u = std::min(t_pb / 60.0, 1.0);
  const double pitch = 36.0 * u * u * u * (10 - 15 * u + 6 * u * u);
  EXPECT_GT(pitch, 29.0) << "t = " << t_pb;
}
