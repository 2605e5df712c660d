#include "core/rao.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/types.hpp"

namespace dicamp::core {
namespace {

constexpr Complex kI{0.0, 1.0};

double sinc(double x) { return std::abs(x) < 1e-8 ? 1.0 - x * x / 6.0 : std::sin(x) / x; }
// 3 (sin x - x cos x) / x^3: the length-averaging of a moment arm, -> 1 for long waves.
double moment_sinc(double x) {
  if (std::abs(x) < 1e-3) return 1.0 - x * x / 10.0;
  return 3.0 * (std::sin(x) - x * std::cos(x)) / (x * x * x);
}
double sign(double x) { return x < 0.0 ? -1.0 : 1.0; }

double wrap_pi(double a) {
  a = std::fmod(a + kPi, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - kPi;
}

// Amplitude and shortest-arc phase blend of two complex values.
Complex blend(const Complex& a, const Complex& b, double t) {
  if (t <= 0.0) return a;
  if (t >= 1.0) return b;
  const double amp = (1.0 - t) * std::abs(a) + t * std::abs(b);
  const double pa = std::arg(a);
  const double ph = pa + t * wrap_pi(std::arg(b) - pa);
  return std::polar(amp, ph);
}

// Index i and weight t such that x lies in [v[i], v[i+1]]; clamps outside.
void bracket(const std::vector<double>& v, double x, std::size_t& i, double& t) {
  if (v.size() == 1 || x <= v.front()) { i = 0; t = 0.0; return; }
  if (x >= v.back()) { i = v.size() - 2; t = 1.0; return; }
  i = static_cast<std::size_t>(std::upper_bound(v.begin(), v.end(), x) - v.begin()) - 1;
  t = (x - v[i]) / (v[i + 1] - v[i]);
}

Rao6 at_speed_heading(const RaoTable& tab, std::size_t is, std::size_t ih, double omega) {
  std::size_t iw;
  double tw;
  bracket(tab.omega, omega, iw, tw);
  Rao6 out;
  const std::size_t iw1 = tab.omega.size() == 1 ? iw : iw + 1;
  for (int d = 0; d < 6; ++d) out[d] = blend(tab.at(is, ih, iw, d), tab.at(is, ih, iw1, d), tw);
  return out;
}

Rao6 at_speed(const RaoTable& tab, std::size_t is, double omega, double h) {
  const auto& hs = tab.heading;
  std::size_t ih0, ih1;
  double th;
  if (tab.starboard_only || hs.size() == 1) {
    bracket(hs, h, ih0, th);
    ih1 = hs.size() == 1 ? ih0 : ih0 + 1;
  } else if (h < hs.front() || h > hs.back()) {
    // Periodic table: interpolate across the 360/0 seam.
    ih0 = hs.size() - 1;
    ih1 = 0;
    const double span = hs.front() + kTwoPi - hs.back();
    th = (h >= hs.back() ? h - hs.back() : h + kTwoPi - hs.back()) / span;
  } else {
    bracket(hs, h, ih0, th);
    ih1 = ih0 + 1;
  }
  const Rao6 a = at_speed_heading(tab, is, ih0, omega);
  const Rao6 b = at_speed_heading(tab, is, ih1, omega);
  Rao6 out;
  for (int d = 0; d < 6; ++d) out[d] = blend(a[d], b[d], th);
  return out;
}

}  // namespace

double wave_number(double omega) { return omega * omega / kGravity; }

double encounter_frequency(double omega, double speed_m_s, double heading_rad) {
  return omega + omega * omega * speed_m_s * std::cos(heading_rad) / kGravity;
}

std::optional<std::string> validate(const RaoTable& t) {
  std::ostringstream os;
  auto increasing = [](const std::vector<double>& v) {
    for (std::size_t i = 1; i < v.size(); ++i)
      if (!(v[i] > v[i - 1])) return i;
    return std::size_t{0};
  };
  if (t.omega.empty() || t.heading.empty() || t.speed.empty()) {
    os << "RAO table needs at least one frequency, heading and speed";
  } else if (auto i = increasing(t.omega)) {
    os << "omega_rad_s[" << i << "] = " << t.omega[i] << ": frequencies must increase";
  } else if (auto i2 = increasing(t.heading)) {
    os << "heading_deg[" << i2 << "] = " << rad2deg(t.heading[i2]) << ": headings must increase";
  } else if (auto i3 = increasing(t.speed)) {
    os << "speed_kn[" << i3 << "] = " << ms2knots(t.speed[i3]) << ": speeds must increase";
  } else if (t.omega.front() <= 0.0) {
    os << "omega_rad_s = " << t.omega.front() << ": frequencies must be > 0";
  } else if (t.values.size() != t.omega.size() * t.heading.size() * t.speed.size() * 6) {
    os << "RAO table is not a full grid of frequency x heading x speed";
  } else {
    return std::nullopt;
  }
  return os.str();
}

Rao6 interpolate(const RaoTable& tab, double omega, double heading_rad, double speed_m_s) {
  double h = std::fmod(heading_rad, kTwoPi);
  if (h < 0) h += kTwoPi;
  bool mirrored = false;
  if (tab.starboard_only && h > kPi) {
    h = kTwoPi - h;
    mirrored = true;
  }
  std::size_t is;
  double ts;
  bracket(tab.speed, speed_m_s, is, ts);
  Rao6 out = at_speed(tab, is, omega, h);
  if (tab.speed.size() > 1 && ts > 0.0) {
    const Rao6 b = at_speed(tab, is + 1, omega, h);
    for (int d = 0; d < 6; ++d) out[d] = blend(out[d], b[d], ts);
  }
  if (mirrored) {
    out[kSway] = -out[kSway];
    out[kRoll] = -out[kRoll];
    out[kYaw] = -out[kYaw];
  }
  return out;
}

std::optional<std::string> validate(const HullParams& h) {
  std::ostringstream os;
  const double cwp =
      h.waterplane_coefficient > 0 ? h.waterplane_coefficient : (1.0 + 2.0 * h.block_coefficient) / 3.0;
  const double kappa = h.roll_aft_beam_ratio > 0 ? h.roll_aft_beam_ratio : cwp;
  const double b1 = std::max(kappa / (1.0 - std::max(cwp - kappa, 0.0)), 1.0 / 6.0) * h.beam_m;
  if (!(h.length_m > 0)) os << "length_m = " << h.length_m << ": must be > 0";
  else if (!(h.beam_m > 0)) os << "beam_m = " << h.beam_m << ": must be > 0";
  else if (!(h.draught_m > 0)) os << "draught_m = " << h.draught_m << ": must be > 0";
  else if (!(h.block_coefficient > 0.3 && h.block_coefficient <= 1.0))
    os << "block_coefficient = " << h.block_coefficient << ": must be in (0.3, 1]";
  else if (!(cwp >= h.block_coefficient && cwp <= 1.0))
    os << "waterplane_coefficient = " << cwp << ": must be in [block_coefficient, 1]";
  else if (!(h.gm_m > 0)) os << "gm_m = " << h.gm_m << ": must be > 0 (stable ship)";
  else if (!(h.roll_damping_ratio >= 0 && h.roll_damping_ratio < 1))
    os << "roll_damping_ratio = " << h.roll_damping_ratio << ": must be in [0, 1)";
  else if (!(h.roll_period_s >= 0)) os << "roll_period_s = " << h.roll_period_s << ": must be >= 0";
  else if (!(kappa > 0 && kappa <= cwp))
    os << "roll_aft_beam_ratio = " << kappa << ": must be in (0, waterplane_coefficient]";
  else if (!(h.beam_m / h.draught_m >= 0.99 && h.beam_m / h.draught_m <= 6.0))
    os << "beam_m / draught_m = " << h.beam_m / h.draught_m
       << ": Jensen's roll damping fit needs 0.99 <= B/T <= 6";
  else if (!(b1 / h.draught_m >= 0.99 && b1 / h.draught_m <= 6.0))
    os << "aft beam / draught_m = " << b1 / h.draught_m
       << ": Jensen's roll damping fit needs 0.99 <= B1/T <= 6 (adjust roll_aft_beam_ratio)";
  else return std::nullopt;
  return os.str();
}

double roll_natural_period(const HullParams& h) {
  if (h.roll_period_s > 0) return h.roll_period_s;
  // IMO A.685(17) rolling-period factor.
  const double f = h.length_m < 45.0
                       ? 0.4
                       : 0.373 + 0.023 * h.beam_m / h.draught_m - 0.043 * h.length_m / 100.0;
  return 2.0 * f * h.beam_m / std::sqrt(h.gm_m);
}

namespace {

// Jensen et al. (2004) fit of the 2-D sectional roll damping of a box section:
// b44 = rho A B^2 sqrt(2g/B) a exp(b w^-1.3) w^d with w the encounter frequency in rad/s, as in
// DTU's NetSSE implementation of the same expressions (a non-dimensional w = omega sqrt(B/2g)
// gives roll excitations ~30 times below the wave-slope moment for a frigate: implausible).
double section_roll_damping(double area, double b, double t_eff, double omega_e) {
  const double bt = b / t_eff;
  double a, bb, d;
  if (bt >= 3.0) {
    a = 0.256 * bt - 0.286; bb = -0.11 * bt - 2.55; d = 0.033 * bt - 1.419;
  } else {
    a = -3.94 * bt + 13.69; bb = -2.12 * bt - 1.89; d = 1.16 * bt - 7.97;
  }
  const double w = omega_e;
  return kSeawaterDensity * area * b * b * std::sqrt(2.0 * kGravity / b) * a *
         std::exp(bb * std::pow(w, -1.3)) * std::pow(w, d);
}

Complex jensen_roll(const HullParams& h, double k, double omega_e, double heading) {
  const double ome = std::abs(omega_e);
  const double sin_h = std::sin(heading);
  if (ome < 1e-6 || std::abs(sin_h) < 1e-12) return {0.0, 0.0};
  const double L = h.length_m, B0 = h.beam_m, T = h.draught_m, cb = h.block_coefficient;
  const double cwp = h.waterplane_coefficient > 0 ? h.waterplane_coefficient : (1.0 + 2.0 * cb) / 3.0;
  const double kappa = h.roll_aft_beam_ratio > 0 ? h.roll_aft_beam_ratio : cwp;
  const double delta = std::max(cwp - kappa, 0.0);
  const double gamma = std::max(kappa / (1.0 - delta), 1.0 / 6.0);
  const double B1 = gamma * B0;
  const double t_eff = std::max({std::min({T, B0, B1}), B0 / 6.0, B1 / 6.0});
  const double displacement = kSeawaterDensity * L * B0 * T * cb;
  const double c44 = kGravity * displacement * h.gm_m;
  const double tn = roll_natural_period(h);
  const double w4 = kTwoPi / tn;
  const double b44_crit = c44 * tn / kPi;
  const double a0 = cb * B0 * T / (delta + gamma * (1.0 - delta));
  const double a1 = gamma * a0;
  const double b0 = section_roll_damping(a0, B0, t_eff, ome);
  const double b1 = section_roll_damping(a1, B1, t_eff, ome);
  if (!(b0 > 0.0)) return {0.0, 0.0};
  const double kap = std::sqrt(b1 / b0);
  const double b44 = L * b0 * (delta + kap * kap * (1.0 - delta)) + h.roll_damping_ratio * b44_crit;
  const double ke = std::abs(k * std::cos(heading));
  // (2/ke) sin(c L ke / 2) written as c L sinc(c L ke / 2) so beam seas (ke = 0) stay finite.
  const double s1 = delta * L * sinc(0.5 * delta * L * ke);
  const double s2 = (1.0 - delta) * L * sinc(0.5 * (1.0 - delta) * L * ke);
  const double mix = s1 * s1 + kap * kap * s2 * s2 + 2.0 * kap * s1 * s2 * std::cos(0.5 * L * ke);
  const double moment = std::abs(sin_h) * std::sqrt(kSeawaterDensity * kGravity * kGravity / ome) *
                        std::sqrt(b0) * std::sqrt(std::max(mix, 0.0));
  // Excitation in phase with the transverse wave slope -d(zeta)/dy = -i k sin(h) zeta.
  const Complex excitation = -kI * sign(sin_h) * moment;
  const double r = omega_e / w4;
  return excitation / Complex(c44 * (1.0 - r * r), omega_e * b44);
}

}  // namespace

Rao6 parametric_rao(const HullParams& h, double omega, double heading, double speed_m_s) {
  Rao6 out{};
  const double k = std::max(wave_number(omega), 1e-9);
  const double L = h.length_m, B = h.block_coefficient * h.beam_m, T = h.draught_m;
  const double cos_h = std::cos(heading), sin_h = std::sin(heading);
  const double alpha = encounter_frequency(omega, speed_m_s, heading) / omega;  // we / w
  const double ke = std::abs(k * cos_h);
  const double kappa = std::exp(-k * T);  // Smith effect at the mean draught

  // Jensen's sectional damping measure A and the damped-oscillator terms; the i-terms are odd in
  // the encounter frequency so the phase sense reverses correctly when we < 0.
  const double a2 = alpha * alpha;
  const double A = 2.0 * std::sin(0.5 * k * B * a2) * std::exp(-k * T * a2);
  const double damp_exc = std::abs(alpha) < 1e-8 ? 0.0 : A * A / (k * B * a2 * alpha);
  const double damp_res = std::abs(alpha) < 1e-8 ? 0.0 : sign(alpha) * A * A / (k * B * a2);
  const Complex f(1.0 - k * T, damp_exc);
  const Complex eta = 1.0 / Complex(1.0 - 2.0 * k * T * a2, damp_res);
  const double x = 0.5 * ke * L;
  const Complex F = kappa * f * sinc(x);
  const Complex G = kappa * f * ke * moment_sinc(x);

  out[kHeave] = -F * eta;                    // z down: heave follows -zeta for long waves
  out[kPitch] = kI * sign(cos_h) * G * eta;  // pitch -> wave slope d(zeta)/dx = i k cos(h) zeta
  out[kRoll] = jensen_roll(h, k, alpha * omega, heading);

  // Water-particle horizontal displacement -i zeta along the propagation direction
  // (-cos h, -sin h), averaged over length and beam.
  const double avg = kappa * sinc(x) * sinc(0.5 * k * std::abs(sin_h) * h.beam_m);
  out[kSurge] = kI * cos_h * avg;
  out[kSway] = kI * sin_h * avg;
  out[kYaw] = -k * sin_h * cos_h * kappa * moment_sinc(x) * sinc(0.5 * k * std::abs(sin_h) * h.beam_m);
  return out;
}

}  // namespace dicamp::core
