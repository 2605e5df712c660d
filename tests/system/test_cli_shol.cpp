// Wind-over-deck envelopes through `dicamp post` (README "Post-processing"): a synthetic campaign
// whose cases' relative winds fall in cells worked out by hand, its verdicts and worst margins,
// port/starboard mirroring of folded headings, and bad [[envelope]] specs (exit 2, file:line:
// key).
//
// Hand cells (postproc/wind_over_deck.hpp: V_r = |(V_t cos a + U, V_t sin a)|, direction
// atan2(V_t sin a, V_t cos a + U)), grid every 30 deg, 0-40 kn in 10 kn steps:
//   a: U 15 kn, 15 kn from 0      -> 30 kn from 0          cell (0, 30)   slid, load 150
//   b: U 10 kn, 10 kn from 120    -> 10 kn from 60         cell (60, 10)  and its mirror 300
//   c: U 0,     20 kn from 90     -> 20 kn from 90         cell (90, 20)  slid, load 120; 270
//   d: U 20 kn, 20 kn from 180    -> calm, from 0          cell (0, 0)    load 10
//   e: U 10 kn, 30 kn from 180    -> 20 kn from 180        cell (180, 20) load 100 (= allowable)
//   f: SS 3, U 10 kn, 10 kn from 0 -> 20 kn from 0         cell (0, 20) of sea state 3
//   g: U 0,     10 kn from 90     -> 10 kn from 90         cell (90, 10)  load 50; 270: the
//      limit contour runs between it and c's cell
// Exact comparisons: the grid only selects and compares values.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "campaign/io/h5_io.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

namespace dicamp::test {
namespace {

using campaign::H5Reader;

struct WindCase {
  std::string id, ss;
  double ship_kn, wind_kn, wind_from_deg, load;
  bool slid;
};

const char* const kWindEnvelopes =
    "[[envelope]]\nname = \"wod\"\naxes = \"wind_over_deck\"\nevent = \"first_slide\"\n"
    "wind_dir_step_deg = 30.0\nwind_speed_min_kn = 0.0\nwind_speed_step_kn = 10.0\n"
    "wind_speed_count = 5\n"
    "[[envelope]]\nname = \"wod_load\"\naxes = \"wind_over_deck\"\nchannel = \"load\"\n"
    "allowable = 100.0\nmargin = true\nwind_dir_step_deg = 30.0\nwind_speed_step_kn = 10.0\n"
    "wind_speed_count = 5\n";

void write_wind_cases(const std::string& dir, const std::vector<WindCase>& cases) {
  for (const WindCase& w : cases) {
    SyntheticCase c;
    c.id = w.id;
    c.sea_state = w.ss;
    c.speed_kn = w.ship_kn;
    c.true_wind_kn = w.wind_kn;
    c.true_wind_from_deg = w.wind_from_deg;
    c.peak_load = w.load;
    c.turning_points = {0.0, 1.0, 0.0};
    if (w.slid) c.events = {"first_slide"};
    write_synthetic_case(dir, c);
  }
}

void run_post(const std::string& dir, const std::string& toml) {
  write_text(dir + "/post.toml", toml);
  const auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/post.toml'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

// [sea state][direction][speed] of a 12 x 5 grid.
std::size_t cell(int g, double dir_deg, double kn) {
  return static_cast<std::size_t>((g * 12 + static_cast<int>(dir_deg / 30)) * 5 +
                                  static_cast<int>(kn / 10));
}

}  // namespace

TEST(CliShol, WindOverDeckVerdictsAndMarginsPerHandCell) {
  const std::string dir = scratch_dir("shol_wod");
  write_wind_cases(dir, {{"a", "5", 15, 15, 0, 150, true},
                         {"b", "5", 10, 10, 120, 40, false},
                         {"c", "5", 0, 20, 90, 120, true},
                         {"d", "5", 20, 20, 180, 10, false},
                         {"e", "5", 10, 30, 180, 100, false},
                         {"f", "3", 10, 10, 0, 50, false},
                         {"g", "5", 0, 10, 90, 50, false}});
  run_post(dir, std::string("[[polar]]\nchannel = \"load\"\n") + kWindEnvelopes);
  const H5Reader r(dir + "/post/post.h5");
  std::vector<std::size_t> dims;
  const auto v = r.read_int64s("/envelopes/wod/verdict", &dims);
  ASSERT_EQ(dims, (std::vector<std::size_t>{2, 12, 5}));
  EXPECT_EQ(r.read_strings("/envelopes/wod/sea_state"), (std::vector<std::string>{"3", "5"}));
  EXPECT_EQ(r.read_doubles("/envelopes/wod/wind_speed_kn"),
            (std::vector<double>{0, 10, 20, 30, 40}));
  // Every cell of the expected envelope, the rest unknown (0). 1 allowed, 2 forbidden.
  std::vector<std::int64_t> expected(2 * 12 * 5, 0);
  expected[cell(1, 0, 30)] = 2;
  expected[cell(1, 60, 10)] = expected[cell(1, 300, 10)] = 1;
  expected[cell(1, 90, 20)] = expected[cell(1, 270, 20)] = 2;
  expected[cell(1, 0, 0)] = 1;
  expected[cell(1, 180, 20)] = 1;
  expected[cell(0, 0, 20)] = 1;
  expected[cell(1, 90, 10)] = expected[cell(1, 270, 10)] = 1;
  EXPECT_EQ(v, expected);
  // The load limit gives the same verdicts here (slid cases are the overloaded ones) and its
  // worst margins are allowable - peak.
  EXPECT_EQ(r.read_int64s("/envelopes/wod_load/verdict"), expected);
  const auto m = r.read_doubles("/envelopes/wod_load/worst_margin");
  EXPECT_EQ(m[cell(1, 0, 30)], -50.0);
  EXPECT_EQ(m[cell(1, 60, 10)], 60.0);
  EXPECT_EQ(m[cell(1, 300, 10)], 60.0);
  EXPECT_EQ(m[cell(1, 90, 20)], -20.0);
  EXPECT_EQ(m[cell(1, 0, 0)], 90.0);
  EXPECT_EQ(m[cell(1, 180, 20)], 0.0);
  EXPECT_EQ(m[cell(0, 0, 20)], 50.0);
  EXPECT_EQ(m[cell(1, 270, 10)], 50.0);
  EXPECT_TRUE(std::isnan(m[cell(1, 120, 10)]));
  // The tables and charts of the set.
  const std::string csv = slurp(dir + "/post/envelope_wod_load.csv");
  EXPECT_EQ(csv.rfind("sea_state,wind_dir_deg,wind_speed_kn,verdict,worst_margin\n", 0), 0u);
  EXPECT_NE(csv.find("\n5,0,30,forbidden,-50\n"), std::string::npos) << csv;
  const std::string shol = slurp(dir + "/post/shol_wod_5.svg");
  EXPECT_NE(shol.find("relative wind from (deg, 0 = bow, 90 = starboard)"), std::string::npos);
  EXPECT_NE(shol.find("<title>90 deg, 20 kn: forbidden</title>"), std::string::npos);
  const std::string margin = slurp(dir + "/post/margin_wod_load_5.svg");
  // The contour: one arc between (90, 10) and (90, 20) and its mirror at 270 deg.
  const std::size_t contour = margin.find("<path class=\"limit\" d=\"");
  ASSERT_NE(contour, std::string::npos);
  const std::string path = margin.substr(contour, margin.find('>', contour) - contour);
  std::size_t arcs = 0;
  for (std::size_t p = path.find(" A"); p != std::string::npos; p = path.find(" A", p + 1)) ++arcs;
  EXPECT_EQ(arcs, 2u) << path;
  EXPECT_NE(margin.find("worst margin -50 N"), std::string::npos);
}

TEST(CliShol, FoldedHeadingsMirrorPortAndStarboard) {
  // Headings 0-180 with the wind from the waves (a campaign run over one side): with mirroring
  // every cell at 360 - d equals the cell at d; without, the port side stays unknown.
  const std::string dir = scratch_dir("shol_mirror");
  std::vector<WindCase> cases;
  for (int h = 0; h <= 180; h += 30)
    cases.push_back({"h" + std::to_string(h), "5", 10.0, 20.0, static_cast<double>(h),
                     h == 60 || h == 90 ? 200.0 : 10.0, false});
  write_wind_cases(dir, cases);
  run_post(dir,
           "[[envelope]]\nname = \"m\"\naxes = \"wind_over_deck\"\nchannel = \"load\"\n"
           "allowable = 100.0\nwind_dir_step_deg = 15.0\nwind_speed_step_kn = 10.0\n"
           "wind_speed_count = 4\n"
           "[[envelope]]\nname = \"one_side\"\naxes = \"wind_over_deck\"\nchannel = \"load\"\n"
           "allowable = 100.0\nmirror = false\nwind_dir_step_deg = 15.0\n"
           "wind_speed_step_kn = 10.0\nwind_speed_count = 4\n");
  const H5Reader r(dir + "/post/post.h5");
  const auto v = r.read_int64s("/envelopes/m/verdict");
  const auto one = r.read_int64s("/envelopes/one_side/verdict");
  ASSERT_EQ(v.size(), 24u * 4u);
  int known = 0, forbidden = 0;
  for (int d = 0; d < 24; ++d)
    for (int s = 0; s < 4; ++s) {
      const auto at = [&](const std::vector<std::int64_t>& x, int dd) {
        return x[static_cast<std::size_t>(dd * 4 + s)];
      };
      EXPECT_EQ(at(v, d), at(v, (24 - d) % 24)) << d * 15 << " deg, " << s * 10 << " kn";
      if (d > 12) {
        EXPECT_EQ(at(one, d), 0) << d * 15 << " deg";
      } else {
        EXPECT_EQ(at(one, d), at(v, d)) << d * 15 << " deg";
      }
      known += at(v, d) != 0;
      forbidden += at(v, d) == 2;
    }
  // 7 cases: 0 and 180 deg relative wind are their own mirrors, the other 5 fill two cells each.
  EXPECT_EQ(known, 12);
  EXPECT_EQ(forbidden, 4);
}

TEST(CliShol, GroupByGivesOneChartPerSeaStateAndConfiguration) {
  // The same wind cell (20 kn from 90 deg) in two securing configurations: free slides, harpoon
  // does not; grouped by the securing axis the two get their own charts.
  const std::string dir = scratch_dir("shol_group");
  for (const char* config : {"free", "harpoon"}) {
    SyntheticCase c;
    c.id = std::string("g_").append(config);
    c.true_wind_kn = 20.0;
    c.true_wind_from_deg = 90.0;
    c.more_levels = {{"securing", config}};
    c.turning_points = {0.0, 1.0, 0.0};
    if (std::string(config) == "free") c.events = {"first_slide"};
    write_synthetic_case(dir, c);
  }
  run_post(dir,
           "[[envelope]]\nname = \"g\"\naxes = \"wind_over_deck\"\nevent = \"first_slide\"\n"
           "group_by = \"securing\"\nwind_dir_step_deg = 30.0\nwind_speed_step_kn = 10.0\n"
           "wind_speed_count = 5\n");
  const H5Reader r(dir + "/post/post.h5");
  EXPECT_EQ(r.read_strings("/envelopes/g/sea_state"),
            (std::vector<std::string>{"5, securing=free", "5, securing=harpoon"}));
  const auto v = r.read_int64s("/envelopes/g/verdict");
  EXPECT_EQ(v[cell(0, 90, 20)], 2);
  EXPECT_EQ(v[cell(1, 90, 20)], 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/post/shol_g_5__securing_harpoon.svg"));
  // An axis no case has is named at its line.
  write_text(dir + "/bad.toml",
             "[[envelope]]\nname = \"g\"\naxes = \"wind_over_deck\"\nevent = \"first_slide\"\n"
             "group_by = \"securing,rotor\"\n");
  const auto bad = run_dicamp("post '" + dir + "' --config '" + dir + "/bad.toml'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find(dir + "/bad.toml:5: envelope[0].group_by = \"rotor\": no campaign axis"),
            std::string::npos)
      << bad.err;
}

TEST(CliShol, BadEnvelopeSpecsExitTwoWithFileLineAndKey) {
  const std::string dir = scratch_dir("shol_bad");
  write_wind_cases(dir, {{"a", "5", 10, 10, 0, 10, false}});
  auto expect_bad = [&](const std::string& text, const std::string& message) {
    write_text(dir + "/bad.toml", text);
    const auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/bad.toml'");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(dir + "/bad.toml:" + message), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/post/post.h5"));
  };
  const std::string head = "[[envelope]]\nname = \"e\"\nevent = \"first_slide\"\n";
  expect_bad(head + "axes = \"wind_direction\"\n",
             "4: envelope[0].axes = \"wind_direction\": unknown value");
  expect_bad(head + "axes = \"wind_over_deck\"\nwind_speed_step_kn = 0.0\n",
             "5: envelope[0].wind_speed_step_kn = 0: must be in [0.01, 100]");
  expect_bad(head + "axes = \"wind_over_deck\"\nwind_speed_count = 0\n",
             "5: envelope[0].wind_speed_count = 0: must be in [1, 1000]");
  expect_bad(head + "speed_count = 0\n", "4: envelope[0].speed_count = 0: must be in [1, 1000]");
  expect_bad(head + "axes = \"wind_over_deck\"\nwind_dir_step_deg = 25.0\n",
             "5: envelope[0].wind_dir_step_deg = 25: must divide 360");
  expect_bad(head + "axes = \"wind_over_deck\"\nmargin = true\n",
             "5: envelope[0].margin = true: an event has no margin");
  // The heading grid's keys on a wind envelope (and the other way round) are not its keys.
  expect_bad(head + "axes = \"wind_over_deck\"\nspeed_step_kn = 5.0\n",
             "5: envelope[0].speed_step_kn: unknown key");
  expect_bad(head + "wind_speed_count = 3\n", "4: envelope[0].wind_speed_count: unknown key");
}

TEST(CliShol, ResultsWithoutTrueWindAreRefusedForWindEnvelopes) {
  const std::string dir = scratch_dir("shol_old");
  SyntheticCase c;  // a result written before /case carried the true wind
  c.id = "old";
  c.turning_points = {0.0, 1.0, 0.0};
  write_synthetic_case(dir, c);
  write_text(dir + "/post.toml", std::string(kWindEnvelopes));
  const auto r = run_dicamp("post '" + dir + "' --config '" + dir + "/post.toml'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/case has no true_wind_speed_kn"), std::string::npos) << r.err;
}

}  // namespace dicamp::test
