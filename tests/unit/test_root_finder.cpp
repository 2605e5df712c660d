// The force-element stations' root finder (core/root_finder.hpp) on residuals whose roots are
// known by hand, and on the two it has no root for: a flat residual and one that saturates
// (a gear topped out in the air: its balance stops depending on the stroke rate). Those must
// give a finite abscissa with the last residual evaluated there, not a 0/0 of the regula falsi
// (which made the mutation study's SS5 head-seas case after a 1 s ramp fail as non-finite).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/root_finder.hpp"

namespace {

using dicamp::core::find_falling_root;
using dicamp::core::RootWarmStart;

struct Recorded {
  double (*f)(double);
  std::vector<double> calls;
  double operator()(double q) {
    calls.push_back(q);
    return f(q);
  }
};

// r(q) = 3 - 2q falls through zero at q = 1.5; a cubic 8 - q^3 at q = 2, far from the warm start.
TEST(RootFinder, FallingResidualsFindTheirRootsWithTheLastCallThere) {
  for (auto [f, root] :
       {std::pair<double (*)(double), double>{[](double q) { return 3 - 2 * q; }, 1.5},
        {[](double q) { return 8 - q * q * q; }, 2.0}}) {
    Recorded r{f, {}};
    RootWarmStart warm;
    const double q = find_falling_root(r, 1e-10, warm);
    EXPECT_NEAR(q, root, 1e-9);
    EXPECT_EQ(r.calls.back(), q);
    EXPECT_EQ(warm.guess, q);
  }
}

// No root: a constant residual, and 1 + exp(-q), which falls but never reaches 0 (and is exactly
// 1.0 once exp(-q) underflows). The finder returns a finite abscissa, evaluated last.
TEST(RootFinder, ResidualsWithoutARootGiveAFiniteAbscissaEvaluatedLast) {
  for (auto f : {+[](double) { return 2.0; }, +[](double q) { return 1.0 + std::exp(-q); }}) {
    Recorded r{f, {}};
    RootWarmStart warm;
    const double q = find_falling_root(r, 1e-6, warm);
    EXPECT_TRUE(std::isfinite(q));
    EXPECT_EQ(r.calls.back(), q);
    EXPECT_TRUE(std::isfinite(f(q)));
    for (double c : r.calls) EXPECT_TRUE(std::isfinite(c));
  }
}

}  // namespace
