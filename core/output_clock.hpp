// The output instants of the time integrators (core/integrator.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace dicamp::core::integrator_detail {

// Output times k * output_dt in (t0, t1]: whole multiples, so a run split into segments (a
// resumed case) samples the same instants as an unbroken one. Each time is computed from k, not
// accumulated, so 10^7 outputs do not drift; the last one is snapped onto t1 when rounding puts
// it a hair beyond.
class OutputClock {
 public:
  OutputClock(double t0, double t1, double output_dt)
      : t1_(t1),
        dt_(output_dt),
        k_(output_dt > 0.0 ? multiples_up_to(t0 / output_dt) + 1 : 1),
        k_last_(output_dt > 0.0 ? multiples_up_to(t1 / output_dt) : 0) {}
  bool due(double t) const { return k_ <= k_last_ && time() <= t; }
  // The latest output time <= t still to come; NaN when none is.
  double last_due_by(double t) const {
    const std::int64_t k =
        dt_ > 0.0 ? std::min(k_last_, multiples_up_to(t / dt_)) : static_cast<std::int64_t>(-1);
    if (k < k_) return std::numeric_limits<double>::quiet_NaN();
    return std::min(static_cast<double>(k) * dt_, t1_);
  }
  double time() const { return std::min(static_cast<double>(k_) * dt_, t1_); }
  void advance() { ++k_; }

 private:
  // floor(q), forgiving the relative rounding of the division t / dt (t = 2.0, dt = 0.01 must
  // count 200 multiples even if 2.0 / 0.01 comes out as 199.99999999999997).
  static std::int64_t multiples_up_to(double q) {
    return static_cast<std::int64_t>(std::floor(q + 1e-12 * std::max(1.0, std::abs(q))));
  }

  double t1_, dt_;
  std::int64_t k_, k_last_;
};

}  // namespace dicamp::core::integrator_detail
