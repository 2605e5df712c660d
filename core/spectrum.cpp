#include "core/spectrum.hpp"

#include <cmath>
#include <sstream>

#include "core/number_text.hpp"
#include "core/types.hpp"

namespace dicamp::core {
namespace {

// Integrates S_shape over a range wide enough to hold all but ~1e-10 of the energy.
double integrate_shape(const auto& f, double omega_p) {
  const double lo = 0.2 * omega_p, hi = 40.0 * omega_p;
  const int n = 40000;
  const double h = (hi - lo) / n;
  double sum = f(lo) + f(hi);
  for (int i = 1; i < n; ++i) sum += f(lo + i * h) * ((i % 2) ? 4.0 : 2.0);
  return sum * h / 3.0;
}

}  // namespace

std::optional<std::string> validate(const SpectrumParams& p) {
  std::ostringstream os;
  if (!(p.hs_m > 0.0))
    os << "hs_m = " << number_text(p.hs_m) << ": must be > 0";
  else if (!(p.tp_s > 0.0))
    os << "tp_s = " << number_text(p.tp_s) << ": must be > 0";
  else if (p.kind == SpectrumKind::jonswap && !(p.gamma >= 1.0 && p.gamma <= 20.0))
    os << "gamma = " << number_text(p.gamma) << ": must be in [1, 20]";
  else if (p.kind == SpectrumKind::jonswap && !(p.sigma_a > 0.0 && p.sigma_b > 0.0))
    os << "sigma_a/sigma_b = " << number_text(p.sigma_a) << "/" << number_text(p.sigma_b)
       << ": must be > 0";
  else
    return std::nullopt;
  return os.str();
}

SpectrumParams pierson_moskowitz_from_wind(double u) {
  SpectrumParams p;
  p.kind = SpectrumKind::pierson_moskowitz;
  // m0 = alpha g^2 / (4 beta g^4/U^4) with alpha = 0.0081, beta = 0.74.
  p.hs_m = 4.0 * std::sqrt(0.0081 * std::pow(u, 4) / (4.0 * 0.74 * kGravity * kGravity));
  const double omega_p = std::pow(0.74 / 1.25, 0.25) * kGravity / u;
  p.tp_s = kTwoPi / omega_p;
  return p;
}

WaveSpectrum::WaveSpectrum(const SpectrumParams& params)
    : params_(params), omega_p_(kTwoPi / params.tp_s) {
  if (params_.kind == SpectrumKind::jonswap && params_.gamma != 1.0) {
    // The common closed-form normalisation (1 - 0.287 ln gamma) is only ~1% accurate;
    // integrating once gives m0 = Hs^2/16 to the integration accuracy.
    const double m0 = integrate_shape([this](double w) { return shape(w); }, omega_p_);
    scale_ = params_.hs_m * params_.hs_m / 16.0 / m0;
  }
}

double WaveSpectrum::shape(double omega) const {
  if (omega <= 0.0) return 0.0;
  const double hs = params_.hs_m;
  const double r = omega_p_ / omega;
  const double r4 = r * r * r * r;
  // Bretschneider / ITTC two-parameter: S = 5/16 Hs^2 wp^4 / w^5 exp(-5/4 (wp/w)^4).
  double s = 5.0 / 16.0 * hs * hs * r4 / omega * std::exp(-1.25 * r4);
  if (params_.kind == SpectrumKind::jonswap && params_.gamma != 1.0) {
    const double sigma = omega <= omega_p_ ? params_.sigma_a : params_.sigma_b;
    const double d = (omega - omega_p_) / (sigma * omega_p_);
    s *= std::pow(params_.gamma, std::exp(-0.5 * d * d));
  }
  return s;
}

double WaveSpectrum::density(double omega) const { return scale_ * shape(omega); }

double WaveSpectrum::moment(int n, double lo, double hi, int intervals) const {
  if (intervals % 2) ++intervals;
  const double h = (hi - lo) / intervals;
  auto f = [&](double w) { return std::pow(w, n) * density(w); };
  double sum = f(lo) + f(hi);
  for (int i = 1; i < intervals; ++i) sum += f(lo + i * h) * ((i % 2) ? 4.0 : 2.0);
  return sum * h / 3.0;
}

double WaveSpectrum::energy_quantile(double fraction) const {
  const double lo = 0.2 * omega_p_, hi = 40.0 * omega_p_;
  const double total = moment(0, lo, hi, 8000);
  double a = lo, b = hi;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (a + b);
    (moment(0, lo, mid, 2000) < fraction * total ? a : b) = mid;
  }
  return 0.5 * (a + b);
}

double period_ratio(const SpectrumParams& shape, PeriodKind kind) {
  if (kind == PeriodKind::tp) return 1.0;
  SpectrumParams unit = shape;
  unit.tp_s = 1.0;
  unit.hs_m = 1.0;
  if (unit.kind != SpectrumKind::jonswap || unit.gamma == 1.0) {
    // Closed form for the Bretschneider shape: m_n ~ B^{(n-4)/4} Gamma((4-n)/4), B = 1.25 wp^4.
    const double b14 = std::pow(1.25, 0.25);
    return kind == PeriodKind::t1 ? 1.0 / (b14 * std::tgamma(0.75))
                                  : 1.0 / (b14 * std::pow(kPi, 0.25));
  }
  const WaveSpectrum s(unit);
  const double wp = s.peak_frequency();
  const double m0 = s.moment(0, 0.2 * wp, 40.0 * wp);
  if (kind == PeriodKind::t1) return kTwoPi * m0 / s.moment(1, 0.2 * wp, 40.0 * wp);
  return kTwoPi * std::sqrt(m0 / s.moment(2, 0.2 * wp, 40.0 * wp));
}

double peak_period_from(const SpectrumParams& shape, PeriodKind kind, double period_s) {
  return period_s / period_ratio(shape, kind);
}

double spreading_density(double s, double theta) {
  const double c = std::exp(std::lgamma(s + 1.0) - std::lgamma(s + 0.5)) / (2.0 * std::sqrt(kPi));
  return c * std::pow(std::cos(0.5 * theta), 2.0 * s);
}

double spreading_quantile(double s, double u) {
  // The CDF has no closed form for non-integer s: tabulate it once per call on a fine grid.
  constexpr int n = 4000;
  const double h = kTwoPi / n;
  double cdf = 0.0, prev = spreading_density(s, -kPi);
  for (int i = 1; i <= n; ++i) {
    const double th = -kPi + i * h;
    const double cur = spreading_density(s, th);
    const double next = cdf + 0.5 * (prev + cur) * h;
    if (next >= u) return th - h + h * (u - cdf) / std::max(next - cdf, 1e-300);
    cdf = next;
    prev = cur;
  }
  return kPi;
}

}  // namespace dicamp::core
