// Solver core cost: real-time factor (simulated seconds per CPU second, one core) of the
// reference helicopter on the frigate's deck in sea state 5, steps per simulated second, RHS
// evaluations per step, heap allocations per step (must be 0), and the cost of one right-hand
// side evaluation. `Campaign` runs at the reference fatigue campaign's solver settings
// (force-element stations, rel_tol 1e-4, abs_tol 1e-6).
#include <benchmark/benchmark.h>

#include "campaign/config/case_config.hpp"
#include "core/simulation.hpp"
#include "tests/support/count_allocations.hpp"

using namespace dicamp;

namespace {

void run_case(benchmark::State& state, const std::string& file, bool massless, double rtol = 1e-6,
              double atol = 1e-8) {
  campaign::CaseSpec spec =
      campaign::load_case_file(std::string(DICAMP_SOURCE_DIR) + "/configs/cases/" + file);
  spec.sim.massless_stations = massless;
  spec.sim.integrator.rel_tol = rtol;
  spec.sim.integrator.abs_tol = atol;
  spec.sim.duration_s = 120.0;
  spec.sim.ramp_s = 10.0;
  campaign::PreparedCase pc = campaign::prepare_case(spec);
  double simulated = 0, steps = 0, rhs = 0, allocs_per_step = 0;
  for (auto _ : state) {
    test::AllocationCounter a;
    const auto s = pc.simulation->run();
    const auto n = a.count();
    // A second, longer run: the difference in allocations over the difference in steps is the
    // per-step figure, independent of the fixed set-up allocations.
    state.PauseTiming();
    spec.sim.duration_s = 240.0;
    campaign::PreparedCase longer = campaign::prepare_case(spec);
    test::AllocationCounter b;
    const auto s2 = longer.simulation->run();
    allocs_per_step =
        static_cast<double>(b.count() - n) /
        static_cast<double>(s2.integration.steps_accepted - s.integration.steps_accepted);
    spec.sim.duration_s = 120.0;
    state.ResumeTiming();
    simulated += s.simulated_s;
    steps += static_cast<double>(s.integration.steps_accepted);
    rhs += static_cast<double>(s.integration.rhs_evaluations);
  }
  state.counters["real_time_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["steps_per_sim_s"] = steps / simulated;
  state.counters["rhs_per_step"] = rhs / steps;
  state.counters["allocs_per_step"] = allocs_per_step;
  state.counters["rhs_evaluations"] =
      benchmark::Counter(rhs, benchmark::Counter::kIsRate);  // per s
}

// One right-hand side evaluation at a state of the running probe case (mid-run, ship moving).
void rhs_cost(benchmark::State& state, bool massless) {
  campaign::CaseSpec spec =
      campaign::load_case_file(std::string(DICAMP_SOURCE_DIR) + "/configs/cases/ss5_probe.toml");
  spec.sim.massless_stations = massless;
  spec.sim.duration_s = 30.0;
  campaign::PreparedCase pc = campaign::prepare_case(spec);
  const auto s = pc.simulation->run();
  const core::DynamicsContext& ctx = pc.simulation->context();
  core::DynamicsWorkspace ws = pc.simulation->workspace();  // warm from the run, kept warm below
  core::State dx;
  double t = s.simulated_s;
  for (auto _ : state) {
    core::evaluate_dynamics(ctx, ws, t, s.final_state, dx);
    benchmark::DoNotOptimize(dx);
    t += 1e-4;  // moves the ship a little, as the stages of a step do
  }
}
void BM_RhsMassless(benchmark::State& state) { rhs_cost(state, true); }
void BM_RhsUnsprungMass(benchmark::State& state) { rhs_cost(state, false); }

void BM_UnsecuredSS5(benchmark::State& state) { run_case(state, "ss5_unsecured.toml", false); }
void BM_ProbeSecuredSS5(benchmark::State& state) { run_case(state, "ss5_probe.toml", false); }
void BM_ProbeSecuredSS5Massless(benchmark::State& state) {
  run_case(state, "ss5_probe.toml", true);
}
void BM_ProbeSecuredSS5Campaign(benchmark::State& state) {
  run_case(state, "ss5_probe.toml", true, 1e-4, 1e-6);
}

}  // namespace

BENCHMARK(BM_UnsecuredSS5)->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK(BM_ProbeSecuredSS5)->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK(BM_ProbeSecuredSS5Massless)->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK(BM_ProbeSecuredSS5Campaign)->Unit(benchmark::kSecond)->Iterations(3);
BENCHMARK(BM_RhsMassless);
BENCHMARK(BM_RhsUnsprungMass);
BENCHMARK_MAIN();
