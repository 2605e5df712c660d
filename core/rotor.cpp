#include "core/rotor.hpp"

#include <algorithm>
#include <cmath>

namespace dicamp::core {

Vec3 rotor_force(const RotorParams& p, const RotorSetup& s, double weight, const Vec3& w,
                 double thrust_fraction_now) {
  if (!p.fitted || s.mode == RotorMode::stopped) return Vec3::Zero();
  double fraction = thrust_fraction_now;
  if (s.mode == RotorMode::turning) {
    // Upflow through the disc (air moving towards -z_A relative to the aircraft) raises thrust.
    const double horizontal = std::hypot(w.x(), w.y());
    const double aoa = std::atan2(-w.z(), std::max(horizontal, 1e-6));
    const double v2 = (w.squaredNorm()) / (p.reference_wind_speed_m_s * p.reference_wind_speed_m_s);
    const double shape = std::clamp(aoa / p.aoa_saturation_rad, -1.0, 1.0);
    fraction += std::clamp(p.max_force_fraction * std::min(v2, 1.0) * shape, -p.max_force_fraction,
                           p.max_force_fraction);
  }
  return Vec3(0.0, 0.0, -fraction * weight);
}

}  // namespace dicamp::core
