// The solver's step loop allocates nothing: allocations of a case do not grow with its length.
#include <gtest/gtest.h>

#include "campaign/config/case_config.hpp"
#include "core/simulation.hpp"
#include "tests/support/count_allocations.hpp"

using namespace dicamp;

TEST(SolverAllocations, NoHeapAllocationPerStep) {
  for (const bool massless : {false, true}) {
    campaign::CaseSpec spec = campaign::load_case_file(std::string(DICAMP_SOURCE_DIR) +
                                                       "/configs/cases/ss5_unsecured.toml");
    spec.sim.ramp_s = 2.0;
    spec.sim.massless_stations = massless;
    auto count = [&](double duration, std::int64_t& steps) {
      spec.sim.duration_s = duration;
      campaign::PreparedCase pc = campaign::prepare_case(spec);
      test::AllocationCounter a;
      const auto s = pc.simulation->run();
      steps = s.integration.steps_accepted;
      return a.count();
    };
    std::int64_t s1 = 0, s2 = 0;
    // The force-element stations take ~10x longer steps: a longer run for as many extra steps.
    const auto a1 = count(5.0, s1);
    const auto a2 = count(massless ? 150.0 : 20.0, s2);
    ASSERT_GT(s2, s1 + 5000) << "massless " << massless;
    // The same fixed set-up (stats vectors, solver buffers, motion window) and nothing per step;
    // events may add a few strings, so allow a handful, far below one per step.
    EXPECT_LE(std::abs(a2 - a1), 8) << a1 << " vs " << a2 << " allocations for " << s1 << " vs "
                                    << s2 << " steps, massless " << massless;
  }
}
