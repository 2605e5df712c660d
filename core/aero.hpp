// Fuselage aerodynamic drag ([DYNAFACE] "Aerodynamics").
#pragma once

#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/types.hpp"

namespace dicamp::core {

// Fuselage drag from frontal, side and plan areas at a centre of pressure.
struct AeroParams {
  double frontal_area_m2 = 0.0, side_area_m2 = 0.0, plan_area_m2 = 0.0;
  double cd_frontal = 1.0, cd_side = 1.0, cd_plan = 1.0;
  Vec3 center_of_pressure_A = Vec3::Zero();
};

// The aircraft file's [aero] table (core/param.hpp): equivalent flat-plate areas per axis.
template <class V>
void describe(V& v, AeroParams& p) {
  namespace rg = ranges;
  v.number(
      {"frontal_area_m2", "area seen by a wind along the aircraft's x", rg::area_m2(), kRequired},
      p.frontal_area_m2);
  v.number({"side_area_m2", "area seen by a wind along the aircraft's y", rg::area_m2(), kRequired},
           p.side_area_m2);
  v.number({"plan_area_m2", "area seen by a flow along the aircraft's z", rg::area_m2()},
           p.plan_area_m2);
  v.number({"cd_frontal", "drag coefficient of the frontal area", rg::drag_coefficient()},
           p.cd_frontal);
  v.number({"cd_side", "drag coefficient of the side area", rg::drag_coefficient()}, p.cd_side);
  v.number({"cd_plan", "drag coefficient of the plan area", rg::drag_coefficient()}, p.cd_plan);
  v.numbers({"center_of_pressure_m", "where the drag acts, aircraft axes from the CG",
             rg::aircraft_coordinate_m(), kRequired},
            coordinates(p.center_of_pressure_A));
}

// Drag force (aircraft axes) for the air velocity relative to the aircraft (aircraft axes):
// each equivalent area sees the dynamic pressure of the velocity component normal to it,
//   F_i = 1/2 rho Cd_i A_i V_i |V_i|   (i = x frontal, y side, z plan).
// The one drag law of dicamp: the dynamic model and the quasi-static check both call it.
// Why component-wise and not |V| V_i: (a) 001 (Ferrier & Duncan, eq 6) writes the lateral wind
// load as FW_y = 3.5 Ay (VWlat/100)^2, the square of the LATERAL component of the wind, not
// |V| times it; (b) 000 (Dynaface, "Aerodynamics") computes the drag "based on the equivalent
// frontal and side areas of the aircraft fuselage and the relative wind speed", one area per
// axis, which is this form when each area is taken with the flow normal to it; (c) it is the
// cross-flow principle for bluff bodies inclined to the flow (S. F. Hoerner, "Fluid-Dynamic
// Drag", 1965, on inclined cylinders and bodies: the normal force follows the dynamic pressure of
// the normal velocity component, q sin^2(beta)); with |V| V_i a 45 deg wind would load the side
// area sqrt(2) (41%) more than its own cross-flow does.
Vec3 fuselage_drag(const AeroParams& p, const Vec3& air_velocity_A,
                   double air_density = kAirDensity);

}  // namespace dicamp::core
