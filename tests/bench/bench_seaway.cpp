// Ship-motion evaluation cost per query (the solver asks at millions of non-uniform times per
// case): the quintic-Hermite node table against the direct harmonic sum, N = 48 and 200.
// Queries advance like an adaptive Runge-Kutta solver: ~2 ms steps with stage offsets inside.
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

namespace {

std::vector<Harmonic> ss5_response(int n) {
  SeawayParams p;
  p.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
  p.heading_rad = deg2rad(120);
  p.speed_m_s = knots2ms(15);
  p.components = n;
  const HullParams hull;
  return ship_response(
      discretize_seaway(p),
      [&](double w, double h, double u) { return parametric_rao(hull, w, h, u); }, p.speed_m_s);
}

// Dormand-Prince stage nodes c_i, to imitate the solver's query pattern.
constexpr double kStages[] = {0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0};

void BM_MotionQueryTable(benchmark::State& state) {
  const auto h = ss5_response(static_cast<int>(state.range(0)));
  auto src = std::make_shared<HarmonicSource>(h);
  MotionEvaluator ev(src);
  double t = 0, sink = 0;
  const double step = 0.002;
  for (auto _ : state) {
    for (double c : kStages) sink += ev(t + c * step).qdd[kHeave];
    t += step;
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * 6);
  // Accuracy against the direct sum over the queried span, relative to each DOF's std.
  const ChannelMoments m = spectral_moments(h);
  double worst = 0;
  MotionEvaluator check(src);
  for (double tq = 0; tq < std::min(t, 2000.0); tq += 0.37) {
    const MotionSample a = check(tq), b = src->evaluate_exact(tq);
    for (int d = 0; d < 6; ++d)
      worst = std::max(worst, std::abs(a.q[d] - b.q[d]) / std::sqrt(m.m0[1 + d]));
  }
  state.counters["node_interval_s"] = src->node_interval();
  state.counters["max_rel_err_q"] = worst;
  state.counters["simulated_s"] = t;
}

void BM_MotionQueryDirect(benchmark::State& state) {
  const auto h = ss5_response(static_cast<int>(state.range(0)));
  const HarmonicSource src(h);
  double t = 0, sink = 0;
  const double step = 0.002;
  for (auto _ : state) {
    for (double c : kStages) sink += src.evaluate_exact(t + c * step).qdd[kHeave];
    t += step;
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations() * 6);
}

void BM_SynthesisSetup(benchmark::State& state) {
  for (auto _ : state) {
    auto h = ss5_response(static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(h.data());
  }
}

}  // namespace

BENCHMARK(BM_MotionQueryTable)->Arg(48)->Arg(200);
BENCHMARK(BM_MotionQueryDirect)->Arg(48)->Arg(200);
BENCHMARK(BM_SynthesisSetup)->Arg(48)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
