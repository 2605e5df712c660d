#include "core/seaway.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/number_text.hpp"
#include "core/types.hpp"

namespace dicamp::core {
namespace {

// Cumulative energy of the spectrum on a fine grid, for equal-energy bin edges and bin energies.
struct EnergyTable {
  std::vector<double> omega, cumulative;
  double at(double w) const {
    if (w <= omega.front()) return 0.0;
    if (w >= omega.back()) return cumulative.back();
    const auto i =
        static_cast<std::size_t>(std::upper_bound(omega.begin(), omega.end(), w) - omega.begin()) -
        1;
    const double t = (w - omega[i]) / (omega[i + 1] - omega[i]);
    return cumulative[i] + t * (cumulative[i + 1] - cumulative[i]);
  }
  double inverse(double e) const {
    const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), e);
    if (it == cumulative.begin()) return omega.front();
    if (it == cumulative.end()) return omega.back();
    const auto i = static_cast<std::size_t>(it - cumulative.begin()) - 1;
    const double de = cumulative[i + 1] - cumulative[i];
    return omega[i] + (de > 0 ? (e - cumulative[i]) / de : 0.0) * (omega[i + 1] - omega[i]);
  }
};

EnergyTable energy_table(const WaveSpectrum& s, double lo, double hi) {
  // Trapezoid on 20,000 cells: the bin energies are exact to ~1e-8 relative, far below the
  // sampling variability of any record.
  constexpr int n = 20000;
  EnergyTable t;
  t.omega.resize(n + 1);
  t.cumulative.resize(n + 1);
  const double h = (hi - lo) / n;
  double prev = s.density(lo), acc = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = lo + i * h;
    const double cur = s.density(w);
    if (i > 0) acc += 0.5 * (prev + cur) * h;
    t.omega[i] = w;
    t.cumulative[i] = acc;
    prev = cur;
  }
  return t;
}

}  // namespace

std::optional<std::string> validate(const SeawayParams& p) {
  if (auto e = validate(p.spectrum)) return e;
  return validate(p,
                  p.omega_max > 0 ? p.omega_max : WaveSpectrum(p.spectrum).energy_quantile(0.999));
}

std::optional<FieldProblem> relation_problem(const SeawayParams& p) {
  if (p.omega_max > 0.0 && !(p.omega_min < p.omega_max))
    return FieldProblem{"omega_min_rad_s", p.omega_min,
                        "must be < omega_max_rad_s = " + number_text(p.omega_max)};
  return std::nullopt;
}

std::optional<std::string> validate(const SeawayParams& p, double upper_energy_omega) {
  if (auto e = validate(p.spectrum)) return e;
  std::ostringstream os;
  if (p.components < 1 || p.components > 100000)
    os << "components = " << p.components << ": must be in [1, 100000]";
  else if (!(p.speed_m_s >= 0.0))
    os << "speed = " << number_text(p.speed_m_s) << ": must be >= 0";
  else if (!(p.spreading_s >= 0.0))
    os << "spreading_s = " << number_text(p.spreading_s) << ": must be >= 0";
  else if (p.omega_min < 0.0 || p.omega_max < 0.0 ||
           (p.omega_max > 0.0 && p.omega_min >= p.omega_max))
    os << "omega range [" << number_text(p.omega_min) << ", " << number_text(p.omega_max)
       << "]: must be 0 <= min < max";
  else if (p.omega_min > kMaxWaveOmega || p.omega_max > kMaxWaveOmega)
    os << "omega range [" << number_text(p.omega_min) << ", " << number_text(p.omega_max)
       << "]: must be <= " << number_text(kMaxWaveOmega) << " rad/s";
  else if (const double hi = p.omega_max > 0 ? p.omega_max : upper_energy_omega;
           !(hi <= kMaxWaveOmega))
    os << "the spectrum's 99.9 % energy frequency is " << significant_text(hi, 6)
       << " rad/s, above " << number_text(kMaxWaveOmega)
       << " rad/s: not a ship-motion sea (or set omega_max)";
  else
    return std::nullopt;
  return os.str();
}

EnergyBand energy_band(const SpectrumParams& s) {
  const WaveSpectrum spectrum(s);
  return {spectrum.energy_quantile(0.0005), spectrum.energy_quantile(0.999)};
}

std::vector<WaveComponent> discretize_seaway(const SeawayParams& p) {
  // Only the quantiles the range needs.
  const WaveSpectrum spectrum(p.spectrum);
  EnergyBand band;
  if (!(p.omega_min > 0)) band.lower = spectrum.energy_quantile(0.0005);
  if (!(p.omega_max > 0)) band.upper = spectrum.energy_quantile(0.999);
  return discretize_seaway(p, band);
}

std::vector<WaveComponent> discretize_seaway(const SeawayParams& p, const EnergyBand& band) {
  const WaveSpectrum spectrum(p.spectrum);
  const double lo = p.omega_min > 0 ? p.omega_min : band.lower;
  const double hi = p.omega_max > 0 ? p.omega_max : band.upper;
  const EnergyTable table = energy_table(spectrum, lo, hi);
  const int n = p.components;

  std::vector<double> edges(n + 1);
  for (int i = 0; i <= n; ++i) {
    edges[i] = p.binning == FrequencyBinning::equal_width
                   ? lo + (hi - lo) * i / n
                   : table.inverse(table.cumulative.back() * i / n);
  }
  edges.front() = lo;
  edges.back() = hi;

  SplitMix64 rng(p.seed);
  // Stratified directions in random order, so direction and frequency are uncorrelated.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (int i = n - 1; i > 0; --i)
    std::swap(order[i], order[static_cast<int>(rng.next() % static_cast<std::uint64_t>(i + 1))]);

  std::vector<WaveComponent> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    WaveComponent c;
    c.omega = edges[i] + rng.uniform() * (edges[i + 1] - edges[i]);
    const double energy = table.at(edges[i + 1]) - table.at(edges[i]);
    c.amplitude = std::sqrt(2.0 * std::max(energy, 0.0));
    c.phase = kTwoPi * rng.uniform();
    const double u = (order[i] + rng.uniform()) / n;
    c.heading_rad =
        p.heading_rad + (p.spreading_s > 0.0 ? spreading_quantile(p.spreading_s, u) : 0.0);
    c.omega_e = encounter_frequency(c.omega, p.speed_m_s, c.heading_rad);
    out.push_back(c);
  }
  return out;
}

std::vector<Harmonic> ship_response(const std::vector<WaveComponent>& waves, const RaoFunction& rao,
                                    double speed_m_s) {
  std::vector<Harmonic> out;
  out.reserve(waves.size());
  for (const auto& w : waves) {
    Harmonic h;
    h.omega_e = w.omega_e;
    const std::complex<double> zeta = std::polar(w.amplitude, w.phase);
    h.amp[0] = zeta;
    const Rao6 r = rao(w.omega, w.heading_rad, speed_m_s);
    for (int d = 0; d < 6; ++d) h.amp[1 + d] = r[d] * zeta;
    out.push_back(h);
  }
  return out;
}

std::vector<Harmonic> sinusoidal_motion(const std::array<Sinusoid, 6>& dofs) {
  std::vector<Harmonic> out;
  for (int d = 0; d < 6; ++d) {
    if (dofs[d].period_s <= 0.0 || dofs[d].amplitude == 0.0) continue;
    Harmonic h;
    h.omega_e = kTwoPi / dofs[d].period_s;
    h.amp.fill({0.0, 0.0});
    h.amp[1 + d] = std::polar(dofs[d].amplitude, dofs[d].phase_rad);
    out.push_back(h);
  }
  return out;
}

ChannelMoments spectral_moments(const std::vector<Harmonic>& hs) {
  ChannelMoments m;
  for (const auto& h : hs) {
    for (int c = 0; c < kMotionChannels; ++c) {
      const double e = 0.5 * std::norm(h.amp[c]);
      m.m0[c] += e;
      m.m2[c] += e * h.omega_e * h.omega_e;
    }
  }
  return m;
}

}  // namespace dicamp::core
