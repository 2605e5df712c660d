// The parametric hull's heave, pitch and roll against limits that this project did not choose:
// long-wave behaviour (the ship contours the wave), the single-DOF oscillator's free decay, a
// numerical quadrature of the Froude-Krylov pressure, and hand calculations of quartering-sea
// roll (README "Parametric roll").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

namespace {

// The 3,200 t frigate of configs/ships/frigate_3200t.toml (its defaults are HullParams').
HullParams frigate() { return HullParams{}; }

double dynamic_amplification(const HullParams& h, double we, double u) {
  const double wn = kTwoPi / roll_natural_period(h);
  const double r = we / wn;
  const double zeta = roll_damping_ratio_at(h, we, u);
  return 1.0 / std::abs(Complex(1.0 - r * r, 2.0 * zeta * r));
}

// Depth of G below the waterline from the hull strips' own hydrostatics, V GM = I_T - V OB +
// V z_G, over the model's 48 midpoint strips; also returns V (per unit of 2/L) in `volume`.
double strip_centre_of_gravity_depth(const HullParams& h, double* volume = nullptr) {
  double it = 0, vob = 0, v = 0;
  for (int j = 0; j < 48; ++j) {
    const HullSection s = hull_section(h, (j + 0.5) / 48);
    it += std::pow(s.beam_m, 3) / 12;
    vob += 0.5 * s.beam_m * s.draught_m * s.draught_m;
    v += s.beam_m * s.draught_m;
  }
  if (volume) *volume = v;
  return h.gm_m - (it - vob) / v;
}

}  // namespace

// Waves 6-10 ship lengths long: the hull contours the surface. Heave (z down) -> -zeta, pitch ->
// the longitudinal slope k cos(h), roll -> the transverse slope k sin(h) times the single-DOF
// amplification at the encounter frequency, within the 10 %. The largest departure is
// roll at 6 L: the Smith effect is already several per cent there, because the roll moment is the
// difference of the waterplane and buoyancy moments, each ~4 times C44 (BM/GM = 4 multiplies the
// O(kT) decay).
TEST(ParametricRoll, LongWavesFollowTheWaveSlope) {
  const HullParams h = frigate();
  for (double lengths : {6.0, 8.0, 10.0}) {
    const double k = kTwoPi / (lengths * h.length_m);
    const double w = std::sqrt(k * kGravity);
    for (double kn : {0.0, 15.0, 25.0}) {
      const double u = knots2ms(kn);
      for (double hdeg : {0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0}) {
        const double hr = deg2rad(hdeg);
        const Rao6 r = parametric_rao(h, w, hr, u);
        const double we = encounter_frequency(w, u, hr);
        SCOPED_TRACE(testing::Message() << lengths << " L, " << kn << " kn, " << hdeg << " deg");
        EXPECT_NEAR(std::abs(r[kHeave]), 1.0, 0.10);
        if (std::abs(std::cos(hr)) > 0.1) {
          EXPECT_NEAR(std::abs(r[kPitch]) / (k * std::abs(std::cos(hr))), 1.0, 0.10);
        }
        if (std::abs(std::sin(hr)) < 0.1) continue;
        const double slope_daf = k * std::abs(std::sin(hr)) * dynamic_amplification(h, we, u);
        EXPECT_NEAR(std::abs(r[kRoll]) / slope_daf, 1.0, 0.10);
        // Phase: starboard goes down when the surface slopes down to starboard, i.e. roll
        // follows -d(zeta)/dy; below resonance in phase with it.
        if (std::abs(we) < 0.8 * kTwoPi / roll_natural_period(h)) {
          const Complex slope(0.0, -k * std::sin(hr));
          EXPECT_GT(std::real(r[kRoll] * std::conj(slope)), 0.0);
        }
      }
    }
  }
}

// The hull form: its strips integrate to the displacement and the waterplane area (Cb, Cw), the
// midship section is Kerlen's Cm B T.
TEST(ParametricRoll, HullFormHasTheStatedCoefficients) {
  const HullParams h = frigate();
  const int n = 20000;
  double area = 0, volume = 0;
  for (int i = 0; i < n; ++i) {
    const HullSection s = hull_section(h, (i + 0.5) / n);
    area += s.beam_m / n;
    volume += s.beam_m * s.draught_m / n;
  }
  const double cwp = (1 + 2 * h.block_coefficient) / 3;
  EXPECT_NEAR(area / h.beam_m, cwp, 1e-3);
  EXPECT_NEAR(volume / (h.beam_m * h.draught_m), h.block_coefficient, 2e-3);
  const double cm = 1.006 - 0.0056 * std::pow(h.block_coefficient, -3.56);
  EXPECT_NEAR(hull_section(h, 0.0).beam_m * hull_section(h, 0.0).draught_m,
              cm * h.beam_m * h.draught_m, 1e-9);
}

// The Froude-Krylov moment on the hull's strips about G by direct quadrature of the incident
// pressure rho g e^{-kz} e^{i(k cos(h) x + q y)} over each strip's bottom and sides (an
// independent computation of the closed form behind roll_effective_slope), several wave lengths
// and headings; G's depth from the strips' own hydrostatics, V GM = I_T - V OB + V z_G.
TEST(ParametricRoll, EffectiveSlopeEqualsPressureQuadrature) {
  const HullParams h = frigate();
  const int strips = 48;  // the model's strips (roll_effective_slope's midpoint rule)
  double v = 0;
  const double zg = strip_centre_of_gravity_depth(h, &v);
  for (double hdeg : {90.0, 60.0, 150.0})
    for (double w : {0.3, 0.55, 0.8, 1.2}) {
      const double k = w * w / kGravity, q = k * std::sin(deg2rad(hdeg));
      const double kx = k * std::abs(std::cos(deg2rad(hdeg))) * 0.5 * h.length_m;
      const int n = 2000;  // midpoint rule across each strip, error ~1e-7 relative
      double m = 0.0;
      for (int j = 0; j < strips; ++j) {
        const double u = (j + 0.5) / strips;
        const HullSection s = hull_section(h, u);
        const double B = s.beam_m, T = s.draught_m, b = 0.5 * B;
        // Moment about G of the force -p n dA, n the outward normal; only the part in phase with
        // sin(q y) (the slope) survives the symmetric integrals.
        double ms = 0.0;
        for (int i = 0; i < n; ++i) {
          const double y = -b + (i + 0.5) * B / n;
          ms += -(y * std::exp(-k * T) * std::sin(q * y)) * B / n;  // bottom: y F_z, F_z = -p
        }
        for (int i = 0; i < n; ++i) {
          const double z = (i + 0.5) * T / n;
          ms += (z - zg) * std::exp(-k * z) * 2 * std::sin(q * b) * T / n;  // sides: p(b) - p(-b)
        }
        m += ms * std::cos(kx * u);  // fore and aft halves together: the cosine part
      }
      // In long waves m tends to -q V GM (V summed over the same strips).
      const double quadrature = -m / (q * v * h.gm_m);
      EXPECT_NEAR(roll_effective_slope(h, w, deg2rad(hdeg)), quadrature,
                  1e-5 * std::abs(quadrature) + 1e-7)
          << hdeg << " deg, " << w << " rad/s";
    }
}

// Free roll decay in calm water, integrated in time (RK4, 2,000 steps per period: phase error
// ~1e-9) with the oscillator's inertia, stiffness and damping at the natural frequency: the
// period equals the stated natural period / sqrt(1 - zeta^2) and the logarithmic decrement gives
// the stated damping ratio, both within 1 %.
TEST(ParametricRoll, FreeDecayGivesStatedPeriodAndDamping) {
  for (double kn : {0.0, 15.0}) {
    const HullParams h = frigate();
    const double u = knots2ms(kn);
    const RollOscillator o = roll_oscillator(h, u);
    const double tn = roll_natural_period(h);
    const double wn = kTwoPi / tn;
    const double damping = o.viscous_damping + roll_radiation_damping(h, wn);
    const double zeta = roll_damping_ratio_at(h, wn, u);
    // Hand value of the stated period: 2 pi sqrt(1.2 (0.38 B)^2 / (g GM)).
    const double tn_hand =
        kTwoPi * std::sqrt(1.2 * std::pow(0.38 * h.beam_m, 2) / (kGravity * h.gm_m));
    EXPECT_NEAR(tn, tn_hand, 1e-9 * tn_hand);
    double p = deg2rad(10.0), v = 0.0, t = 0.0;
    const double dt = tn / 2000.0;
    auto acc = [&](double pp, double vv) { return -(damping * vv + o.stiffness * pp) / o.inertia; };
    std::vector<double> crossings, peaks;
    double prev_v = v;
    while (crossings.size() < 7 && t < 20 * tn) {
      const double k1p = v, k1v = acc(p, v);
      const double k2p = v + 0.5 * dt * k1v, k2v = acc(p + 0.5 * dt * k1p, v + 0.5 * dt * k1v);
      const double k3p = v + 0.5 * dt * k2v, k3v = acc(p + 0.5 * dt * k2p, v + 0.5 * dt * k2v);
      const double k4p = v + dt * k3v, k4v = acc(p + dt * k3p, v + dt * k3v);
      const double pn = p + dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
      const double vn = v + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (p > 0 && pn <= 0) crossings.push_back(t + dt * p / (p - pn));
      if (prev_v > 0 && vn <= 0 && pn > 0) peaks.push_back(pn);
      prev_v = vn;
      p = pn;
      v = vn;
      t += dt;
    }
    ASSERT_GE(crossings.size(), 4u);
    const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
    EXPECT_NEAR(period * std::sqrt(1 - zeta * zeta), tn, 0.01 * tn) << kn;
    ASSERT_GE(peaks.size(), 2u);
    const double delta = std::log(peaks[0] / peaks[1]);
    const double zeta_decay = delta / std::sqrt(4 * kPi * kPi + delta * delta);
    EXPECT_NEAR(zeta_decay, zeta, 0.01 * zeta) << kn;
  }
}

// A beam-sea sweep at zero speed: the roll per unit wave slope peaks at the natural roll
// frequency (within 2 %: the effective slope and the radiation damping vary slowly across the
// peak) with the amplification 1 / (2 zeta) that the stated damping gives (within 3 %).
TEST(ParametricRoll, BeamSeaResonanceAtNaturalFrequency) {
  const HullParams h = frigate();
  const double wn = kTwoPi / roll_natural_period(h);
  double best_w = 0, best = 0;
  for (double w = 0.3; w < 1.0; w += 1e-4) {
    const double k = w * w / kGravity;
    const double a = std::abs(parametric_rao(h, w, deg2rad(90), 0.0)[kRoll]) / k;
    if (a > best) {
      best = a;
      best_w = w;
    }
  }
  EXPECT_NEAR(best_w, wn, 0.02 * wn);
  const double zeta = roll_damping_ratio_at(h, wn, 0.0);
  EXPECT_NEAR(best / roll_effective_slope(h, wn, deg2rad(90)), 1.0 / (2 * zeta), 0.03 / (2 * zeta));
  // The frigate's stated damping: 8 % linear viscous plus radiation (< 1 %) at zero speed.
  EXPECT_GT(zeta, 0.08);
  EXPECT_LT(zeta, 0.09);
}

// Quartering seas at 15 kn, regular waves of 0.6 rad/s (wave length 171 m, 1.6 L), hand
// calculation: slope k sin(h) = 0.0367 * 0.5 = 0.0184 rad/m; encounter frequency
// 0.6 + 0.36 * 7.717 * cos(h) / g; amplification from the natural frequency and damping; the
// effective-slope and length factors are each at least 0.6 at this length (Smith decay e^{-kT} =
// 0.86, parabolic length factor at k L |cos h| / 2 = 1.73: 0.81). The roll must be at least the
// product of the lower bounds and at most the bare slope times the amplification.
TEST(ParametricRoll, QuarteringSeasRollAsTheSlopeSays) {
  const HullParams h = frigate();
  const double u = knots2ms(15), w = 0.6, k = w * w / kGravity;
  for (double hdeg : {30.0, 150.0, 210.0, 330.0}) {
    const double hr = deg2rad(hdeg);
    const double we = w + w * w * u * std::cos(hr) / kGravity;
    const double upper = k * std::abs(std::sin(hr)) * dynamic_amplification(h, we, u);
    const double roll = std::abs(parametric_rao(h, w, hr, u)[kRoll]);
    EXPECT_GT(roll, 0.6 * 0.6 * upper) << hdeg;
    EXPECT_LT(roll, upper) << hdeg;
  }
  // Stern quartering is below resonance (we = 0.355 rad/s < wn), bow quartering above it: the
  // stern-quartering roll is the larger one, as frigates' is.
  EXPECT_GT(std::abs(parametric_rao(h, w, deg2rad(150), u)[kRoll]),
            std::abs(parametric_rao(h, w, deg2rad(30), u)[kRoll]));
}

// Significant roll in sea state 5 (Hs 3.25 m, Tp 9.7 s) at 15 kn against a hand estimate from
// the same wave components: the bare transverse slope times the single-DOF amplification at each
// component's encounter frequency (effective slope 1). The model must lie within 0.25-1.5 of it:
// what it adds is the strip Froude-Krylov factor, which for the waves that carry the roll (1-2 L)
// is 0.4-1.2 (below 1 from the Smith effect; above 1 in oblique waves, where the hull's ends,
// whose sectional moment has the opposite sign, come in at the opposite phase). The issue's
// 0.02 deg at 150 deg was 100 times too small: frigates roll degrees there.
TEST(ParametricRoll, SeaState5RollInQuarteringSeas) {
  const HullParams h = frigate();
  const double u = knots2ms(15);
  SeawayParams p;
  p.spectrum.hs_m = 3.25;
  p.spectrum.tp_s = 9.7;
  p.spectrum.gamma = 1.0;
  p.speed_m_s = u;
  p.components = 400;
  for (double hdeg : {30.0, 60.0, 90.0, 120.0, 150.0}) {
    p.heading_rad = deg2rad(hdeg);
    const auto waves = discretize_seaway(p);
    double m0_roll = 0, m0_hand = 0;
    for (const auto& c : waves) {
      const Rao6 r = parametric_rao(h, c.omega, c.heading_rad, u);
      m0_roll += 0.5 * std::norm(r[kRoll] * c.amplitude);
      const double slope = c.omega * c.omega / kGravity * std::abs(std::sin(c.heading_rad));
      m0_hand += 0.5 * std::pow(slope * c.amplitude * dynamic_amplification(h, c.omega_e, u), 2);
    }
    const double sig = 2 * std::sqrt(m0_roll), hand = 2 * std::sqrt(m0_hand);
    EXPECT_GT(sig, 0.25 * hand) << hdeg;
    EXPECT_LT(sig, 1.5 * hand) << hdeg;
    EXPECT_GT(rad2deg(sig), hdeg == 30.0 ? 0.3 : 1.0) << hdeg;  // bow quartering: above resonance
    std::printf("SS5 15 kn %3.0f deg: significant roll %.2f deg (hand estimate %.2f)\n", hdeg,
                rad2deg(sig), rad2deg(hand));
  }
}

// Statistical linearisation of quadratic damping: the equivalent coefficient is
// sqrt(8/pi) B2 sigma(roll rate) at the fixed point, and more damping means less roll.
TEST(ParametricRoll, QuadraticDampingLinearisedSpectrally) {
  HullParams h = frigate();
  h.roll_damping_ratio = 0.02;
  h.roll_quadratic_damping = 2e9;  // N m s^2
  SeawayParams p;
  p.spectrum.hs_m = 3.25;
  p.spectrum.tp_s = 9.7;
  p.heading_rad = deg2rad(90);
  p.components = 200;
  const auto waves = discretize_seaway(p);
  const HullParams lin = linearise_roll_damping(h, waves, 0.0);
  double var = 0;
  for (const auto& c : waves) {
    const double a =
        std::abs(parametric_rao(lin, c.omega, c.heading_rad, 0.0)[kRoll]) * c.amplitude * c.omega_e;
    var += 0.5 * a * a;
  }
  EXPECT_NEAR(lin.roll_linearised_damping,
              std::sqrt(8 / kPi) * h.roll_quadratic_damping * std::sqrt(var),
              1e-6 * lin.roll_linearised_damping);
  EXPECT_GT(lin.roll_linearised_damping, 0.0);
  const double w4 = kTwoPi / roll_natural_period(h);
  EXPECT_LT(std::abs(parametric_rao(lin, w4, deg2rad(90), 0)[kRoll]),
            std::abs(parametric_rao(h, w4, deg2rad(90), 0)[kRoll]));
  // No quadratic term: unchanged.
  EXPECT_EQ(linearise_roll_damping(frigate(), waves, 0.0).roll_linearised_damping, 0.0);
}

// Forward speed adds Ikeda's lift damping, proportional to speed (hand value of the formula
// for the frigate at 15 kn, computed term by term; OG from the hull strips' hydrostatics).
TEST(ParametricRoll, LiftDampingGrowsWithSpeed) {
  const HullParams h = frigate();
  const double d = h.draught_m, u = knots2ms(15);
  const double og = strip_centre_of_gravity_depth(h);
  EXPECT_LT(og, 0.0);  // G above the waterline, as in frigates
  const double hand = 0.5 * 1025.0 * 109.0 * d * u * (kTwoPi * d / 109.0) * (0.3 * d) * (0.5 * d) *
                      (1 + 1.4 * og / (0.5 * d) + 0.7 * og * og / (0.15 * d * d));
  EXPECT_NEAR(roll_lift_damping(h, u), hand, 1e-9 * hand);
  EXPECT_NEAR(roll_lift_damping(h, 2 * u), 2 * hand, 1e-9 * hand);
  EXPECT_EQ(roll_lift_damping(h, 0.0), 0.0);
  HullParams off = h;
  off.roll_lift_damping = false;
  EXPECT_EQ(roll_lift_damping(off, u), 0.0);
}
