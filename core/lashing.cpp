#include "core/lashing.hpp"

#include <algorithm>

namespace dicamp::core {

double lashing_tension(const LashingParams& l, double length, double length_rate) {
  double t = 0.0;
  if (l.mode == LashingMode::active) {
    // Hydraulic link: the pretension plus the small stiffness of the actuator about the rest.
    t = l.pretension_n + l.stiffness_n_m * (length - l.rest_length_m) +
        l.damping_n_s_m * length_rate;
  } else {
    const double stretch = length - l.rest_length_m;
    if (stretch <= 0.0) return 0.0;
    t = l.stiffness_n_m * stretch + l.damping_n_s_m * length_rate;
  }
  return std::max(t, 0.0);
}

}  // namespace dicamp::core
