// Student t quantiles, batch-means intervals and the per-block damage sums of the record-length
// monitor (postproc/batch_means.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "postproc/batch_means.hpp"

namespace {

using namespace dicamp::postproc;

// Two-sided quantiles t_{dof, (1 + c) / 2} as printed (3 decimals) in [ABRAMOWITZ64] Table 26.10
// and every statistics text: the closed form must give them to the printed rounding (5e-4).
TEST(StudentT, QuantilesMatchThePrintedTable) {
  struct Row {
    double confidence;
    int dof;
    double t;
  };
  for (const Row& r :
       {Row{0.95, 1, 12.706}, Row{0.95, 2, 4.303}, Row{0.95, 3, 3.182}, Row{0.95, 4, 2.776},
        Row{0.95, 9, 2.262}, Row{0.95, 19, 2.093}, Row{0.95, 30, 2.042}, Row{0.90, 4, 2.132},
        Row{0.90, 10, 1.812}, Row{0.99, 5, 4.032}, Row{0.80, 7, 1.415}})
    EXPECT_NEAR(student_t_two_sided_quantile(r.confidence, r.dof), r.t, 5e-4)
        << r.confidence << " " << r.dof;
}

// Exact values of the closed forms: Cauchy (dof 1) P(|T| <= 1) = 1/2; dof 2: t / sqrt(2 + t^2).
TEST(StudentT, ClosedFormsAtHandValues) {
  EXPECT_DOUBLE_EQ(student_t_central_probability(1.0, 1), 0.5);
  EXPECT_NEAR(student_t_central_probability(2.0, 2), 2.0 / std::sqrt(6.0), 1e-15);
  // Large dof: t_{1000, 0.975} = 1.962 (tables, 3 decimals); towards the normal's 1.959964 as
  // 1 + (z^2 + 1) / (4 dof) [ABRAMOWITZ64 26.7.5]: 1.95999 at 1e5 (to 1e-5).
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 1000), 1.962, 5e-4);
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 100000), 1.959964 * (1 + 4.8414 / 4e5), 1e-5);
  EXPECT_THROW(student_t_two_sided_quantile(1.0, 3), std::invalid_argument);
  EXPECT_THROW(student_t_two_sided_quantile(0.9, 0), std::invalid_argument);
}

// {1, 2, 3, 4}: mean 2.5, s = sqrt(5/3), half-width t_{3, 0.975} s / 2 = 3.18245 x 1.29099 / 2.
TEST(BatchMeans, IntervalByHand) {
  const std::vector<double> b{1, 2, 3, 4};
  const BatchMeansInterval ci = batch_means(b, 0.95);
  EXPECT_EQ(ci.batches, 4);
  EXPECT_DOUBLE_EQ(ci.mean, 2.5);
  EXPECT_NEAR(ci.std_dev, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(ci.half_width, 3.182446305 * std::sqrt(5.0 / 3.0) / 2.0, 1e-8);
  EXPECT_NEAR(ci.relative_half_width(), ci.half_width / 2.5, 1e-15);
  const std::vector<double> zeros{0, 0, 0};
  EXPECT_EQ(batch_means(zeros, 0.9).relative_half_width(), 0.0);  // nothing to estimate
  EXPECT_THROW(batch_means(std::vector<double>{1.0}, 0.9), std::invalid_argument);
}

// Coverage: on independent normal batches the 90% interval holds the true mean in ~90% of
// 4000 trials (binomial sd 0.47%: 1.5% is over 3 sd).
TEST(BatchMeans, CoversTheMeanAtTheStatedConfidence) {
  std::mt19937_64 rng(15);
  std::normal_distribution<double> n(10.0, 3.0);
  int covered = 0;
  const int trials = 4000;
  for (int i = 0; i < trials; ++i) {
    std::vector<double> b(6);
    for (double& v : b) v = n(rng);
    const BatchMeansInterval ci = batch_means(b, 0.9);
    covered += std::abs(ci.mean - 10.0) <= ci.half_width;
  }
  EXPECT_NEAR(covered / static_cast<double>(trials), 0.9, 0.015);
}

// Two cases by hand: weights 2 and 1, batches {1, 2, 3} (s^2 = 1, k = 3: Var = 3) and {4, 6}
// (s^2 = 2, k = 2: Var = 4), fixed parts 0.5 and 0. Total 2 (6 + 0.5) + 10 = 23; Var = 4 x 3 +
// 4 = 16; Satterthwaite dof 16^2 / (12^2 / 2 + 4^2 / 1) = 256 / 88 = 2.909 -> t at 2 dof
// (4.302653 for 95%, the printed table); a case of one batch adds its total, no spread.
TEST(WeightedBatchSum, IntervalByHand) {
  WeightedBatchSum sum;
  sum.add(2.0, std::vector<double>{1, 2, 3}, 0.5);
  sum.add(1.0, std::vector<double>{4, 6}, 0.0);
  sum.add(3.0, std::vector<double>{7}, 0.0);
  const SumInterval iv = sum.interval(0.95);
  EXPECT_DOUBLE_EQ(iv.total, 23.0 + 21.0);
  EXPECT_NEAR(iv.dof, 256.0 / 88.0, 1e-12);
  EXPECT_NEAR(iv.half_width, 4.302653 * 4.0, 1e-5);
  EXPECT_EQ(iv.cases, 3);
  EXPECT_EQ(iv.cases_without_batches, 1);
  EXPECT_NEAR(iv.relative_half_width(), iv.half_width / 44.0, 1e-15);
  EXPECT_EQ(WeightedBatchSum{}.interval(0.95).relative_half_width(), 0.0);
}

// Coverage of the campaign's interval, checked against what it claims: 300 cases of skewed
// (gamma, shape 0.5: a few large cycles make most damage) batch sums, 4 to 20 batches each,
// weights over 3 decades; the 95% interval of the weighted total holds the true total
// sum w_i k_i mu_i in 95% of 2000 trials (binomial sd 0.49%: 2% is 4 sd; the sum of 300
// skewed cases is near normal, which is what the interval assumes).
TEST(WeightedBatchSum, CoversTheWeightedTotalAtTheStatedConfidence) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Case {
    double w, mu;
    int k;
  };
  std::vector<Case> cases;
  double truth = 0.0;
  for (int i = 0; i < 300; ++i) {
    const Case c{std::pow(10.0, 3.0 * u(rng)), 1.0 + 9.0 * u(rng),
                 4 + static_cast<int>(17 * u(rng))};
    cases.push_back(c);
    truth += c.w * c.k * c.mu;
  }
  int covered = 0;
  const int trials = 2000;
  std::vector<double> b;
  for (int t = 0; t < trials; ++t) {
    WeightedBatchSum sum;
    for (const Case& c : cases) {
      std::gamma_distribution<double> g(0.5, c.mu / 0.5);
      b.assign(static_cast<std::size_t>(c.k), 0.0);
      for (double& v : b) v = g(rng);
      sum.add(c.w, b, 0.0);
    }
    const SumInterval iv = sum.interval(0.95);
    covered += std::abs(iv.total - truth) <= iv.half_width;
  }
  EXPECT_NEAR(covered / static_cast<double>(trials), 0.95, 0.02);
}

// The blocks' sums are the record's rainflow cycles (one count over the whole record) less
// the residue, wherever the blocks are cut: sum count x range^m of count_cycles less the
// residue's half cycles. Hand case first (ASTM E1049 5.4.4, m = 1): 0 3 1 | 2 0 4 closes
// nothing in the first block; in the second, 0 closes (1, 2) (range 1) and then the start-point
// half cycle (0, 3), and 4 the half cycle (3, 0): 1 + 1.5 + 1.5 = 4.
TEST(BlockDamage, BlocksHoldTheClosedCyclesOfOneCount) {
  BlockDamage hand(1.0);
  for (const double p : {0.0, 3.0, 1.0}) hand.push(p);
  hand.end_block();
  for (const double p : {2.0, 0.0, 4.0}) hand.push(p);
  hand.end_block();
  ASSERT_EQ(hand.blocks().size(), 2u);
  EXPECT_DOUBLE_EQ(hand.blocks()[0], 0.0);
  EXPECT_DOUBLE_EQ(hand.blocks()[1], 4.0);

  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<double> points(5000);
  for (double& p : points) p = n(rng);
  const std::vector<double> tp = extract_turning_points(points);
  const double m = 5.0;
  double closed = 0.0;
  RainflowCounter counter;
  counter.push(std::span<const double>(tp),
               [&](const Cycle& c) { closed += c.count * std::pow(c.range, m); });
  for (const std::size_t block : {1u, 7u, 100u, 999u}) {
    BlockDamage d(m);
    for (std::size_t i = 0; i < tp.size(); ++i) {
      d.push(tp[i]);
      if ((i + 1) % block == 0) d.end_block();
    }
    d.end_block();
    double sum = 0.0;
    for (const double b : d.blocks()) sum += b;
    EXPECT_NEAR(sum, closed, 1e-12 * closed) << block;
  }
}

}  // namespace
