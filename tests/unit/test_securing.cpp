// Securing devices, drag and rotor force laws (core/probe.hpp, core/lashing.hpp, core/aero.hpp,
// core/rotor.hpp) against hand values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/aero.hpp"
#include "core/lashing.hpp"
#include "core/probe.hpp"
#include "core/rotor.hpp"

using namespace dicamp::core;

TEST(Lashing, NeverPushesAndSlackCarriesNothingUntilTakenUp) {
  LashingParams l;
  l.mode = LashingMode::slack;
  l.stiffness_n_m = 1e6;
  l.damping_n_s_m = 5e3;
  l.rest_length_m = 3.0;  // initial length 2.95 + slack 0.05
  for (double len : {2.0, 2.95, 2.999999}) {
    EXPECT_EQ(lashing_tension(l, len, 0.0), 0.0);
    EXPECT_EQ(lashing_tension(l, len, 10.0), 0.0);  // even stretching fast: still slack
  }
  EXPECT_NEAR(lashing_tension(l, 3.01, 0.0), 1e4, 1e-6);
  // Shortening fast while taut: damping would push; the tension is clamped at zero.
  EXPECT_EQ(lashing_tension(l, 3.001, -10.0), 0.0);
  EXPECT_NEAR(lashing_tension(l, 3.01, 0.2), 1e4 + 1e3, 1e-6);
}

TEST(Lashing, PretensionedAndActiveLinks) {
  LashingParams l;
  l.mode = LashingMode::pretensioned;
  l.stiffness_n_m = 2e6;
  l.pretension_n = 2e4;
  l.rest_length_m = 4.0 - 2e4 / 2e6;  // resolved so the tension is 20 kN at length 4
  EXPECT_NEAR(lashing_tension(l, 4.0, 0.0), 2e4, 1e-6);
  EXPECT_EQ(lashing_tension(l, 3.98, 0.0), 0.0);  // unloaded beyond its pretension stretch
  LashingParams a = l;
  a.mode = LashingMode::active;
  a.stiffness_n_m = 1e4;  // soft hydraulic link
  a.rest_length_m = 4.0;
  EXPECT_NEAR(lashing_tension(a, 4.1, 0.0), 2e4 + 1e3, 1e-6);
  EXPECT_EQ(lashing_tension(a, 1.0, 0.0), 0.0);  // never pushes
}

TEST(Probe, RadialAndVerticalRestraint) {
  ProbeParams p;
  p.fitted = true;
  p.radial_stiffness_n_m = 3e6;
  p.vertical_stiffness_n_m = 5e6;
  p.radial_damping_n_s_m = 0;
  p.vertical_damping_n_s_m = 0;
  ProbeEngagement e;
  e.engaged = true;
  e.preload_n = 5000;
  const ProbeForce f = probe_force(p, e, Vec3(0.003, -0.004, -0.001), Vec3::Zero());
  EXPECT_NEAR(f.radial, 3e6 * 0.005, 1e-6);           // KR |d_R|
  EXPECT_NEAR(f.vertical, 5000 + 5e6 * 0.001, 1e-6);  // preload + KV d_V (tip lifted 1 mm)
  EXPECT_NEAR(f.force_S.x(), -9000, 1e-6);
  e.engaged = false;
  EXPECT_EQ(probe_force(p, e, Vec3(1, 1, 1), Vec3::Zero()).radial, 0.0);
}

TEST(Aero, FlatPlateDrag) {
  AeroParams a;
  a.side_area_m2 = 25;
  a.cd_side = 0.9;
  const Vec3 f = fuselage_drag(a, Vec3(0, 18.0, 0));  // 35 kn beam wind
  EXPECT_NEAR(f.y(), 0.5 * kAirDensity * 18.0 * 18.0 * 0.9 * 25, 1e-9);
  EXPECT_EQ(f.x(), 0.0);
}

TEST(Rotor, MinimumCollectiveForceSaturatesAtTheConfiguredFraction) {
  RotorParams r;
  r.fitted = true;
  r.reference_wind_speed_m_s = 18.0;  // a round speed (the default is the files' 35 kn)
  RotorSetup s;
  s.mode = RotorMode::turning;
  const double w = 1e5;
  EXPECT_NEAR(rotor_force(r, s, w, Vec3(-18, 0, 0), 0.0).z(), 0.0, 1e-9);  // edgewise: no lift
  // Strong upflow at the reference speed: +30% of weight (up = -z), and -30% for downflow.
  EXPECT_NEAR(rotor_force(r, s, w, Vec3(-18, 0, -5), 0.0).z(), -0.3 * w, 1e-9);
  EXPECT_NEAR(rotor_force(r, s, w, Vec3(-18, 0, 5), 0.0).z(), 0.3 * w, 1e-9);
  // Below the reference speed the force scales with V^2 (here |V|^2 = 106 m^2/s^2; the angle of
  // attack atan(5/9) still saturates).
  EXPECT_NEAR(rotor_force(r, s, w, Vec3(-9, 0, -5), 0.0).z(), -0.3 * 106.0 / (18.0 * 18.0) * w,
              1e-9);
  s.mode = RotorMode::stopped;
  EXPECT_EQ(rotor_force(r, s, w, Vec3(-18, 0, -5), 0.0).norm(), 0.0);
}
