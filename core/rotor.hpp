// Rotor force at minimum collective ([DYNAFACE] "Aerodynamics").
#pragma once

#include "core/types.hpp"

namespace dicamp::core {

struct RotorParams {
  bool fitted = false;
  Vec3 hub_A = Vec3::Zero();
  double max_force_fraction = 0.3;         // of weight, at minimum collective (Dynaface: ~30%)
  double reference_wind_speed_m_s = 18.0;  // apparent wind at which the full fraction develops
  double aoa_saturation_rad = 0.17;        // disc angle of attack giving the full fraction
};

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
