#include "core/probe.hpp"

#include <cmath>

namespace dicamp::core {

ProbeForce probe_force(const ProbeParams& p, const ProbeEngagement& e, const Vec3& d,
                       const Vec3& v) {
  ProbeForce out;
  if (!p.fitted || !e.engaged) return out;
  // Radial restraint in the deck plane, vertical hold-down about the preloaded state.
  const Vec3 f(-p.radial_stiffness_n_m * d.x() - p.radial_damping_n_s_m * v.x(),
               -p.radial_stiffness_n_m * d.y() - p.radial_damping_n_s_m * v.y(),
               e.preload_n - p.vertical_stiffness_n_m * d.z() - p.vertical_damping_n_s_m * v.z());
  out.force_S = f;
  out.radial = std::hypot(f.x(), f.y());
  out.vertical = f.z();  // z down: positive pulls the aircraft towards the deck
  return out;
}

}  // namespace dicamp::core
