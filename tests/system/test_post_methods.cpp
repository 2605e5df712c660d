// post.toml's counting method, consistent Miner and library S-N curves through run_post on
// synthetic case folders (tests/system/post_support.hpp).
// References: the four-point method with half cycles counts ASTM's cycles (test_rainflow_methods),
// so the damage agrees to summation order (1e-12 relative); the consistent damage is recomputed
// here exactly from every case's cycles with its yearly repeats as weight (postproc's
// consistent_miner_damage): post's binned spectrum (1000 bins per decade) may exceed it by at
// most the bins' conservatism, under 2% for these slopes (a level joins 0.23% early in stress).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "campaign/post/post.hpp"
#include "campaign/post/sn_library.hpp"
#include "postproc/miner_consistent.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

using namespace dicamp;
using namespace dicamp::test;

namespace {

std::string folder(const std::string& name) {
  const std::string dir = scratch_dir(name);
  SyntheticCase a{"a", 1.0};
  a.turning_points = sample_load_history();
  SyntheticCase b{"b", 2.0};
  for (double v : sample_load_history()) b.turning_points.push_back(1.3 * v - 4e3);
  write_synthetic_case(dir, a);
  write_synthetic_case(dir, b);
  return dir;
}

campaign::PostConfig config(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/post.toml";
  std::ofstream(path) << text;
  return campaign::read_post_config(path);
}

const char* kHotspot =
    "[[sn_curve]]\nname = \"knee\"\nform = \"basquin\"\nstress_pa = 150.0e6\ncycles = 1.0e4\n"
    "slopes = [4.0]\ntail = \"endurance_limit\"\nendurance_stress_pa = 25.0e6\n"
    "[[hotspot]]\nname = \"lug\"\nchannel = \"load\"\npa_per_unit = 5.0e3\nsn_curve = \"%s\"\n"
    "mean_stress = { rule = \"none\" }\n%s";

std::string post_toml(const std::string& post, const std::string& sn, const std::string& extra) {
  char b[1024];
  std::snprintf(b, sizeof b, kHotspot, sn.c_str(), extra.c_str());
  return "[post]\n" + post + b;
}

}  // namespace

TEST(PostMethods, FourPointAndHcmCountInPost) {
  const std::string dir = folder("post_methods");
  const auto astm = campaign::run_post(dir, config(dir, post_toml("", "knee", "")));
  const auto four =
      campaign::run_post(dir, config(dir, post_toml("method = \"four_point\"\n", "knee", "")));
  ASSERT_EQ(astm.hotspots.size(), 1u);
  EXPECT_NEAR(four.hotspots[0].year.damage, astm.hotspots[0].year.damage,
              1e-12 * astm.hotspots[0].year.damage);
  EXPECT_EQ(four.hotspots[0].year.cycles, astm.hotspots[0].year.cycles);
  // Every residue mode runs through post; discard counts fewer cycles than full_cycles.
  const auto discard = campaign::run_post(
      dir, config(dir, post_toml("method = \"hcm\"\nresidual = \"discard\"\n", "knee", "")));
  const auto full = campaign::run_post(
      dir, config(dir, post_toml("method = \"hcm\"\nresidual = \"full_cycles\"\n", "knee", "")));
  EXPECT_LT(discard.hotspots[0].year.cycles, full.hotspots[0].year.cycles);
}

TEST(PostMethods, ConsistentMinerOverTheWeightedSpectrum) {
  const std::string dir = folder("post_consistent");
  const auto original = campaign::run_post(dir, config(dir, post_toml("", "knee", "")));
  const auto cfg = config(dir, post_toml("", "knee", "miner = \"consistent\"\n"));
  const auto consistent = campaign::run_post(dir, cfg);
  // The exact consistent damage of the year's spectrum: every case's cycles, weighted.
  std::vector<postproc::StressCycle> year;
  for (const auto& c : consistent.cases) {
    const std::vector<double> tp = c.id == "a" ? sample_load_history() : [] {
      std::vector<double> v;
      for (double x : sample_load_history()) v.push_back(1.3 * x - 4e3);
      return v;
    }();
    for (auto s : postproc::stress_cycles(postproc::count_cycles(tp), 5.0e3, 0.0)) {
      s.count *= c.repeats_per_year;
      year.push_back(s);
    }
  }
  const postproc::FatigueModel model{cfg.hotspots[0].mean_stress, cfg.sn_curves[0].curve,
                                     cfg.sn_curves[0].modifiers};
  const double exact = postproc::consistent_miner_damage(year, model).damage;
  const double got = consistent.hotspots[0].year.damage;
  EXPECT_GE(got, exact * (1 - 1e-12));
  EXPECT_LE(got, exact * 1.02);
  // Cycles below the limit now do damage.
  EXPECT_GT(got, original.hotspots[0].year.damage);
  EXPECT_EQ(consistent.hotspots[0].life_years,
            consistent.design_life_years / consistent.hotspots[0].life.damage);
}

TEST(PostMethods, LibraryCurveNamedByTheHotspot) {
  const std::string dir = folder("post_library");
  const auto cfg = config(dir, post_toml("", "EN1993-1-9:71", ""));
  const auto r = campaign::run_post(dir, cfg);
  const postproc::FatigueModel model{
      cfg.hotspots[0].mean_stress,
      campaign::make_library_curve(*campaign::find_library_curve("EN1993-1-9:71")),
      {}};
  double want = 0.0;
  for (const auto& c : r.cases) {
    const std::vector<double> tp = c.id == "a" ? sample_load_history() : [] {
      std::vector<double> v;
      for (double x : sample_load_history()) v.push_back(1.3 * x - 4e3);
      return v;
    }();
    want += c.repeats_per_year *
            postproc::miner_damage(postproc::stress_cycles(postproc::count_cycles(tp), 5.0e3, 0.0),
                                   model)
                .damage;
  }
  ASSERT_GT(want, 0.0);
  EXPECT_NEAR(r.hotspots[0].year.damage, want, 1e-12 * want);
}
