// Lashings: tension-only links between the aircraft and the deck ([DYNAFACE]
// "Securing systems").
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/types.hpp"

namespace dicamp::core {

enum class LashingMode { slack, pretensioned, active };
inline constexpr std::array<std::pair<std::string_view, LashingMode>, 3> kLashingModeNames{
    {{"slack", LashingMode::slack},
     {"pretensioned", LashingMode::pretensioned},
     {"active", LashingMode::active}}};

// A tension-only link between an aircraft point and a deck point (lashing chain/strap, gear
// restraint, or an active pretensioned link whose hydraulics hold a near-constant tension).
struct LashingParams {
  std::string name;
  Vec3 aircraft_A = Vec3::Zero();
  Vec3 deck_S = Vec3::Zero();
  LashingMode mode = LashingMode::slack;
  double stiffness_n_m = 1.0e6;
  double damping_n_s_m = 0.0;
  double slack_m = 0.0;        // slack: extra length beyond the initial distance
  double pretension_n = 0.0;   // pretensioned / active: tension at the static equilibrium
  double rest_length_m = 0.0;  // resolved at the start (see Simulation)
};

// A case's [[securing.lashing]] keys (core/param.hpp) besides its end points, which name an
// aircraft and a deck point of the other files and are resolved by the case reader.
template <class V>
void describe(V& v, LashingParams& l) {
  namespace rg = ranges;
  v.name({"name", "the lashing's name in channels (lashing.<name>.tension)", {}, kRequired},
         l.name);
  v.choice({"mode", "slack: a chain with slack; pretensioned or active: tight at equilibrium"},
           l.mode, kLashingModeNames);
  v.number({"stiffness_n_m", "axial stiffness while taut", rg::stiffness_n_m(), kRequired},
           l.stiffness_n_m);
  v.number({"damping_n_s_m", "axial damping while taut", rg::damping_n_s_m()}, l.damping_n_s_m);
  v.number({"slack_m", "slack lashing: length beyond the initial distance", rg::slack_m()},
           l.slack_m);
  v.number({"pretension_n", "pretensioned or active: tension at equilibrium (> 0 for them)",
            rg::force_or_zero_n()},
           l.pretension_n);
}

// Tension (>= 0: a lashing never pushes) for the current length and its rate. Damping acts only
// while taut and can never make the tension negative.
double lashing_tension(const LashingParams& l, double length, double length_rate);

}  // namespace dicamp::core
