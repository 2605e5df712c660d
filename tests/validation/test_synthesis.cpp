// Random-phase synthesis of the seaway and ship response against spectral theory.
// References: m0 = Hs^2/16 and Tz = 2 pi sqrt(m0/m2) (linear random-wave theory); the response
// variance in following seas is integral |H(w)|^2 S(w) dw over WAVE frequency (the mapping to
// encounter frequency conserves energy), which checks the signed-encounter synthesis.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

using namespace dicamp::core;

namespace {

std::vector<double> wave_record(const SeawayParams& p, double duration, double dt) {
  const auto waves = discretize_seaway(p);
  const auto h = ship_response(
      waves, [](double, double, double) { return Rao6{}; }, p.speed_m_s);
  MotionEvaluator ev(std::make_shared<HarmonicSource>(h));
  std::vector<double> x;
  for (double t = 0; t < duration; t += dt) x.push_back(ev(t).wave);
  return x;
}

double stddev(const std::vector<double>& x) {
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
  double s = 0;
  for (double v : x) s += (v - mean) * (v - mean);
  return std::sqrt(s / x.size());
}

}  // namespace

TEST(Synthesis, TenThousandSecondRecordHasHsAndDoesNotRepeat) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SeawayParams p;
    p.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
    p.seed = seed;
    const double dt = 0.5;
    const auto x = wave_record(p, 10000.0, dt);
    const double sd = stddev(x);
    // Issue tolerance 3%. Sampling variability of 4 std over 10,000 s is ~0.7% (1 sigma).
    EXPECT_NEAR(4.0 * sd, 3.25, 0.03 * 3.25) << "seed " << seed;
    // Normalised autocorrelation at lags 300..5,000 s: a repeating record would show peaks near 1.
    const std::size_t n = x.size();
    double worst = 0.0, worst_lag = 0.0;
    for (std::size_t lag = static_cast<std::size_t>(300 / dt); lag <= 5000 / dt; ++lag) {
      double s = 0;
      for (std::size_t i = 0; i + lag < n; ++i) s += x[i] * x[i + lag];
      const double rho = s / (n - lag) / (sd * sd);
      if (std::abs(rho) > worst) {
        worst = std::abs(rho);
        worst_lag = lag * dt;
      }
    }
    EXPECT_LT(worst, 0.25) << "seed " << seed << " at lag " << worst_lag << " s";
  }
}

TEST(Synthesis, ComponentsCarryTheSpectrumEnergyForBothBinnings) {
  for (auto binning : {FrequencyBinning::equal_energy, FrequencyBinning::equal_width}) {
    for (int n : {48, 200}) {
      SeawayParams p;
      p.spectrum = {SpectrumKind::jonswap, 1.88, 8.8, 3.3};
      p.components = n;
      p.binning = binning;
      double m0 = 0;
      for (const auto& c : discretize_seaway(p)) m0 += 0.5 * c.amplitude * c.amplitude;
      // The default range drops 0.05% + 0.1% of the energy; 0.2% tolerance.
      EXPECT_NEAR(m0, 1.88 * 1.88 / 16.0, 0.002 * 1.88 * 1.88 / 16.0);
    }
  }
}

TEST(Synthesis, SameSeedSameRecordDifferentSeedDifferentRecord) {
  SeawayParams p;
  p.spectrum = {SpectrumKind::bretschneider, 2.0, 8.0};
  const auto a = discretize_seaway(p), b = discretize_seaway(p);
  p.seed = 2;
  const auto c = discretize_seaway(p);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].omega, b[i].omega);
    EXPECT_EQ(a[i].phase, b[i].phase);
  }
  EXPECT_NE(a[0].phase, c[0].phase);
}

TEST(Synthesis, FollowingSeasResponseVarianceMatchesWaveFrequencyIntegral) {
  const HullParams hull;
  const double u = knots2ms(25.0), heading = deg2rad(165.0);
  SeawayParams p;
  p.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
  p.heading_rad = heading;
  p.speed_m_s = u;
  p.components = 400;
  const auto waves = discretize_seaway(p);
  int negative = 0;
  for (const auto& w : waves) negative += w.omega_e < 0;
  ASSERT_GT(negative, 10) << "case must include overtaken waves (we < 0)";
  auto rao = [&](double w, double h, double s) { return parametric_rao(hull, w, h, s); };
  const auto harmonics = ship_response(waves, rao, u);
  MotionEvaluator ev(std::make_shared<HarmonicSource>(harmonics));
  const WaveSpectrum spec(p.spectrum);
  for (int dof : {kHeave, kPitch, kRoll}) {
    double var_theory = 0;
    const double lo = 0.2, hi = 4.0;
    const int m = 20000;
    for (int i = 0; i < m; ++i) {
      const double w = lo + (i + 0.5) * (hi - lo) / m;
      var_theory += std::norm(rao(w, heading, u)[dof]) * spec.density(w) * (hi - lo) / m;
    }
    std::vector<double> x;
    for (double t = 0; t < 20000.0; t += 0.5) x.push_back(ev(t).q[dof]);
    const double sd = stddev(x);
    // 10% on the standard deviation: a 20,000 s record of a slowly-varying (long encounter
    // period) process has ~3-5% sampling error; larger misses mean a wrong encounter mapping.
    EXPECT_NEAR(sd, std::sqrt(var_theory), 0.10 * std::sqrt(var_theory)) << kDofNames[dof];
  }
}

TEST(Synthesis, TableEvaluatorMatchesDirectSum) {
  const HullParams hull;
  // Head, quartering and following seas at 30 kn (the highest encounter frequencies, short node
  // intervals), and following-quartering seas at 15 and 10 kn, where the encounter frequencies
  // fold down and the nodes lie furthest apart.
  const std::pair<double, double> cases[] = {{0, 30}, {120, 30}, {180, 30}, {120, 15}, {150, 10}};
  for (auto [hdeg, kn] : cases) {
    SeawayParams p;
    p.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
    p.heading_rad = deg2rad(hdeg);
    p.speed_m_s = knots2ms(kn);
    const auto h = ship_response(
        discretize_seaway(p),
        [&](double w, double hd, double s) { return parametric_rao(hull, w, hd, s); }, p.speed_m_s);
    auto src = std::make_shared<HarmonicSource>(h);
    MotionEvaluator ev(src);
    const ChannelMoments m = spectral_moments(h);
    double worst = 0;
    dicamp::core::SplitMix64 rng(7);
    double t = 0;
    for (int i = 0; i < 20000; ++i) {
      t += 0.5 * rng.uniform();  // non-uniform, increasing, with window refills
      const MotionSample a = ev(t), b = src->evaluate_exact(t);
      for (int d = 0; d < 6; ++d) {
        const double sd = std::sqrt(m.m0[1 + d]);
        const double sdd = std::sqrt(m.m2[1 + d]);
        if (sd < 1e-9) continue;
        worst =
            std::max({worst, std::abs(a.q[d] - b.q[d]) / sd, std::abs(a.qd[d] - b.qd[d]) / sdd});
        // Acceleration relative to the std of acceleration (~ m4): use max component scale.
        double acc_scale = 0;
        for (const auto& c : h) acc_scale += 0.5 * std::norm(c.amp[1 + d]) * std::pow(c.omega_e, 4);
        worst = std::max(worst, std::abs(a.qdd[d] - b.qdd[d]) / std::sqrt(acc_scale));
      }
    }
    // Errors relative to each quantity's standard deviation; 1e-5 is far below any load effect.
    EXPECT_LT(worst, 1e-5) << "heading " << hdeg << " node interval " << src->node_interval();
    std::printf("heading %g deg, %g kn: node interval %g s, worst %.3g\n", hdeg, kn,
                src->node_interval(), worst);
  }
}

TEST(Synthesis, Heading60And300AreMirrorImages) {
  // Same seed, long-crested: the components are identical, so the port/starboard symmetry of the
  // RAOs must give identical heave/pitch/surge and sign-reversed sway/roll/yaw records.
  const HullParams hull;
  auto record = [&](double hdeg) {
    SeawayParams p;
    p.spectrum = {SpectrumKind::bretschneider, 3.25, 9.7};
    p.heading_rad = deg2rad(hdeg);
    p.speed_m_s = knots2ms(15);
    const auto h = ship_response(
        discretize_seaway(p),
        [&](double w, double hd, double s) { return parametric_rao(hull, w, hd, s); }, p.speed_m_s);
    return HarmonicSource(h);
  };
  const HarmonicSource a = record(60), b = record(300);
  for (double t = 0; t < 600; t += 7.3) {
    const MotionSample x = a.evaluate_exact(t), y = b.evaluate_exact(t);
    for (int d : {kSurge, kHeave, kPitch}) EXPECT_NEAR(x.q[d], y.q[d], 1e-12) << d;
    for (int d : {kSway, kRoll, kYaw}) EXPECT_NEAR(x.q[d], -y.q[d], 1e-12) << d;
  }
}
