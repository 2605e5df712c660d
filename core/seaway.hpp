// Random-phase multi-harmonic synthesis of the seaway and the ship response.
//
// Method (README "Seaway and ship motion"): the spectrum is split into N frequency bins (equal
// energy by default, or equal width); each bin gets one component whose wave frequency is drawn
// uniformly inside the bin and whose amplitude carries the bin's energy exactly,
// a = sqrt(2 * integral of S over the bin). Random frequencies within bins keep the record from
// repeating (no common period). With directional spreading each component also gets a direction
// drawn (stratified) from the cos-2s distribution (single-summation: one direction per
// frequency, no phase locking). Each component is synthesized in the WAVE-frequency domain: its
// RAO is looked up at its wave frequency and its time dependence is e^{i we t} with the signed
// encounter frequency we, so following seas, where several wave frequencies share one |we| and
// we may be negative, come out right without folding the spectrum.
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/param.hpp"
#include "core/rao.hpp"
#include "core/spectrum.hpp"

namespace dicamp::core {

enum class FrequencyBinning { equal_energy, equal_width };
inline constexpr std::array<std::pair<std::string_view, FrequencyBinning>, 2> kBinningNames{
    {{"equal_energy", FrequencyBinning::equal_energy},
     {"equal_width", FrequencyBinning::equal_width}}};

struct SeawayParams {
  SpectrumParams spectrum;
  double heading_rad = 0.0;  // mean wave heading relative to the ship, 0 = head seas
  double speed_m_s = 0.0;    // ship speed
  double spreading_s = 0.0;  // cos-2s exponent; 0 = long-crested
  int components = 200;      // N harmonic components
  FrequencyBinning binning = FrequencyBinning::equal_energy;
  double omega_min = 0.0;  // rad/s; 0 = energy quantile 0.05 %
  double omega_max = 0.0;  // rad/s; 0 = energy quantile 99.9 %
  std::uint64_t seed = 1;
};

// Highest wave frequency a ship-motion sea may have (rad/s: periods under 0.2 s). Beyond it the
// motion evaluator's node index would overflow over a case's duration, and no ship responds.
inline constexpr double kMaxWaveOmega = 30.0;

// Also bounds the frequency range: omega_min/max <= kMaxWaveOmega, and with omega_max = 0 the
// spectrum's own 99.9 % energy frequency.
std::optional<std::string> validate(const SeawayParams& p);
// The same given the spectrum's 99.9 % energy frequency already found (a reader that checks it
// at its own key, once per spectrum: the quantile costs ~2 ms, a campaign reads every case).
std::optional<std::string> validate(const SeawayParams& p, double upper_energy_omega);
// The rule over two of the [motion] keys, named at omega_min_rad_s (so a reader reports it at
// that key's line): omega_min_rad_s < omega_max_rad_s where the latter is set.
std::optional<FieldProblem> relation_problem(const SeawayParams& p);

// Described keys (core/param.hpp) besides the spectrum's (describe(v, p.spectrum), read first
// by the readers). The seed is the case's (derived from the campaign seed), not a [motion] key.
template <class V>
void describe(V& v, SeawayParams& p) {
  v.number({"heading_deg", "mean wave heading: 0 head seas, 90 from starboard, 180 following",
            Rule::range(-360.0, 360.0), kRequired, KeyUnit::deg},
           p.heading_rad);
  v.number({"speed_kn", "ship speed", Rule::range(0.0, 60.0), false, KeyUnit::kn}, p.speed_m_s);
  v.number({"spreading_s", "cos-2s spreading exponent (0 = long-crested)", ranges::spreading_s()},
           p.spreading_s);
  v.integer({"components", "number of harmonic components N", Rule::range(1, 100000)},
            p.components);
  v.choice({"binning", "frequency bins of equal energy or equal width"}, p.binning, kBinningNames);
  v.number({"omega_min_rad_s", "lowest wave frequency (0 = the spectrum's 0.05 % energy point)",
            Rule::range(0.0, kMaxWaveOmega)},
           p.omega_min);
  v.number({"omega_max_rad_s", "highest wave frequency (0 = the spectrum's 99.9 % energy point)",
            Rule::range(0.0, kMaxWaveOmega)},
           p.omega_max);
}

struct WaveComponent {
  double omega;        // wave frequency, rad/s
  double omega_e;      // signed encounter frequency, rad/s
  double amplitude;    // m
  double phase;        // rad, at t = 0 at the ship reference point
  double heading_rad;  // direction of this component relative to the ship
};

std::vector<WaveComponent> discretize_seaway(const SeawayParams& p);

// The spectrum's energy quantiles that bound the components where omega_min / omega_max are 0:
// 0.05 % and 99.9 % of its energy. Each costs ~2 ms (a bisection over Simpson integrals) and
// depends on the spectrum alone, so a caller that makes many cases from a few spectra finds
// them once (campaign/config/motion_setup.cpp) and hands them to the overload below, which
// gives the same components bit for bit.
struct EnergyBand {
  double lower = 0.0;  // rad/s, 0.05 % energy quantile
  double upper = 0.0;  // rad/s, 99.9 % energy quantile
};
EnergyBand energy_band(const SpectrumParams& s);
std::vector<WaveComponent> discretize_seaway(const SeawayParams& p, const EnergyBand& band);

// One harmonic of a motion record: complex amplitudes (phase included) of the wave elevation at
// the reference point (channel 0) and the six DOFs (channels 1..6), time dependence e^{i we t}.
inline constexpr int kMotionChannels = 7;
struct Harmonic {
  double omega_e;
  std::array<std::complex<double>, kMotionChannels> amp;
};

using RaoFunction = std::function<Rao6(double omega, double heading_rad, double speed_m_s)>;

std::vector<Harmonic> ship_response(const std::vector<WaveComponent>& waves, const RaoFunction& rao,
                                    double speed_m_s);

// Sinusoidal motion per DOF (incident reconstruction): amplitude (m or rad), period, phase.
struct Sinusoid {
  double amplitude = 0.0;
  double period_s = 0.0;  // 0 = DOF at rest
  double phase_rad = 0.0;
};
std::vector<Harmonic> sinusoidal_motion(const std::array<Sinusoid, 6>& dofs);

// A [motion.<dof>] table of kind = "sinusoidal" (core/param.hpp): surge, sway and heave take
// their amplitude in metres, roll, pitch and yaw in degrees.
template <class V>
void describe_sinusoid(V& v, Sinusoid& s, bool rotation) {
  namespace rg = ranges;
  if (rotation)
    v.number({"amplitude_deg", "roll, pitch or yaw amplitude", rg::motion_amplitude_deg(),
              kRequired, KeyUnit::deg},
             s.amplitude);
  else
    v.number({"amplitude_m", "surge, sway or heave amplitude", rg::motion_amplitude_m(), kRequired},
             s.amplitude);
  v.number({"period_s", "period of the sinusoid", rg::motion_period_s(), kRequired}, s.period_s);
  v.number({"phase_deg", "phase at t = 0", rg::phase_deg(), false, KeyUnit::deg}, s.phase_rad);
}

// Spectral statistics of a harmonic set: per channel m0 and m2 (in encounter frequency).
struct ChannelMoments {
  std::array<double, kMotionChannels> m0{}, m2{};
};
ChannelMoments spectral_moments(const std::vector<Harmonic>& h);

// Deterministic uniform [0, 1) from a 64-bit seed stream (splitmix64): unlike std's
// distributions its output is the same on every platform and standard library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t state_;
};

}  // namespace dicamp::core
