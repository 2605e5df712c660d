// Wave spectra: normalisation, peak, JONSWAP/Bretschneider identity, period conversions.
// References: Bretschneider/ITTC two-parameter form and its moments (closed form, see
// core/spectrum.cpp); DNV-RP-C205 (2010) sec. 3.5.5 for the JONSWAP Tz/Tp, T1/Tp polynomials.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sea_state.hpp"
#include "core/spectrum.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

namespace {

// Independent trapezoid integration, wide range, so the test does not reuse the class's moment().
double m0_trapezoid(const WaveSpectrum& s) {
  const double wp = s.peak_frequency();
  const double lo = 0.05 * wp, hi = 60.0 * wp;
  const int n = 400000;
  const double h = (hi - lo) / n;
  double sum = 0.5 * (s.density(lo) + s.density(hi));
  for (int i = 1; i < n; ++i) sum += s.density(lo + i * h);
  return sum * h;
}

std::vector<SpectrumParams> all_shapes() {
  SpectrumParams b{SpectrumKind::bretschneider, 3.25, 9.7};
  SpectrumParams j{SpectrumKind::jonswap, 3.25, 9.7, 3.3};
  SpectrumParams j7{SpectrumKind::jonswap, 1.88, 8.8, 7.0};
  return {b, j, j7, pierson_moskowitz_from_wind(knots2ms(35.0))};
}

}  // namespace

TEST(Spectrum, ZerothMomentIsHsSquaredOver16) {
  for (const auto& p : all_shapes()) {
    const WaveSpectrum s(p);
    // Issue tolerance 0.5%; the tail beyond 60 wp holds < 1e-7 of m0.
    EXPECT_NEAR(m0_trapezoid(s), p.hs_m * p.hs_m / 16.0, 0.005 * p.hs_m * p.hs_m / 16.0)
        << "kind " << static_cast<int>(p.kind) << " gamma " << p.gamma;
  }
}

TEST(Spectrum, PeakLiesAtTpWithinResolution) {
  for (const auto& p : all_shapes()) {
    const WaveSpectrum s(p);
    const double dw = 1e-4;
    double best = 0, w_best = 0;
    for (double w = dw; w < 5.0; w += dw) {
      if (s.density(w) > best) {
        best = s.density(w);
        w_best = w;
      }
    }
    EXPECT_NEAR(w_best, kTwoPi / p.tp_s, dw);
  }
}

TEST(Spectrum, JonswapWithGammaOneEqualsBretschneider) {
  const WaveSpectrum b(SpectrumParams{SpectrumKind::bretschneider, 2.0, 8.0});
  const WaveSpectrum j(SpectrumParams{SpectrumKind::jonswap, 2.0, 8.0, 1.0});
  for (double w = 0.1; w < 4.0; w += 0.01) EXPECT_DOUBLE_EQ(j.density(w), b.density(w));
}

TEST(Spectrum, BretschneiderPeriodRatiosMatchClosedForm) {
  const SpectrumParams b{SpectrumKind::bretschneider, 1.0, 10.0};
  // T1 = 0.7718 Tp and Tz = 0.7104 Tp (ITTC); 4-digit literature values.
  EXPECT_NEAR(period_ratio(b, PeriodKind::t1), 0.7718, 5e-5);
  EXPECT_NEAR(period_ratio(b, PeriodKind::tz), 0.7104, 5e-5);
  // Closed form against numerical moments of the spectrum itself (1e-4: Simpson accuracy).
  const WaveSpectrum s(b);
  const double wp = s.peak_frequency();
  const double m0 = s.moment(0, 0.2 * wp, 40 * wp), m2 = s.moment(2, 0.2 * wp, 40 * wp);
  EXPECT_NEAR(kTwoPi * std::sqrt(m0 / m2) / 10.0, period_ratio(b, PeriodKind::tz), 1e-3);
  EXPECT_NEAR(peak_period_from(b, PeriodKind::tz, 7.104), 10.0, 1e-3);
}

TEST(Spectrum, JonswapPeriodRatiosMatchDnvFit) {
  for (double g : {2.0, 3.3, 5.0}) {
    const SpectrumParams j{SpectrumKind::jonswap, 1.0, 10.0, g};
    const double tz = 0.6673 + 0.05037 * g - 0.006230 * g * g + 0.0003341 * g * g * g;
    const double t1 = 0.7303 + 0.04936 * g - 0.006556 * g * g + 0.0003610 * g * g * g;
    // DNV's polynomial fit is quoted to ~0.5%.
    EXPECT_NEAR(period_ratio(j, PeriodKind::tz), tz, 0.005 * tz) << g;
    EXPECT_NEAR(period_ratio(j, PeriodKind::t1), t1, 0.005 * t1) << g;
  }
}

TEST(Spectrum, PiersonMoskowitzFromWind) {
  const double u = 20.0;
  const SpectrumParams p = pierson_moskowitz_from_wind(u);
  EXPECT_NEAR(p.hs_m, 0.2092 * u * u / kGravity, 1e-3 * p.hs_m);
  EXPECT_NEAR(kTwoPi / p.tp_s, 0.8772 * kGravity / u, 1e-3);
}

TEST(Spectrum, ValidateRejectsNonPositiveHs) {
  SpectrumParams p{SpectrumKind::bretschneider, -1.0, 8.0};
  ASSERT_TRUE(validate(p).has_value());
  EXPECT_NE(validate(p)->find("hs_m = -1"), std::string::npos);
}

TEST(Spreading, DensityIntegratesToOneAndQuantileInverts) {
  for (double s : {1.0, 4.0, 15.5}) {
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += spreading_density(s, -kPi + (i + 0.5) * kTwoPi / n);
    EXPECT_NEAR(sum * kTwoPi / n, 1.0, 1e-6);
    EXPECT_NEAR(spreading_quantile(s, 0.5), 0.0, 1e-3);
    EXPECT_LT(spreading_quantile(s, 0.25), 0.0);
  }
}

TEST(SeaStateTable, BuiltinIsTable1OfTheProbeStudy) {
  const auto t = builtin_sea_states();
  ASSERT_EQ(t.size(), 5u);
  const SeaState* s5 = find_sea_state(t, "5");
  ASSERT_NE(s5, nullptr);
  EXPECT_DOUBLE_EQ(s5->hs_m, 3.25);
  EXPECT_DOUBLE_EQ(s5->tp_s, 9.7);
  EXPECT_DOUBLE_EQ(s5->wind_speed_m_s, knots2ms(35.0));
  EXPECT_EQ(find_sea_state(t, "1"), find_sea_state(t, "0-1"));
  EXPECT_EQ(find_sea_state(t, "6"), nullptr);
}
