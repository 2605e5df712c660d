// One centre of gravity (issue 11): the aircraft file's origin is the WHOLE aircraft's CG and
// mass_kg includes the unsprung masses. On a level deck the static load per gear station from
// the dynamic model (settled; both station models) and from the quasi-static module agree, and
// both match the footprint statics of a rigid body with its weight at that CG (the lever rule).
// Before the fix the sprung body's CG sat at the origin with the unsprung masses at the axles
// added, which moved the weight sum m_u x_axle / m = 5.6 mm forward: +0.5% on the nose gear in
// the dynamic model, while the quasi-static module put it at the origin.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "campaign/config/aircraft_config.hpp"
#include "core/quasistatic.hpp"
#include "core/simulation.hpp"
#include "tests/support/reference_aircraft.hpp"

using namespace dicamp::core;

namespace {

std::shared_ptr<AircraftModel> reference() { return dicamp::test::reference_helicopter(); }

struct StationResult {
  std::vector<double> load;   // per station: sum of its tires' fz (N)
  std::vector<Vec2> contact;  // per station: centroid of its contact points from the CG's foot (m)
};

// The dynamic model on a level, fixed deck, run 5 s from its static start: the settled loads.
StationResult dynamic_loads(bool massless) {
  auto model = reference();
  SimulationOptions o;
  o.ramp_s = 0;
  o.duration_s = 5;
  o.output_rate_hz = 10;
  o.integrator.rel_tol = 1e-9;
  o.integrator.abs_tol = 1e-11;
  o.massless_stations = massless;
  Simulation sim(model, o, nullptr);
  const auto s = sim.run();
  EXPECT_TRUE(s.completed()) << s.integration.reason;
  State dx;
  Evaluation ev;
  DynamicsWorkspace ws = sim.workspace();
  evaluate_dynamics(sim.context(), ws, s.integration.t_end, s.final_state, dx, &ev);
  const Vec3 cg_S = ev.ship.R_ES.transpose() * (s.final_state.segment<3>(0) - ev.ship.p_E);
  StationResult r;
  for (std::size_t i = 0; i < model->stations.size(); ++i) {
    double load = 0.0;
    Vec2 c = Vec2::Zero();
    for (int j = 0; j < model->stations[i].wheels; ++j) {
      load += ev.stations[i].wheels[j].fz;
      c += (ev.stations[i].wheels[j].contact_S - cg_S).head<2>();
    }
    r.load.push_back(load);
    r.contact.push_back(c / model->stations[i].wheels);
  }
  return r;
}

// Lever rule by hand for a tricycle footprint: sum N = W, sum N x = 0, sum N y = 0 about the
// whole CG's foot point (3 equations, 3 station loads).
std::vector<double> lever_rule(double weight, const std::vector<Vec2>& r) {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i)
    A.col(i) << 1.0, r[static_cast<std::size_t>(i)].x(), r[static_cast<std::size_t>(i)].y();
  const Eigen::Vector3d N = A.fullPivLu().solve(Eigen::Vector3d(weight, 0.0, 0.0));
  return {N[0], N[1], N[2]};
}

}  // namespace

TEST(WholeAircraftCg, TheWeightActsAtTheAircraftOrigin) {
  auto model = reference();
  for (bool massless : {true, false}) {
    DynamicsContext ctx;
    ctx.model = model.get();
    ctx.massless_stations = massless;
    prepare_context(ctx);
    Vec3 moment = model->sprung_mass() * ctx.sprung_cg_A;
    for (const auto& st : model->stations)
      moment += st.unsprung_mass_kg * station_geometry(st, 0.0).axle_A;
    EXPECT_LT(moment.norm() / model->mass_kg, 1e-12) << "massless " << massless;
  }
}

TEST(WholeAircraftCg, StaticStationLoadsAgreeBetweenModelsAndWithTheLeverRule) {
  auto model = reference();
  const double W = model->mass_kg * kGravity;
  const QuasiStaticParams qs = quasistatic_params(*model, QuasiStaticAero{}, 0.8);
  const std::vector<double> quasi = station_loads(qs, Vec3(0.0, 0.0, W));
  ASSERT_EQ(quasi.size(), 3u);
  // Tolerance 0.1% of each station's load (the issue's): the lever rule is exact statics, the
  // dynamic model's settled state is at rest to ~1e-9 relative (tolerances 1e-9/1e-11), and the
  // contact positions it uses are the model's own (the body's static pitch moves them by ~1 mm).
  for (bool massless : {true, false}) {
    const StationResult d = dynamic_loads(massless);
    const std::vector<double> hand = lever_rule(W, d.contact);
    double total = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string what =
          model->stations[i].name + (massless ? " (massless)" : " (unsprung_mass)");
      EXPECT_NEAR(d.load[i], hand[i], 1e-3 * hand[i]) << what << ": dynamic vs lever rule";
      EXPECT_NEAR(quasi[i], hand[i], 1e-3 * hand[i]) << what << ": quasi-static vs lever rule";
      EXPECT_NEAR(d.load[i], quasi[i], 1e-3 * quasi[i]) << what << ": dynamic vs quasi-static";
      total += d.load[i];
    }
    EXPECT_NEAR(total, W, 1e-6 * W);
  }
  // And the hand statics of the file's nominal geometry (attach x: nose 4.2 m, mains -1.1 m):
  // the nose gear carries 1.1 / 5.3 = 20.75% of the weight. Tolerance 2%: the axles stand 1.71 m
  // (nose) and 1.755 m (mains) below the CG at rest, so the body pitches 0.49 deg nose-down and
  // the contacts straight below the axles move ~12 mm aft of their nominal x: 1.1% of the mains'
  // 1.1 m lever. (The checks above use the contacts the model really has.)
  EXPECT_NEAR(quasi[0], W * 1.1 / 5.3, 2e-2 * W * 1.1 / 5.3);
}
