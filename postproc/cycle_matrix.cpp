#include "postproc/cycle_matrix.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "postproc/validation.hpp"

namespace dicamp::postproc {

std::optional<std::string> validate(const BinSpec& bins, std::string_view name) {
  if (bins.n < 1) return field_error(field_name(name, "n"), bins.n, "must be >= 1");
  if (!std::isfinite(bins.lo))
    return field_error(field_name(name, "lo"), bins.lo, "must be finite");
  if (!std::isfinite(bins.hi))
    return field_error(field_name(name, "hi"), bins.hi, "must be finite");
  if (!(bins.hi > bins.lo))
    return field_error(field_name(name, "hi"), bins.hi,
                       "must be > " + field_name(name, "lo") + " = " + number_text(bins.lo));
  return std::nullopt;
}

double bin_width(const BinSpec& bins) { return (bins.hi - bins.lo) / bins.n; }

double bin_lower(const BinSpec& bins, int i) { return bins.lo + i * bin_width(bins); }

double bin_centre(const BinSpec& bins, int i) { return bins.lo + (i + 0.5) * bin_width(bins); }

int bin_index(const BinSpec& bins, double value) {
  const double t = (value - bins.lo) * (bins.n / (bins.hi - bins.lo));
  return static_cast<int>(std::min(bins.n - 1.0, std::max(0.0, t)));
}

bool operator==(const BinSpec& a, const BinSpec& b) {
  return a.lo == b.lo && a.hi == b.hi && a.n == b.n;
}

double CycleMatrix::total() const { return std::accumulate(counts.begin(), counts.end(), 0.0); }

namespace {

CycleMatrix make_matrix(MatrixKind kind, const BinSpec& rows, const BinSpec& cols) {
  CycleMatrix m;
  m.kind = kind;
  m.rows = rows;
  m.cols = cols;
  m.counts.assign(static_cast<std::size_t>(rows.n) * static_cast<std::size_t>(cols.n), 0.0);
  return m;
}

}  // namespace

CycleMatrix make_range_mean_matrix(const BinSpec& range, const BinSpec& mean) {
  return make_matrix(MatrixKind::range_mean, range, mean);
}

CycleMatrix make_from_to_matrix(const BinSpec& levels) {
  return make_matrix(MatrixKind::from_to, levels, levels);
}

CycleMatrixSink::Axis CycleMatrixSink::axis(const BinSpec& b) {
  return Axis{b.lo, b.n / (b.hi - b.lo), b.n - 1.0, static_cast<double>(b.n)};
}

CycleMatrixSink::CycleMatrixSink(CycleMatrix& matrix)
    : counts_(matrix.counts.data()),
      clamped_(&matrix.clamped),
      kind_(matrix.kind),
      rows_(axis(matrix.rows)),
      cols_(axis(matrix.cols)),
      stride_(matrix.cols.n) {}

void add_cycles(CycleMatrix& matrix, std::span<const Cycle> cycles) {
  CycleMatrixSink sink(matrix);
  for (const Cycle& c : cycles) sink(c);
}

std::optional<std::string> accumulate(CycleMatrix& total, const CycleMatrix& part, double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight))
    return field_error("weight", weight, "must be finite and >= 0");
  if (total.kind != part.kind) return "matrix kinds differ: cannot add range/mean and from/to";
  if (!(total.rows == part.rows) || !(total.cols == part.cols) ||
      total.counts.size() != part.counts.size())
    return "matrix bins differ: every case must be counted with the same BinSpecs";
  for (std::size_t i = 0; i < total.counts.size(); ++i) total.counts[i] += weight * part.counts[i];
  total.clamped += weight * part.clamped;
  return std::nullopt;
}

void scale(CycleMatrix& matrix, double factor) {
  for (double& c : matrix.counts) c *= factor;
  matrix.clamped *= factor;
}

std::optional<std::string> validate(const Exposure& e) {
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(e.record_duration_s))
    return field_error("exposure.record_duration_s", e.record_duration_s, "must be > 0");
  if (!(e.duration_per_event_s >= 0.0) || !std::isfinite(e.duration_per_event_s))
    return field_error("exposure.duration_per_event_s", e.duration_per_event_s, "must be >= 0");
  if (!positive(e.events_per_year))
    return field_error("exposure.events_per_year", e.events_per_year, "must be > 0");
  if (!positive(e.design_life_events))
    return field_error("exposure.design_life_events", e.design_life_events, "must be > 0");
  return std::nullopt;
}

double repeats_per_year(const Exposure& e) {
  return e.events_per_year * e.duration_per_event_s / e.record_duration_s;
}

double repeats_per_design_life(const Exposure& e) {
  return e.design_life_events * e.duration_per_event_s / e.record_duration_s;
}

double design_life_years(const Exposure& e) { return e.design_life_events / e.events_per_year; }

void radial_resultant(std::span<const double> fx, std::span<const double> fy,
                      std::span<double> out) {
  if (fx.size() != fy.size() || fx.size() != out.size())
    throw std::invalid_argument("radial_resultant: fx, fy and out must have the same length");
  for (std::size_t i = 0; i < fx.size(); ++i) out[i] = std::sqrt(fx[i] * fx[i] + fy[i] * fy[i]);
}

std::vector<double> radial_resultant(std::span<const double> fx, std::span<const double> fy) {
  std::vector<double> out(fx.size());
  radial_resultant(fx, fy, out);
  return out;
}

std::vector<ExceedancePoint> exceedance(std::span<const Cycle> cycles, ExceedanceOf of) {
  std::map<double, double> per_level;
  for (const Cycle& c : cycles)
    per_level[of == ExceedanceOf::range ? c.range : std::max(c.from, c.to)] += c.count;
  std::vector<ExceedancePoint> curve(per_level.size());
  double above = 0.0;
  std::size_t i = curve.size();
  for (auto it = per_level.rbegin(); it != per_level.rend(); ++it) {
    above += it->second;
    curve[--i] = ExceedancePoint{it->first, above};
  }
  return curve;
}

std::vector<ExceedancePoint> exceedance(const CycleMatrix& m) {
  // Per-level totals first: the row for range/mean, the larger of the two levels for from/to.
  std::vector<double> per_level(static_cast<std::size_t>(m.rows.n), 0.0);
  for (int r = 0; r < m.rows.n; ++r)
    for (int c = 0; c < m.cols.n; ++c)
      per_level[static_cast<std::size_t>(m.kind == MatrixKind::range_mean ? r : std::max(r, c))] +=
          m.at(r, c);
  std::vector<ExceedancePoint> curve(per_level.size());
  double above = 0.0;
  for (int i = m.rows.n - 1; i >= 0; --i) {
    above += per_level[static_cast<std::size_t>(i)];
    curve[static_cast<std::size_t>(i)] = ExceedancePoint{bin_lower(m.rows, i), above};
  }
  return curve;
}

}  // namespace dicamp::postproc
