// Whole-campaign projection for the reference fatigue campaign (configs/probe_fatigue.toml):
// a fixed random sample of its planned cases, each the full duration (10,000 s), run through
// the real campaign engine (TBB on all jobs, SQLite store, HDF5 result files) and the whole
// campaign's wall time projected from the plan.
//   bench_projection                                  20 cases, 2 jobs
//   DICAMP_PROJECTION_CASES=40 DICAMP_PROJECTION_JOBS=2 bench_projection
// Counters: projected_h (the whole campaign's wall time on `jobs` cores, from the sample's mean
// case time), projected_h_ci95 (its 95% half-width from the sample's spread), rtf_per_core
// (simulated seconds per case-second), bytes_per_case, projected_GB (all result files),
// sample_wall_s (the sample's own wall time), projected_post_s (configs/post_probe_fatigue.toml
// over the sample's results, scaled linearly to all cases: post reads every case once),
// case_wall_s and case_cpu_s (a case's mean wall time and the run's CPU seconds per case).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "campaign/io/campaign_store.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/post/post.hpp"
#include "campaign/run/campaign_run.hpp"
#include "tests/support/cpu_time.hpp"
#include "tests/support/sample_cases.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;

namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

void BM_ReferenceCampaignProjection(benchmark::State& state) {
  const int n_sample = env_int("DICAMP_PROJECTION_CASES", 20);
  const int jobs = env_int("DICAMP_PROJECTION_JOBS", 2);
  const CampaignPlan full =
      plan_campaign(std::string(DICAMP_SOURCE_DIR) + "/configs/probe_fatigue.toml");
  CampaignPlan sample = full;
  sample.cases.clear();
  for (std::size_t i : dicamp::test::sample_indices(full.cases.size(),
                                                    static_cast<std::size_t>(n_sample), 20261213))
    sample.cases.push_back(full.cases[i]);
  // A plan's cases are sorted by id (the engine looks them up by binary search).
  std::sort(sample.cases.begin(), sample.cases.end(),
            [](const PlannedCase& a, const PlannedCase& b) { return a.id < b.id; });
  const std::string dir =
      (fs::temp_directory_path() / ("dicamp-projection-" + std::to_string(getpid()))).string();
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir);
    RunOptions o;
    o.out_dir = dir;
    o.jobs = jobs;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = dicamp::test::process_cpu_s();
    if (run_campaign(sample, o) != 0) state.SkipWithError("a sampled case failed (see the store)");
    cpu = dicamp::test::process_cpu_s() - c0;
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  // Per-case times from the store; the projection assumes the jobs stay busy (10,000 cases on
  // 2 cores: the tail is one case out of thousands).
  CampaignStore store(dir);
  double sum = 0.0, sum2 = 0.0, simulated = 0.0;
  std::uintmax_t bytes = 0;
  std::size_t n = 0;
  for (const CaseRow& r : store.cases()) {
    std::fprintf(stderr, "  case %s  %-28s %-40s %7.1f s wall\n", r.id.c_str(), r.phases.c_str(),
                 r.levels.c_str(), r.wall_s);
    sum += r.wall_s;
    sum2 += r.wall_s * r.wall_s;
    ++n;
    if (!r.result_file.empty()) bytes += fs::file_size(fs::path(dir) / r.result_file);
  }
  for (const auto& c : sample.cases) simulated += c.duration_s + c.ramp_s;
  const double mean = sum / static_cast<double>(n);
  const double sd = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
  const double cases = static_cast<double>(full.cases.size());
  state.counters["cases_planned"] = cases;
  state.counters["sample_cases"] = static_cast<double>(n);
  state.counters["jobs"] = jobs;
  state.counters["sample_wall_s"] = wall;
  // Beside the mean case wall time (from the store), the CPU seconds per case of all the run's
  // threads (getrusage): on a shared machine the wall time counts the other work too.
  state.counters["case_wall_s"] = mean;
  state.counters["case_cpu_s"] = cpu / static_cast<double>(n);
  state.counters["rtf_per_core"] = simulated / sum;
  state.counters["projected_h"] = mean * cases / jobs / 3600.0;
  state.counters["projected_h_ci95"] =
      1.96 * sd / std::sqrt(static_cast<double>(n)) * cases / jobs / 3600.0;
  // Parallel efficiency of the sample itself: busy core-seconds over jobs x wall.
  state.counters["core_utilisation"] = sum / (jobs * wall);
  state.counters["bytes_per_case"] = static_cast<double>(bytes) / static_cast<double>(n);
  state.counters["projected_GB"] =
      static_cast<double>(bytes) / static_cast<double>(n) * cases / 1e9;
  const PostConfig post =
      read_post_config(std::string(DICAMP_SOURCE_DIR) + "/configs/post_probe_fatigue.toml");
  const auto p0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(run_post(dir, post));
  const double post_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
  state.counters["projected_post_s"] = post_s * cases / static_cast<double>(n);
  fs::remove_all(dir);
}
BENCHMARK(BM_ReferenceCampaignProjection)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
