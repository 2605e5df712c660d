// The quick-start demo tells a story (issue 16): configs/quickstart.toml run as written and
// post-processed with configs/post_quickstart.toml, as scripts/demo does. Every hotspot uses up
// some of its life (damage > 0, a finite life of a size one can read), every envelope has allowed
// and forbidden cells, every polar has at least 12 headings, and scripts/demo_summary reads the
// tables. These are properties of the configs, not of the code: the test fails when a change of
// the model, its seeds or the configs turns the demo back into "damage 0, life inf" or an
// envelope of one colour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "campaign/io/h5_io.hpp"
#include "tests/system/campaign_support.hpp"
#include "tests/system/cli_runner.hpp"

namespace dicamp::test {
namespace {

using campaign::H5Reader;

// The verdicts of one envelope chart (sea state index `g`) of a [charts, directions, speeds]
// grid: 0 unknown, 1 allowed, 2 forbidden.
std::vector<std::int64_t> chart(const std::vector<std::int64_t>& v,
                                const std::vector<std::size_t>& dims, std::size_t g) {
  const std::size_t n = dims.at(1) * dims.at(2);
  return {v.begin() + static_cast<std::ptrdiff_t>(g * n),
          v.begin() + static_cast<std::ptrdiff_t>((g + 1) * n)};
}

void expect_hotspots_use_up_life(const H5Reader& r) {
  const auto names = r.read_strings("/hotspots/name");
  const auto damage = r.read_doubles("/hotspots/damage_design_life");
  const auto life = r.read_doubles("/hotspots/life_years");
  ASSERT_EQ(names.size(), 3u);
  for (std::size_t i = 0; i < names.size(); ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_GT(damage[i], 0.0);
    EXPECT_TRUE(std::isfinite(life[i])) << life[i];
    // Readable: longer than the 25-year design life (the example's details are not failing),
    // and not the 1e30 years of a curve whose endurance limit sits above every cycle.
    EXPECT_GT(life[i], 25.0);
    EXPECT_LT(life[i], 1.0e5);
  }
  // Sea state 5 does most of each hotspot's damage although it has the smaller share of the
  // time (40%): damage goes with the stress range to the power 3-5. (Which single case does the
  // most is the wave seeds' chance: at model revision 7 it is a sea state 4 case for the oleo
  // lug, 13% against 12% for the next, sea state 5, one.)
  std::vector<std::size_t> dims;
  const auto per_case = r.read_doubles("/cases/damage_design_life", &dims);
  const auto sea_state = r.read_strings("/cases/sea_state");
  ASSERT_EQ(dims.size(), 2u);
  for (std::size_t h = 0; h < dims[1]; ++h) {
    double total = 0.0, in_5 = 0.0;
    for (std::size_t c = 0; c < dims[0]; ++c) {
      total += per_case[c * dims[1] + h];
      if (sea_state.at(c) == "5") in_5 += per_case[c * dims[1] + h];
    }
    EXPECT_GT(in_5, 0.5 * total) << names[h];
  }
}

void expect_envelopes_have_both_verdicts(const H5Reader& r) {
  const auto envelopes = r.list("/envelopes");
  ASSERT_EQ(envelopes.size(), 2u);
  for (const std::string& e : envelopes) {
    SCOPED_TRACE(e);
    std::vector<std::size_t> dims;
    const auto v = r.read_int64s("/envelopes/" + e + "/verdict", &dims);
    ASSERT_EQ(dims,
              (std::vector<std::size_t>{2, 12, 2}));  // sea states 4, 5; 12 headings; 2 speeds
    EXPECT_EQ(r.read_strings("/envelopes/" + e + "/sea_state"),
              (std::vector<std::string>{"4", "5"}));
    EXPECT_EQ(std::count(v.begin(), v.end(), 0), 0) << "every cell has its cases";
    EXPECT_GT(std::count(v.begin(), v.end(), 1), 0) << "no allowed cell";
    EXPECT_GT(std::count(v.begin(), v.end(), 2), 0) << "no forbidden cell";
    // The higher sea state forbids at least what the lower one does.
    const auto ss4 = chart(v, dims, 0), ss5 = chart(v, dims, 1);
    for (std::size_t i = 0; i < ss4.size(); ++i) {
      if (ss4[i] == 2) {
        EXPECT_EQ(ss5[i], 2) << "cell " << i << " (heading x speed)";
      }
    }
    EXPECT_GT(std::count(ss5.begin(), ss5.end(), 1), 0) << "sea state 5 allows nothing";
  }
}

// One test, not three: the campaign runs once (~6 CPU-s in Release).
TEST(DemoStory, QuickstartShowsDamageEnvelopesAndPolars) {
#if defined(__SANITIZE_ADDRESS__)
  // 84 cases of 130 s: ~6 s in Release, minutes under ASan, which would take scripts/test past
  // its budget. The Release tier runs it; the sanitizer tier runs the same run and post code
  // on the shortened quick-start campaign of test_post_reliability and test_cli_campaign.
  GTEST_SKIP() << "configuration test: run in the Release tier";
#endif
  const std::string dir = scratch_dir("demo_story");
  const auto run = run_dicamp("run '" + source_path("configs/quickstart.toml") + "' --out '" + dir +
                              "/qs' --jobs 2");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;  // no failed case leaves a hole
  const auto post = run_dicamp("post '" + dir + "/qs' --config '" +
                               source_path("configs/post_quickstart.toml") + "'");
  ASSERT_EQ(post.exit_code, 0) << post.out << post.err;
  EXPECT_EQ(post.out.find("life inf"), std::string::npos) << post.out;

  const H5Reader r(dir + "/qs/post/post.h5");
  expect_hotspots_use_up_life(r);
  expect_envelopes_have_both_verdicts(r);
  const auto polars = r.list("/polars");
  ASSERT_EQ(polars.size(), 2u);
  for (const std::string& p : polars)
    EXPECT_GE(r.read_doubles("/polars/" + p + "/heading_deg").size(), 12u) << p;

  // scripts/demo ends with this summary: a line per hotspot, polar and envelope chart.
  const std::string summary = dir + "/summary.txt";
  // (append, not operator+ on a literal: GCC 12 reports a false -Wrestrict for the latter)
  const std::string cmd = std::string("'")
                              .append(source_path("scripts/demo_summary"))
                              .append("' '" + dir + "/qs/post' > '" + summary + "' 2>&1");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(summary);
  const std::string text = slurp(summary);
  for (const char* line :
       {"hotspots: ", "\n  main_gear_beam ", "\n  nose_gear_lug ", "\n  main_left_oleo_lug ",
        "polars: ", "\n  main_left_oleo ", "envelopes: ", "\n  slide                sea state 5: "})
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  EXPECT_EQ(text.find(" inf "), std::string::npos) << text;
}

}  // namespace
}  // namespace dicamp::test
