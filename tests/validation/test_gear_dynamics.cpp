// Solver core I against analytic results (issue "Solver core I"):
// - drop test, linear oleo, no damping: closed-form mass-spring solution;
// - drop test with gas spring, damping and friction: energy balance at peak stroke;
// - static equilibrium on a level deck: statics of the footprint;
// - conservative model on a fixed deck: energy conservation;
// - slowly tilting deck, brakes on: slide at tan(tilt) = mu;
// - bounce: exactly zero contact forces in the air, continuous touchdown, converged impact peak;
// - ship-motion case: peak loads converged in the integrator tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "campaign/config/aircraft_config.hpp"
#include "campaign/config/ship_config.hpp"
#include "core/ship_model.hpp"
#include "core/simulation.hpp"

using namespace dicamp::core;
using dicamp::campaign::load_aircraft_config;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

AircraftModel reference_aircraft() {
  return *load_aircraft_config(kRoot + "/configs/aircraft/helo_10t.toml");
}

// Records chosen channels of every output sample.
class Recorder : public ChannelSink {
 public:
  Recorder(const ChannelRegistry& reg, std::vector<std::string> names) {
    for (const auto& n : names) {
      const int i = reg.find(n);
      EXPECT_GE(i, 0) << n;
      idx_.push_back(i);
    }
    data.resize(idx_.size());
  }
  void on_sample(double t, std::span<const double> v) override {
    time.push_back(t);
    for (std::size_t k = 0; k < idx_.size(); ++k)
      data[k].push_back(v[static_cast<std::size_t>(idx_[k])]);
  }
  std::vector<double> time;
  std::vector<std::vector<double>> data;

 private:
  std::vector<int> idx_;
};

// One vertical cantilever station under a point-mass aircraft, near-rigid tire.
AircraftModel drop_rig(double mass, const OleoParams& oleo) {
  AircraftModel m;
  m.name = "drop_rig";
  m.mass_kg = mass;
  m.inertia_A = Mat3::Identity() * 1000.0;
  StationParams s;
  s.name = "main";
  s.attach_A = Vec3(0, 0, 0.5);
  s.extended_length_m = 0.8;
  s.unsprung_mass_kg = 1.0;
  s.oleo = oleo;
  s.tire.radius_m = 0.3;
  s.tire.stages[0] = {0.0, 1e9, 0.0, 0.0};
  // Critical damping of the 1 kg unsprung mass on the rigid tire kills its ringing; it dissipates
  // at most the unsprung kinetic energy (1e-3 of the drop energy).
  s.tire.vertical_damping_n_s_m = 2.0 * std::sqrt(1e9 * 1.0);
  s.tire.damping_ramp_m = 1e-6;
  s.tire.max_deflection_m = 0.1;
  m.stations.push_back(s);
  return m;
}

SimulationOptions drop_options(double duration) {
  SimulationOptions o;
  // The analytic drop solutions have the unsprung mass in them, and undamped stations have no
  // force-element rate (the massless balance needs damping to fix the stroke rate).
  o.massless_stations = false;
  o.duration_s = duration;
  o.output_rate_hz = 20000;
  o.ramp_s = 0;
  o.dofs.translation = {false, false, true};
  o.dofs.rotation = {false, false, false};
  o.integrator.rel_tol = 1e-9;
  o.integrator.abs_tol = 1e-11;
  o.integrator.h_max = 1e-3;
  return o;
}

// Body falling at v0 with the tire just touching and the oleo fully extended.
State touchdown_state(const AircraftModel& m, double v0) {
  State x = State::Zero();
  x[state_index::kQuat] = 1.0;
  const StationParams& s = m.stations[0];
  x[state_index::kPosition + 2] = -(s.attach_A.z() + s.extended_length_m + s.tire.radius_m);
  x[state_index::kVelocity + 2] = v0;
  return x;
}

}  // namespace

TEST(DropTest, LinearOleoWithoutDampingMatchesAnalyticPeak) {
  OleoParams o;
  o.spring_model = OleoSpringModel::linear;
  o.linear_stiffness_n_m = 2.0e5;
  o.stroke_max_m = 0.6;
  o.extension_stiffness_n_m = 1e7;
  o.transition_m = 1e-5;  // the cubic joint's energy (~k_ext d^2) stays < 1e-5 of the drop energy
  o.bottoming_stiffness_n_m = 1e8;
  ASSERT_FALSE(validate(o)) << *validate(o);
  auto model = std::make_shared<AircraftModel>(drop_rig(1000.0, o));
  ASSERT_FALSE(validate(*model)) << *validate(*model);
  Simulation sim(model, drop_options(0.6), nullptr);
  Recorder rec(sim.channels(), {"gear.main.stroke"});
  const double v0 = 2.0;
  const auto summary = sim.run_from(touchdown_state(*model, v0), &rec);
  ASSERT_EQ(summary.integration.termination, Termination::completed) << summary.integration.reason;
  const auto& s = rec.data[0];
  const auto it = std::max_element(s.begin(), s.end());
  const double t_peak = rec.time[static_cast<std::size_t>(it - s.begin())];
  // m x'' = m g - k x, x(0) = 0, x'(0) = v0 with m the body (sprung) mass.
  const double mb = model->sprung_mass(), w = std::sqrt(o.linear_stiffness_n_m / mb);
  const double xs = kGravity / (w * w);
  const double peak = xs + std::sqrt(xs * xs + v0 * v0 / (w * w));
  const double tp = (kPi - std::atan(v0 * w / kGravity)) / w;
  // Issue tolerance 0.5%. Model differences: tire compliance (F/1e9 ~ 2e-5 m) and the 1 kg
  // unsprung mass (1e-3 of the body) stay below 0.1%; output sampling 50 us on ~0.3 s.
  EXPECT_NEAR(*it, peak, 0.005 * peak);
  EXPECT_NEAR(t_peak, tp, 0.005 * tp);
}

TEST(DropTest, GasSpringWithDampingAbsorbsTheDropEnergy) {
  const AircraftModel ref = reference_aircraft();
  auto model = std::make_shared<AircraftModel>(drop_rig(5000.0, ref.stations[1].oleo));
  Simulation sim(model, drop_options(0.8), nullptr);
  Recorder rec(sim.channels(), {"gear.main.stroke", "gear.main.oleo.force"});
  const double v0 = 3.0;
  const auto summary = sim.run_from(touchdown_state(*model, v0), &rec);
  ASSERT_EQ(summary.integration.termination, Termination::completed) << summary.integration.reason;
  const auto& s = rec.data[0];
  const auto& f = rec.data[1];
  const std::size_t ip = static_cast<std::size_t>(std::max_element(s.begin(), s.end()) - s.begin());
  double absorbed = 0;
  for (std::size_t i = 1; i <= ip; ++i) absorbed += 0.5 * (f[i] + f[i - 1]) * (s[i] - s[i - 1]);
  const double mb = model->sprung_mass();
  const double drop_energy = 0.5 * mb * v0 * v0 + mb * kGravity * s[ip];
  // Issue tolerance 0.5%. Trapezoid error at 50 us sampling ~1e-6; the unsprung mass and tire
  // compliance account for < 0.1%.
  EXPECT_NEAR(absorbed, drop_energy, 0.005 * drop_energy);
  EXPECT_GT(s[ip], 0.05);  // the test really strokes the oleo
}

TEST(StaticEquilibrium, TireLoadsCarryTheWeightAndSplitAsStatics) {
  auto model = std::make_shared<AircraftModel>(reference_aircraft());
  SimulationOptions o;
  o.duration_s = 30;
  o.ramp_s = 0;
  o.integrator.rel_tol = 1e-9;
  o.integrator.abs_tol = 1e-11;
  Simulation sim(model, o, nullptr);
  const auto summary = sim.run();
  ASSERT_EQ(summary.integration.termination, Termination::completed);
  const State& x = summary.final_state;
  State dx;
  Evaluation ev;
  DynamicsWorkspace ws = sim.workspace();
  evaluate_dynamics(sim.context(), ws, 0.0, x, dx, &ev);
  const double weight = model->mass_kg * kGravity;
  double total = 0;
  std::vector<double> load;
  std::vector<Vec3> contact;
  for (std::size_t i = 0; i < model->stations.size(); ++i) {
    double l = 0;
    Vec3 c = Vec3::Zero();
    for (int j = 0; j < model->stations[i].wheels; ++j) {
      l += ev.stations[i].wheels[j].fz;
      c += ev.stations[i].wheels[j].contact_S / model->stations[i].wheels;
    }
    load.push_back(l);
    contact.push_back(c);
    total += l;
  }
  // Issue tolerance 1e-6: after 30 s the residual motion's accelerations are < 1e-7 g.
  EXPECT_NEAR(total, weight, 1e-6 * weight);
  // Statics: sum F = W, sum F x = W x_G, sum F y = W y_G about the total CG (sprung body at its
  // CG, offset from the state's reference point so that the whole CG is the aircraft origin;
  // unsprung masses at their axles).
  const Mat3 R = ev.R_EA;
  Vec3 cg =
      model->sprung_mass() * (x.segment<3>(state_index::kPosition) + R * sim.context().sprung_cg_A);
  for (std::size_t i = 0; i < model->stations.size(); ++i)
    cg += model->stations[i].unsprung_mass_kg *
          (x.segment<3>(state_index::kPosition) +
           R * station_geometry(model->stations[i], x[state_index::kStation + static_cast<int>(i)])
                   .axle_A);
  cg /= model->mass_kg;
  Mat3 A;
  Vec3 b(weight, weight * cg.x(), weight * cg.y());
  for (int i = 0; i < 3; ++i)
    A.col(i) << 1.0, contact[static_cast<std::size_t>(i)].x(),
        contact[static_cast<std::size_t>(i)].y();
  const Vec3 expected = A.colPivHouseholderQr().solve(b);
  for (int i = 0; i < 3; ++i)  // issue tolerance 0.1%
    EXPECT_NEAR(load[static_cast<std::size_t>(i)], expected[i], 1e-3 * expected[i])
        << model->stations[static_cast<std::size_t>(i)].name;
}

TEST(EnergyConservation, UndampedModelOnFixedDeckDriftsLessThan1e5) {
  AircraftModel m = reference_aircraft();
  for (auto& s : m.stations) {
    s.oleo.compression_damping = {};
    s.oleo.extension_damping = {};
    s.oleo.seal_friction_n = 0;
    s.oleo.bearing_friction_coeff = 0;
    s.tire.vertical_damping_n_s_m = 0;
    s.tire.longitudinal_damping_n_s_m = 0;
    s.tire.lateral_damping_n_s_m = 0;
    s.tire.rolling_resistance = 0;
  }
  m.aero = {};  // fuselage drag in still air damps the motion too
  auto model = std::make_shared<AircraftModel>(m);
  SimulationOptions o;
  o.massless_stations = false;  // undamped: only the unsprung-mass model defines the stroke rate
  o.duration_s = 1.0;
  o.ramp_s = 0;
  o.output_rate_hz = 10;
  o.deck.friction = {2.9, 2.9, 0.02, 0.005};  // no sliding: the tires stay elastic
  o.integrator.rel_tol = 1e-10;
  o.integrator.abs_tol = 1e-12;
  Simulation sim(model, o, nullptr);
  State x = sim.initial_state();
  const double e_eq = mechanical_energy(sim.context(), x);
  x[state_index::kVelocity + 2] = 0.3;
  x[state_index::kOmega + 0] = 0.05;
  x[state_index::kOmega + 1] = 0.03;
  const double e0 = mechanical_energy(sim.context(), x);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    const auto s = sim.run_from(x, nullptr);
    ASSERT_EQ(s.integration.termination, Termination::completed);
    x = s.final_state;
    worst = std::max(worst, std::abs(mechanical_energy(sim.context(), x) - e0));
  }
  // Relative to the perturbation energy e0 - e_eq (~500 J), the strictest meaningful reference.
  EXPECT_LT(worst / (e0 - e_eq), 1e-5) << "perturbation energy " << e0 - e_eq << " J";
}

TEST(Sliding, TiltingDeckWithBrakesOnSlidesAtTanTiltEqualsMu) {
  AircraftModel m = reference_aircraft();
  m.stations[0].swivel = Swivel::fixed;  // every wheel resists: the onset is tan(tilt) = mu
  for (auto& s : m.stations) s.brakes = true;
  auto model = std::make_shared<AircraftModel>(m);
  // Roll ramp of 0.1 deg/s as a measured record.
  std::vector<double> t;
  std::array<std::vector<double>, 6> d;
  for (int i = 0; i <= 4000; ++i) {
    t.push_back(0.1 * i);
    for (int k = 0; k < 6; ++k) d[k].push_back(k == kRoll ? deg2rad(0.1) * 0.1 * i : 0.0);
  }
  auto source = std::make_shared<SampledSource>(t, d);
  SimulationOptions o;
  o.duration_s = 390;
  o.ramp_s = 0;
  o.output_rate_hz = 10;
  // One coefficient: with mu_s > mu_d the tires saturate one after another (the lightly loaded
  // uphill tires first, which then hold only mu_d), and the onset lies between atan(mu_d) and
  // atan(mu_s) -- physics, but not the single-coefficient statement this test checks.
  o.deck.friction = {0.5, 0.5, 0.02, 0.005};
  o.slide_threshold_m = 0.10;  // beyond the elastic tire deflection at the limit (~4 cm)
  o.placement.x_S = -42.0;
  o.deck.z_S = -5.5;
  Simulation sim(model, o, source);
  const auto s = sim.run();
  const Event* slide = nullptr;
  for (const auto& e : s.events)
    if (e.name == "first_slide") slide = &e;
  ASSERT_NE(slide, nullptr) << dicamp::core::termination_name(s.integration.termination);
  const double tilt_deg = 0.1 * slide->t;
  std::printf("slide onset at %.2f deg tilt (atan mu = %.2f deg)\n", tilt_deg,
              rad2deg(std::atan(0.5)));
  // Issue tolerance 0.5 deg. Detection lag: after onset the aircraft accelerates at
  // g (sin - mu cos), growing from zero as the tilt passes atan(mu) at 0.1 deg/s.
  EXPECT_NEAR(tilt_deg, rad2deg(std::atan(0.5)), 0.5);
}

TEST(Bounce, AirborneForcesAreExactlyZeroAndTouchdownIsClean) {
  AircraftModel m = reference_aircraft();
  for (auto& s : m.stations) s.tire.vertical_damping_n_s_m = 200.0;  // a lively, bouncing tire
  auto model = std::make_shared<AircraftModel>(m);
  auto run = [&](double rtol, Recorder*& out) {
    SimulationOptions o;
    o.duration_s = 4.0;
    o.ramp_s = 0;
    o.output_rate_hz = 4000;
    o.dofs.station = {false, false, false};  // gagged oleos: the tires alone take the impact
    o.integrator.rel_tol = rtol;
    o.integrator.abs_tol = rtol * 1e-2;
    auto* sim = new Simulation(model, o, nullptr);
    State x = sim->initial_state();
    x[state_index::kPosition + 2] -= 0.5;  // 0.5 m above the resting position
    out = new Recorder(sim->channels(),
                       {"tire.main_left.fz", "tire.main_left.fx", "tire.main_left.fy",
                        "tire.main_left.deflection", "aircraft.z_rel_m"});
    const auto s = sim->run_from(x, out);
    EXPECT_EQ(s.integration.termination, Termination::completed);
    delete sim;
  };
  Recorder* a = nullptr;
  Recorder* b = nullptr;
  run(1e-7, a);
  run(1e-8, b);
  const auto& fz = a->data[0];
  const auto& defl = a->data[3];
  int liftoffs = 0;
  double first_peak = 0, first_peak_fine = 0;
  bool in_first_impact = false, first_done = false;
  const double dt = a->time[1] - a->time[0];
  const TireParams& tp = model->stations[1].tire;
  const double v_impact = std::sqrt(2 * kGravity * 0.5) * 1.2;  // bound with margin
  const double k_max = tire_vertical_stiffness(tp, tp.max_deflection_m);
  // Physical bound on the force rise per sample: spring k v dt plus the damping ramp-in.
  const double max_rise = dt * (k_max * v_impact + tp.vertical_damping_n_s_m * v_impact * 1.5 *
                                                       v_impact / tp.damping_ramp_m);
  for (std::size_t i = 0; i < fz.size(); ++i) {
    if (defl[i] <= 0) {
      EXPECT_EQ(fz[i], 0.0);
      EXPECT_EQ(a->data[1][i], 0.0);
      EXPECT_EQ(a->data[2][i], 0.0);
      if (i > 0 && defl[i - 1] > 0) ++liftoffs;
      if (in_first_impact) first_done = true;
    } else if (!first_done) {
      in_first_impact = true;
      first_peak = std::max(first_peak, fz[i]);
    }
    if (i > 0 && defl[i - 1] <= 0 && defl[i] > 0) {
      EXPECT_LE(fz[i] - fz[i - 1], max_rise) << "t " << a->time[i];
    }
  }
  first_done = in_first_impact = false;
  for (std::size_t i = 0; i < b->data[0].size(); ++i) {
    if (b->data[3][i] <= 0) {
      if (in_first_impact) first_done = true;
    } else if (!first_done) {
      in_first_impact = true;
      first_peak_fine = std::max(first_peak_fine, b->data[0][i]);
    }
  }
  EXPECT_GE(liftoffs, 1) << "the case must bounce";
  // No numerical spike: the impact peak is converged in the tolerance (0.5%).
  EXPECT_NEAR(first_peak, first_peak_fine, 0.005 * first_peak_fine);
  // No energy gain: after the first impact the aircraft never rises above its drop height.
  const auto& z = a->data[4];  // z_rel: down positive; drop height is -0.5 relative to rest
  double highest_after = 1e9;
  bool touched = false;
  for (std::size_t i = 0; i < z.size(); ++i) {
    if (defl[i] > 0) touched = true;
    if (touched) highest_after = std::min(highest_after, z[i]);
  }
  EXPECT_GT(highest_after, -0.5 + 1e-3);
  delete a;
  delete b;
}

TEST(Convergence, HalvingToleranceChangesPeakLoadsByLessThanHalfPercent) {
  auto model = std::make_shared<AircraftModel>(reference_aircraft());
  const auto ship = dicamp::campaign::load_ship_config(kRoot + "/configs/ships/frigate_3200t.toml");
  MotionSpec spec;
  spec.seaway.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
  spec.seaway.heading_rad = deg2rad(120);
  spec.seaway.speed_m_s = knots2ms(15);
  const auto motion = build_ship_motion(spec, ship);
  auto peaks = [&](double rtol) {
    SimulationOptions o;
    o.duration_s = 60;
    o.ramp_s = 10;
    o.integrator.rel_tol = rtol;
    o.integrator.abs_tol = rtol * 1e-2;
    o.deck.z_S = ship.landing_spot_S.z();
    o.placement.x_S = ship.landing_spot_S.x();
    Simulation sim(model, o, motion.source);
    const auto s = sim.run();
    EXPECT_EQ(s.integration.termination, Termination::completed);
    std::vector<double> p;
    for (const char* c :
         {"gear.nose.oleo.force", "gear.main_left.oleo.force", "gear.main_right.oleo.force",
          "tire.nose_port.fz", "tire.main_left.fz", "tire.main_right.fz"})
      p.push_back(s.stats[static_cast<std::size_t>(sim.channels().find(c))].max);
    return p;
  };
  const auto a = peaks(1e-6), b = peaks(5e-7);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 0.005 * std::abs(b[i])) << i;
}

TEST(TrailingArm, DropEnergyBalanceAndStaticsThroughTheArmKinematics) {
  // A trailing-arm station: the oleo strokes stroke_per_rad_m per radian of arm rotation, the
  // axle moves on an arc. At the peak the body is at rest, so the drop energy (kinetic plus the
  // body's fall) equals the oleo's absorbed energy (the rigid tire stores ~0).
  const AircraftModel ref = reference_aircraft();
  AircraftModel m = drop_rig(5000.0, ref.stations[1].oleo);
  StationParams& s = m.stations[0];
  s.kind = StationKind::trailing_arm;
  s.attach_A = Vec3(0.3, 0.0, 0.6);  // pivot forward of the CG line, arm trailing aft
  s.arm_length_m = 0.6;
  s.arm_angle_extended_rad = deg2rad(35.0);
  s.stroke_per_rad_m = 0.55;  // 0.4 m of stroke over ~0.73 rad
  // The arc moves the contact point ~0.1 m along the deck: rolling resistance would dissipate
  // ~1% of the drop energy there, so it is switched off for the balance.
  s.tire.rolling_resistance = 0.0;
  auto model = std::make_shared<AircraftModel>(m);
  ASSERT_FALSE(validate(*model)) << *validate(*model);
  SimulationOptions o = drop_options(1.0);
  o.dofs.translation = {false, false, true};
  Simulation sim(model, o, nullptr);
  Recorder rec(sim.channels(), {"gear.main.stroke", "gear.main.oleo.force", "aircraft.z_rel_m"});
  State x = State::Zero();
  x[state_index::kQuat] = 1.0;
  const Vec3 axle = station_geometry(s, 0.0).axle_A;
  x[state_index::kPosition + 2] = -(axle.z() + s.tire.radius_m);
  const double v0 = 2.5;
  x[state_index::kVelocity + 2] = v0;
  const auto summary = sim.run_from(x, &rec);
  ASSERT_TRUE(summary.completed()) << summary.integration.reason;
  const auto& st = rec.data[0];
  const auto& f = rec.data[1];
  const auto& z = rec.data[2];
  const std::size_t ip =
      static_cast<std::size_t>(std::max_element(st.begin(), st.end()) - st.begin());
  double absorbed = 0;
  for (std::size_t i = 1; i <= ip; ++i) absorbed += 0.5 * (f[i] + f[i - 1]) * (st[i] - st[i - 1]);
  const double mb = model->sprung_mass();
  const double drop = 0.5 * mb * v0 * v0 + mb * kGravity * (z[ip] - z[0]);
  // 0.5%: as the cantilever test; the arc kinematics must not create or lose energy.
  EXPECT_NEAR(absorbed, drop, 0.005 * drop);
  EXPECT_GT(st[ip], 0.05);
  // At rest afterwards: the oleo force times the lever balances the tire load about the pivot
  // (generalized force balance), and the tire carries the weight.
  SimulationOptions o2 = o;
  o2.duration_s = 20;
  o2.output_rate_hz = 10;
  Simulation rest(model, o2, nullptr);
  Recorder last(rest.channels(), {"tire.main.fz"});
  const auto r = rest.run(&last);
  ASSERT_TRUE(r.completed());
  EXPECT_NEAR(last.data[0].back(), model->mass_kg * kGravity, 1e-6 * model->mass_kg * kGravity);
}
