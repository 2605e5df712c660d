// Record length by convergence (campaign.record_length) on the reference campaign: a random
// sample of configs/probe_fatigue.toml's cases run at the full 10,000 s and with converged
// record lengths (the same cases: a converged case keeps its fixed twin's wave seed), one case
// thread each, then post (configs/post_probe_fatigue.toml) on both. Reports the mean stopping
// length, the simulated seconds saved and the per-hotspot design-life damage of the sample with
// each length. Takes minutes of CPU (the fixed runs: ~20 s CPU per case).
//   bench_record_length                         8 cases, the settings below
//   DICAMP_RL_CASES=6 DICAMP_RL_SN_SLOPE=5 DICAMP_RL_TOLERANCE=0.1 bench_record_length
// (also DICAMP_RL_BLOCK_S, _MIN_S, _CONFIDENCE, _CHANNELS, _SEED: the sample's seed). The
// default slope 6 is the first slope of post_probe_fatigue.toml's curves.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/post/post.hpp"
#include "campaign/run/campaign_run.hpp"

namespace fs = std::filesystem;
using namespace dicamp::campaign;
namespace rs = result_schema;

namespace {

const std::string kRoot = DICAMP_SOURCE_DIR;

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

double load_average() {
  double l = 0.0;
  std::ifstream("/proc/loadavg") >> l;
  return l;
}

// probe_fatigue.toml with absolute file names and the record-length table, in `dir`.
std::string converged_campaign(const std::string& dir) {
  std::string t = slurp(kRoot + "/configs/probe_fatigue.toml");
  for (const std::string f : {"aircraft/helo_10t.toml", "ships/frigate_3200t.toml"}) {
    const std::string q = "\"" + f + "\"";
    t.replace(t.find(q), q.size(), "\"" + kRoot + "/configs/" + f + "\"");
  }
  t += "\n[campaign.record_length]\nmode = \"converged\"\nblock_s = " +
       env_or("DICAMP_RL_BLOCK_S", "500.0") + "\nmin_s = " + env_or("DICAMP_RL_MIN_S", "5000.0") +
       "\ntolerance = " + env_or("DICAMP_RL_TOLERANCE", "0.1") +
       "\nconfidence = " + env_or("DICAMP_RL_CONFIDENCE", "0.95") +
       "\nsn_slope = " + env_or("DICAMP_RL_SN_SLOPE", "6.0") + "\nchannels = \"" +
       env_or("DICAMP_RL_CHANNELS", "") + "\"\n";
  const std::string path = dir + "/probe_fatigue_converged.toml";
  std::ofstream(path) << t;
  return path;
}

// The plan less every case not in `keep` (wave seeds), in the plan's order.
CampaignPlan sample_of(const CampaignPlan& plan, const std::set<std::uint64_t>& keep) {
  CampaignPlan p = plan;
  p.cases.clear();
  for (const auto& c : plan.cases)
    if (keep.count(c.wave_seed)) p.cases.push_back(c);
  return p;
}

double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

std::map<std::uint64_t, const CaseFacts*> by_seed(const PostResult& r) {
  std::map<std::uint64_t, const CaseFacts*> m;
  for (const auto& c : r.cases) {
    H5Reader h(c.file);
    m[static_cast<std::uint64_t>(h.attr_int("/", rs::kWaveSeed.name))] = &c;
  }
  return m;
}

void BM_RecordLengthSaving(benchmark::State& state) {
  const std::string dir =
      (fs::temp_directory_path() / ("dicamp-bench-rl-" + std::to_string(getpid()))).string();
  fs::create_directories(dir);
  const int n = std::stoi(env_or("DICAMP_RL_CASES", "8"));
  const CampaignPlan fixed_plan = plan_campaign(kRoot + "/configs/probe_fatigue.toml");
  const CampaignPlan conv_plan = plan_campaign(converged_campaign(dir));
  std::mt19937_64 rng(std::stoull(env_or("DICAMP_RL_SEED", "15")));
  std::set<std::uint64_t> keep;
  while (static_cast<int>(keep.size()) < n)
    keep.insert(fixed_plan.cases[rng() % fixed_plan.cases.size()].wave_seed);
  const PostConfig post = read_post_config(kRoot + "/configs/post_probe_fatigue.toml");
  const double load0 = load_average();
  double cpu_fixed = 0.0, cpu_conv = 0.0;
  for (auto _ : state) {
    fs::remove_all(dir + "/fixed");
    fs::remove_all(dir + "/conv");
    RunOptions o;
    o.jobs = 1;
    o.out_dir = dir + "/fixed";
    double c0 = cpu_s();
    run_campaign(sample_of(fixed_plan, keep), o);
    cpu_fixed = cpu_s() - c0;
    o.out_dir = dir + "/conv";
    c0 = cpu_s();
    run_campaign(sample_of(conv_plan, keep), o);
    cpu_conv = cpu_s() - c0;
  }
  const PostResult pf = run_post(dir + "/fixed", post), pc = run_post(dir + "/conv", post);
  // The damage the monitor estimates: one slope (sn_slope), no cut-off, on the derived hotspots.
  const std::string m_post = dir + "/post_single_slope.toml";
  std::ofstream(m_post)
      << "[[sn_curve]]\nname = \"m\"\nform = \"basquin\"\nstress_pa = 700.0e6\n"
         "cycles = 1.0e4\nslopes = ["
      << env_or("DICAMP_RL_SN_SLOPE", "6.0")
      << "]\ntail = \"extrapolate\"\n"
         "[[hotspot]]\nname = \"outer_housing\"\nchannel = \"hotspot.outer_housing\"\n"
         "sn_curve = \"m\"\nmean_stress = { rule = \"none\" }\n"
         "[[hotspot]]\nname = \"claw_ring_ball\"\nchannel = \"hotspot.claw_ring_ball\"\n"
         "sn_curve = \"m\"\nmean_stress = { rule = \"none\" }\n";
  const PostConfig single = read_post_config(m_post);
  const PostResult sf = run_post(dir + "/fixed", single), sc = run_post(dir + "/conv", single);
  for (std::size_t k = 0; k < sf.hotspots.size(); ++k) {
    const double df = sf.hotspots[k].life.damage, dc = sc.hotspots[k].life.damage;
    std::printf("single-slope hotspot %-14s sample damage fixed %.4e converged %.4e (%+.1f%%)\n",
                sf.hotspots[k].name.c_str(), df, dc, df > 0 ? 100.0 * (dc - df) / df : 0.0);
  }
  const auto mf = by_seed(pf), mc = by_seed(pc);
  std::printf("%-18s %-40s %9s %9s  %s\n", "case", "levels", "record_s", "converged",
              "damage conv/fixed per hotspot");
  double stop_sum = 0.0, max_s = 0.0;
  // What-if: the stop each tolerance at or above the run's would have given, from the judged
  // boundaries' widest relative half-widths (the first boundary at or below it).
  const std::vector<double> what_if{0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5};
  std::vector<double> what_if_sum(what_if.size(), 0.0);
  for (const auto& [seed, f] : mf) {
    const CaseFacts* c = mc.at(seed);
    H5Reader h(c->file);
    const double rec = h.attr_double(rs::kRlRecordS.object, rs::kRlRecordS.name);
    max_s = h.attr_double(rs::kRlMaxS.object, rs::kRlMaxS.name);
    std::vector<double> at, hw;
    if (h.exists(rs::kRlJudgedAt.path)) {
      at = h.read_doubles(rs::kRlJudgedAt.path);
      hw = h.read_doubles(rs::kRlHistory.path);
    }
    for (std::size_t k = 0; k < what_if.size(); ++k) {
      double stop = max_s;
      for (std::size_t i = 0; i < at.size(); ++i)
        if (hw[i] <= what_if[k]) {
          stop = at[i];
          break;
        }
      what_if_sum[k] += stop;
    }
    std::printf("  judged: ");
    for (std::size_t i = 0; i < at.size(); ++i) std::printf("%.0f:%.2f ", at[i], hw[i]);
    std::printf("\n");
    stop_sum += rec;
    std::printf("%-18s %-40s %9.0f %9lld ", f->id.c_str(), f->levels.substr(0, 40).c_str(), rec,
                static_cast<long long>(h.attr_int(rs::kRlConverged.object, rs::kRlConverged.name)));
    for (std::size_t k = 0; k < f->damage_life.size(); ++k)
      std::printf(" %.3f", f->damage_life[k] > 0 ? c->damage_life[k] / f->damage_life[k] : 0.0);
    std::printf("\n");
  }
  double worst = 0.0;
  for (std::size_t k = 0; k < pf.hotspots.size(); ++k) {
    const double df = pf.hotspots[k].life.damage, dc = pc.hotspots[k].life.damage;
    const double rel = df > 0 ? (dc - df) / df : 0.0;
    worst = std::max(worst, std::abs(rel));
    // The fixed sample's own 95% interval from its records' scatter (post's
    // damage_half_width_95): a converged damage within it is as good as another draw of seeds.
    const double hw = pf.hotspots[k].life_interval.half_width;
    std::printf(
        "post_probe_fatigue hotspot %-20s sample damage fixed %.4e (+-%.0f%% at 95%%) converged "
        "%.4e (%+.1f%%, %s the fixed sample's interval; converged +-%.0f%%)\n",
        pf.hotspots[k].name.c_str(), df, df > 0 ? 100.0 * hw / df : 0.0, dc, 100.0 * rel,
        std::abs(dc - df) <= hw ? "within" : "OUTSIDE",
        dc > 0 ? 100.0 * pc.hotspots[k].life_interval.half_width / dc : 0.0);
  }
  // What a campaign-level allocation could save: each case's record length set so that the
  // sample's design-life damage keeps the fixed run's variance, the least total seconds
  // (Neyman's allocation [COCHRAN77 5.5]: T_i proportional to the case's damage sd at the
  // fixed length, clamped to [t_min, the fixed length]). An oracle figure: the sd come from the
  // full 10,000 s records, which a real rule would have to estimate from a shorter pilot.
  for (const double t_min : {1000.0, 5000.0}) {
    std::vector<double> t_case(pf.cases.size(), t_min);
    for (std::size_t k = 0; k < pf.hotspots.size(); ++k) {
      double v_total = 0.0;
      for (const CaseFacts& c : pf.cases) v_total += c.damage_variance_life[k];
      if (!(v_total > 0.0)) continue;
      auto allocation = [&](double scale, std::vector<double>& t) {
        double v = 0.0;
        for (std::size_t i = 0; i < pf.cases.size(); ++i) {
          const CaseFacts& c = pf.cases[i];
          t[i] = std::clamp(scale * std::sqrt(c.damage_variance_life[k]), t_min, c.record_s);
          v += c.damage_variance_life[k] * c.record_s / t[i];
        }
        return v;
      };
      std::vector<double> t(pf.cases.size());
      double lo = 0.0, hi = 1.0;
      while (allocation(hi, t) > v_total * (1.0 + 1e-9)) hi *= 2.0;
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (allocation(mid, t) > v_total * (1.0 + 1e-9) ? lo : hi) = mid;
      }
      allocation(hi, t);
      double sum = 0.0, full = 0.0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        sum += t[i], full += pf.cases[i].record_s;
        t_case[i] = std::max(t_case[i], t[i]);
      }
      std::printf(
          "campaign-level allocation, t_min %.0f s, hotspot %-20s: %.1f%% of the fixed "
          "seconds at the fixed run's precision\n",
          t_min, pf.hotspots[k].name.c_str(), 100.0 * sum / full);
    }
    double sum = 0.0, full = 0.0;
    for (std::size_t i = 0; i < t_case.size(); ++i) sum += t_case[i], full += pf.cases[i].record_s;
    std::printf(
        "campaign-level allocation, t_min %.0f s, every hotspot at once: %.1f%% of the "
        "fixed seconds\n",
        t_min, 100.0 * sum / full);
  }
  const double mean_stop = stop_sum / static_cast<double>(mf.size());
  const double run_tolerance = std::stod(env_or("DICAMP_RL_TOLERANCE", "0.1"));
  for (std::size_t k = 0; k < what_if.size(); ++k)
    if (what_if[k] >= run_tolerance)  // below it the judged history ends too soon to tell
      std::printf("tolerance %.2f would stop at %.0f s on average\n", what_if[k],
                  what_if_sum[k] / static_cast<double>(mf.size()));
  std::printf(
      "mean stop %.0f s of %.0f s: %.1f%% of simulated seconds saved; CPU %.0f s fixed, "
      "%.0f s converged; load %.1f -> %.1f\n",
      mean_stop, max_s, 100.0 * (1.0 - mean_stop / max_s), cpu_fixed, cpu_conv, load0,
      load_average());
  state.counters["mean_stop_s"] = mean_stop;
  state.counters["saved_fraction"] = 1.0 - mean_stop / max_s;
  state.counters["worst_damage_rel_diff"] = worst;
  state.counters["cpu_fixed_s"] = cpu_fixed;
  state.counters["cpu_converged_s"] = cpu_conv;
  fs::remove_all(dir);
}
BENCHMARK(BM_RecordLengthSaving)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
