// `dicamp post`, `dicamp rainflow` and derived channels end to end: weighting and design-life
// scaling of the damage through the CLI on synthetic campaign folders (exact to 1e-12: the chain
// is linear in weight and exposure, so only rounding separates the two sides), polar grids and
// envelopes against hand values, and the bad-input corpus (exit 2, file:line: key).
#include <gtest/gtest.h>

#include <cmath>

#include "campaign/io/csv_io.hpp"
#include "campaign/io/h5_io.hpp"
#include "postproc/fatigue.hpp"
#include "postproc/rainflow.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

using campaign::H5Reader;

double hotspot_damage(const std::string& dir) {
  return H5Reader(dir + "/post/post.h5").read_doubles("/hotspots/damage_design_life").at(0);
}

std::string post(const std::string& dir, const std::string& toml_text) {
  write_text(dir + "/post.toml", toml_text);
  const auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/post.toml'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

// The damage of one weight-1 case by hand from the postproc pieces.
double hand_damage_one_case() {
  using namespace dicamp::postproc;
  const auto cycles = count_cycles(sample_load_history());
  BasquinParams b;
  b.stress_pa = 300e6;
  b.cycles = 1e4;
  b.slopes = {5.0};
  SnModifiers m;
  m.surface = 0.9;
  m.life_reduction = 2.0;
  FatigueModel model{
      {MeanStressRule::soderberg, 800e6, 0.0, CompressiveMean::ignore}, make_sn_curve(b), m};
  const double d = miner_damage(stress_cycles(cycles, 5e3, 1e6), model).damage;
  const double repeats_per_year = 480.0 * 600.0 / 100.0;  // embarked cycles x on-deck s / record s
  return d * repeats_per_year * 25.0;                     // 12,000 / 480 = 25 years
}

TEST(CliPost, WeightsAddAndDesignLifeScalesDamage) {
  const std::string one = scratch_dir("post_weight_one"), two = scratch_dir("post_weight_two");
  SyntheticCase c;
  c.turning_points = sample_load_history();
  c.id = "a";
  write_synthetic_case(one, c);
  const double w1 = 0.3, w2 = 0.45;
  c.weight = w1;
  write_synthetic_case(two, c);
  c.id = "b";
  c.weight = w2;
  write_synthetic_case(two, c);
  post(one, synthetic_post_toml());
  post(two, synthetic_post_toml());
  const double d1 = hotspot_damage(one), d2 = hotspot_damage(two);
  ASSERT_GT(d1, 0.0);
  EXPECT_NEAR(d1, hand_damage_one_case(), 1e-12 * d1);
  EXPECT_NEAR(d2, (w1 + w2) * d1, 1e-12 * d1);

  // Twice the design life (24,000 embarked cycles instead of 12,000): twice the damage, half
  // the life in embarked cycles, the same life in years.
  post(two, synthetic_post_toml("design_life_cycles = 24000.0\n"));
  EXPECT_NEAR(hotspot_damage(two), 2.0 * d2, 1e-12 * d2);
  const H5Reader r(two + "/post/post.h5");
  EXPECT_NEAR(r.read_doubles("/hotspots/life_years").at(0), 25.0 / ((w1 + w2) * d1),
              1e-9 * 25.0 / d1);

  // The weighted matrices hold (w1 + w2) x repeats x the one case's cycles.
  const auto m1 = H5Reader(one + "/post/post.h5").read_doubles("/spectra/load/range_mean_year");
  post(two, synthetic_post_toml());
  const auto m2 = H5Reader(two + "/post/post.h5").read_doubles("/spectra/load/range_mean_year");
  ASSERT_EQ(m1.size(), m2.size());
  for (std::size_t i = 0; i < m1.size(); ++i)
    EXPECT_NEAR(m2[i], (w1 + w2) * m1[i], 1e-12 * (1 + m1[i]));
  EXPECT_TRUE(std::filesystem::exists(two + "/post/damage.csv"));
  EXPECT_TRUE(std::filesystem::exists(two + "/post/matrix_load.svg"));
  EXPECT_TRUE(std::filesystem::exists(two + "/post/shol_slide_5.svg"));
}

TEST(CliPost, PolarGridAndEnvelopeFromSyntheticPeaks) {
  const std::string dir = scratch_dir("post_polar");
  // (sea state, heading, speed, peak, slid)
  struct P {
    const char* ss;
    double h, v, peak;
    bool slid;
  };
  const P cases[] = {{"3", 0, 0, 10, false},  {"3", 30, 0, 20, false}, {"3", 30, 10, 25, true},
                     {"3", 180, 0, 5, false}, {"5", 90, 0, 40, true},  {"5", 330, 10, 33, false}};
  int k = 0;
  for (const P& p : cases) {
    SyntheticCase c;
    c.id = "c" + std::to_string(k++);
    c.sea_state = p.ss;
    c.heading_deg = p.h;
    c.speed_kn = p.v;
    c.peak_load = p.peak;
    c.turning_points = {0.0, 1.0, 0.0};
    if (p.slid) c.events = {"first_slide"};
    write_synthetic_case(dir, c);
  }
  post(dir, synthetic_post_toml());
  const H5Reader r(dir + "/post/post.h5");
  std::vector<std::size_t> dims;
  const auto peak = r.read_doubles("/polars/load/peak", &dims);
  ASSERT_EQ(dims, (std::vector<std::size_t>{2, 12}));
  EXPECT_EQ(r.read_strings("/polars/load/sea_state"), (std::vector<std::string>{"3", "5"}));
  auto at = [&](int g, double h) {
    return peak[static_cast<std::size_t>(g * 12 + static_cast<int>(h / 30))];
  };
  EXPECT_EQ(at(0, 0), 10);
  EXPECT_EQ(at(0, 30), 25);   // max over speeds
  EXPECT_EQ(at(0, 330), 25);  // its mirror
  EXPECT_EQ(at(0, 180), 5);
  EXPECT_TRUE(std::isnan(at(0, 90)));
  EXPECT_EQ(at(1, 90), 40);
  EXPECT_EQ(at(1, 270), 40);
  EXPECT_EQ(at(1, 330), 33);
  EXPECT_EQ(at(1, 30), 33);

  // Envelope verdicts [sea state][heading][speed]: 0 unknown, 1 allowed, 2 forbidden.
  const auto v = r.read_int64s("/envelopes/slide/verdict", &dims);
  ASSERT_EQ(dims, (std::vector<std::size_t>{2, 12, 2}));
  auto verdict = [&](int g, double h, int s) {
    return v[static_cast<std::size_t>((g * 12 + static_cast<int>(h / 30)) * 2 + s)];
  };
  EXPECT_EQ(verdict(0, 0, 0), 1);
  EXPECT_EQ(verdict(0, 30, 0), 1);
  EXPECT_EQ(verdict(0, 30, 1), 2);
  EXPECT_EQ(verdict(0, 330, 1), 2);
  EXPECT_EQ(verdict(0, 90, 0), 0);
  EXPECT_EQ(verdict(1, 90, 0), 2);
  EXPECT_EQ(verdict(1, 270, 0), 2);
  EXPECT_EQ(verdict(1, 30, 1), 1);
}

TEST(CliPost, BadConfigExitsTwoWithFileLineAndKey) {
  const std::string dir = scratch_dir("post_bad");
  SyntheticCase c;
  c.id = "a";
  c.turning_points = sample_load_history();
  write_synthetic_case(dir, c);
  auto expect_bad = [&](const std::string& text, const std::string& dir_arg,
                        const std::string& message) {
    write_text(dir + "/bad.toml", text);
    const auto r = run_dicamp("post '" + dir_arg + "' --config '" + dir + "/bad.toml'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir_arg + "/post/post.h5"));
  };
  std::string text = synthetic_post_toml();
  std::string unknown = text;
  unknown.replace(unknown.find("channel = \"load\"\npa_per_unit"), 16, "channel = \"nope\"");
  expect_bad(unknown, dir, "bad.toml:16: hotspot[0].channel = \"nope\": unknown channel");
  std::string sn =
      "[[sn_curve]]\nname = \"t\"\nform = \"table\"\nstress_pa = [300.0e6, 300.0e6]\ncycles = "
      "[1.0e4, 1.0e6]\n"
      "[[polar]]\nchannel = \"load\"\n";
  expect_bad(sn, dir, "bad.toml:4: sn_curve[0].stress_pa[1] = 3e+08: stresses must decrease");
  expect_bad(text +
                 "[[hotspot]]\nname = \"x\"\nchannel = \"load\"\nsn_curve = \"steel\"\nmean_stress "
                 "= { rule = \"sodberg\" }\n",
             dir, "bad.toml:37: hotspot[1].mean_stress.rule = \"sodberg\": unknown value");
  expect_bad(text + "[post2]\n", dir, "bad.toml:33: post2: unknown key");
  const std::string empty = scratch_dir("post_empty");
  std::filesystem::create_directories(empty + "/cases");
  expect_bad(text, empty, "empty campaign");
}

TEST(CliRainflow, CountsACsvColumnLikeTheLibrary) {
  const std::string dir = scratch_dir("rainflow_cli");
  // ASTM E1049-85 Fig. 6 history, with a time column.
  const std::vector<double> x{-2, 1, -3, 5, -1, 3, -4, 4, -2};
  std::string csv = "# a record\ntime_s,load_n\n";
  for (std::size_t i = 0; i < x.size(); ++i)
    csv += std::to_string(i) + "," + std::to_string(x[i]) + "\n";
  write_text(dir + "/s.csv", csv);
  const auto r =
      run_dicamp("rainflow '" + dir + "/s.csv' --column load_n --out '" + dir +
                 "/c.csv' --matrix '" + dir + "/m.csv' --range-bins 0:10:10 --mean-bins -5:5:10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = campaign::read_numeric_csv(dir + "/c.csv");
  const auto want = postproc::rainflow(x);
  ASSERT_EQ(t.rows.size(), want.size());
  double total = 0;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(t.rows[i][0], want[i].range);
    EXPECT_EQ(t.rows[i][2], want[i].count);
    total += want[i].count;
  }
  // ASTM E1049 Table 4: ranges 3 (0.5), 4 (1.5), 6 (0.5), 8 (1.0), 9 (0.5): 4 cycles.
  EXPECT_EQ(total, 4.0);
  double binned = 0;
  for (const auto& row : campaign::read_numeric_csv(dir + "/m.csv").rows) binned += row[4];
  EXPECT_EQ(binned, 4.0);
  const auto bad = run_dicamp("rainflow '" + dir + "/s.csv' --column nope");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("columns: time_s, load_n"), std::string::npos) << bad.err;
}

TEST(CampaignDerived, DerivedChannelIsFormedSampleWiseAndStored) {
  const std::string dir = scratch_dir("derived_campaign");
  const std::string extra =
      "[[campaign.derived]]\nname = \"hotspot.nose\"\nterms = { \"gear.nose.oleo.force\" = 2.0 "
      "}\noffset = 3.0\nunit = \"Pa\"\n"
      "[[campaign.derived]]\nname = \"hotspot.mains\"\nterms = { \"gear.main_left.oleo.force\" = "
      "1.0, "
      "\"gear.main_right.oleo.force\" = -1.0 }\n";
  write_text(dir + "/c.toml", tiny_campaign("derived", 1, 1, 1.0, extra));
  const auto r = run_dicamp("run '" + dir + "/c.toml' --out '" + dir + "/out' --jobs 1");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto files = result_files(dir + "/out");
  ASSERT_EQ(files.size(), 1u);
  const H5Reader h5(dir + "/out/cases/" + files[0]);
  const auto nose = h5.read_doubles("/turning_points/gear.nose.oleo.force");
  const auto derived = h5.read_doubles("/turning_points/hotspot.nose");
  ASSERT_EQ(nose.size(), derived.size());
  ASSERT_GT(nose.size(), 3u);
  for (std::size_t i = 0; i < nose.size(); ++i) EXPECT_EQ(derived[i], 2.0 * nose[i] + 3.0) << i;
  EXPECT_EQ(h5.attr_string("/turning_points/hotspot.nose", "unit"), "Pa");
  EXPECT_TRUE(h5.exists("/turning_points/hotspot.mains"));

  write_text(
      dir + "/bad.toml",
      tiny_campaign("derived", 1, 1, 1.0,
                    "[[campaign.derived]]\nname = \"h\"\nterms = { \"probe.nope\" = 1.0 }\n"));
  const auto bad = run_dicamp("plan '" + dir + "/bad.toml'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("campaign.derived[0].terms.\"probe.nope\": unknown channel"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace dicamp::test
