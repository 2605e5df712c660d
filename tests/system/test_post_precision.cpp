// The 95% interval post gives the design-life damage (README "Precision of the design-life
// damage"), checked against a method it does not use: replication. The same synthetic campaign
// is drawn again and again on new seeds, and the spread of its damage over the draws is what
// each draw's interval, from its own records' batches alone, claims it to be.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "campaign/post/post.hpp"
#include "tests/system/cli_runner.hpp"
#include "tests/system/post_support.hpp"

using namespace dicamp;
using namespace dicamp::test;

namespace {

// A record of independent load cycles about 0: peaks and valleys of Rayleigh amplitude (a
// narrow-band Gaussian load's), `n` turning points.
std::vector<double> random_record(std::mt19937_64& rng, std::size_t n, double scale) {
  std::uniform_real_distribution<double> u(1e-12, 1.0);
  std::vector<double> tp(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = scale * std::sqrt(-2.0 * std::log(u(rng)));
    tp[i] = (i % 2 ? -a : a);
  }
  return tp;
}

campaign::PostConfig post_config(const std::string& dir, const std::string& extra) {
  const std::string path = dir + "/post.toml";
  std::ofstream(path) << "[post]\nresidual = \"repeat\"\n"
                         "[[sn_curve]]\nname = \"steep\"\nform = \"basquin\"\n"
                         "stress_pa = 150.0e6\ncycles = 1.0e4\nslopes = [5.0]\n"
                         "[[hotspot]]\nname = \"lug\"\nchannel = \"load\"\npa_per_unit = 5.0e3\n"
                         "sn_curve = \"steep\"\nmean_stress = { rule = \"none\" }\n"
                      << extra;
  return campaign::read_post_config(path);
}

// One draw of the campaign: 4 cases of 10,000 s (20 batches), weights and load levels apart
// so that one case does not carry it all, 4,000 turning points each.
std::string draw_campaign(const std::string& name, std::mt19937_64& rng) {
  const std::string dir = scratch_dir(name);
  const double weights[] = {1.0, 2.0, 0.5, 3.0}, scales[] = {9e3, 7e3, 12e3, 6e3};
  for (int i = 0; i < 4; ++i) {
    SyntheticCase c{"c" + std::to_string(i), weights[i]};
    c.record_s = 10000.0;
    c.turning_points = random_record(rng, 4000, scales[i]);
    write_synthetic_case(dir, c);
  }
  return dir;
}

}  // namespace

// 80 draws. Checked: (1) the draws' standard deviation of the damage against the mean of what
// the intervals say it is (half-width / t): the sample deviation of 80 draws is itself known
// to ~8% (1 / sqrt(2 x 79)), and the per-draw estimates average to a few %, so 0.75-1.33 is a
// 3-sigma band; (2) the fraction of draws whose interval holds the draws' mean: 95% of 80
// has a binomial sd of 2.4%, so >= 85% is over 4 sd below the claim.
TEST(PostPrecision, IntervalMatchesTheSpreadOverRedrawnCampaigns) {
  std::mt19937_64 rng(2026);
  const int draws = 80;
  std::vector<double> damage, half_width, dof;
  for (int d = 0; d < draws; ++d) {
    const std::string dir = draw_campaign("post_precision_" + std::to_string(d % 4), rng);
    const auto r = campaign::run_post(dir, post_config(dir, ""));
    ASSERT_EQ(r.hotspots.size(), 1u);
    const auto& h = r.hotspots[0];
    // The interval's total is the same damage, summed from the batches.
    ASSERT_NEAR(h.life_interval.total, h.life.damage, 1e-9 * h.life.damage);
    damage.push_back(h.life.damage);
    half_width.push_back(h.life_interval.half_width);
    dof.push_back(h.life_interval.dof);
  }
  double mean = 0.0;
  for (double v : damage) mean += v / draws;
  double ss = 0.0, claimed_sd = 0.0;
  int covered = 0;
  for (int d = 0; d < draws; ++d) {
    ss += (damage[d] - mean) * (damage[d] - mean);
    // The sd the interval stands for: its half-width over its own t quantile (Satterthwaite's
    // dof, ~20-40 here: the 0.5-weight case at the highest load holds half the damage).
    const int nu = static_cast<int>(std::floor(dof[d]));
    ASSERT_GE(nu, 10);
    claimed_sd += half_width[d] / postproc::student_t_two_sided_quantile(0.95, nu) / draws;
    covered += std::abs(damage[d] - mean) <= half_width[d];
  }
  const double observed_sd = std::sqrt(ss / (draws - 1));
  std::printf("observed sd / claimed sd %.3f, covered %d of %d\n", observed_sd / claimed_sd,
              covered, draws);
  EXPECT_GT(observed_sd / claimed_sd, 0.75) << observed_sd << " vs " << claimed_sd;
  EXPECT_LT(observed_sd / claimed_sd, 1.33) << observed_sd << " vs " << claimed_sd;
  EXPECT_GE(covered, 68) << covered << " of " << draws;
}

// A record that repeats one cycle has the same damage in every batch: an interval of nothing.
// With the consistent Miner rule (not a sum over cases) there is none at all.
TEST(PostPrecision, ARepeatingRecordIsExactAndConsistentMinerHasNoInterval) {
  const std::string dir = scratch_dir("post_precision_periodic");
  SyntheticCase c{"p", 1.0};
  c.record_s = 10000.0;
  for (int i = 0; i < 4000; ++i) c.turning_points.push_back(i % 2 ? -5e3 : 5e3);
  write_synthetic_case(dir, c);
  const auto r = campaign::run_post(dir, post_config(dir, ""));
  ASSERT_GT(r.hotspots[0].life.damage, 0.0);
  EXPECT_LT(r.hotspots[0].life_interval.half_width, 1e-9 * r.hotspots[0].life.damage);
  EXPECT_EQ(r.hotspots[0].life_interval.cases, 1);
  const auto consistent = campaign::run_post(dir, post_config(dir, "miner = \"consistent\"\n"));
  EXPECT_EQ(consistent.hotspots[0].life_interval.cases, 0);
  EXPECT_EQ(consistent.hotspots[0].life_interval.half_width, 0.0);
}
