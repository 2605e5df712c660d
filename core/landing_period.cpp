#include "core/landing_period.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/number_text.hpp"

namespace dicamp::core {
namespace {

double rms(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v * v;
  return x.empty() ? 0.0 : std::sqrt(s / static_cast<double>(x.size()));
}

// Adds e_x into `out` as the running maximum.
void accumulate_term(std::span<const double> x, std::span<const double> xd, double limit,
                     std::vector<double>& out) {
  const double sx = rms(x), sxd = rms(xd);
  const double w = sx > 0 ? sxd / sx : 0.0;
  const double inv_w2 = w > 0 ? 1.0 / (w * w) : 0.0;
  const double inv_l2 = 1.0 / (limit * limit);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = std::max(out[i], (x[i] * x[i] + xd[i] * xd[i] * inv_w2) * inv_l2);
}

}  // namespace

std::optional<std::string> validate(const EnergyIndexParams& p) {
  std::ostringstream os;
  if (!(p.roll_limit_rad > 0))
    os << "roll_limit = " << number_text(p.roll_limit_rad) << ": must be > 0";
  else if (!(p.pitch_limit_rad > 0))
    os << "pitch_limit = " << number_text(p.pitch_limit_rad) << ": must be > 0";
  else if (!(p.heave_rate_limit_m_s > 0))
    os << "heave_rate_limit_m_s = " << number_text(p.heave_rate_limit_m_s) << ": must be > 0";
  else if (!(p.threshold > 0))
    os << "threshold = " << number_text(p.threshold) << ": must be > 0";
  else if (!(p.min_window_s > 0))
    os << "min_window_s = " << number_text(p.min_window_s) << ": must be > 0";
  else
    return std::nullopt;
  return os.str();
}

std::vector<double> energy_index(const EnergyIndexParams& p, std::span<const double> roll,
                                 std::span<const double> roll_rate, std::span<const double> pitch,
                                 std::span<const double> pitch_rate,
                                 std::span<const double> heave_rate,
                                 std::span<const double> heave_acc) {
  std::vector<double> ei(roll.size(), 0.0);
  accumulate_term(roll, roll_rate, p.roll_limit_rad, ei);
  accumulate_term(pitch, pitch_rate, p.pitch_limit_rad, ei);
  accumulate_term(heave_rate, heave_acc, p.heave_rate_limit_m_s, ei);
  return ei;
}

std::vector<QuiescentWindow> quiescent_windows(const EnergyIndexParams& p,
                                               std::span<const double> t,
                                               std::span<const double> index) {
  std::vector<QuiescentWindow> out;
  std::size_t i = 0;
  while (i < index.size()) {
    if (index[i] > p.threshold) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j + 1 < index.size() && index[j + 1] <= p.threshold) ++j;
    if (t[j] - t[i] >= p.min_window_s) out.push_back({t[i], t[j]});
    i = j + 1;
  }
  return out;
}

}  // namespace dicamp::core
