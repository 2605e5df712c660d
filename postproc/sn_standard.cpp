#include "postproc/sn_standard.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "postproc/validation.hpp"

namespace dicamp::postproc {
namespace {

constexpr double kPaPerMPa = 1e6;

bool positive_finite(double v) { return v > 0.0 && std::isfinite(v); }

// log10 of the stress range where lines k - 1 and k cross.
double log_knee_stress(const StandardSnCurve& c, std::size_t k) {
  return (c.log_a[k] - c.log_a[k - 1]) / (c.slopes[k] - c.slopes[k - 1]);
}

}  // namespace

std::optional<std::string> validate(const StandardSnCurve& c, std::string_view prefix) {
  if (c.log_a.empty()) return field_name(prefix, "log_a") + ": at least one line is needed";
  if (c.slopes.size() != c.log_a.size())
    return field_name(prefix, "slopes") + ": " + std::to_string(c.slopes.size()) + " values for " +
           std::to_string(c.log_a.size()) + " lines: sizes must match";
  for (std::size_t k = 0; k < c.log_a.size(); ++k) {
    if (!std::isfinite(c.log_a[k]))
      return field_error(indexed_name(prefix, "log_a", k), c.log_a[k], "must be finite");
    if (!positive_finite(c.slopes[k]))
      return field_error(indexed_name(prefix, "slopes", k), c.slopes[k], "must be > 0");
    // Increasing slopes make each later line flatter in S over N, so consecutive lines cross
    // once and the knees follow in order of cycles (checked next).
    if (k > 0 && !(c.slopes[k] > c.slopes[k - 1]))
      return field_error(indexed_name(prefix, "slopes", k), c.slopes[k],
                         "slopes must increase from line to line");
    if (k > 1 && !(log_knee_stress(c, k) < log_knee_stress(c, k - 1)))
      return field_error(indexed_name(prefix, "log_a", k), c.log_a[k],
                         "the lines must cross in order of increasing cycles");
  }
  if (!(c.cutoff_cycles >= 0.0) || !std::isfinite(c.cutoff_cycles))
    return field_error(field_name(prefix, "cutoff_cycles"), c.cutoff_cycles,
                       "must be finite and >= 0");
  if (!positive_finite(c.reference_thickness_mm))
    return field_error(field_name(prefix, "reference_thickness_mm"), c.reference_thickness_mm,
                       "must be > 0");
  if (!(c.thickness_exponent >= 0.0) || !std::isfinite(c.thickness_exponent))
    return field_error(field_name(prefix, "thickness_exponent"), c.thickness_exponent,
                       "must be finite and >= 0");
  return std::nullopt;
}

double thickness_factor(const StandardSnCurve& c, double thickness_mm) {
  if (!(thickness_mm > c.reference_thickness_mm)) return 1.0;
  return std::pow(thickness_mm / c.reference_thickness_mm, c.thickness_exponent);
}

double standard_cycles(const StandardSnCurve& c, double range_mpa, double thickness_mm) {
  const double log_s = std::log10(range_mpa * thickness_factor(c, thickness_mm));
  double log_n = c.log_a[0] - c.slopes[0] * log_s;
  for (std::size_t k = 1; k < c.log_a.size(); ++k)
    log_n = std::max(log_n, c.log_a[k] - c.slopes[k] * log_s);
  return std::pow(10.0, log_n);
}

SnCurve make_sn_curve(const StandardSnCurve& c, double thickness_mm) {
  // The knees where consecutive lines cross; the anchor a decade before the first knee (or at
  // 1e4 cycles for a single line), on the first line.
  BasquinParams p;
  for (std::size_t k = 1; k < c.log_a.size(); ++k)
    p.knee_cycles.push_back(
        std::pow(10.0, c.log_a[k - 1] - c.slopes[k - 1] * log_knee_stress(c, k)));
  p.cycles = p.knee_cycles.empty() ? 1e4 : std::min(1e4, 0.1 * p.knee_cycles.front());
  const double range_mpa = std::pow(10.0, (c.log_a[0] - std::log10(p.cycles)) / c.slopes[0]);
  // The thickness effect multiplies the applied range, i.e. divides the curve's stresses.
  p.stress_pa = 0.5 * range_mpa * kPaPerMPa / thickness_factor(c, thickness_mm);
  p.slopes = c.slopes;
  if (c.cutoff_cycles > 0.0) {
    p.tail.kind = SnTail::cutoff;
    p.tail.cutoff_cycles = c.cutoff_cycles;
  }
  return make_sn_curve(p);
}

BasquinParams detail_category_curve(double detail_category_mpa, double reference_cycles,
                                    std::vector<double> slopes, std::vector<double> knee_cycles,
                                    double cutoff_cycles) {
  BasquinParams p;
  p.stress_pa = 0.5 * detail_category_mpa * kPaPerMPa;
  p.cycles = reference_cycles;
  p.slopes = std::move(slopes);
  p.knee_cycles = std::move(knee_cycles);
  if (cutoff_cycles > 0.0) {
    p.tail.kind = SnTail::cutoff;
    p.tail.cutoff_cycles = cutoff_cycles;
  }
  return p;
}

}  // namespace dicamp::postproc
