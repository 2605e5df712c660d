// Morrow, Smith-Watson-Topper and Walker mean-stress corrections and the consistent Miner rule
// (postproc/fatigue.hpp, postproc/miner_consistent.hpp) against hand values.
//
// Mean stress: [DOWLING09] eqs. for the equivalent fully reversed amplitude sigma_ar, by hand
// for sigma_a = 100 MPa, sigma_m = 50 MPa (sigma_max = 150 MPa):
//   SWT    sqrt(150 x 100)              = 122.47448713915891 MPa
//   Walker 150^0.6 x 100^0.4 (gamma 0.4) = 127.54245006257908 MPa
//   Morrow 100 / (1 - 50 / 900)         = 105.88235294117648 MPa
// Consistent Miner: [HAIBACH06] 3.2.11 by hand (see the test). Tolerance 1e-12 relative: a few
// pow/sqrt calls, each correctly rounded to an ulp or two.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "postproc/fatigue.hpp"
#include "postproc/miner_consistent.hpp"

namespace pp = dicamp::postproc;

namespace {

constexpr double kMPa = 1e6;

void expect_rel(double actual, double expected, double rel = 1e-12) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "expected " << expected;
}

pp::MeanStressCorrection rule(pp::MeanStressRule r) {
  pp::MeanStressCorrection c;
  c.rule = r;
  c.true_fracture_pa = 900 * kMPa;
  c.walker_exponent = 0.4;
  return c;
}

}  // namespace

TEST(MeanStress, MorrowSwtWalkerAgainstHandValues) {
  const auto e = [](pp::MeanStressRule r, double gamma = 0.4) {
    auto c = rule(r);
    c.walker_exponent = gamma;
    EXPECT_FALSE(pp::validate(c));
    return pp::equivalent_amplitude(c, 100 * kMPa, 50 * kMPa).amplitude_pa / kMPa;
  };
  expect_rel(e(pp::MeanStressRule::swt), 122.47448713915891);
  expect_rel(e(pp::MeanStressRule::walker), 127.54245006257908);
  expect_rel(e(pp::MeanStressRule::morrow), 105.88235294117648);
  // Walker with gamma = 0.5 is SWT; gamma = 1 ignores the mean.
  expect_rel(e(pp::MeanStressRule::walker, 0.5), 122.47448713915891);
  expect_rel(e(pp::MeanStressRule::walker, 1.0), 100.0);
  // Zero mean: every rule gives the amplitude itself.
  for (auto r : {pp::MeanStressRule::swt, pp::MeanStressRule::walker, pp::MeanStressRule::morrow})
    expect_rel(pp::equivalent_amplitude(rule(r), 80 * kMPa, 0.0).amplitude_pa, 80 * kMPa);
}

TEST(MeanStress, SwtAndWalkerGiveNoDamageToFullyCompressiveCycles) {
  for (auto r : {pp::MeanStressRule::swt, pp::MeanStressRule::walker}) {
    auto c = rule(r);
    c.compressive = pp::CompressiveMean::apply;
    // sigma_max = -150 + 100 < 0: the parameter is 0 (Dowling: infinite life).
    const auto e = pp::equivalent_amplitude(c, 100 * kMPa, -150 * kMPa);
    EXPECT_EQ(e.amplitude_pa, 0.0);
    EXPECT_FALSE(e.static_failure);
    // sigma_m = -50: sigma_max = 50 > 0, SWT sqrt(50 x 100).
    if (r == pp::MeanStressRule::swt)
      expect_rel(pp::equivalent_amplitude(c, 100 * kMPa, -50 * kMPa).amplitude_pa,
                 std::sqrt(5000.0) * kMPa);
    // ignore (default): compressive means keep the amplitude.
    c.compressive = pp::CompressiveMean::ignore;
    EXPECT_EQ(pp::equivalent_amplitude(c, 100 * kMPa, -150 * kMPa).amplitude_pa, 100 * kMPa);
  }
}

TEST(MeanStress, MorrowStaticFailureAtTheFractureStrength) {
  const auto e = pp::equivalent_amplitude(rule(pp::MeanStressRule::morrow), 10 * kMPa, 900 * kMPa);
  EXPECT_TRUE(e.static_failure);
}

TEST(MeanStress, NewRulesNeedTheirParameters) {
  auto c = rule(pp::MeanStressRule::morrow);
  c.true_fracture_pa = 0.0;
  EXPECT_EQ(pp::validate(c).value_or(""),
            "mean_stress.true_fracture_pa = 0: must be > 0 for the Morrow rule");
  c = rule(pp::MeanStressRule::walker);
  c.walker_exponent = 1.5;
  EXPECT_EQ(pp::validate(c).value_or(""),
            "mean_stress.walker_exponent = 1.5: must be in (0, 1] for the Walker rule");
}

namespace {

// N = 1e6 (S / 100 MPa)^-3 above the endurance limit S_D = 100 MPa.
pp::FatigueModel knee_model() {
  pp::BasquinParams b;
  b.stress_pa = 100 * kMPa;
  b.cycles = 1e6;
  b.slopes = {3.0};
  b.tail.kind = pp::SnTail::endurance_limit;
  b.tail.endurance_stress_pa = 100 * kMPa;
  pp::FatigueModel m;
  m.mean_stress.rule = pp::MeanStressRule::none;
  m.sn = pp::make_sn_curve(b);
  return m;
}

}  // namespace

TEST(ConsistentMiner, TwoLevelSpectrumAgainstHaibachByHand) {
  // 1e3 cycles at 2 S_D and 1e5 at S_D / 2, q = k - 1 = 2. Elementary damage per repetition:
  // d1 = 1e3 x 2^3 / 1e6 = 8e-3, d2 = 1e5 x 0.5^3 / 1e6 = 0.0125. While S_D(D) falls from S_D
  // to S_D / 2, (S/S_D)^2 falls by 0.75 at rate d1: 93.75 repetitions; then by 0.25 at rate
  // d1 + d2: 12.1951... repetitions. D = 1 / (93.75 + 0.25 / 0.0205) = 0.00943884892086331.
  const std::vector<pp::StressCycle> spectrum{{200 * kMPa, 0.0, 1e3}, {50 * kMPa, 0.0, 1e5}};
  const auto model = knee_model();
  const auto r = pp::consistent_miner_damage(spectrum, model);
  expect_rel(r.damage, 0.00943884892086331);
  EXPECT_EQ(r.cycles, 1e3 + 1e5);
  EXPECT_EQ(r.cycles_below_endurance, 1e5);
  // Original Miner: the small cycles do nothing; elementary Miner: they do their full share.
  // Consistent lies between.
  const double original = pp::miner_damage(spectrum, model).damage;
  expect_rel(original, 8e-3);
  EXPECT_GT(r.damage, original);
  EXPECT_LT(r.damage, 8e-3 + 0.0125);
}

TEST(ConsistentMiner, EqualsOriginalMinerWhenEveryCycleIsAboveTheLimitOrNoneIs) {
  const auto model = knee_model();
  const std::vector<pp::StressCycle> above{{200 * kMPa, 0.0, 1e3}, {100 * kMPa, 0.0, 2e3}};
  expect_rel(pp::consistent_miner_damage(above, model).damage,
             pp::miner_damage(above, model).damage);
  // All below: the limit never falls, no damage.
  const std::vector<pp::StressCycle> below{{90 * kMPa, 0.0, 1e9}};
  EXPECT_EQ(pp::consistent_miner_damage(below, model).damage, 0.0);
  // An explicit q: q = 1 gives 1 / (0.5 / 8e-3 + 0.5 / 0.0205).
  const std::vector<pp::StressCycle> two{{200 * kMPa, 0.0, 1e3}, {50 * kMPa, 0.0, 1e5}};
  expect_rel(pp::consistent_miner_damage(two, model, {1.0}).damage,
             1.0 / (0.5 / 8e-3 + 0.5 / 0.0205));
}
