// Rank 0's capacity and the resume check at scale (issue 13), measured on the real `dicamp run`.
//   bench_dispatch
// BM_DispatchNullCases/R/J: a campaign of 21,600 cases run by `mpirun -np R dicamp run -j J`
//   with DICAMP_NULL_CASES=1 (nothing computed; every case recorded failed "not computed"), so
//   what is measured is rank 0 alone: handing out ids, answering requests, committing reports.
//   Counters: cases_per_s (from the first id handed out to the last report, as rank 0 prints
//   it), rank0_cpu_us_per_case (CPU of rank 0's dispatching thread per case), load1 (the
//   machine's 1-minute load average before the run: R ranks oversubscribe a 2-core machine).
// BM_Resume100k: a finished campaign of 101,520 cases (store rows done, one small result file
//   each, written through the store API), then `dicamp run` on it again: resume_s is the wall
//   time of that command (plan, store sync, the resume check of every result, adoption) until
//   it would hand out its first case; cpu_s its CPU time. /1 = with --verify (every file read
//   and checksummed; these files are small, real ones ~50 kB, so that figure is a floor).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/plan/campaign_plan.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;

namespace {

std::string axis(const std::string& name, const std::string& key, int n, double step,
                 double first) {
  std::string v, p;
  for (int i = 0; i < n; ++i) {
    char b[64];
    std::snprintf(b, sizeof b, "%s%.6f", i ? ", " : "", first + step * i);
    v += b;
    std::snprintf(b, sizeof b, "%s%.17g", i ? ", " : "", 1.0 / n);
    p += b;
  }
  return "[[axis]]\nname = \"" + name + "\"\nkey = \"" + key + "\"\nvalues = [" + v + "]\np = [" +
         p + "]\n";
}

// 72 headings x 30 speeds x `durations` case durations.
std::string write_campaign(const std::string& dir, int durations) {
  fs::create_directories(dir);
  const std::string src = DICAMP_SOURCE_DIR;
  const std::string text =
      "[campaign]\nname = \"dispatch\"\nseed = 7\n[template.case]\naircraft = \"" + src +
      "/configs/aircraft/helo_10t.toml\"\nship = \"" + src +
      "/configs/ships/frigate_3200t.toml\"\nduration_s = 1.0\nramp_s = 0.5\n"
      "[template.motion]\nkind = \"seaway\"\nsea_state = \"5\"\nheading_deg = 0.0\ncomponents = "
      "10\n" +
      axis("heading", "motion.heading_deg", 72, 5.0, 0.0) +
      axis("speed", "motion.speed_kn", 30, 1.0, 0.0) +
      axis("duration", "case.duration_s", durations, 0.01, 1.0);
  std::ofstream(dir + "/c.toml") << text;
  return dir + "/c.toml";
}

double load1() {
  double l[1] = {0};
  return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

// Runs `cmd` through the shell; returns its wall time and (via cpu) its children's CPU time.
double timed(const std::string& cmd, double& cpu) {
  rusage before{}, after{};
  getrusage(RUSAGE_CHILDREN, &before);
  const auto t0 = std::chrono::steady_clock::now();
  if (std::system(cmd.c_str()) != 0) cpu = -1.0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  getrusage(RUSAGE_CHILDREN, &after);
  auto sec = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  if (cpu >= 0)
    cpu = sec(after.ru_utime) - sec(before.ru_utime) + sec(after.ru_stime) - sec(before.ru_stime);
  return wall;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}

void BM_DispatchNullCases(benchmark::State& state) {
  const int ranks = static_cast<int>(state.range(0)), jobs = static_cast<int>(state.range(1));
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    state.SkipWithError("mpirun not installed");
    return;
  }
  const std::string dir =
      (fs::temp_directory_path() / ("dicamp-dispatch-" + std::to_string(getpid()))).string();
  const std::string campaign = write_campaign(dir, 10);
  double rate = 0, cpu_per_case = 0, load = 0;
  for (auto _ : state) {
    fs::remove_all(dir + "/out");
    load = load1();
    double cpu = 0;
    timed("DICAMP_NULL_CASES=1 mpirun --allow-run-as-root --oversubscribe --bind-to none -np " +
              std::to_string(ranks) + " '" + DICAMP_EXE + "' run '" + campaign + "' --out '" + dir +
              "/out' -j " + std::to_string(jobs) + " > '" + dir + "/log' 2>/dev/null",
          cpu);
    const std::string log = slurp(dir + "/log");
    std::smatch m;
    if (!std::regex_search(
            log, m,
            std::regex("rank 0: (\\d+) cases handed out, the last reported ([0-9.]+) s after "
                       "the first went out \\((\\d+) cases/s\\); its dispatching thread used "
                       "([0-9.]+) s of CPU"))) {
      state.SkipWithError(("no rank 0 line in the run's output: " + log).c_str());
      break;
    }
    rate = std::stod(m[3]);
    cpu_per_case = 1e6 * std::stod(m[4]) / std::stod(m[1]);
  }
  state.counters["cases_per_s"] = rate;
  state.counters["rank0_cpu_us_per_case"] = cpu_per_case;
  state.counters["load1"] = load;
  fs::remove_all(dir);
}
BENCHMARK(BM_DispatchNullCases)
    ->Args({4, 1})
    ->Args({8, 2})
    ->Args({16, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

void BM_Resume100k(benchmark::State& state) {
  const bool verify = state.range(0) != 0;
  const std::string dir =
      (fs::temp_directory_path() / ("dicamp-resume-" + std::to_string(getpid()))).string();
  fs::remove_all(dir);
  const std::string campaign = write_campaign(dir, 47);
  const std::string out = dir + "/out";
  {
    const CampaignPlan plan = plan_campaign(campaign);
    fs::create_directories(out + "/cases");
    CampaignStore store(out);
    store.sync(plan);
    std::vector<FinishedCase> done;
    for (const PlannedCase& c : plan.cases) {
      const std::string rel = "cases/" + c.id + ".h5", body = "result of " + c.id + "\n";
      std::ofstream(out + "/" + rel) << body;
      done.push_back({c.id, true, "completed", "", 1.0, rel, bytes_checksum(body)});
    }
    store.mark_running_many([&] {
      std::vector<std::string> ids;
      for (const auto& c : plan.cases) ids.push_back(c.id);
      return ids;
    }());
    store.finish_many(done);
    state.counters["cases"] = static_cast<double>(plan.cases.size());
  }
  double wall = 0, cpu = 0, load = 0;
  for (auto _ : state) {
    load = load1();
    cpu = 0;
    std::string cmd("'");
    cmd.append(DICAMP_EXE)
        .append("' run '")
        .append(campaign)
        .append("' --out '")
        .append(out)
        .append("' -j 1");
    cmd.append(verify ? " --verify" : "")
        .append(" > '")
        .append(dir)
        .append("/log' 2>&1");  // append: GCC 12 -Wrestrict false positive on operator+
    wall = timed(cmd, cpu);
    if (cpu < 0 || slurp(dir + "/log").find("ran 0 cases") == std::string::npos) {
      state.SkipWithError(("the resume ran cases or failed: " + slurp(dir + "/log")).c_str());
      break;
    }
  }
  state.counters["resume_s"] = wall;
  state.counters["cpu_s"] = cpu;
  state.counters["load1"] = load;
  fs::remove_all(dir);
}
BENCHMARK(BM_Resume100k)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
