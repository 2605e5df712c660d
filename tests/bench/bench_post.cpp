// Post-processing throughput: `run_post` over a synthetic 10,000-case output folder (two
// channels of ~2,000 turning points each, the layout write_result produces), with two spectra,
// three hotspots (Soderberg, degraded two-slope S-N) and a polar grid. The folder is built once
// (about 40 s: 10k HDF5 files) in $DICAMP_BENCH_POST_DIR or out/bench_post and reused.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/post/post.hpp"

namespace fs = std::filesystem;
using namespace dicamp;

namespace {

constexpr int kCases = 10000, kPoints = 2000;

std::string folder() {
  if (const char* d = std::getenv("DICAMP_BENCH_POST_DIR")) return d;
  return std::string(DICAMP_SOURCE_DIR) + "/out/bench_post";
}

// Turning points of a narrow-band random-like load: alternating peaks and valleys.
std::vector<double> history(std::uint64_t seed, double mean, double scale) {
  std::vector<double> x(kPoints);
  std::uint64_t s = seed * 0x9E3779B97F4A7C15ull + 1;
  for (int i = 0; i < kPoints; ++i) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    const double u = static_cast<double>(s >> 11) / 9007199254740992.0;
    const double a = scale * std::sqrt(-2.0 * std::log(1.0 - u));  // Rayleigh amplitude
    x[static_cast<std::size_t>(i)] = mean + (i % 2 ? -a : a);
  }
  return x;
}

void build_folder(const std::string& dir) {
  if (fs::exists(dir + "/complete_2")) return;
  fs::remove_all(dir);
  fs::create_directories(dir + "/cases");
  const char* ss[] = {"3", "4", "5"};
  for (int k = 0; k < kCases; ++k) {
    char id[20];
    std::snprintf(id, sizeof id, "%016x", k);
    campaign::H5Writer h5(dir + "/cases/" + id + ".h5");
    const double w = 1.0 / kCases;
    h5.set_attr("/", "campaign", "bench_post");
    h5.set_attr("/", "weight", w);
    h5.set_attr("/", "cycles_per_year", w * 480.0);
    h5.set_attr("/", "cycles_design_life", w * 12000.0);
    h5.set_attr("/", "exposure_s_per_cycle", w * 1200.0);
    h5.set_attr("/", "levels", "synthetic");
    char toml[200];
    std::snprintf(toml, sizeof toml,
                  "[motion]\nsea_state = \"%s\"\nheading_deg = %d\nspeed_kn = %d\n", ss[k % 3],
                  (k / 3) % 13 * 15, (k / 39) % 7 * 5);
    h5.write_strings("/inputs/case_toml", {toml});
    campaign::result_schema::ResultCase rc;  // what post reads of the case
    rc.id = id;
    rc.weight = w;
    rc.exposure_s_per_cycle = w * 1200.0;
    rc.sea_state = ss[k % 3];
    rc.heading_deg = (k / 3) % 13 * 15;
    rc.speed_kn = (k / 39) % 7 * 5;
    campaign::result_schema::write_result_case(h5, rc);
    h5.write_strings("/summary/channel", {"probe.radial", "probe.vertical"});
    h5.write_strings("/summary/unit", {"N", "N"});
    const double level = 1.0 + (k % 3);
    h5.write("/summary/min", std::vector<double>{0.0, -1e4 * level});
    h5.write("/summary/max", std::vector<double>{3e4 * level, 2e4 * level});
    h5.write("/summary/peak", std::vector<double>{3e4 * level, 2e4 * level});
    h5.write("/summary/t_end", std::vector<double>{10020.0});
    h5.create_group("/events");
    h5.create_group("/turning_points");
    h5.set_attr("/turning_points", "from_t_s", 20.0);
    h5.write("/turning_points/probe.radial", history(2 * k, 1.5e4, 4e3 * level));
    h5.write("/turning_points/probe.vertical", history(2 * k + 1, 5e3, 3e3 * level));
    h5.close();
  }
  std::ofstream(dir + "/complete_2") << kCases << "\n";
}

std::string write_config(const std::string& dir) {
  const std::string p = dir + "/post.toml";
  std::ofstream(p) << R"([[spectrum]]
channel = "probe.radial"
range_bins = { lo = 0.0, hi = 1.0e5, n = 50 }
mean_bins = { lo = -2.0e4, hi = 6.0e4, n = 50 }
from_to_bins = { lo = -4.0e4, hi = 1.0e5, n = 50 }
[[spectrum]]
channel = "probe.vertical"
range_bins = { lo = 0.0, hi = 1.0e5, n = 50 }
mean_bins = { lo = -4.0e4, hi = 5.0e4, n = 50 }
[[sn_curve]]
name = "degraded"
form = "basquin"
stress_pa = 500.0e6
cycles = 1.0e4
slopes = [4.0, 8.0]
knee_cycles = [1.0e6]
tail = "cutoff"
cutoff_cycles = 1.0e8
modifiers = { surface = 0.8, reliability = 0.81, flaw = 0.9, life_reduction = 3.0 }
[[hotspot]]
name = "housing_radial"
channel = "probe.radial"
pa_per_unit = 4.0e3
sn_curve = "degraded"
mean_stress = { rule = "soderberg", yield_pa = 900.0e6 }
[[hotspot]]
name = "housing_vertical"
channel = "probe.vertical"
pa_per_unit = 6.0e3
sn_curve = "degraded"
mean_stress = { rule = "soderberg", yield_pa = 900.0e6 }
del = { slope = 4.0, reference_cycles = 1.0e7 }
[[hotspot]]
name = "pin"
channel = "probe.radial"
pa_per_unit = 2.5e3
offset_pa = 2.0e7
sn_curve = "degraded"
mean_stress = { rule = "goodman", ultimate_pa = 1100.0e6 }
[[polar]]
channel = "probe.radial"
[[envelope]]
name = "radial_60kN"
channel = "probe.radial"
allowable = 6.0e4
)";
  return p;
}

void BM_PostTenThousandCases(benchmark::State& state) {
  const std::string dir = folder();
  build_folder(dir);
  const campaign::PostConfig cfg = campaign::read_post_config(write_config(dir));
  double damage = 0;
  for (auto _ : state) {
    const campaign::PostResult r = campaign::run_post(dir, cfg);
    damage = r.hotspots.front().life.damage;
    benchmark::DoNotOptimize(damage);
  }
  state.counters["cases_per_s"] =
      benchmark::Counter(kCases, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["turning_points_per_s"] =
      benchmark::Counter(2.0 * kCases * kPoints, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_PostTenThousandCases)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
