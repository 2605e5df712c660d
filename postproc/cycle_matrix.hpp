// Cycle matrices (range/mean and from/to), their weighted sum over a campaign, exposure scaling
// to a year and to the design life, the radial resultant channel and exceedance curves.
//
// Bin convention: BinSpec{lo, hi, n} is n equal bins over [lo, hi]; bin i holds
// [lo + i*w, lo + (i+1)*w) and the last bin also holds hi. Values outside [lo, hi] are clamped
// into the end bins, so no cycle is lost, and their weighted count is also added to
// CycleMatrix::clamped: a non-zero value means the bins were too narrow (clamping a large range
// into the last bin under-states its damage). NaN counts as outside and lands in bin 0.
// Counts are doubles: cases are weighted by probability and exposure.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "postproc/rainflow.hpp"

namespace dicamp::postproc {

struct BinSpec {
  double lo = 0.0;
  double hi = 1.0;
  int n = 1;
};

// `name` prefixes the message: "range_bins.n = 0: must be >= 1".
std::optional<std::string> validate(const BinSpec& bins, std::string_view name = "bins");

double bin_width(const BinSpec& bins);
double bin_lower(const BinSpec& bins, int i);
double bin_centre(const BinSpec& bins, int i);
int bin_index(const BinSpec& bins, double value);  // clamped, see the file comment
bool operator==(const BinSpec& a, const BinSpec& b);

enum class MatrixKind { range_mean, from_to };

struct CycleMatrix {
  MatrixKind kind = MatrixKind::range_mean;
  BinSpec rows;                // range (range_mean) or from level (from_to)
  BinSpec cols;                // mean (range_mean) or to level (from_to)
  std::vector<double> counts;  // rows.n x cols.n, row-major
  double clamped = 0.0;        // weighted count that was clamped into an end bin

  double& at(int row, int col) { return counts[index(row, col)]; }
  double at(int row, int col) const { return counts[index(row, col)]; }
  double total() const;

 private:
  std::size_t index(int row, int col) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(cols.n) +
           static_cast<std::size_t>(col);
  }
};

// Bins must be valid (validate them first); empty matrices.
CycleMatrix make_range_mean_matrix(const BinSpec& range, const BinSpec& mean);
CycleMatrix make_from_to_matrix(const BinSpec& levels);

// Rainflow sink that bins each cycle's count into a matrix. Keeps pointers into the matrix,
// which must outlive it and must not be reshaped while it is used. The per-cycle work is two
// multiplies and two clamps: no division.
class CycleMatrixSink {
 public:
  explicit CycleMatrixSink(CycleMatrix& matrix);

  void operator()(const Cycle& c) {
    const bool range_mean = kind_ == MatrixKind::range_mean;
    add(range_mean ? c.range : c.from, range_mean ? c.mean : c.to, c.count);
  }
  void add(double row_value, double col_value, double count);

 private:
  struct Axis {
    double lo, scale, last, n;
  };
  static Axis axis(const BinSpec& b);

  double* counts_;
  double* clamped_;
  MatrixKind kind_;
  Axis rows_, cols_;
  std::ptrdiff_t stride_;
};

inline void CycleMatrixSink::add(double row_value, double col_value, double count) {
  // t in bin units. Outside means t < 0 or t > n, so hi itself (t == n) belongs to the last
  // bin without being "clamped". Written as selects and bitwise ands so that g++ emits
  // maxsd/minsd and no branches; `t > 0 ? t : 0` also sends NaN to bin 0.
  const double tr = (row_value - rows_.lo) * rows_.scale;
  const double tc = (col_value - cols_.lo) * cols_.scale;
  const bool inside = (tr >= 0.0) & (tr <= rows_.n) & (tc >= 0.0) & (tc <= cols_.n);
  const double cr = tr > 0.0 ? tr : 0.0;
  const double cc = tc > 0.0 ? tc : 0.0;
  const auto r = static_cast<std::ptrdiff_t>(rows_.last < cr ? rows_.last : cr);
  const auto c = static_cast<std::ptrdiff_t>(cols_.last < cc ? cols_.last : cc);
  counts_[r * stride_ + c] += count;
  *clamped_ += count * static_cast<double>(!inside);
}

// Bins every cycle of a list.
void add_cycles(CycleMatrix& matrix, std::span<const Cycle> cycles);

// total += weight * part. The campaign total is the sum over cases of
// case matrix x probability x exposure repeats (see Exposure). Fails, leaving `total`
// unchanged, if the kinds or bins differ or the weight is negative or not finite.
[[nodiscard]] std::optional<std::string> accumulate(CycleMatrix& total, const CycleMatrix& part,
                                                    double weight);

void scale(CycleMatrix& matrix, double factor);

// How often one simulated record repeats in service, for a case whose condition occurs during
// part of each embarked cycle (the reference paper 002: 10,000 s records, 480 embarked cycles
// a year, 12,000 over the design life, phases of a few minutes per cycle, Tables 2-3).
struct Exposure {
  double record_duration_s = 0.0;     // length of the record the case matrix was counted over
  double duration_per_event_s = 0.0;  // time spent in this condition per embarked cycle
  double events_per_year = 0.0;       // embarked cycles per year (480 in the paper)
  double design_life_events = 0.0;    // embarked cycles over the design life (12,000)
};

std::optional<std::string> validate(const Exposure& e);
// events_per_year * duration_per_event_s / record_duration_s.
double repeats_per_year(const Exposure& e);
// design_life_events * duration_per_event_s / record_duration_s = per year x design_life_years.
double repeats_per_design_life(const Exposure& e);
// design_life_events / events_per_year (25 years in the paper). Scaling a per-year matrix by
// this gives the design-life matrix; doubling it doubles every count and the damage.
double design_life_years(const Exposure& e);

// Radial resultant sqrt(fx^2 + fy^2), sample by sample, formed before counting (the paper's
// radial probe load is the resultant of its longitudinal and lateral components). The sizes
// must match (std::invalid_argument otherwise). Plain sqrt, not hypot: loads are far from
// overflow and hypot costs several times more per sample.
void radial_resultant(std::span<const double> fx, std::span<const double> fy,
                      std::span<double> out);
std::vector<double> radial_resultant(std::span<const double> fx, std::span<const double> fy);

// Exceedance curve: cycles whose value is >= level, levels ascending (cycles non-increasing).
struct ExceedancePoint {
  double level;
  double cycles;
};
enum class ExceedanceOf { range, peak };  // peak = max(from, to) of the cycle

// One point per distinct value in the list.
std::vector<ExceedancePoint> exceedance(std::span<const Cycle> cycles, ExceedanceOf of);
// One point per bin, at the bin's lower edge: range exceedance for a range/mean matrix, peak
// exceedance (peak bin = max(from bin, to bin)) for a from/to matrix. Exact at bin edges for
// cycles that were not clamped.
std::vector<ExceedancePoint> exceedance(const CycleMatrix& matrix);

}  // namespace dicamp::postproc
