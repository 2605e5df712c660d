// Integrator throughput on a 30-state system (15 masses on a chain of springs and dampers), the
// size class of the case solver. The right-hand side is cheap, so the numbers are mostly the
// integrator's own cost per step: stage combinations, error norm, step control.
//   steps_per_s  accepted steps per second of wall time
//   s_per_step   wall time per accepted step (printed as e.g. 287n = 287 ns)
//   rhs_per_step right-hand-side evaluations per accepted step (6 + rejections for dopri54, 4 rk4)
#include <benchmark/benchmark.h>

#include "core/integrator.hpp"

namespace {

using dicamp::core::Integrator;
using dicamp::core::IntegratorOptions;
using dicamp::core::OdeSolver;

constexpr int kMasses = 15;
constexpr int kN = 2 * kMasses;
using State = Eigen::Matrix<double, kN, 1>;

// Fixed-fixed chain, spring stiffness rising along the chain (100..240 N/m, unit masses) and
// light damping, so the step size is set by the highest mode (~30 rad/s), not a single frequency.
void chain_rhs(double /*t*/, const State& z, State& dz) {
  for (int i = 0; i < kMasses; ++i) {
    const double k_left = 100.0 + 10.0 * i;
    const double k_right = 110.0 + 10.0 * i;
    const double left = i > 0 ? z[i - 1] : 0.0;
    const double right = i + 1 < kMasses ? z[i + 1] : 0.0;
    dz[i] = z[kMasses + i];
    dz[kMasses + i] = k_left * (left - z[i]) + k_right * (right - z[i]) - 0.05 * z[kMasses + i];
  }
}

void run(benchmark::State& state, const IntegratorOptions& options) {
  OdeSolver<kN> solver(options);
  std::int64_t steps = 0, rhs = 0;
  for (auto _ : state) {
    State z = State::Zero();
    for (int i = 0; i < kMasses; ++i) z[i] = 0.01 * (i % 3 - 1);
    const auto stats = solver.integrate(chain_rhs, 0.0, 10.0, z);
    benchmark::DoNotOptimize(z.data());
    steps += stats.steps_accepted;
    rhs += stats.rhs_evaluations;
  }
  const auto n = static_cast<double>(steps);
  state.counters["steps_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  // Printed with an SI prefix: "287n" is 287 ns per step.
  state.counters["s_per_step"] =
      benchmark::Counter(n, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rhs_per_step"] = benchmark::Counter(static_cast<double>(rhs) / n);
  state.counters["steps_per_run"] = benchmark::Counter(n / static_cast<double>(state.iterations()));
}

void BM_Dopri54_N30(benchmark::State& state) {
  IntegratorOptions o;
  o.method = Integrator::dopri54;
  o.rel_tol = 1e-6;
  o.abs_tol = 1e-8;
  run(state, o);
}

void BM_Rk4_N30(benchmark::State& state) {
  IntegratorOptions o;
  o.method = Integrator::rk4;
  o.rk4_step = 1e-3;
  run(state, o);
}

BENCHMARK(BM_Dopri54_N30)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Rk4_N30)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
