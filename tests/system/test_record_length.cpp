// Record length by convergence (issue 15, campaign.record_length): a case ends at the first
// block boundary where every monitored channel's damage rate is known to `tolerance`
// (batch means [LAWKELTON00 9.5.3]); post scales each case's cycles by its own counted length;
// the stop depends on the case's samples only; fixed (the default) leaves every id and result
// as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/post/post.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace fs = std::filesystem;
using namespace dicamp::test;
namespace rs = dicamp::campaign::result_schema;

namespace {

// probe_fatigue.toml's sea-state-5 sample (configs/probe_fatigue_ss5_sample.toml), headings
// 0-180 deg in 60 deg steps, cut to `duration_s` per case, with `record` appended.
std::string probe_sample(double duration_s, const std::string& record) {
  std::string t = slurp(source_path("configs/probe_fatigue_ss5_sample.toml"));
  const auto swap = [&t](const std::string& from, const std::string& to) {
    const auto at = t.find(from);
    if (at == std::string::npos) throw std::runtime_error("probe_sample: no " + from);
    t.replace(at, from.size(), to);
  };
  swap("\"aircraft/helo_10t.toml\"", "\"" + source_path("configs/aircraft/helo_10t.toml") + "\"");
  swap("\"ships/frigate_3200t.toml\"",
       "\"" + source_path("configs/ships/frigate_3200t.toml") + "\"");
  swap("duration_s = 10000.0", "duration_s = " + std::to_string(duration_s));
  swap("values = [0, 30, 60, 90, 120, 150, 180]", "values = [0, 60, 120, 180]");
  return t + record;
}

// 2,000 s cases judged every 100 s from 1,000 s on (the minimum of 10 blocks; the defaults'
// 5000 / 500 at a fifth of the length). With 4 blocks of 200 s from 800 s, revision 6's seeds
// stopped one case at 800 s with 9% of its 2,000 s damage rate: the sample's damage was 85%
// low, outside the tolerance (record_length.hpp: why 10 batches). The
// hotspots' damage-equivalent rate at m = 6, the first slope of post_probe_fatigue.toml's
// curves. Tolerance 0.6 at 90%: what 2,000 s records reach (README "Record length by
// convergence": the reference's own 10,000 s records hold the m = 6 rate to 30-75% at 95%).
constexpr const char* kConverged =
    "\n[campaign.record_length]\nmode = \"converged\"\nblock_s = 100.0\nmin_s = 1000.0\n"
    "tolerance = 0.6\nconfidence = 0.9\nsn_slope = 6.0\nchannels = \"hotspot.*\"\n";
constexpr double kTolerance = 0.6;
constexpr double kDurationS = 2000.0;

// The damage the monitor estimates: Miner's sum on a single-slope m = 6 curve without cut-off
// (sum of range^6 up to a constant). post_probe_fatigue.toml's curves cut off below 1e8 cycles
// and bend to m = 10: their damage comes from the few largest cycles, a tail that the rate of
// all cycles does not bound (README).
constexpr const char* kPostM6 =
    "[post]\nresidual = \"half_cycles\"\n"
    "[[sn_curve]]\nname = \"m6\"\nform = \"basquin\"\nstress_pa = 700.0e6\ncycles = 1.0e4\n"
    "slopes = [6.0]\ntail = \"extrapolate\"\n"
    "[[hotspot]]\nname = \"outer_housing\"\nchannel = \"hotspot.outer_housing\"\n"
    "sn_curve = \"m6\"\nmean_stress = { rule = \"none\" }\n"
    "[[hotspot]]\nname = \"claw_ring_ball\"\nchannel = \"hotspot.claw_ring_ball\"\n"
    "sn_curve = \"m6\"\nmean_stress = { rule = \"none\" }\n";

struct Record {
  double t_end = 0.0, to_t = -1.0, record_s = 0.0, worst = 0.0;
  std::string worst_channel;
  bool converged = false;
};

Record read_record(const std::string& file) {
  dicamp::campaign::H5Reader r(file);
  Record rec;
  rec.t_end = r.read_doubles(rs::kTEnd.path).at(0);
  if (r.has_attr(rs::kTpToT.object, rs::kTpToT.name))
    rec.to_t = r.attr_double(rs::kTpToT.object, rs::kTpToT.name);
  if (r.exists(rs::kRecordLength.path)) {
    rec.record_s = r.attr_double(rs::kRlRecordS.object, rs::kRlRecordS.name);
    rec.converged = r.attr_int(rs::kRlConverged.object, rs::kRlConverged.name) == 1;
    rec.worst = r.attr_double(rs::kRlWorst.object, rs::kRlWorst.name);
    rec.worst_channel = r.attr_string(rs::kRlWorstChannel.object, rs::kRlWorstChannel.name);
  }
  return rec;
}

dicamp::campaign::PostResult post_of(const std::string& dir, const std::string& post_toml) {
  return dicamp::campaign::run_post(dir, dicamp::campaign::read_post_config(post_toml));
}

std::int64_t wave_seed(const std::string& file) {
  return dicamp::campaign::H5Reader(file).attr_int("/", rs::kWaveSeed.name);
}

// A converged record is its fixed twin's prefix (same wave seed, the same integration up to
// the stop): the same turning points up to the last two (the extrema pending when it ended).
void expect_prefix(const std::string& fixed_file, const std::string& conv_file) {
  dicamp::campaign::H5Reader rf(fixed_file), rc(conv_file);
  for (const std::string ch : {"probe.radial", "hotspot.outer_housing"}) {
    const auto a = rf.read_doubles(rs::turning_points(ch));
    const auto b = rc.read_doubles(rs::turning_points(ch));
    ASSERT_LT(b.size(), a.size()) << ch;
    ASSERT_GT(b.size(), 2u) << ch;
    for (std::size_t i = 0; i + 2 < b.size(); ++i) ASSERT_EQ(a[i], b[i]) << ch << " point " << i;
  }
}

}  // namespace

// The reference campaign's sample: with converged record lengths the design-life damage of each
// hotspot is within the stated tolerance of the fixed-length run's; the records that converged
// are prefixes of the fixed ones, each weighted by its own counted length; and the stop depends
// on the case's own samples only (one thread, two threads, a resume: the same files bit for
// bit). The interval bounds each case's rate error at the stated confidence; the sample's cases
// are seeded, so the test is deterministic.
TEST(RecordLength, ReferenceSampleWithinToleranceOfFixedLength) {
#if defined(__SANITIZE_ADDRESS__)
  // An accuracy test of 16,000 simulated seconds: 6 s in Release, 125 s under ASan, which would
  // take scripts/test past its budget. The Release tier runs it; the sanitizer tier keeps the
  // other record-length tests, which take the same code paths on shorter records.
  GTEST_SKIP() << "accuracy test: run in the Release tier";
#endif
  const std::string dir = scratch_dir("record_length_reference");
  write_text(dir + "/fixed.toml", probe_sample(kDurationS, ""));
  write_text(dir + "/conv.toml", probe_sample(kDurationS, kConverged));
  write_text(dir + "/post.toml", kPostM6);
  ASSERT_EQ(run_dicamp("run fixed.toml --out fixed -j 2", dir).exit_code, 0);
  const auto r = run_dicamp("run conv.toml --out conv -j 2", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto fixed = post_of(dir + "/fixed", dir + "/post.toml");
  const auto conv = post_of(dir + "/conv", dir + "/post.toml");
  ASSERT_EQ(fixed.cases.size(), 4u);
  ASSERT_EQ(conv.cases.size(), 4u);
  ASSERT_EQ(conv.hotspots.size(), 2u);
  for (std::size_t h = 0; h < fixed.hotspots.size(); ++h) {
    const double df = fixed.hotspots[h].life.damage, dc = conv.hotspots[h].life.damage;
    std::printf("hotspot %s: design-life damage fixed %.4e, converged %.4e (%+.1f%%)\n",
                fixed.hotspots[h].name.c_str(), df, dc, 100.0 * (dc - df) / df);
    ASSERT_GT(df, 0.0);
    EXPECT_LE(std::abs(dc - df) / df, kTolerance) << fixed.hotspots[h].name;
  }
  std::map<std::int64_t, std::string> fixed_by_seed;
  for (const auto& c : fixed.cases) fixed_by_seed[wave_seed(c.file)] = c.file;
  int shorter = 0;
  double simulated = 0.0;
  for (const auto& c : conv.cases) {
    const Record rec = read_record(c.file);
    std::printf("case %s: record %.0f s, converged %d, widest half-width / mean %.3f (%s)\n",
                c.id.c_str(), rec.record_s, rec.converged, rec.worst, rec.worst_channel.c_str());
    ASSERT_GT(rec.record_s, 0.0) << c.id;
    ASSERT_TRUE(fixed_by_seed.count(wave_seed(c.file))) << c.id << ": no fixed twin";
    for (const auto& f : fixed.cases) EXPECT_NE(c.id, f.id) << "a converged case has its own id";
    if (rec.converged) {
      ++shorter;
      EXPECT_LE(rec.worst, kTolerance);
      EXPECT_LT(rec.record_s, kDurationS);
      EXPECT_DOUBLE_EQ(rec.to_t, 20.0 + rec.record_s);  // ramp_s + the counted record
      EXPECT_GE(rec.t_end, rec.to_t);                   // the step the stop came in
      EXPECT_LT(rec.t_end - rec.to_t, 1.0);
      expect_prefix(fixed_by_seed.at(wave_seed(c.file)), c.file);
    }
    simulated += rec.record_s;
    // Repeats a year = cycles a year x exposure / the case's own record, not duration_s: were
    // post to divide by duration_s, a record that stopped at half of it would count half.
    const double exposure = c.weight * 150.0;  // one phase of 150 s
    EXPECT_NEAR(c.repeats_per_year, 480.0 * exposure / rec.record_s, 1e-9 * c.repeats_per_year)
        << c.id;
  }
  EXPECT_GT(shorter, 0) << "no record converged: the test shows nothing";
  std::printf("reference sample: %d of 4 records converged, %.0f of %.0f s simulated\n", shorter,
              simulated, 4 * kDurationS);

  // The stop is the case's own: one thread, and a resume after a lost result, give the same.
  ASSERT_EQ(run_dicamp("run conv.toml --out one -j 1", dir).exit_code, 0);
  expect_same_results(dir + "/conv", dir + "/one");
  const auto files = result_files(dir + "/one");
  ASSERT_FALSE(files.empty());
  fs::remove(dir + "/one/cases/" + files.front());
  const auto again = run_dicamp("run conv.toml --out one -j 2", dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  expect_same_results(dir + "/conv", dir + "/one");
}

// `fixed` spelt out is the default (the same ids); a converged record length gives other ids.
TEST(RecordLength, FixedIsTheDefaultAndConvergedCasesHaveTheirOwnIds) {
  const std::string dir = scratch_dir("record_length_ids");
  write_text(dir + "/conv.toml", probe_sample(200.0, std::string(kConverged)));
  write_text(dir + "/fixed.toml",
             probe_sample(200.0, "\n[campaign.record_length]\nmode = \"fixed\"\n"));
  write_text(dir + "/plain.toml", probe_sample(200.0, ""));
  const auto p1 = run_dicamp("plan fixed.toml --list f.csv", dir);
  const auto p2 = run_dicamp("plan plain.toml --list p.csv", dir);
  ASSERT_EQ(p1.exit_code, 0) << p1.err;
  ASSERT_EQ(p2.exit_code, 0) << p2.err;
  EXPECT_EQ(slurp(dir + "/f.csv"), slurp(dir + "/p.csv"));
  ASSERT_EQ(run_dicamp("plan conv.toml --list c.csv", dir).exit_code, 0);
  EXPECT_NE(slurp(dir + "/c.csv"), slurp(dir + "/p.csv"));
}

// Bad values: exit 2 at the key's line (ranges: the generated DescribedBounds tests).
TEST(RecordLength, RelationsAndChannelsAreCheckedAtPlanTime) {
  const std::string dir = scratch_dir("record_length_bad");
  const std::string base = probe_sample(200.0, "");
  write_text(
      dir + "/short_min.toml",
      base + "\n[campaign.record_length]\nmode = \"converged\"\nblock_s = 50.0\nmin_s = 400.0\n");
  auto r = run_dicamp("plan short_min.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("campaign.record_length.min_s = 400: must be >= 10 x block_s = 500"),
            std::string::npos)
      << r.err;
  write_text(dir + "/no_channel.toml",
             base + "\n[campaign.record_length]\nmode = \"converged\"\nchannels = \"tire.*\"\n");
  r = run_dicamp("plan no_channel.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("campaign.record_length.channels = \"tire.*\": selects none of the stored"),
            std::string::npos)
      << r.err;
  write_text(dir + "/bad_mode.toml", base + "\n[campaign.record_length]\nmode = \"adaptive\"\n");
  r = run_dicamp("plan bad_mode.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("mode"), std::string::npos) << r.err;
}
