// Cost of one oleo force evaluation (spring + damping with relief valve + friction), the call the
// case solver makes per strut per right-hand-side evaluation. Strokes and velocities sweep all
// branches (extension stop, transition, gas, orifice stages) so the branch mix is realistic.
#include <benchmark/benchmark.h>

#include "core/oleo.hpp"

namespace {

using dicamp::core::OleoParams;

OleoParams strut() {
  OleoParams p;
  p.stroke_max_m = 0.25;
  p.piston_area_m2 = 5e-3;
  p.precharge_pressure_pa = 3e6;
  p.gas_volume_m3 = 1.5e-3;
  p.polytropic_exponent = 1.3;
  p.extension_stiffness_n_m = 5e7;
  p.transition_m = 1e-4;
  p.bottoming_stiffness_n_m = 1e8;
  p.compression_damping.stage_count = 2;
  p.compression_damping.stages[0] = {0.0, 2e4, 1.0};
  p.compression_damping.stages[1] = {0.3, 5e3, 2.0};
  p.compression_damping.relief = {true, 50e3, 3e3};
  p.extension_damping.stage_count = 1;
  p.extension_damping.stages[0] = {0.0, 6e4, 1.0};
  p.seal_friction_n = 500.0;
  p.bearing_friction_coeff = 0.1;
  return p;
}

void BM_OleoForce(benchmark::State& state) {
  const OleoParams p = strut();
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
