// Securing devices and rotor in the full model (issue "Solver core II"):
// - probe-secured helicopter on a statically heeled and trimmed deck: the probe's restraint
//   equals the weight's deck-plane component minus what the tires carry (statics);
// - pretensioned lashings hold their pretension at rest; a slack lashing carries nothing until
//   its slack is taken up;
// - after touchdown the tire loads follow (1 - thrust fraction) x weight as the thrust decays.
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/ship_config.hpp"
#include "core/simulation.hpp"
#include "tests/support/reference_aircraft.hpp"
#include "tests/support/sample_rows.hpp"

using namespace dicamp::core;

namespace {

std::shared_ptr<AircraftModel> reference() { return dicamp::test::reference_helicopter(); }

SimulationOptions still_deck() {
  SimulationOptions o;
  o.ramp_s = 0;
  o.duration_s = 10;
  o.output_rate_hz = 10;
  o.integrator.rel_tol = 1e-9;
  o.integrator.abs_tol = 1e-11;
  o.deck.z_S = -5.5;
  o.placement.x_S = -42.0;
  return o;
}

using Last = dicamp::test::SampleRows;

}  // namespace

TEST(Probe, RestraintOnHeeledTrimmedDeckMatchesStatics) {
  auto model = reference();
  SimulationOptions o = still_deck();
  o.probe.engaged = true;
  o.probe.preload_n = 5000;
  MotionSample heel;
  heel.q[kRoll] = deg2rad(6.0);
  heel.q[kPitch] = deg2rad(2.0);
  Simulation sim(model, o, nullptr, heel);
  const auto s = sim.run();
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  State dx;
  Evaluation ev;
  DynamicsWorkspace ws = sim.workspace();
  evaluate_dynamics(sim.context(), ws, 0.0, s.final_state, dx, &ev);
  // Deck-plane force balance at rest: probe + tires + weight = 0 (ship axes x, y).
  const Vec3 weight_S = ev.ship.R_ES.transpose() * Vec3(0, 0, model->mass_kg * kGravity);
  Vec3 tires_S = Vec3::Zero();
  for (std::size_t i = 0; i < model->stations.size(); ++i)
    for (int j = 0; j < model->stations[i].wheels; ++j)
      tires_S += ev.ship.R_ES.transpose() * ev.stations[i].wheels[j].force_E;
  const Vec2 statics = -(weight_S.head<2>() + tires_S.head<2>());  // what the probe must carry
  const Vec2 probe = ev.probe.force_S.head<2>();
  EXPECT_GT(probe.norm(), 1000.0) << "the probe must carry a real share";
  // Issue tolerance 1% of the probe load; at rest after 10 s the residual accelerations are
  // < 1e-6 g, i.e. ~1 N.
  EXPECT_NEAR((probe - statics).norm(), 0.0, 0.01 * probe.norm())
      << "probe " << probe.transpose() << " statics " << statics.transpose();
}

TEST(Lashings, PretensionHeldAtRestAndSlackCarriesNothingUntilTakenUp) {
  auto model = reference();
  SimulationOptions o = still_deck();
  const auto ship = dicamp::campaign::load_ship_config(std::string(DICAMP_SOURCE_DIR) +
                                                       "/configs/ships/frigate_3200t.toml");
  auto deck_point = [&](const std::string& n) {
    for (const auto& [name, p] : ship.points)
      if (name == n) return p;
    return Vec3(Vec3::Zero());
  };
  auto air_point = [&](const std::string& n) {
    for (const auto& p : model->points)
      if (p.name == n) return p.position;
    return Vec3(Vec3::Zero());
  };
  const char* pairs[4][2] = {
      {"fl", "fwd_left"}, {"fr", "fwd_right"}, {"al", "aft_left"}, {"ar", "aft_right"}};
  for (auto& pr : pairs) {
    LashingParams l;
    l.name = pr[0];
    l.aircraft_A = air_point(std::string("lash_") + pr[1]);
    l.deck_S = deck_point(std::string("eye_") + pr[1]);
    l.mode = LashingMode::pretensioned;
    l.stiffness_n_m = 1.0e6;
    l.damping_n_s_m = 2e3;
    l.pretension_n = 2.0e4;
    o.lashings.push_back(l);
  }
  {
    Simulation sim(model, o, nullptr);
    Last rec;
    const auto s = sim.run(&rec);
    ASSERT_TRUE(s.completed()) << s.integration.reason;
    for (const char* n : {"fl", "fr", "al", "ar"}) {
      const int c = sim.channels().find(std::string("lashing.") + n + ".tension");
      // Issue tolerance 0.1% of the pretension.
      EXPECT_NEAR(rec.rows.back()[static_cast<std::size_t>(c)], 2.0e4, 20.0) << n;
      // The components are the tension along the lashing, split into radial and vertical.
      const auto& row = rec.rows.back();
      const auto at = [&](const char* a) {
        return row[static_cast<std::size_t>(
            sim.channels().find(std::string("lashing.") + n + "." + a))];
      };
      EXPECT_NEAR(std::hypot(at("radial"), at("vertical")), at("tension"), 1e-6 * at("tension"))
          << n;
      EXPECT_GT(at("vertical"), 0.0) << n;  // deck eyes below the airframe eyes: holds it down
    }
  }
  // Slack lashings, 3 cm each, while the deck rolls slowly to 12 deg: nothing until taken up.
  for (auto& l : o.lashings) {
    l.mode = LashingMode::slack;
    l.slack_m = 0.03;
    l.pretension_n = 0;
  }
  std::vector<double> t;
  std::array<std::vector<double>, 6> d;
  for (int i = 0; i <= 1300; ++i) {
    t.push_back(0.1 * i);
    for (int k = 0; k < 6; ++k) d[k].push_back(k == kRoll ? deg2rad(0.1) * 0.1 * i : 0.0);
  }
  o.duration_s = 120;
  Simulation sim(model, o, std::make_shared<SampledSource>(t, d));
  Last rec;
  const auto s = sim.run(&rec);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  int engaged = 0;
  for (const char* n : {"fl", "fr", "al", "ar"}) {
    const std::size_t ct =
        static_cast<std::size_t>(sim.channels().find(std::string("lashing.") + n + ".tension"));
    const std::size_t cl =
        static_cast<std::size_t>(sim.channels().find(std::string("lashing.") + n + ".length"));
    const double initial = rec.rows.front()[cl];
    bool taut = false;
    for (const auto& row : rec.rows) {
      if (row[cl] <= initial + 0.03) {
        EXPECT_EQ(row[ct], 0.0) << n;  // slack not yet taken up
      }
      if (row[ct] > 0.0) taut = true;
    }
    engaged += taut;
  }
  EXPECT_GE(engaged, 2) << "the roll must take up the slack of the uphill lashings";
}

TEST(Rotor, TireLoadsFollowTheDecayingThrustAfterTouchdown) {
  auto model = reference();
  SimulationOptions o = still_deck();
  o.duration_s = 12;
  o.output_rate_hz = 50;
  o.integrator.rel_tol = 1e-8;
  o.integrator.abs_tol = 1e-10;
  o.rotor.mode = RotorMode::descent;
  o.rotor.thrust_fraction = 0.8;
  o.rotor.decay_time_s = 3.0;
  o.initial_height_m = 0.3;
  o.sink_speed_m_s = 0.5;
  Simulation sim(model, o, nullptr);
  Last rec;
  const auto s = sim.run(&rec);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  double t_touch = -1;
  for (const auto& e : s.events)
    if (e.name == "touchdown") t_touch = e.t;
  ASSERT_GT(t_touch, 0.0);
  const std::size_t fz = static_cast<std::size_t>(sim.channels().find("tires.fz_total"));
  const std::size_t tf = static_cast<std::size_t>(sim.channels().find("rotor.thrust_fraction"));
  const double w = model->mass_kg * kGravity;
  int checked = 0;
  for (std::size_t i = 0; i < rec.times.size(); ++i) {
    if (rec.times[i] < t_touch + 2.0) continue;  // the touchdown transient
    // Newton for the whole aircraft: sum Fz = (1 - f) W - M a_z; the slow decay keeps M a_z
    // far below 1% of W after the transient. Issue tolerance 1% of W.
    EXPECT_NEAR(rec.rows[i][fz], (1.0 - rec.rows[i][tf]) * w, 0.01 * w) << "t " << rec.times[i];
    ++checked;
  }
  EXPECT_GT(checked, 300);
  // The thrust really decays with the configured time constant.
  const double f_end = 0.8 * std::exp(-(rec.times.back() - t_touch) / 3.0);
  EXPECT_NEAR(rec.rows.back()[tf], f_end, 1e-3);
}

TEST(Probe, TraverseTrackCarriesTheAircraftAlongTheDeck) {
  // RSD traversing at 0.1 m/s with brakes off: after the start-up the aircraft follows the anchor
  // (x_rel grows at the traverse speed) while the probe's longitudinal load stays the rolling
  // resistance it has to overcome (~ 0.015 W).
  auto model = reference();
  SimulationOptions o = still_deck();
  o.duration_s = 20;
  o.brakes_on = false;
  o.probe.engaged = true;
  o.probe.traverse_speed_m_s = 0.1;
  o.integrator.rel_tol = 1e-7;
  o.integrator.abs_tol = 1e-9;
  Simulation sim(model, o, nullptr);
  Last rec;
  const auto s = sim.run(&rec);
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  const std::size_t x = static_cast<std::size_t>(sim.channels().find("aircraft.x_rel_m"));
  const std::size_t fx = static_cast<std::size_t>(sim.channels().find("probe.fx"));
  const double t_end = rec.times.back();
  // 1 cm: the probe's radial compliance (load / KR ~ 0.5 mm) and the start-up transient.
  EXPECT_NEAR(rec.rows.back()[x], 0.1 * t_end, 0.01);
  const double weight = model->mass_kg * kGravity;
  EXPECT_NEAR(rec.rows.back()[fx], 0.015 * weight, 0.005 * weight);
}
