#include "postproc/batch_means.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace dicamp::postproc {

double student_t_central_probability(double t, int dof) {
  if (dof < 1) throw std::invalid_argument("student_t: dof must be >= 1");
  if (std::isinf(t)) return 1.0;
  const double theta = std::atan(std::abs(t) / std::sqrt(static_cast<double>(dof)));
  const double s = std::sin(theta), c = std::cos(theta), c2 = c * c;
  if (dof % 2 == 0) {
    // 26.7.4: sin(theta) (1 + c^2/2 + (1 3)/(2 4) c^4 + ... up to c^(dof-2)).
    double term = 1.0, sum = 1.0;
    for (int k = 1; k <= dof / 2 - 1; ++k) {
      term *= c2 * (2.0 * k - 1.0) / (2.0 * k);
      sum += term;
    }
    return s * sum;
  }
  // 26.7.3: (2/pi) (theta + sin(theta) (c + (2/3) c^3 + ... up to c^(dof-2))); dof = 1: 2 theta/pi.
  double sum = 0.0;
  if (dof > 1) {
    double term = c;
    sum = term;
    for (int k = 1; k <= (dof - 3) / 2; ++k) {
      term *= c2 * (2.0 * k) / (2.0 * k + 1.0);
      sum += term;
    }
  }
  return 2.0 / std::numbers::pi * (theta + s * sum);
}

double student_t_two_sided_quantile(double confidence, int dof) {
  if (!(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("student_t: confidence must be in (0, 1)");
  if (dof < 1) throw std::invalid_argument("student_t: dof must be >= 1");
  double lo = 0.0, hi = 1.0;
  while (student_t_central_probability(hi, dof) < confidence) hi *= 2.0;
  // The probability is increasing in t: halve until the bracket is one ulp wide.
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (student_t_central_probability(mid, dof) < confidence ? lo : hi) = mid;
  }
  return hi;
}

double BatchMeansInterval::relative_half_width() const {
  if (half_width == 0.0) return 0.0;
  return mean > 0.0 ? half_width / mean : std::numeric_limits<double>::infinity();
}

BatchMeansInterval batch_means(std::span<const double> batch_values, double confidence) {
  const std::size_t k = batch_values.size();
  if (k < 2) throw std::invalid_argument("batch_means: needs at least 2 batches");
  BatchMeansInterval out;
  out.batches = static_cast<int>(k);
  double sum = 0.0;
  for (const double v : batch_values) sum += v;
  out.mean = sum / static_cast<double>(k);
  double ss = 0.0;
  for (const double v : batch_values) ss += (v - out.mean) * (v - out.mean);
  out.std_dev = std::sqrt(ss / static_cast<double>(k - 1));
  out.half_width = student_t_two_sided_quantile(confidence, out.batches - 1) * out.std_dev /
                   std::sqrt(static_cast<double>(k));
  return out;
}

double SumInterval::relative_half_width() const {
  if (half_width == 0.0) return 0.0;
  return total > 0.0 ? half_width / total : std::numeric_limits<double>::infinity();
}

double weighted_batch_variance(double weight, std::span<const double> batches) {
  const std::size_t k = batches.size();
  if (k < 2) return 0.0;
  double sum = 0.0;
  for (const double v : batches) sum += v;
  const double mean = sum / static_cast<double>(k);
  double ss = 0.0;
  for (const double v : batches) ss += (v - mean) * (v - mean);
  // Var(sum of k batches) = k s^2 with s^2 = ss / (k - 1).
  return weight * weight * static_cast<double>(k) * ss / static_cast<double>(k - 1);
}

void WeightedBatchSum::add(double weight, std::span<const double> batches, double fixed_part) {
  ++cases_;
  double sum = 0.0;
  for (const double v : batches) sum += v;
  total_ += weight * (sum + fixed_part);
  if (batches.size() < 2) {
    ++without_batches_;
    return;
  }
  const double v = weighted_batch_variance(weight, batches);
  variance_ += v;
  dof_denominator_ += v * v / static_cast<double>(batches.size() - 1);
}

SumInterval WeightedBatchSum::interval(double confidence) const {
  SumInterval out;
  out.total = total_;
  out.cases = cases_;
  out.cases_without_batches = without_batches_;
  if (!(variance_ > 0.0)) return out;
  out.dof = variance_ * variance_ / dof_denominator_;
  // The closed-form t costs O(dof) a call; beyond 1e4 degrees of freedom it is the normal
  // quantile to 1e-4 relative, so the count is capped there.
  const int dof = static_cast<int>(std::clamp(std::floor(out.dof), 1.0, 1e4));
  out.half_width = student_t_two_sided_quantile(confidence, dof) * std::sqrt(variance_);
  return out;
}

BlockDamage::BlockDamage(double slope) : slope_(slope), counter_(ResidualMode::half_cycles) {
  if (!(slope > 0.0)) throw std::invalid_argument("BlockDamage: slope must be > 0");
}

void BlockDamage::push(double turning_point) {
  counter_.push(turning_point,
                [this](const Cycle& c) { current_ += c.count * std::pow(c.range, slope_); });
}

void BlockDamage::end_block() {
  blocks_.push_back(current_);
  current_ = 0.0;
}

}  // namespace dicamp::postproc
