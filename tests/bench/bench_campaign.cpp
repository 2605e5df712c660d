// Campaign engine throughput and per-case overhead.
//   bench_campaign --benchmark_filter=Throughput   cases/s with 1 and 2 threads (target >= 1.8x),
//                                                  wall and CPU (getrusage) ms per case
//   bench_campaign --benchmark_filter=Overhead     planning, store and HDF5 time per case
//                                                  (target < 5 ms together)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "campaign/config/case_config.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/campaign_run.hpp"
#include "tests/support/cpu_time.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

std::string scratch(const std::string& name) {
  const std::string d =
      (fs::temp_directory_path() / ("dicamp-bench-" + std::to_string(getpid()) + "-" + name))
          .string();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// n headings x 2 speeds, each case `duration_s` long.
std::string write_campaign(const std::string& dir, int n, double duration_s) {
  std::string h, p;
  for (int i = 0; i < n; ++i) {
    h += (i ? ", " : "") + std::to_string(i);
    char b[32];
    std::snprintf(b, sizeof b, "%s%.17g", i ? ", " : "", 1.0 / n);
    p += b;
  }
  const std::string path = dir + "/bench.toml";
  std::ofstream(path) << "[campaign]\nname = \"bench\"\nfatigue_channels = \"gear.*.oleo.force\"\n"
                         "[template.case]\naircraft = \""
                      << kRoot
                      << "/configs/aircraft/helo_10t.toml\"\n"
                         "ship = \""
                      << kRoot << "/configs/ships/frigate_3200t.toml\"\nduration_s = " << duration_s
                      << "\nramp_s = 1.0\n[template.motion]\nkind = \"seaway\"\nsea_state = \"5\"\n"
                         "heading_deg = 0.0\ncomponents = 50\n"
                         "[[axis]]\nname = \"heading\"\nkey = \"motion.heading_deg\"\nvalues = ["
                      << h << "]\np = [" << p
                      << "]\n[[axis]]\nname = \"speed\"\nkey = \"motion.speed_kn\"\n"
                         "values = [5, 15]\np = [0.5, 0.5]\n";
  return path;
}

void BM_Throughput(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const std::string dir = scratch("throughput");
  const CampaignPlan plan = plan_campaign(write_campaign(dir, 12, 12.0));  // 24 cases
  double cpu = 0.0, wall = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir + "/out");
    RunOptions o;
    o.out_dir = dir + "/out";
    o.jobs = jobs;
    const double c0 = dicamp::test::process_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(run_campaign(plan, o));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += dicamp::test::process_cpu_s() - c0;
  }
  const double cases = static_cast<double>(plan.cases.size()) * state.iterations();
  state.counters["cases_per_s"] = benchmark::Counter(cases, benchmark::Counter::kIsRate);
  // Per case: the run's wall time over its cases and the CPU time of all its threads.
  state.counters["wall_ms_per_case"] = 1e3 * wall / cases;
  state.counters["cpu_ms_per_case"] = 1e3 * cpu / cases;
  fs::remove_all(dir);
}
BENCHMARK(BM_Throughput)->Arg(1)->Arg(2)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

// Planning (expansion, hashing, validation of the covering set) per case.
void BM_OverheadPlanPerCase(benchmark::State& state) {
  const std::string dir = scratch("plan");
  const std::string path = write_campaign(dir, 50, 1.0);  // 100 cases
  for (auto _ : state) benchmark::DoNotOptimize(plan_campaign(path));
  state.SetItemsProcessed(state.iterations() * 100);  // cases planned per second
  fs::remove_all(dir);
}
BENCHMARK(BM_OverheadPlanPerCase)->Unit(benchmark::kMillisecond);

// Store: the two transactions of a case (running, then done with file and checksum).
void BM_OverheadStorePerCase(benchmark::State& state) {
  const std::string dir = scratch("store");
  const CampaignPlan plan = plan_campaign(write_campaign(dir, 50, 1.0), {.validate = false});
  CampaignStore store(dir);
  store.sync(plan);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::string& id = plan.cases[i++ % plan.cases.size()].id;
    store.mark_running_many({id});
    store.mark_finished(id, true, "completed", "", 1.0, "cases/" + id + ".h5",
                        "fnv1a64:0123456789abcdef");
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_OverheadStorePerCase)->Unit(benchmark::kMillisecond);

// Result file: run_planned_case (read case, prepare, simulate, turning points, HDF5 write,
// fsync + rename, checksum) minus the bare simulation of the same case.
void BM_OverheadCaseFileAndSetup(benchmark::State& state) {
  const std::string dir = scratch("case");
  const CampaignPlan plan = plan_campaign(write_campaign(dir, 2, 2.0), {.validate = false});
  const PlannedCase& c = plan.cases.front();
  fs::create_directories(dir + "/cases");
  double sim_only = 0.0, setup = 0.0, full = 0.0, full_cpu = 0.0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    {
      CaseSpec spec = read_planned_case(plan, c);
      PreparedCase pc = prepare_case(spec);
      auto t1 = std::chrono::steady_clock::now();
      setup += std::chrono::duration<double>(t1 - t0).count();
      benchmark::DoNotOptimize(pc.simulation->run(nullptr));
      sim_only += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    t0 = std::chrono::steady_clock::now();
    const double c0 = dicamp::test::thread_cpu_s();
    benchmark::DoNotOptimize(run_planned_case(plan, c, dir, nullptr));
    full_cpu += dicamp::test::thread_cpu_s() - c0;
    full += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // overhead: what run_planned_case adds to reading, preparing (motion synthesis) and
  // simulating the case: turning points, HDF5 writing, fsync + rename, checksum.
  state.counters["overhead_ms"] =
      1e3 * (full - setup - sim_only) / static_cast<double>(state.iterations());
  state.counters["setup_ms"] = 1e3 * setup / static_cast<double>(state.iterations());
  state.counters["simulation_ms"] = 1e3 * sim_only / static_cast<double>(state.iterations());
  // The whole run_planned_case, wall and CPU (this thread's: the case runs on it).
  state.counters["case_ms"] = 1e3 * full / static_cast<double>(state.iterations());
  state.counters["case_cpu_ms"] = 1e3 * full_cpu / static_cast<double>(state.iterations());
  fs::remove_all(dir);
}
BENCHMARK(BM_OverheadCaseFileAndSetup)->Iterations(20)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
