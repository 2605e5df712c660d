// Rotor force at minimum collective ([DYNAFACE] "Aerodynamics").
#pragma once

#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/types.hpp"

namespace dicamp::core {

struct RotorParams {
  bool fitted = false;
  Vec3 hub_A = Vec3::Zero();
  double max_force_fraction = 0.3;  // of weight, at minimum collective (Dynaface: ~30%)
  double reference_wind_speed_m_s = knots2ms(35.0);  // apparent wind giving the full fraction
  double aoa_saturation_rad = deg2rad(10.0);         // disc angle of attack giving it
};

// The aircraft file's [rotor] table (core/param.hpp); the table's presence fits the rotor.
template <class V>
void describe(V& v, RotorParams& p) {
  namespace rg = ranges;
  v.numbers(
      {"hub_m", "rotor hub, aircraft axes from the CG", rg::aircraft_coordinate_m(), kRequired},
      coordinates(p.hub_A));
  v.number({"max_force_fraction", "largest rotor force / weight at minimum collective",
            Rule::range(0.0, 1.0)},
           p.max_force_fraction);
  v.number({"reference_wind_speed_kn", "apparent wind at which the full force fraction develops",
            rg::wind_speed_kn(), false, KeyUnit::kn},
           p.reference_wind_speed_m_s);
  v.number({"aoa_saturation_deg", "disc angle of attack at which the full fraction develops",
            Rule{.min = 0.0, .max = 45.0, .min_exclusive = true}, false, KeyUnit::deg},
           p.aoa_saturation_rad);
}

enum class RotorMode { stopped, descent, turning };

struct RotorSetup {
  RotorMode mode = RotorMode::stopped;
  double thrust_fraction = 0.0;  // descent: thrust / weight before touchdown;
                                 // turning: steady thrust / weight at minimum collective
  double decay_time_s = 2.0;     // descent: thrust decay after the first wheel contact
};

// Rotor force (aircraft axes, along -z_A: the disc normal) at minimum collective from the
// apparent wind's angle of attack on the disc: F = W [f0 + f_max (V/V_ref)^2 clamp(aoa/aoa_sat)],
// limited to +-f_max W around f0 (README).
Vec3 rotor_force(const RotorParams& p, const RotorSetup& s, double weight_n,
                 const Vec3& air_velocity_A, double thrust_fraction_now);

}  // namespace dicamp::core
