#include "core/rao.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/number_text.hpp"
#include "core/seaway.hpp"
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
  if (v.size() == 1 || x <= v.front()) {
    i = 0;
    t = 0.0;
    return;
  }
  if (x >= v.back()) {
    i = v.size() - 2;
    t = 1.0;
    return;
  }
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
    os << "omega_rad_s[" << i << "] = " << number_text(t.omega[i]) << ": frequencies must increase";
  } else if (auto i2 = increasing(t.heading)) {
    os << "heading_deg[" << i2 << "] = " << significant_text(rad2deg(t.heading[i2]), 6)
       << ": headings must increase";
  } else if (auto i3 = increasing(t.speed)) {
    os << "speed_kn[" << i3 << "] = " << significant_text(ms2knots(t.speed[i3]), 6)
       << ": speeds must increase";
  } else if (t.omega.front() <= 0.0) {
    os << "omega_rad_s = " << number_text(t.omega.front()) << ": frequencies must be > 0";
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

namespace {

double waterplane_coefficient(const HullParams& h) {
  return h.waterplane_coefficient > 0 ? h.waterplane_coefficient
                                      : (1.0 + 2.0 * h.block_coefficient) / 3.0;
}
double displaced_volume(const HullParams& h) {
  return h.length_m * h.beam_m * h.draught_m * h.block_coefficient;
}
double roll_stiffness(const HullParams& h) {
  return kSeawaterDensity * kGravity * displaced_volume(h) * h.gm_m;
}
double roll_gyradius(const HullParams& h) {
  return h.roll_gyradius_m > 0 ? h.roll_gyradius_m : 0.38 * h.beam_m;
}
double roll_inertia(const HullParams& h) {
  if (h.roll_period_s > 0) {
    const double wn = kTwoPi / h.roll_period_s;
    return roll_stiffness(h) / (wn * wn);
  }
  const double r = roll_gyradius(h);
  return kSeawaterDensity * displaced_volume(h) * r * r * (1.0 + h.roll_added_inertia_ratio);
}
}  // namespace

std::optional<std::string> validate(const HullParams& h) {
  std::ostringstream os;
  const double cwp = waterplane_coefficient(h);
  const double kappa = h.roll_aft_beam_ratio > 0 ? h.roll_aft_beam_ratio : cwp;
  const double b1 = std::max(kappa / (1.0 - std::max(cwp - kappa, 0.0)), 1.0 / 6.0) * h.beam_m;
  // The single keys' rules are the description's (one rule, as the ship file reads it); the
  // rest here are rules over several.
  if (auto e = check_rules(h)) return e;
  if (!(cwp >= h.block_coefficient && cwp <= 1.0))
    os << "waterplane_coefficient = " << significant_text(cwp, 6)
       << ": must be in [block_coefficient, 1]";
  else if (!(h.roll_gyradius_m >= 0 && h.roll_gyradius_m <= h.beam_m))
    os << "roll_gyradius_m = " << number_text(h.roll_gyradius_m) << ": must be in [0, beam_m]";
  else if (!(kappa > 0 && kappa <= cwp))
    os << "roll_aft_beam_ratio = " << significant_text(kappa, 6)
       << ": must be in (0, waterplane_coefficient]";
  else if (!(h.beam_m / h.draught_m >= 0.99 && h.beam_m / h.draught_m <= 6.0))
    os << "beam_m / draught_m = " << significant_text(h.beam_m / h.draught_m, 6)
       << ": Jensen's roll damping fit needs 0.99 <= B/T <= 6";
  else if (!(b1 / h.draught_m >= 0.99 && b1 / h.draught_m <= 6.0))
    os << "aft beam / draught_m = " << significant_text(b1 / h.draught_m, 6)
       << ": Jensen's roll damping fit needs 0.99 <= B1/T <= 6 (adjust roll_aft_beam_ratio)";
  else
    return std::nullopt;
  return os.str();
}

double roll_natural_period(const HullParams& h) {
  return kTwoPi * std::sqrt(roll_inertia(h) / roll_stiffness(h));
}

namespace {

// Jensen et al. [JENSEN04] fit of the 2-D potential roll damping of a box-like section,
// b44 = rho A B^2 sqrt(2g/B) a exp(b w^-1.3) w^d with the non-dimensional frequency
// w = omega_e sqrt(B / 2g) as published. (Session 1 used omega in rad/s because the damping
// then also set the excitation through the Haskind relation; the excitation now comes from
// the Froude-Krylov moment, so the fit is used as published.)
double section_roll_damping(double area, double b, double t_eff, double omega_e) {
  const double bt = b / t_eff;
  double a, bb, d;
  if (bt >= 3.0) {
    a = 0.256 * bt - 0.286;
    bb = -0.11 * bt - 2.55;
    d = 0.033 * bt - 1.419;
  } else {
    a = -3.94 * bt + 13.69;
    bb = -2.12 * bt - 1.89;
    d = 1.16 * bt - 7.97;
  }
  const double w = omega_e * std::sqrt(b / (2.0 * kGravity));
  if (w < 1e-3) return 0.0;  // exp(b w^-1.3) < 1e-100 there
  return kSeawaterDensity * area * b * b * std::sqrt(2.0 * kGravity / b) * a *
         std::exp(bb * std::pow(w, -1.3)) * std::pow(w, d);
}

// (1 - e^{-x}(1 + x)) / x^2 and (1 - e^{-x}) / x, by series where the direct forms cancel.
double first_moment_decay(double x) {
  if (x < 1e-3) return 0.5 - x / 3.0 + x * x / 8.0;
  return (-std::expm1(-x) - x * std::exp(-x)) / (x * x);
}
double mean_decay(double x) { return x < 1e-8 ? 1.0 - 0.5 * x : -std::expm1(-x) / x; }

}  // namespace

double roll_radiation_damping(const HullParams& h, double omega_e) {
  const double ome = std::abs(omega_e);
  if (ome < 1e-6) return 0.0;
  const double L = h.length_m, B0 = h.beam_m, T = h.draught_m, cb = h.block_coefficient;
  const double cwp = waterplane_coefficient(h);
  const double kappa = h.roll_aft_beam_ratio > 0 ? h.roll_aft_beam_ratio : cwp;
  const double delta = std::max(cwp - kappa, 0.0);
  const double gamma = std::max(kappa / (1.0 - delta), 1.0 / 6.0);
  const double B1 = gamma * B0;
  const double t_eff = std::max({std::min({T, B0, B1}), B0 / 6.0, B1 / 6.0});
  const double a0 = cb * B0 * T / (delta + gamma * (1.0 - delta));
  const double a1 = gamma * a0;
  const double b0 = section_roll_damping(a0, B0, t_eff, ome);
  const double b1 = section_roll_damping(a1, B1, t_eff, ome);
  return L * (delta * b0 + (1.0 - delta) * b1);
}

// Ikeda's lift component of roll damping at forward speed, as given by Himeno [HIMENO81] (his
// eq. for B_L): (rho/2) L d U k_N l_o l_R [1 + 1.4 OG/l_R + 0.7 OG^2 / (l_o l_R)], with
// k_N = 2 pi d / L (kappa = 0: midship coefficient below 0.92, slender naval hulls), l_o = 0.3 d,
// l_R = 0.5 d and OG the depth of G below the waterline (negative above it). The bracket has
// no real root, so the term is never negative.
double roll_lift_damping(const HullParams& h, double speed_m_s) {
  return roll_lift_damping(h, hull_strips(h), speed_m_s);
}

double roll_lift_damping(const HullParams& h, const HullStrips& strips, double speed_m_s) {
  if (!h.roll_lift_damping) return 0.0;
  const double d = h.draught_m, U = std::abs(speed_m_s);
  const double kn = kTwoPi * d / h.length_m;
  const double lo = 0.3 * d, lr = 0.5 * d;
  const double og = strips.zg;
  return 0.5 * kSeawaterDensity * h.length_m * d * U * kn * lo * lr *
         (1.0 + 1.4 * og / lr + 0.7 * og * og / (lo * lr));
}

RollOscillator roll_oscillator(const HullParams& h, double speed_m_s) {
  return roll_oscillator(h, hull_strips(h), speed_m_s);
}

RollOscillator roll_oscillator(const HullParams& h, const HullStrips& strips, double speed_m_s) {
  RollOscillator o;
  o.inertia = roll_inertia(h);
  o.stiffness = roll_stiffness(h);
  const double critical = 2.0 * std::sqrt(o.inertia * o.stiffness);
  o.viscous_damping = h.roll_damping_ratio * critical + roll_lift_damping(h, strips, speed_m_s) +
                      h.roll_linearised_damping;
  return o;
}

double roll_damping_ratio_at(const HullParams& h, double omega_e, double speed_m_s) {
  const RollOscillator o = roll_oscillator(h, speed_m_s);
  return (o.viscous_damping + roll_radiation_damping(h, omega_e)) /
         (2.0 * std::sqrt(o.inertia * o.stiffness));
}

HullSection hull_section(const HullParams& h, double u) {
  const double cwp = waterplane_coefficient(h);
  // Midship-section coefficient from the block coefficient: Kerlen's formula (1970), as given in
  // [SCHNEEK98]; the prismatic coefficient follows.
  const double cm =
      std::clamp(1.006 - 0.0056 * std::pow(h.block_coefficient, -3.56), h.block_coefficient, 1.0);
  const double cp = std::min(h.block_coefficient / cm, 0.99);
  const double nw = cwp / (1.0 - std::min(cwp, 0.99)), np = cp / (1.0 - cp);
  const double au = std::min(std::abs(u), 1.0);
  const double b_rel = 1.0 - std::pow(au, nw), a_rel = 1.0 - std::pow(au, np);
  HullSection s;
  s.beam_m = h.beam_m * b_rel;
  // Draught of the box with the section's beam and area; at the very ends (b, A -> 0) the
  // ratio tends to cm T np / nw.
  const double d = b_rel > 1e-9 ? cm * h.draught_m * a_rel / b_rel : cm * h.draught_m * np / nw;
  s.draught_m = std::min(d, h.draught_m);
  return s;
}

namespace {

// The Froude-Krylov roll moment about G of one box section (beam b, draught d) per unit length
// and wave amplitude, divided by rho g q (q = k |sin h| the transverse wave number): bottom
// pressure (b^3/12) e^{-kd} m(qb/2), side pressure -b s(qb/2) Iz and the sway force's moment
// about G, z_G b s(qb/2) I0, with s = sinc, m = 3 (sin x - x cos x)/x^3, Iz = int_0^d z e^{-kz}
// dz and I0 = int_0^d e^{-kz} dz. Long waves: b^3/12 - b d^2/2 + z_G b d.
double section_roll_moment(const HullSection& s, double k, double q, double zg) {
  const double b = s.beam_m, d = s.draught_m, x = k * d, y = 0.5 * q * b;
  return b * b * b / 12.0 * std::exp(-x) * moment_sinc(y) -
         b * sinc(y) * d * d * first_moment_decay(x) + zg * b * sinc(y) * d * mean_decay(x);
}

// Depth of G below the waterline that gives the strip hull the ship's GM:
// V GM = I_T - V OB + V z_G summed over the strips.
double strip_centre_of_gravity_depth(const HullStrips& strips, const HullParams& h) {
  double it = 0, vob = 0, v = 0;
  for (const HullSection& s : strips.section) {
    it += s.beam_m * s.beam_m * s.beam_m / 12.0;
    vob += 0.5 * s.beam_m * s.draught_m * s.draught_m;
    v += s.beam_m * s.draught_m;
  }
  return h.gm_m - (it - vob) / v;
}

}  // namespace

HullStrips hull_strips(const HullParams& h) {
  HullStrips strips;
  for (int i = 0; i < kHullStrips; ++i)
    strips.section[static_cast<std::size_t>(i)] = hull_section(h, (i + 0.5) / kHullStrips);
  strips.zg = strip_centre_of_gravity_depth(strips, h);
  return strips;
}

// Sectional (strip) Froude-Krylov integration over the parametric hull form: each strip's moment
// at the wave's phase along the hull, cos(k cos(h) x) (the hull is symmetric fore and aft, so the
// sine part cancels), summed and divided by its long-wave value V GM. Near the ends the strips
// are narrow and their buoyancy moment outweighs their waterplane moment, so the sectional
// moment changes sign along the hull: in oblique waves about a ship length long the ends and
// the middle then add instead of cancelling, which a single length factor cannot show.
double roll_effective_slope(const HullParams& h, double omega, double heading_rad) {
  return roll_effective_slope(h, hull_strips(h), omega, heading_rad);
}

double roll_effective_slope(const HullParams& h, const HullStrips& strips, double omega,
                            double heading_rad) {
  const double k = wave_number(omega);
  const double q = k * std::abs(std::sin(heading_rad));
  const double kx = k * std::abs(std::cos(heading_rad)) * 0.5 * h.length_m;
  const double zg = strips.zg;
  double moment = 0, long_wave = 0;
  for (int i = 0; i < kHullStrips; ++i) {
    const double u = (i + 0.5) / kHullStrips;
    const HullSection& s = strips.section[static_cast<std::size_t>(i)];
    moment += section_roll_moment(s, k, q, zg) * std::cos(kx * u);
    long_wave += section_roll_moment(s, 0.0, 0.0, zg);
  }
  return moment / long_wave;
}

namespace {

// Length averages of the wave's phase over the hull form's waterplane, at x = k |cos h| L / 2:
// force int b cos(x u) du / int b du and moment int b u sin(x u) du / (x int b u^2 du). For a
// rectangular waterplane they are Jensen's sinc(x) and 3 (sin x - x cos x) / x^3; the fine ends
// of a real waterplane cancel less of the wave (README "Published-data validation").
struct WaterplaneAverages {
  double force = 1.0, moment = 1.0;
};
WaterplaneAverages waterplane_averages(const HullStrips& strips, double x) {
  if (x < 1e-9) return {};
  double area = 0, force = 0, inertia = 0, moment = 0;
  for (int i = 0; i < kHullStrips; ++i) {
    const double u = (i + 0.5) / kHullStrips;
    const double b = strips.section[static_cast<std::size_t>(i)].beam_m;
    area += b;
    force += b * std::cos(x * u);
    inertia += b * u * u;
    moment += b * u * std::sin(x * u);
  }
  return {force / area, moment / (x * inertia)};
}

// Excitation at the wave frequency (it is fixed by the wave's shape, not by how fast the ship
// meets it), damping and response at the encounter frequency: the moment -i k sin(h) C r and
// the response divided by C - (I + A) we^2 + i we B(we). With r -> 1 in long waves the roll
// tends to the transverse wave slope -d(zeta)/dy times the dynamic amplification.
Complex parametric_roll(const HullParams& h, const HullStrips& strips, double omega, double heading,
                        double speed_m_s) {
  const double sin_h = std::sin(heading);
  if (std::abs(sin_h) < 1e-12) return {0.0, 0.0};
  const double k = wave_number(omega);
  const double we = encounter_frequency(omega, speed_m_s, heading);
  const RollOscillator o = roll_oscillator(h, strips, speed_m_s);
  const double damping = o.viscous_damping + roll_radiation_damping(h, we);
  const Complex slope = -kI * k * sin_h;
  const Complex dynamic(o.stiffness - o.inertia * we * we, we * damping);
  return slope * roll_effective_slope(h, strips, omega, heading) * o.stiffness / dynamic;
}

}  // namespace

Rao6 parametric_rao(const HullParams& h, double omega, double heading, double speed_m_s) {
  return parametric_rao(h, hull_strips(h), omega, heading, speed_m_s);
}

Rao6 parametric_rao(const HullParams& h, const HullStrips& strips, double omega, double heading,
                    double speed_m_s) {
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
  const WaterplaneAverages wp = waterplane_averages(strips, x);
  const Complex F = kappa * f * wp.force;
  const Complex G = kappa * f * ke * wp.moment;

  out[kHeave] = -F * eta;                    // z down: heave follows -zeta for long waves
  out[kPitch] = kI * sign(cos_h) * G * eta;  // pitch -> wave slope d(zeta)/dx = i k cos(h) zeta
  out[kRoll] = parametric_roll(h, strips, omega, heading, speed_m_s);

  // Water-particle horizontal displacement -i zeta along the propagation direction
  // (-cos h, -sin h), averaged over length and beam.
  const double avg = kappa * sinc(x) * sinc(0.5 * k * std::abs(sin_h) * h.beam_m);
  out[kSurge] = kI * cos_h * avg;
  out[kSway] = kI * sin_h * avg;
  out[kYaw] =
      -k * sin_h * cos_h * kappa * moment_sinc(x) * sinc(0.5 * k * std::abs(sin_h) * h.beam_m);
  return out;
}

HullParams linearise_roll_damping(HullParams h, const std::vector<WaveComponent>& waves,
                                  double speed_m_s) {
  if (!(h.roll_quadratic_damping > 0)) return h;
  const double gain = std::sqrt(8.0 / kPi) * h.roll_quadratic_damping;
  auto roll_rate_sigma = [&](const HullParams& hp) {
    const HullStrips strips = hull_strips(hp);
    double var = 0.0;
    for (const auto& w : waves) {
      const double amp = std::abs(parametric_roll(hp, strips, w.omega, w.heading_rad, speed_m_s)) *
                         w.amplitude * w.omega_e;
      var += 0.5 * amp * amp;
    }
    return std::sqrt(var);
  };
  h.roll_linearised_damping = 0.0;
  for (int it = 0; it < 100; ++it) {
    // Averaging old and new keeps the map contracting where sigma falls steeply with B_eq.
    const double next = 0.5 * (h.roll_linearised_damping + gain * roll_rate_sigma(h));
    const double change = std::abs(next - h.roll_linearised_damping);
    h.roll_linearised_damping = next;
    if (change <= 1e-8 * next) break;
  }
  return h;
}

}  // namespace dicamp::core
