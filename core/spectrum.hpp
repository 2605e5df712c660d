// Wave spectra (one-sided, in wave frequency omega, rad/s; S in m^2 s / rad) and directional
// spreading. All spectra are normalised so that m0 = Hs^2 / 16.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::core {

enum class SpectrumKind { bretschneider, jonswap, pierson_moskowitz };
// The single name table: parsing, help text and "valid values are ..." errors.
inline constexpr std::array<std::pair<std::string_view, SpectrumKind>, 4> kSpectrumNames{{
    {"bretschneider", SpectrumKind::bretschneider},
    {"ittc", SpectrumKind::bretschneider},  // ITTC two-parameter = Bretschneider form
    {"jonswap", SpectrumKind::jonswap},
    {"pierson_moskowitz", SpectrumKind::pierson_moskowitz},
}};

// Which characteristic period the user gave for the two-parameter spectra.
enum class PeriodKind { tp, t1, tz };
inline constexpr std::array<std::pair<std::string_view, PeriodKind>, 3> kPeriodNames{
    {{"tp", PeriodKind::tp}, {"t1", PeriodKind::t1}, {"tz", PeriodKind::tz}}};

struct SpectrumParams {
  SpectrumKind kind = SpectrumKind::bretschneider;
  double hs_m = 1.0;      // significant wave height (4 sqrt(m0))
  double tp_s = 8.0;      // peak (modal) period
  double gamma = 3.3;     // JONSWAP peak enhancement (1 = Bretschneider)
  double sigma_a = 0.07;  // JONSWAP width for omega <= omega_p
  double sigma_b = 0.09;  // JONSWAP width for omega > omega_p
};

std::optional<std::string> validate(const SpectrumParams& p);

// Described keys (core/param.hpp) of a [motion] table with kind = "seaway" (and of
// `dicamp seaway`'s flags): hs_m and tp_s are required unless sea_state names them (or tz_s /
// t1_s gives the period, or the spectrum is pierson_moskowitz), which the readers check.
template <class V>
void describe(V& v, SpectrumParams& p) {
  v.choice({"spectrum", "spectrum shape"}, p.kind, kSpectrumNames);
  v.number({"hs_m", "significant wave height (required unless sea_state gives it)",
            ranges::wave_height_m()},
           p.hs_m);
  v.number({"gamma", "JONSWAP peak enhancement (1 = Bretschneider)", Rule::range(1.0, 20.0)},
           p.gamma);
  v.number({"sigma_a", "JONSWAP width below the peak", ranges::spectral_width()}, p.sigma_a);
  v.number({"sigma_b", "JONSWAP width above the peak", ranges::spectral_width()}, p.sigma_b);
  v.number({"tp_s", "peak (modal) period (required unless sea_state, tz_s or t1_s gives it)",
            ranges::wave_period_s()},
           p.tp_s);
}

// Fully developed Pierson-Moskowitz sea for a wind speed at 19.5 m:
// Hs = 0.2092 U^2/g, omega_p = 0.8772 g/U (from alpha = 0.0081, beta = 0.74).
SpectrumParams pierson_moskowitz_from_wind(double wind_speed_m_s);

// Period ratios T/Tp of a spectrum shape (independent of Tp and Hs). Bretschneider:
// T1 = 0.7718 Tp, Tz = 0.7104 Tp (closed form); JONSWAP: computed from the spectral moments.
double period_ratio(const SpectrumParams& shape, PeriodKind kind);
// Tp from a given T1 or Tz for the shape of `shape` (its tp_s is ignored).
double peak_period_from(const SpectrumParams& shape, PeriodKind kind, double period_s);

class WaveSpectrum {
 public:
  explicit WaveSpectrum(const SpectrumParams& params);
  double density(double omega) const;  // S(omega), m^2 s/rad; 0 for omega <= 0
  // n-th spectral moment over [lo, hi] by composite Simpson integration.
  double moment(int n, double omega_lo, double omega_hi, int intervals = 20000) const;
  // Frequency below which the given fraction of m0 lies (bisection on the integrated energy).
  double energy_quantile(double fraction) const;
  double peak_frequency() const { return omega_p_; }
  const SpectrumParams& params() const { return params_; }

 private:
  double shape(double omega) const;  // unnormalised
  SpectrumParams params_;
  double omega_p_;
  double scale_ = 1.0;  // normalisation so that m0 = Hs^2/16 exactly (JONSWAP)
};

// cos-2s directional spreading D(theta) = C(s) cos^{2s}(theta/2), theta in (-pi, pi],
// C(s) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)); integrates to 1.
double spreading_density(double s, double theta);
// Inverse of the spreading CDF: the direction below which `u` (0..1) of the energy lies.
double spreading_quantile(double s, double u);

}  // namespace dicamp::core
