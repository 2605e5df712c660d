#include "core/aero.hpp"

#include <cmath>

namespace dicamp::core {

Vec3 fuselage_drag(const AeroParams& p, const Vec3& w, double rho) {
  const double h = 0.5 * rho;
  return Vec3(h * p.cd_frontal * p.frontal_area_m2 * w.x() * std::abs(w.x()),
              h * p.cd_side * p.side_area_m2 * w.y() * std::abs(w.y()),
              h * p.cd_plan * p.plan_area_m2 * w.z() * std::abs(w.z()));
}

}  // namespace dicamp::core
