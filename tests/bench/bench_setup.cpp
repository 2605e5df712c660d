// A campaign case's set-up before its first step: reading the planned case (from memory),
// building the ship motion (seaway discretisation, RAOs, the motion window) and the simulation,
// and initial_state() (statics, then the settle on the still deck). Probe-secured cases of the
// reference campaign (configs/probe_fatigue.toml), wall and CPU time per case:
//   BM_SetupFirstOfConfiguration   the settle runs (an empty settle cache)
//   BM_SetupLaterOfConfiguration   the settle comes from the cache, as for a later case of the
//                                  same configuration, air and ship sample at t = 0 (the same
//                                  case run again, e.g. a record extended; target < 20 ms)
//   BM_SettleSharingInReference    how many of the reference campaign's cases could share a
//                                  settle: distinct configurations, and configurations with
//                                  their air velocity (the exact key also holds the signs of the
//                                  zero pose at t = 0, which differ from seaway to seaway)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "campaign/config/case_config.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/shared_settle.hpp"
#include "tests/support/cpu_time.hpp"

using namespace dicamp;

namespace {

const campaign::CampaignPlan& reference_plan() {
  static const campaign::CampaignPlan plan =
      campaign::plan_campaign(std::string(DICAMP_SOURCE_DIR) + "/configs/probe_fatigue.toml");
  return plan;
}

// A fixed spread of the plan's cases (every phase, sea state and heading appear among them).
std::vector<const campaign::PlannedCase*> sample_cases(std::size_t n) {
  const auto& cases = reference_plan().cases;
  std::vector<const campaign::PlannedCase*> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(&cases[(i * 7919) % cases.size()]);
  return out;
}

struct SetupTimes {
  double wall_s = 0.0, cpu_s = 0.0, settle_wall_s = 0.0;
};

// One case's set-up through `cache`; the time of initial_state() alone in settle_wall_s.
void set_up(const campaign::PlannedCase& c, std::shared_ptr<core::SettleCache> cache,
            SetupTimes& t) {
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = test::thread_cpu_s();
  const campaign::CaseSpec spec = campaign::read_planned_case(reference_plan(), c);
  campaign::PreparedCase pc = campaign::prepare_case(spec);
  campaign::share_settle(spec, *pc.simulation, std::move(cache));
  const auto w1 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(pc.simulation->initial_state());
  const auto w2 = std::chrono::steady_clock::now();
  t.cpu_s += test::thread_cpu_s() - c0;
  t.wall_s += std::chrono::duration<double>(w2 - w0).count();
  t.settle_wall_s += std::chrono::duration<double>(w2 - w1).count();
}

void report(benchmark::State& state, const SetupTimes& t, std::size_t cases) {
  const double n = static_cast<double>(cases) * static_cast<double>(state.iterations());
  state.counters["setup_ms"] = 1e3 * t.wall_s / n;
  state.counters["setup_cpu_ms"] = 1e3 * t.cpu_s / n;
  state.counters["initial_state_ms"] = 1e3 * t.settle_wall_s / n;
}

constexpr std::size_t kSample = 8;

void BM_SetupFirstOfConfiguration(benchmark::State& state) {
  const auto cases = sample_cases(kSample);
  SetupTimes t;
  // Untimed: what a process finds once (the sea states' energy bands), not once per case.
  for (const auto* c : cases) set_up(*c, std::make_shared<core::SettleCache>(), t);
  t = {};
  for (auto _ : state)
    for (const auto* c : cases) set_up(*c, std::make_shared<core::SettleCache>(), t);
  report(state, t, cases.size());
}
BENCHMARK(BM_SetupFirstOfConfiguration)->Iterations(3)->Unit(benchmark::kMillisecond);

void BM_SetupLaterOfConfiguration(benchmark::State& state) {
  const auto cases = sample_cases(kSample);
  auto cache = std::make_shared<core::SettleCache>();
  SetupTimes warm;
  for (const auto* c : cases) set_up(*c, cache, warm);  // the first case of each configuration
  SetupTimes t;
  for (auto _ : state)
    for (const auto* c : cases) set_up(*c, cache, t);
  report(state, t, cases.size());
  state.counters["cache_hits"] = static_cast<double>(cache->hits());
}
BENCHMARK(BM_SetupLaterOfConfiguration)->Iterations(3)->Unit(benchmark::kMillisecond);

// The key's configuration part from the parameters, the rest from what the simulation adds:
// the air velocity over the deck (the ramp-in makes the ship's pose at t = 0 the same for all).
void BM_SettleSharingInReference(benchmark::State& state) {
  std::size_t cases = 0, configurations = 0, settles = 0;
  for (auto _ : state) {
    std::set<std::string> config_keys, settle_keys;
    for (const auto& c : reference_plan().cases) {
      const campaign::CaseSpec spec = campaign::read_planned_case(reference_plan(), c);
      const core::Simulation sim(spec.aircraft, spec.sim, nullptr, spec.fixed_pose);
      std::string key = campaign::settle_configuration_key(spec.parameters);
      config_keys.insert(key);
      const core::Vec3 air = sim.context().air_velocity_E;
      key.append(reinterpret_cast<const char*>(air.data()), sizeof(double) * 3);
      settle_keys.insert(key);
    }
    cases = reference_plan().cases.size();
    configurations = config_keys.size();
    settles = settle_keys.size();
  }
  state.counters["cases"] = static_cast<double>(cases);
  state.counters["configurations"] = static_cast<double>(configurations);
  state.counters["distinct_settles"] = static_cast<double>(settles);
}
BENCHMARK(BM_SettleSharingInReference)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
