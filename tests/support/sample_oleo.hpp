// The strut the oleo tests and benchmark share: an illustrative medium-helicopter main gear (not
// a specific aircraft). 80 mm bore, 0.25 m stroke, 30 bar absolute pre-charge, compression ratio
// 6 at full stroke; two-stage damping each way (linear bleed, then orifice); seal and bearing
// friction.
#pragma once

#include "core/oleo.hpp"

namespace dicamp::test {

inline core::OleoParams sample_oleo() {
  core::OleoParams p;
  p.stroke_max_m = 0.25;
  p.piston_area_m2 = 5e-3;
  p.precharge_pressure_pa = 3e6;
  p.gas_volume_m3 = 1.5e-3;
  p.polytropic_exponent = 1.3;
  p.extension_stiffness_n_m = 5e7;
  p.transition_m = 2e-3;  // wide, so the transition cubic is easy to probe
  p.bottoming_stiffness_n_m = 1e8;
  p.compression_damping.stage_count = 2;
  p.compression_damping.stages[0] = {0.0, 2e4, 1.0};  // linear bleed below 0.3 m/s
  p.compression_damping.stages[1] = {0.3, 5e3, 2.0};  // orifice above
  p.extension_damping.stage_count = 2;
  p.extension_damping.stages[0] = {0.0, 6e4, 1.0};
  p.extension_damping.stages[1] = {0.1, 3e4, 2.0};
  p.seal_friction_n = 500.0;
  p.bearing_friction_coeff = 0.1;
  p.friction_decay_s_m = 100.0;
  return p;
}

// The same strut as flown in drops: a transition band narrow enough that the cubic's dip below
// the branches, k_ext d / 4 = 1.25 kN at s = 0, is small against the 14.5 kN extended gas force,
// and a compression relief valve that a 3 m/s impact opens.
inline core::OleoParams sample_drop_oleo() {
  core::OleoParams p = sample_oleo();
  p.transition_m = 1e-4;
  p.compression_damping.relief = {true, 50e3, 3e3};
  return p;
}

}  // namespace dicamp::test
