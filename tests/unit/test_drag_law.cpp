// One drag law (issue 11): the quasi-static wind load and the dynamic model's fuselage drag are
// the same function (core/aero.hpp fuselage_drag: component-wise 1/2 rho Cd_i A_i V_i|V_i|,
// argued there from 001 eq 6, 000 "Aerodynamics" and Hoerner's cross-flow principle). Before the
// fix the dynamic model used |V| V_i: 41% (sqrt 2) more at 45 deg off the bow.
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/config/aircraft_config.hpp"
#include "core/dynamics.hpp"
#include "core/quasistatic.hpp"

using namespace dicamp::core;

namespace {

AircraftModel reference() {
  return *dicamp::campaign::load_aircraft_config(std::string(DICAMP_SOURCE_DIR) +
                                                 "/configs/aircraft/helo_10t.toml");
}

}  // namespace

TEST(DragLaw, ComponentWiseCrossFlowByHand) {
  AeroParams a;
  a.frontal_area_m2 = 8.0;
  a.side_area_m2 = 25.0;
  a.cd_frontal = 1.0;
  a.cd_side = 0.9;
  const double V = 20.0, c = std::sqrt(0.5);
  // Air moving aft and to port (wind from 45 deg to starboard of the bow): each area feels its
  // own normal component V/sqrt(2): F = -1/2 rho Cd A V^2 / 2.
  const Vec3 F = fuselage_drag(a, Vec3(-V * c, -V * c, 0.0));
  EXPECT_NEAR(F.x(), -0.5 * kAirDensity * 1.0 * 8.0 * V * V / 2, 1e-12 * V * V);
  EXPECT_NEAR(F.y(), -0.5 * kAirDensity * 0.9 * 25.0 * V * V / 2, 1e-12 * V * V);
  EXPECT_EQ(F.z(), 0.0);
}

TEST(DragLaw, QuasiStaticWindEqualsTheDynamicModelsAeroForceAtRest) {
  const AircraftModel model = reference();
  const double V = 15.0, from = deg2rad(45.0);
  // Quasi-static: the aircraft's own areas and coefficients (side with cd_side, frontal with
  // cd_frontal), as `dicamp quasistatic` takes them from the aircraft file.
  QuasiStaticAero aero;
  aero.lateral_area_m2 = model.aero.side_area_m2;
  aero.frontal_area_m2 = model.aero.frontal_area_m2;
  aero.drag_coefficient = model.aero.cd_side;
  aero.frontal_drag_coefficient = model.aero.cd_frontal;
  const QuasiStaticParams p = quasistatic_params(model, aero, 0.8);
  QuasiStaticOperation op;
  op.wind_speed_m_s = V;
  op.wind_from_rad = from;
  const QuasiStaticSample q = quasistatic_sample(p, footprint_geometry(p), op, MotionSample{});

  // Dynamic: the same wind over a still deck, the aircraft at rest with its axes along the deck's
  // (held in the air, so no tire enters), evaluated once.
  DynamicsContext ctx;
  ctx.model = &model;
  prepare_context(ctx);
  ctx.air_velocity_E = -V * Vec3(std::cos(from), std::sin(from), 0.0);
  State x = State::Zero();
  x[state_index::kQuat] = 1.0;
  x[state_index::kPosition + 2] = -10.0;
  State dx;
  Evaluation ev;
  DynamicsWorkspace ws;
  evaluate_dynamics(ctx, ws, 0.0, x, dx, &ev);

  ASSERT_GT(q.wind_D.norm(), 100.0);
  // 1e-12 relative: the same function of the same numbers; only rounding may differ.
  EXPECT_LT((q.wind_D - ev.aero_force_A).norm(), 1e-12 * q.wind_D.norm())
      << "quasi-static " << q.wind_D.transpose() << ", dynamic " << ev.aero_force_A.transpose();
}
