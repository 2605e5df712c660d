// Cost of one oleo force evaluation (spring + damping with relief valve + friction), the call the
// case solver makes per strut per right-hand-side evaluation. Strokes and velocities sweep all
// branches (extension stop, transition, gas, orifice stages) so the branch mix is realistic.
#include <benchmark/benchmark.h>

#include "core/oleo.hpp"
#include "tests/support/sample_oleo.hpp"

namespace {

void BM_OleoForce(benchmark::State& state) {
  const dicamp::core::OleoParams p = dicamp::test::sample_drop_oleo();
  double s = -1e-3, v = -1.0, sum = 0.0;
  for (auto _ : state) {
    sum += dicamp::core::oleo_force(p, s, v, 2000.0).total;
    s = s > 0.24 ? -1e-3 : s + 1.3e-4;
    v = v > 3.0 ? -1.0 : v + 2.1e-3;
  }
  benchmark::DoNotOptimize(sum);
}

BENCHMARK(BM_OleoForce);

}  // namespace

BENCHMARK_MAIN();
