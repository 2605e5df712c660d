// Aircraft-mounted probe (harpoon) held by the RSD or deck grid ([DYNAFACE]
// "Securing systems"; [PROBE] eq 5: K_V d_V = F_V, K_R d_R = F_R).
#pragma once

#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/types.hpp"

namespace dicamp::core {

// Aircraft-mounted probe (or harpoon) and the stiffness of its capture in the RSD/grid: vertical
// hold-down stiffness KV and horizontal (radial) restraint stiffness KR.
struct ProbeParams {
  bool fitted = false;
  Vec3 tip_A = Vec3::Zero();              // probe tip, aircraft axes from CG
  double vertical_stiffness_n_m = 5.0e6;  // KV
  double radial_stiffness_n_m = 3.0e6;    // KR
  double vertical_damping_n_s_m = 0.0;
  double radial_damping_n_s_m = 0.0;
};

// The aircraft file's [probe] table (core/param.hpp); the table's presence fits the probe.
template <class V>
void describe(V& v, ProbeParams& p) {
  namespace rg = ranges;
  v.numbers(
      {"tip_m", "probe tip, aircraft axes from the CG", rg::aircraft_coordinate_m(), kRequired},
      coordinates(p.tip_A));
  v.number({"vertical_stiffness_n_m", "KV: hold-down stiffness of the probe in its capture",
            rg::stiffness_n_m(), kRequired},
           p.vertical_stiffness_n_m);
  v.number({"radial_stiffness_n_m", "KR: horizontal restraint stiffness of the capture",
            rg::stiffness_n_m(), kRequired},
           p.radial_stiffness_n_m);
  v.number({"vertical_damping_n_s_m", "damping of the hold-down", rg::damping_n_s_m()},
           p.vertical_damping_n_s_m);
  v.number({"radial_damping_n_s_m", "damping of the horizontal restraint", rg::damping_n_s_m()},
           p.radial_damping_n_s_m);
}

// Where and how the probe is held: the anchor moves along the deck with the traverse speed.
struct ProbeEngagement {
  bool engaged = false;
  double preload_n = 0.0;           // hold-down pull at zero deflection (RSD claw preload)
  double traverse_speed_m_s = 0.0;  // anchor speed along deck x (traversing phase)
  Vec3 anchor_S = Vec3::Zero();     // set at the start: under the probe tip at equilibrium
};

struct ProbeForce {
  Vec3 force_S = Vec3::Zero();  // on the aircraft at the probe tip, ship axes
  double radial = 0.0;          // resultant of longitudinal and lateral load on the probe (N)
  double vertical = 0.0;        // hold-down tension in the probe, > 0 pulling the aircraft down
};

// d_S: tip displacement from the anchor, v_S its rate (ship axes).
ProbeForce probe_force(const ProbeParams& p, const ProbeEngagement& e, const Vec3& d_S,
                       const Vec3& v_S);

}  // namespace dicamp::core
