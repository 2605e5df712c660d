// Stress transfer, mean-stress correction, S-N curves and Palmgren-Miner damage
// (postproc/fatigue.hpp).
//
// Reference values are hand calculations from the formulas of the probe-fatigue reference paper
// ([PROBE]: eq. 6 hotspot stress, eq. 7 Soderberg, eq. 8 Miner, eq. 9 life)
// and the textbook Goodman and Gerber relations (Shigley's Mechanical Engineering Design,
// ch. 6): sigma_e = sigma_a / (1 - sigma_m / sigma_u) and sigma_a / (1 - (sigma_m / sigma_u)^2).
// Tolerances: 1e-12 relative for results that go through pow() (a few ulp per call, summed over
// a handful of terms; 1e-12 leaves margin while catching any formula error); exact where the
// arithmetic is exact in binary (anchors, halves, factors of 2).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "postproc/fatigue.hpp"

namespace pp = dicamp::postproc;

namespace {

constexpr double kMPa = 1e6;
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_rel(double actual, double expected, double rel = 1e-12) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << "expected " << expected;
}

// N = 1e6 (S / 200 MPa)^-4, no endurance limit.
pp::SnCurve single_slope() {
  pp::BasquinParams p;
  p.stress_pa = 200 * kMPa;
  p.cycles = 1e6;
  p.slopes = {4.0};
  return pp::make_sn_curve(p);
}

pp::FatigueModel model_without_mean_effect(pp::SnCurve sn) {
  pp::FatigueModel m;
  m.mean_stress.rule = pp::MeanStressRule::none;
  m.sn = std::move(sn);
  return m;
}

}  // namespace

TEST(Miner, SingleSlopeThreeBlocksMatchesTheHandCalculation) {
  // D = sum n_i (S_i / 200)^4 / 1e6 = (1e3 * 1.5^4 + 5e4 * 1 + 1e6 * 0.5^4) / 1e6 = 0.1175625.
  const std::vector<pp::StressCycle> blocks{
      {300 * kMPa, 0.0, 1e3}, {200 * kMPa, 0.0, 5e4}, {100 * kMPa, 0.0, 1e6}};
  const auto model = model_without_mean_effect(single_slope());
  ASSERT_FALSE(pp::validate(model));
  const auto r = pp::miner_damage(blocks, model);
  expect_rel(r.damage, 0.1175625);
  EXPECT_EQ(r.cycles, 1e3 + 5e4 + 1e6);
  EXPECT_EQ(r.cycles_below_endurance, 0.0);
  EXPECT_FALSE(r.static_failure());
  // Eq. 9: life = design life / D.
  expect_rel(pp::fatigue_life(25.0, r), 25.0 / 0.1175625);
}

TEST(MeanStress, SoderbergGoodmanGerberAgainstHandValues) {
  // sigma_a = 100, sigma_m = 200, sigma_y = 400, sigma_u = 500 (MPa).
  pp::MeanStressCorrection c{pp::MeanStressRule::soderberg, 400 * kMPa, 500 * kMPa,
                             pp::CompressiveMean::ignore};
  auto eq = [&](double a, double m) { return pp::equivalent_amplitude(c, a * kMPa, m * kMPa); };
  EXPECT_EQ(eq(100, 200).amplitude_pa, 200 * kMPa);  // 100 / (1 - 0.5), exact
  c.rule = pp::MeanStressRule::goodman;
  expect_rel(eq(100, 200).amplitude_pa, 100 * kMPa / 0.6, 1e-14);
  c.rule = pp::MeanStressRule::gerber;
  expect_rel(eq(100, 200).amplitude_pa, 100 * kMPa / 0.84, 1e-14);
  c.rule = pp::MeanStressRule::none;
  EXPECT_EQ(eq(100, 200).amplitude_pa, 100 * kMPa);
}

TEST(MeanStress, CompressiveMeanIgnoredOrApplied) {
  pp::MeanStressCorrection c{pp::MeanStressRule::soderberg, 400 * kMPa, 500 * kMPa,
                             pp::CompressiveMean::ignore};
  for (auto rule :
       {pp::MeanStressRule::soderberg, pp::MeanStressRule::goodman, pp::MeanStressRule::gerber}) {
    c.rule = rule;
    EXPECT_EQ(pp::equivalent_amplitude(c, 100 * kMPa, -200 * kMPa).amplitude_pa, 100 * kMPa);
  }
  c.compressive = pp::CompressiveMean::apply;
  c.rule = pp::MeanStressRule::soderberg;
  expect_rel(pp::equivalent_amplitude(c, 100 * kMPa, -200 * kMPa).amplitude_pa, 100 * kMPa / 1.5,
             1e-14);
  c.rule = pp::MeanStressRule::goodman;
  expect_rel(pp::equivalent_amplitude(c, 100 * kMPa, -200 * kMPa).amplitude_pa, 100 * kMPa / 1.4,
             1e-14);
  c.rule = pp::MeanStressRule::gerber;  // even in sigma_m: compression penalised like tension
  expect_rel(pp::equivalent_amplitude(c, 100 * kMPa, -200 * kMPa).amplitude_pa, 100 * kMPa / 0.84,
             1e-14);
}

TEST(MeanStress, MeanAtTheStrengthIsAStaticFailure) {
  pp::MeanStressCorrection c{pp::MeanStressRule::soderberg, 400 * kMPa, 500 * kMPa,
                             pp::CompressiveMean::ignore};
  auto at_yield = pp::equivalent_amplitude(c, 10 * kMPa, 400 * kMPa);
  EXPECT_TRUE(at_yield.static_failure);
  EXPECT_EQ(at_yield.amplitude_pa, kInf);
  EXPECT_TRUE(pp::equivalent_amplitude(c, 10 * kMPa, 450 * kMPa).static_failure);
  auto below = pp::equivalent_amplitude(c, 10 * kMPa, 399 * kMPa);
  EXPECT_FALSE(below.static_failure);
  expect_rel(below.amplitude_pa, 10 * kMPa * 400.0, 1e-12);  // 10 / (1 - 399/400)
  c.rule = pp::MeanStressRule::goodman;
  EXPECT_FALSE(pp::equivalent_amplitude(c, 10 * kMPa, 450 * kMPa).static_failure);
  EXPECT_TRUE(pp::equivalent_amplitude(c, 10 * kMPa, 500 * kMPa).static_failure);
  c.rule = pp::MeanStressRule::gerber;
  c.compressive = pp::CompressiveMean::apply;
  EXPECT_TRUE(pp::equivalent_amplitude(c, 10 * kMPa, -500 * kMPa).static_failure);

  // Miner reports such cycles apart and the life is zero.
  auto model = model_without_mean_effect(single_slope());
  model.mean_stress = {pp::MeanStressRule::soderberg, 400 * kMPa, 0.0, pp::CompressiveMean::ignore};
  const std::vector<pp::StressCycle> cycles{{100 * kMPa, 0.0, 10.0}, {50 * kMPa, 400 * kMPa, 2.0}};
  const auto r = pp::miner_damage(cycles, model);
  EXPECT_EQ(r.static_failure_cycles, 2.0);
  EXPECT_TRUE(r.static_failure());
  expect_rel(r.damage, 10.0 / (1e6 * 16.0));
  EXPECT_EQ(pp::fatigue_life(25.0, r), 0.0);
}

TEST(SnCurve, KneeIsExactAtItsStressAndSlopesChangeAcrossIt) {
  // 400 MPa at 1e4 cycles, m = 3 to the knee at 1e6 cycles, then m = 5.
  pp::BasquinParams p;
  p.stress_pa = 400 * kMPa;
  p.cycles = 1e4;
  p.slopes = {3.0, 5.0};
  p.knee_cycles = {1e6};
  ASSERT_FALSE(pp::validate(p));
  const auto c = pp::make_sn_curve(p);
  ASSERT_FALSE(pp::validate(c));
  ASSERT_EQ(c.stress_pa.size(), 2u);
  const double knee = c.stress_pa[1];
  expect_rel(knee, 400 * kMPa * std::pow(100.0, -1.0 / 3.0));
  EXPECT_EQ(pp::cycles_to_failure(c, knee), 1e6);  // anchored: exact
  EXPECT_EQ(pp::cycles_to_failure(c, 400 * kMPa), 1e4);
  const double above = knee * (1 + 1e-6), below = knee * (1 - 1e-6);
  expect_rel(pp::cycles_to_failure(c, above), 1e4 * std::pow(above / (400 * kMPa), -3.0));
  expect_rel(pp::cycles_to_failure(c, below), 1e6 * std::pow(below / knee, -5.0));
  // The first segment continues above S_0.
  expect_rel(pp::cycles_to_failure(c, 800 * kMPa), 1e4 / 8.0);
  // The inverse lands on the same anchors.
  EXPECT_EQ(pp::stress_at_cycles(c, 1e6), knee);
  expect_rel(pp::stress_at_cycles(c, 1e7), knee * std::pow(10.0, -1.0 / 5.0));
}

TEST(SnCurve, CutoffIsAHardEnduranceLimitAtItsCycles) {
  pp::BasquinParams p;
  p.stress_pa = 200 * kMPa;
  p.cycles = 1e6;
  p.slopes = {4.0};
  p.tail = {pp::SnTail::cutoff, 0.0, 1e7};
  ASSERT_FALSE(pp::validate(p));
  const auto c = pp::make_sn_curve(p);
  const double limit = c.endurance_stress_pa;
  expect_rel(limit, 200 * kMPa * std::pow(10.0, -0.25));
  expect_rel(pp::cycles_to_failure(c, limit), 1e7);  // exactly at the cut-off: finite
  EXPECT_EQ(pp::cycles_to_failure(c, std::nextafter(limit, 0.0)), kInf);
  EXPECT_EQ(pp::cycles_to_failure(c, 0.5 * limit), kInf);
  expect_rel(pp::cycles_to_failure(c, limit * (1 + 1e-9)), 1e7 * std::pow(1 + 1e-9, -4.0));
}

TEST(SnCurve, EnduranceLimitStressDoesNoDamageBelowIt) {
  pp::BasquinParams p;
  p.stress_pa = 200 * kMPa;
  p.cycles = 1e6;
  p.slopes = {4.0};
  p.tail = {pp::SnTail::endurance_limit, 100 * kMPa, 0.0};
  const auto c = pp::make_sn_curve(p);
  EXPECT_EQ(c.endurance_stress_pa, 100 * kMPa);
  expect_rel(pp::cycles_to_failure(c, 100 * kMPa), 1.6e7);
  EXPECT_EQ(pp::cycles_to_failure(c, 99.999 * kMPa), kInf);

  const auto model = model_without_mean_effect(c);
  const std::vector<pp::StressCycle> cycles{{150 * kMPa, 0.0, 3.0}, {80 * kMPa, 0.0, 1e9}};
  const auto r = pp::miner_damage(cycles, model);
  expect_rel(r.damage, 3.0 / (1e6 * std::pow(0.75, -4.0)));
  EXPECT_EQ(r.cycles_below_endurance, 1e9);
  // Only sub-endurance cycles: no damage, infinite life.
  const std::vector<pp::StressCycle> small{{80 * kMPa, 0.0, 1e9}};
  EXPECT_EQ(pp::fatigue_life(25.0, pp::miner_damage(small, model)), kInf);
}

TEST(SnCurve, TableInterpolatesLogLog) {
  pp::SnTableParams t;
  t.stress_pa = {400 * kMPa, 100 * kMPa, 50 * kMPa};
  t.cycles = {1e3, 1e6, 1e8};
  ASSERT_FALSE(pp::validate(t));
  const auto c = pp::make_sn_curve(t);
  ASSERT_FALSE(pp::validate(c));
  EXPECT_EQ(pp::cycles_to_failure(c, 400 * kMPa), 1e3);
  EXPECT_EQ(pp::cycles_to_failure(c, 100 * kMPa), 1e6);
  EXPECT_EQ(pp::cycles_to_failure(c, 50 * kMPa), 1e8);
  // 200 MPa is the log midpoint of 400 and 100, so N is the log midpoint of 1e3 and 1e6.
  expect_rel(pp::cycles_to_failure(c, 200 * kMPa), std::sqrt(1e3 * 1e6));
  // Beyond the last point the last segment (m = log(100)/log(2)) continues.
  expect_rel(pp::cycles_to_failure(c, 25 * kMPa), 1e10);
  // A cut-off at the last point makes it the endurance limit.
  t.tail = {pp::SnTail::cutoff, 0.0, 1e8};
  const auto flat = pp::make_sn_curve(t);
  expect_rel(flat.endurance_stress_pa, 50 * kMPa);
  EXPECT_EQ(pp::cycles_to_failure(flat, 25 * kMPa), kInf);
}

TEST(WorkingCurve, StrengthFactorsScaleTheStress) {
  pp::SnModifiers m;
  m.surface = 0.9;
  m.size = 0.8;
  m.reliability = 0.5;
  expect_rel(pp::strength_factor(m), 0.36, 1e-15);
  const auto c = single_slope();
  // sigma on the working curve = sigma / k_total on the mean curve.
  expect_rel(pp::working_cycles(c, m, 72 * kMPa), pp::cycles_to_failure(c, 200 * kMPa));
  expect_rel(pp::working_cycles(c, m, 36 * kMPa), 16e6);
}

TEST(WorkingCurve, LifeReductionStepAndFadeAtTheirBoundaries) {
  pp::SnModifiers m;
  m.life_reduction = 4.0;
  m.life_reduction_below_cycles = 1e4;
  m.join = pp::LifeReductionJoin::step;
  EXPECT_EQ(pp::reduced_life(m, 5e3), 1.25e3);
  EXPECT_EQ(pp::reduced_life(m, std::nextafter(1e4, 0.0)), std::nextafter(1e4, 0.0) / 4.0);
  EXPECT_EQ(pp::reduced_life(m, 1e4), 1e4);  // "below 1e4" only: jump of 4 at the boundary
  EXPECT_EQ(pp::reduced_life(m, 2e4), 2e4);

  m.join = pp::LifeReductionJoin::fade;
  EXPECT_EQ(pp::reduced_life(m, 5e3), 1.25e3);
  EXPECT_EQ(pp::reduced_life(m, 1e4), 2.5e3);  // full reduction up to 1e4
  EXPECT_EQ(pp::reduced_life(m, 2e4), 1e4);    // N^2 / (4e4) in between
  expect_rel(pp::reduced_life(m, std::nextafter(4e4, 0.0)), 4e4, 1e-15);  // continuous at f * 1e4
  EXPECT_EQ(pp::reduced_life(m, 4e4), 4e4);
  EXPECT_EQ(pp::reduced_life(m, 1e7), 1e7);
  EXPECT_EQ(pp::reduced_life(m, kInf), kInf);
  expect_rel(pp::reduced_life(m, std::nextafter(1e4, kInf)), 2.5e3, 1e-15);  // continuous at 1e4
}

TEST(Transfer, SingleChannelCyclesScaleByTheAbsoluteCoefficient) {
  const auto load = pp::make_cycle(-2e3, 6e3, 1.0);  // range 8 kN, mean 2 kN
  const auto s = pp::stress_cycle(load, -5e4, 1e7);  // sigma = -5e4 F + 1e7
  EXPECT_EQ(s.amplitude_pa, 2e8);                    // |k| range / 2
  EXPECT_EQ(s.mean_pa, -5e4 * 2e3 + 1e7);
  EXPECT_EQ(s.count, 1.0);
}

TEST(Transfer, TwoChannelHotspotStressSampleWise) {
  const pp::HotspotTransfer t{2.0, -3.0, 5.0};
  const std::vector<double> fr{1, 2, 3}, fv{10, 0, -1};
  EXPECT_EQ(pp::hotspot_stress(t, fr, fv), (std::vector<double>{-23, 9, 14}));
  const std::vector<double> short_fv{1};
  EXPECT_THROW(pp::hotspot_stress(t, fr, short_fv), std::invalid_argument);
  EXPECT_EQ(pp::validate(pp::HotspotTransfer{NAN, 0, 0}).value_or(""),
            "hotspot.radial_pa_per_n = nan: must be finite");
}

TEST(Transfer, MatrixBinCentres) {
  auto rm = pp::make_range_mean_matrix({0, 4, 2}, {-2, 2, 2});  // centres: range 1, 3; mean -1, 1
  rm.at(1, 0) = 2.0;
  const auto s = pp::stress_cycles(rm, 10.0, 1.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].amplitude_pa, 15.0);
  EXPECT_EQ(s[0].mean_pa, -9.0);
  EXPECT_EQ(s[0].count, 2.0);
  auto ft = pp::make_from_to_matrix({0, 4, 4});  // centres 0.5 .. 3.5
  ft.at(3, 0) = 1.0;                             // from 3.5 to 0.5: range 3, mean 2
  const auto f = pp::stress_cycles(ft, 2.0, 0.0);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].amplitude_pa, 3.0);
  EXPECT_EQ(f[0].mean_pa, 4.0);
}

TEST(Weighting, DamageIsLinearInCaseWeightsAndDesignLife) {
  // One case: the ASTM history scaled to kN, single-channel hotspot sigma = 2e4 F.
  std::vector<double> load;
  for (double v : {-2, 1, -3, 5, -1, 3, -4, 4, -2}) load.push_back(v * 1e3);
  auto one = pp::make_range_mean_matrix({0, 1e4, 20}, {-5e3, 5e3, 20});
  pp::add_cycles(one, pp::rainflow(load));
  auto model = model_without_mean_effect(single_slope());
  model.mean_stress = {pp::MeanStressRule::soderberg, 500 * kMPa, 0.0, pp::CompressiveMean::ignore};
  auto damage = [&](const pp::CycleMatrix& m) {
    return pp::miner_damage(pp::stress_cycles(m, 2e4, 0.0), model).damage;
  };
  const double w1 = 0.3, w2 = 1.7;
  auto total = pp::make_range_mean_matrix(one.rows, one.cols);
  ASSERT_FALSE(pp::accumulate(total, one, w1));
  ASSERT_FALSE(pp::accumulate(total, one, w2));
  ASSERT_GT(damage(one), 0.0);
  expect_rel(damage(total), (w1 + w2) * damage(one));
  auto doubled = total;
  pp::scale(doubled, 2.0);                          // twice the design life
  EXPECT_EQ(damage(doubled), 2.0 * damage(total));  // exact: every term doubles
  expect_rel(pp::fatigue_life(50.0, pp::miner_damage(pp::stress_cycles(doubled, 2e4, 0.0), model)),
             pp::fatigue_life(25.0, pp::miner_damage(pp::stress_cycles(total, 2e4, 0.0), model)));
}

TEST(DamageEquivalent, HandValues) {
  const pp::DamageEquivalentParams p{4.0, 1e6};
  ASSERT_FALSE(pp::validate(p));
  // (1e5 * 200^4 + 1e4 * 400^4) / 1e6 = 4.16e8, to the power 1/4.
  const std::vector<pp::StressCycle> s{{200.0, 0.0, 1e5}, {400.0, 0.0, 1e4}};
  expect_rel(pp::damage_equivalent(s, p), std::pow(4.16e8, 0.25));
  // n = N_ref at one level gives that level back.
  const std::vector<pp::StressCycle> one{{123.0, 0.0, 1e6}};
  expect_rel(pp::damage_equivalent(one, p), 123.0);
  // Cycle ranges and matrix bin centres.
  const std::vector<pp::Cycle> c{pp::make_cycle(0, 8, 1e6)};
  expect_rel(pp::damage_equivalent(c, p), 8.0);
  auto rm = pp::make_range_mean_matrix({0, 10, 5}, {-1, 1, 1});
  rm.at(3, 0) = 1e6;  // range centre 7
  expect_rel(pp::damage_equivalent(rm, p), 7.0);
  EXPECT_EQ(pp::validate(pp::DamageEquivalentParams{0.0, 1e6}).value_or(""),
            "del.slope = 0: must be > 0");
}

TEST(Validate, SnCurvesRejectBadPointsSlopesAndTails) {
  pp::SnTableParams t;
  t.stress_pa = {5e8, 4e8, 3e8};
  t.cycles = {1e3, 1e4, 1e5};
  EXPECT_FALSE(pp::validate(t));
  t.stress_pa = {5e8, 2e8, 3e8};
  EXPECT_EQ(pp::validate(t).value_or(""),
            "sn.stress_pa[2] = 3e+08: stresses must decrease with cycles");
  t.stress_pa = {5e8, 4e8, 4e8};
  EXPECT_EQ(pp::validate(t).value_or(""),
            "sn.stress_pa[2] = 4e+08: stresses must decrease with cycles");
  t.stress_pa = {5e8, 4e8, 3e8};
  t.cycles = {1e3, 1e4, 1e4};
  EXPECT_EQ(pp::validate(t).value_or(""), "sn.cycles[2] = 10000: cycles must increase");
  t.cycles = {1e3, -1e4, 1e5};
  EXPECT_EQ(pp::validate(t).value_or(""), "sn.cycles[1] = -10000: must be > 0 and finite");
  t.cycles = {1e3, 1e4};
  EXPECT_EQ(pp::validate(t).value_or(""), "sn.cycles: 2 values for 3 stresses: sizes must match");
  t.cycles = {1e3, 1e4, 1e5};
  t.tail = {pp::SnTail::cutoff, 0.0, 10.0};
  EXPECT_EQ(
      pp::validate(t, "material.sn").value_or(""),
      "material.sn.tail.cutoff_cycles = 10: must be finite and > the first point's cycles = 1000");

  pp::BasquinParams b;
  b.stress_pa = 2e8;
  b.cycles = 1e6;
  b.slopes = {3.0, -3.0};
  b.knee_cycles = {1e7};
  EXPECT_EQ(pp::validate(b).value_or(""), "sn.slopes[1] = -3: slopes must be > 0");
  b.slopes = {3.0, 5.0};
  b.knee_cycles = {};
  EXPECT_EQ(pp::validate(b).value_or(""),
            "sn.knee_cycles: 0 values for 2 slopes: there must be one knee fewer than slopes");
  b.knee_cycles = {1e5};
  EXPECT_EQ(pp::validate(b).value_or(""),
            "sn.knee_cycles[0] = 1e+05: knees must increase and lie beyond sn.cycles = 1e+06");
  b.knee_cycles = {1e7};
  b.tail = {pp::SnTail::endurance_limit, 0.0, 0.0};
  EXPECT_EQ(pp::validate(b).value_or(""),
            "sn.tail.endurance_stress_pa = 0: must be > 0 for an endurance limit");
  b.tail = {};
  b.slopes = {};
  EXPECT_EQ(pp::validate(b).value_or(""), "sn.slopes: at least one slope is needed");

  auto c = single_slope();
  c.stress_pa.push_back(1e8);
  c.cycles.push_back(2e7);  // on the curve it would be 1.6e7
  c.slopes.push_back(4.0);
  EXPECT_EQ(pp::validate(c).value_or(""),
            "sn.cycles[1] = 2e+07: not on the segment above it (1.6e+07 expected)");
}

TEST(Validate, ModifiersAndMeanStress) {
  pp::SnModifiers m;
  EXPECT_FALSE(pp::validate(m));
  m.corrosion = 0.0;
  EXPECT_EQ(pp::validate(m).value_or(""), "modifiers.corrosion = 0: must be > 0");
  m.corrosion = 1.0;
  m.life_reduction = 0.5;
  EXPECT_EQ(pp::validate(m).value_or(""),
            "modifiers.life_reduction = 0.5: must be >= 1 (it divides the life)");
  pp::MeanStressCorrection s;  // Soderberg without a yield strength
  EXPECT_EQ(pp::validate(s).value_or(""),
            "mean_stress.yield_pa = 0: must be > 0 for the Soderberg rule");
  s.rule = pp::MeanStressRule::gerber;
  EXPECT_EQ(pp::validate(s).value_or(""),
            "mean_stress.ultimate_pa = 0: must be > 0 for the Gerber rule");
  s.rule = pp::MeanStressRule::none;
  EXPECT_FALSE(pp::validate(s));
}
