// Landing-period energy index (definition in core/landing_period.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/landing_period.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

TEST(EnergyIndex, PureSinusoidGivesConstantSquaredAmplitudeRatio) {
  EnergyIndexParams p;
  const double w = kTwoPi * 30.0 / 300.0, a = 0.5 * p.roll_limit_rad;
  std::vector<double> t, r, rd, z;
  for (int i = 0; i < 6000; ++i) {
    t.push_back(0.05 * i);
    r.push_back(a * std::sin(w * t.back()));
    rd.push_back(a * w * std::cos(w * t.back()));
    z.push_back(0.0);
  }
  // 300 s = 30 whole periods, so the sampled std ratio equals w to ~1e-6.
  const auto ei = energy_index(p, r, rd, z, z, z, z);
  for (std::size_t i = 0; i < ei.size(); i += 97) EXPECT_NEAR(ei[i], 0.25, 1e-3);
}

TEST(EnergyIndex, QuiescentWindowsNeedMinimumDuration) {
  EnergyIndexParams p;
  p.min_window_s = 10.0;
  std::vector<double> t, ei;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.1 * i);
    const double ti = t.back();
    ei.push_back((ti >= 20 && ti <= 35) || (ti >= 60 && ti <= 65) ? 0.5 : 2.0);
  }
  const auto w = quiescent_windows(p, t, ei);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NEAR(w[0].t_start, 20.0, 1e-9);
  EXPECT_NEAR(w[0].t_end, 35.0, 1e-9);
}
