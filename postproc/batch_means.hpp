// The confidence interval of a long-run rate from batch means, and the per-block damage sums a
// record-length monitor feeds it (campaign/run/record_monitor.hpp). No I/O, no core.
//
// Batch means [LAWKELTON00 9.5.3]: a stationary record cut into k blocks long compared with its
// correlation time gives k nearly independent, nearly normal block means; the mean rate then
// lies within mean +- t_{k-1, (1+c)/2} s / sqrt(k) with confidence c (s the blocks' sample
// standard deviation). Stopping when that half-width is a fraction g of the mean is the
// sequential relative-precision procedure of [LAWKELTON00 9.4.2] (which stops at
// g' = g / (1 + g) to bound the relative error of the mean by g).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "postproc/rainflow.hpp"

namespace dicamp::postproc {

// P(|T| <= t) for Student's t with `dof` >= 1 degrees of freedom: the closed forms for integer
// dof of [ABRAMOWITZ64 26.7.3, 26.7.4] (exact, no series truncation). t < 0 counts as |t|.
double student_t_central_probability(double t, int dof);

// The t > 0 with P(|T| <= t) = confidence, for 0 < confidence < 1 and dof >= 1 (bisection on
// the closed form to the last bit). Throws std::invalid_argument outside those.
double student_t_two_sided_quantile(double confidence, int dof);

struct BatchMeansInterval {
  int batches = 0;
  double mean = 0.0;
  double std_dev = 0.0;     // sample standard deviation of the batch values (k - 1 divisor)
  double half_width = 0.0;  // of the confidence interval of the mean
  // half_width / mean; 0 when every batch is 0 (nothing to estimate), +inf for a mean <= 0
  // with spread.
  double relative_half_width() const;
};

// The interval from k >= 2 batch values at `confidence`; throws std::invalid_argument for
// fewer batches or a confidence outside (0, 1).
BatchMeansInterval batch_means(std::span<const double> batch_values, double confidence);

// The confidence interval of a weighted sum of independent cases' totals (a campaign's
// design-life damage: the sum over cases of yearly repeats x design life x the case's damage),
// each case's total the sum of its k batch values plus a part without spread. A case's
// variance is k s^2 (s the batches' sample deviation, the batches nearly independent:
// [LAWKELTON00 9.5.3]), the sum's the weighted sum of those (the cases run on independent wave
// seeds), and its degrees of freedom Welch-Satterthwaite's [SATTERTHWAITE46]
// (sum v_i)^2 / sum v_i^2 / (k_i - 1): few spread cases give a wide t, many the normal limit.
struct SumInterval {
  double total = 0.0;
  double half_width = 0.0;  // 0: no case has spread (or none has 2 batches)
  double dof = 0.0;         // Welch-Satterthwaite's, before rounding down (0: no spread)
  int cases = 0, cases_without_batches = 0;
  // half_width / total; 0 when there is no spread, +inf for a total <= 0 with spread.
  double relative_half_width() const;
  // Some case had the batches to estimate a spread from (else there is no interval at all,
  // which is not an exact total).
  bool estimated() const { return cases > cases_without_batches; }
};

// One case's share of the variance: weight^2 k s^2 for k >= 2 batches, 0 for fewer.
double weighted_batch_variance(double weight, std::span<const double> batches);

class WeightedBatchSum {
 public:
  // A case: `weight` x (sum of `batches` + `fixed_part`). A case with fewer than 2 batches adds
  // its total without spread and is counted in cases_without_batches.
  void add(double weight, std::span<const double> batches, double fixed_part);
  SumInterval interval(double confidence) const;

 private:
  double total_ = 0.0, variance_ = 0.0, dof_denominator_ = 0.0;
  int cases_ = 0, without_batches_ = 0;
};

// Damage-equivalent sums per block of a record: sum over rainflow cycles (ASTM E1049 5.4.4,
// one count over the whole record) of count x range^m, a cycle put in the block in which it
// closes (the leading half cycles of the start-point rule too; the residue at the record's
// end in none). The blocks' sums add up to the record's sum less its residue, so their mean
// over equal blocks is the record's damage rate per block for any S-N curve of slope m up to
// the curve's constant and the blocks' unequal share of the few cycles that span them.
class BlockDamage {
 public:
  explicit BlockDamage(double slope);
  void push(double turning_point);
  void end_block();  // the cycles closed since the last end_block() form one block
  const std::vector<double>& blocks() const { return blocks_; }

 private:
  double slope_;
  RainflowCounter counter_;
  double current_ = 0.0;
  std::vector<double> blocks_;
};

}  // namespace dicamp::postproc
