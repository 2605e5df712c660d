// Stations as massless force elements (`[solver] station_model = "massless"`, Dynaface's
// treatment): the station rate comes from the tire/oleo force balance instead of the unsprung
// inertia. Checked: statics, convergence in the tolerance, and agreement with the unsprung-mass
// model on the probe-secured SS5 case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "campaign/config/case_config.hpp"
#include "core/simulation.hpp"

using namespace dicamp;

namespace {

campaign::CaseSpec probe_case(double duration) {
  campaign::CaseSpec spec =
      campaign::load_case_file(std::string(DICAMP_SOURCE_DIR) + "/configs/cases/ss5_probe.toml");
  spec.sim.duration_s = duration;
  spec.sim.ramp_s = 10.0;
  return spec;
}

double peak(const core::Simulation& sim, const core::SimulationSummary& s, const char* ch) {
  return s.stats[static_cast<std::size_t>(sim.channels().find(ch))].max;
}

}  // namespace

TEST(MasslessStations, StaticTireLoadsCarryTheWeight) {
  campaign::CaseSpec spec = probe_case(20.0);
  spec.fixed_ship = true;  // still, level deck
  spec.sim.massless_stations = true;
  spec.sim.probe.engaged = false;
  spec.sim.wind.speed_m_s = 0.0;
  spec.sim.ship_speed_m_s = 0.0;
  spec.sim.integrator.rel_tol = 1e-9;
  spec.sim.integrator.abs_tol = 1e-11;
  auto pc = campaign::prepare_case(spec);
  const auto s = pc.simulation->run();
  ASSERT_TRUE(s.completed()) << s.integration.reason;
  const double w = spec.aircraft->mass_kg * core::kGravity;
  core::State dx;
  core::Evaluation ev;
  core::DynamicsWorkspace ws = pc.simulation->workspace();
  core::evaluate_dynamics(pc.simulation->context(), ws, 0.0, s.final_state, dx, &ev);
  double total = 0;
  for (std::size_t i = 0; i < spec.aircraft->stations.size(); ++i)
    for (int j = 0; j < spec.aircraft->stations[i].wheels; ++j)
      total += ev.stations[i].wheels[j].fz;
  EXPECT_NEAR(total, w, 1e-6 * w);  // as the unsprung-mass model: 1e-6 of the weight at rest
}

// The starting pose must be an equilibrium of the model being run. The force-element stations
// once put the unsprung weight on the body (so the oleos carried it too) while the statics put
// it below the oleos: the aircraft then crept down through the oleo friction after the settle
// and the probe lost 1.4 kN of its 5 kN preload, which showed as a 15% lower vertical probe peak
// than the unsprung-mass model.
TEST(MasslessStations, StaticEquilibriumIsAtRest) {
  for (bool massless : {false, true}) {
    campaign::CaseSpec spec = probe_case(20.0);
    spec.fixed_ship = true;
    spec.sim.massless_stations = massless;
    spec.sim.wind.speed_m_s = 0.0;
    spec.sim.ship_speed_m_s = 0.0;
    auto pc = campaign::prepare_case(spec);
    core::DynamicsContext ctx = pc.simulation->context();
    const core::State x = core::static_equilibrium(ctx, pc.simulation->options().placement);
    ctx.probe.anchor_S =
        core::probe_tip_S(ctx, 0.0, x);  // claw closed at the resting pose: pulls the preload
    core::State dx;
    core::DynamicsWorkspace ws = pc.simulation->workspace();
    core::evaluate_dynamics(ctx, ws, 0.0, x, dx);
    // 1e-4 g is 10 N of the 98 kN weight: micrometres of tire deflection (measured 3.6e-5 g
    // for the unsprung-mass model, the statics' residual). The misplaced unsprung weight gave
    // 1.1e-3 g. Vertical only: the tire force states start at zero, so the few newtons of oleo
    // force that the resting pitch tilts into the deck plane are not yet balanced.
    EXPECT_LT(std::abs(dx[core::state_index::kVelocity + 2]), 1e-4 * core::kGravity)
        << "massless " << massless;
  }
}

TEST(MasslessStations, ConvergedAndCloseToTheUnsprungMassModel) {
  auto run = [](bool massless, double rtol) {
    campaign::CaseSpec spec = probe_case(60.0);
    spec.sim.massless_stations = massless;
    spec.sim.integrator.rel_tol = rtol;
    spec.sim.integrator.abs_tol = rtol * 1e-2;
    auto pc = campaign::prepare_case(spec);
    const auto s = pc.simulation->run();
    EXPECT_TRUE(s.completed()) << s.integration.reason;
    std::vector<double> p;
    for (const char* c : {"probe.radial", "probe.vertical", "gear.main_left.oleo.force",
                          "gear.main_right.oleo.force", "gear.nose.oleo.force"})
      p.push_back(peak(*pc.simulation, s, c));
    return std::make_pair(p, s.integration.steps_accepted);
  };
  const auto [a, steps_a] = run(true, 1e-6);
  const auto [b, steps_b] = run(true, 5e-7);
  const auto [m, steps_m] = run(false, 1e-6);
  const char* names[] = {"probe.radial", "probe.vertical", "oleo main_left", "oleo main_right",
                         "oleo nose"};
  for (std::size_t i = 0; i < a.size(); ++i) {
    std::printf("%-16s peak massless %10.1f N, unsprung mass %10.1f N (%+.1f%%)\n", names[i], a[i],
                m[i], 100.0 * (a[i] / m[i] - 1.0));
    // Halving the tolerance: < 0.5% (the convergence criterion).
    EXPECT_NEAR(a[i], b[i], 0.005 * std::abs(b[i])) << i;
    // Against the unsprung-mass model: 1.5%. The unsprung masses are 1.9% of the aircraft and
    // their modes (~10 Hz and up) lie far above the ship's excitation, so Dynaface's
    // observation that mass coupling is very weak (000, "Suspension Systems") should hold to a
    // few per cent; measured after the statics fix: within 0.6% on every load.
    EXPECT_NEAR(a[i], m[i], 0.015 * std::abs(m[i])) << names[i];
  }
  EXPECT_LT(steps_a * 5, steps_m)
      << "the force-element stations must remove the stiff unsprung modes";
}

// A released direction (brakes off) relaxes its force state with release_s; as an eigenvalue of
// the tire states that bounds the explicit step, so at 5 ms the brakes-off phases took twice the
// steps of the braked ones. At 50 ms the force it releases is still negligible: peaks within
// 0.2% of the 5 ms release.
TEST(MasslessStations, BrakesOffStepsAreNotBoundByTheTireRelease) {
  auto run = [](bool brakes, double release_s) {
    campaign::CaseSpec spec = probe_case(100.0);
    spec.sim.integrator.rel_tol = 1e-4;  // the reference campaign's tolerances
    spec.sim.integrator.abs_tol = 1e-6;
    spec.sim.brakes_on = brakes;
    spec.sim.deck.friction.release_s = release_s;
    auto pc = campaign::prepare_case(spec);
    const auto s = pc.simulation->run();
    EXPECT_TRUE(s.completed()) << s.integration.reason;
    return std::make_pair(s.integration.steps_accepted,
                          peak(*pc.simulation, s, "gear.main_left.oleo.force"));
  };
  const auto [on_steps, on_peak] = run(true, 0.05);
  const auto [off_steps, off_peak] = run(false, 0.05);
  const auto [off_fast_steps, off_fast_peak] = run(false, 0.005);
  std::printf("steps: brakes on %lld, off %lld (release 5 ms: %lld)\n",
              static_cast<long long>(on_steps), static_cast<long long>(off_steps),
              static_cast<long long>(off_fast_steps));
  EXPECT_LT(off_steps, 1.3 * on_steps);
  EXPECT_NEAR(off_peak, off_fast_peak, 0.002 * off_fast_peak);
}
