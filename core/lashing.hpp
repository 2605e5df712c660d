// Lashings: tension-only links between the aircraft and the deck ([DYNAFACE]
// "Securing systems").
#pragma once

#include <string>

#include "core/types.hpp"

namespace dicamp::core {

enum class LashingMode { slack, pretensioned, active };

// A tension-only link between an aircraft point and a deck point (lashing chain/strap, gear
// restraint, or an active pretensioned link whose hydraulics hold a near-constant tension).
struct LashingParams {
  std::string name;
  Vec3 aircraft_A = Vec3::Zero();
  Vec3 deck_S = Vec3::Zero();
  LashingMode mode = LashingMode::slack;
  double stiffness_n_m = 1.0e6;
  double damping_n_s_m = 1.0e3;
  double slack_m = 0.0;        // slack: extra length beyond the initial distance
  double pretension_n = 0.0;   // pretensioned / active: tension at the static equilibrium
  double rest_length_m = 0.0;  // resolved at the start (see Simulation)
};

// Tension (>= 0: a lashing never pushes) for the current length and its rate. Damping acts only
// while taut and can never make the tension negative.
double lashing_tension(const LashingParams& l, double length, double length_rate);

}  // namespace dicamp::core
