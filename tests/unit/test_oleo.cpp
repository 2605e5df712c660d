// Oleo force model, one behaviour per test: gas law against hand values, continuity of force and
// stiffness where the curve changes branch, analytic stiffness against finite differences,
// multistage damping, relief valves, friction limits, the static-stroke inverse, validate().
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/oleo.hpp"
#include "tests/support/count_allocations.hpp"
#include "tests/support/sample_oleo.hpp"

namespace dicamp::core {
namespace {

using test::sample_oleo;

constexpr double kPatm = 101325.0;

TEST(OleoGasSpring, MatchesHandValuesOfThePolytropicLaw) {
  const OleoParams p = sample_oleo();
  // s = 0.1: V = 1.5e-3 - 5e-3 * 0.1 = 1.0e-3 m^3, V0/V = 1.5, 1.5^1.3 = 1.6940204;
  // p = 3e6 * 1.6940204 = 5.0820612e6 Pa; F = 5e-3 (p - 101325) = 24903.681 N;
  // dF/ds = n p A^2 / V = 1.3 * 5.0820612e6 * 25e-6 / 1e-3 = 165166.99 N/m.
  // Hand values to 8 digits: 1e-7 relative.
  EXPECT_NEAR(oleo_spring_force(p, 0.1), 24903.681, 24903.681 * 1e-7);
  EXPECT_NEAR(oleo_spring_stiffness(p, 0.1), 165166.99, 165166.99 * 1e-7);
  // s = 0.2: V = 0.5e-3, V0/V = 3, 3^1.3 = 4.1711675; F = 5e-3 (12513502.5 - 101325) = 62060.888.
  EXPECT_NEAR(oleo_spring_force(p, 0.2), 62060.888, 62060.888 * 1e-7);

  // Isothermal (n = 1), where the law is p V = const: p = 4.5e6 at s = 0.1, exactly.
  OleoParams iso = p;
  iso.polytropic_exponent = 1.0;
  EXPECT_NEAR(oleo_spring_force(iso, 0.1), 5e-3 * (4.5e6 - kPatm), 1e-9);
  EXPECT_NEAR(oleo_spring_stiffness(iso, 0.1), 4.5e6 * 25e-6 / 1e-3, 1e-9);

  // Atmosphere acts on the outside: with p_atm = 0 the pre-charge force is the full p0 A.
  OleoParams vacuum = p;
  vacuum.atmospheric_pressure_pa = 0.0;
  EXPECT_NEAR(oleo_spring_force(vacuum, 0.1) - oleo_spring_force(p, 0.1), kPatm * 5e-3, 1e-9);
}

TEST(OleoGasSpring, ExtensionStopIsTheLinearSpringFromTheExtendedForce) {
  const OleoParams p = sample_oleo();
  const double f0 = 5e-3 * (3e6 - kPatm);  // gas force at s = 0
  for (double s : {-0.0021, -0.005, -0.02}) {
    EXPECT_NEAR(oleo_spring_force(p, s), f0 + 5e7 * s, 1e-6) << s;
    EXPECT_EQ(oleo_spring_stiffness(p, s), 5e7) << s;
  }
}

TEST(OleoGasSpring, TransitionMatchesForceAndStiffnessOfBothBranches) {
  const OleoParams p = sample_oleo();
  const double d = p.transition_m;
  // One-sided limits 1e-12 m either side of +-d. Force: what is left after removing the slope
  // over the 2e-12 m gap is rounding (~1e-10 N at 1e5 N). Stiffness: may differ by F'' * 2e-12
  // with the cubic's F'' <~ k_ext / d = 2.5e10 N/m^2, < 0.1 N/m, i.e. 1e-6 of the larger slope.
  for (double edge : {-d, 0.0}) {
    const double below = edge - 1e-12, above = edge + 1e-12;
    const double k_below = oleo_spring_stiffness(p, below);
    const double k_above = oleo_spring_stiffness(p, above);
    const double jump = oleo_spring_force(p, above) - oleo_spring_force(p, below) -
                        0.5 * (k_below + k_above) * (above - below);
    EXPECT_NEAR(jump, 0.0, 1e-6) << edge;
    // The one-sided stiffnesses may differ by F'' * 2e-12 with the cubic's F'' <~ 2 k_ext / d
    // = 1e11 N/m^2 for this band: < 0.5 N/m.
    EXPECT_NEAR(k_below, k_above, 0.5) << edge;
  }
  // The band lies in the extension stop: the gas law is exact from s = 0 on (no dip below
  // F_gas(0)), and through the band the force rises monotonically between the stop line and
  // F_gas(0).
  OleoParams no_band = p;
  no_band.transition_m = 1e-9;
  const double f_gas0 = oleo_spring_force(p, 0.0);
  EXPECT_NEAR(f_gas0, oleo_spring_force(no_band, 0.0), 1e-9 * f_gas0);
  EXPECT_NEAR(oleo_spring_force(p, 1e-4), oleo_spring_force(no_band, 1e-4), 1e-9 * f_gas0);
  double prev = oleo_spring_force(p, -d);
  for (double s = -d; s <= 0.0; s += d / 200) {
    const double f = oleo_spring_force(p, s);
    EXPECT_GE(f, prev - 1e-9);
    EXPECT_LE(f, f_gas0 + 1e-9);
    EXPECT_GE(f, f_gas0 + 5e7 * s - 1e-9);
    prev = f;
  }
  EXPECT_NEAR(oleo_spring_stiffness(p, -d), 5e7, 1e-3);
}

TEST(OleoGasSpring, StiffnessIsTheDerivativeOfTheForceEverywhere) {
  OleoParams p = sample_oleo();
  p.stiffness_stage_count = 1;
  p.stiffness_stages[0] = {0.18, 2e5};
  // Central differences with ds = 1e-7 m: truncation ds^2 F'''/6 stays below 0.02 N/m even in
  // the transition cubic (F''' ~ k_ext / d^2 ~ 1e13), rounding F eps / ds below 1e-4 N/m: the
  // 1e-6 relative (+1 N/m) tolerance is far above both. Skipped: the C0 points (stage start,
  // full stroke), where the stiffness steps by design, and the C1 ends of the transition band,
  // where F'' steps and a central difference is off by ds * jump(F'') / 4 ~ 100 N/m.
  const double ds = 1e-7;
  auto skip = [&](double s) {
    for (double x : {-p.transition_m, 0.0, 0.18, p.stroke_max_m}) {
      if (std::abs(s - x) < 2 * ds) return true;
    }
    return false;
  };
  for (double s = -0.01; s < 0.3; s += 7.3e-4) {
    if (skip(s)) continue;
    const double fd = (oleo_spring_force(p, s + ds) - oleo_spring_force(p, s - ds)) / (2 * ds);
    const double k = oleo_spring_stiffness(p, s);
    EXPECT_NEAR(fd, k, 1e-6 * std::abs(k) + 1.0) << "s = " << s;
    EXPECT_GT(k, 0.0) << "s = " << s;  // strictly rising: the static stroke is unique
  }
  for (double s = -3e-3; s < 3e-3; s += 1e-5) {  // densely through the transition band
    if (skip(s)) continue;
    const double fd = (oleo_spring_force(p, s + ds) - oleo_spring_force(p, s - ds)) / (2 * ds);
    EXPECT_NEAR(fd, oleo_spring_stiffness(p, s), 1e-6 * oleo_spring_stiffness(p, s) + 1.0)
        << "s = " << s;
  }
}

TEST(OleoGasSpring, BottomingAddsAStopAndKeepsTheForceContinuousAndFinite) {
  const OleoParams p = sample_oleo();
  const double s_max = p.stroke_max_m;
  const double k_gas = oleo_spring_stiffness(p, s_max - 1e-12);
  const double f_max = oleo_spring_force(p, s_max);
  // Continuous force: a 2e-12 m step moves it by (k_gas + k_bottom) 1e-12 < 1e-3 N.
  EXPECT_NEAR(oleo_spring_force(p, s_max + 1e-12), f_max, 1e-3);
  // Beyond: gas tangent plus the stop, exactly linear.
  for (double over : {1e-3, 0.01, 0.05}) {
    EXPECT_NEAR(oleo_spring_force(p, s_max + over), f_max + (k_gas + 1e8) * over,
                1e-9 * (f_max + (k_gas + 1e8) * over));
    EXPECT_NEAR(oleo_spring_stiffness(p, s_max + over), k_gas + 1e8, 1e-6 * (k_gas + 1e8));
  }
  // V0 / A = 0.3 m is where the gas law would be singular; the tangent keeps it finite.
  EXPECT_TRUE(std::isfinite(oleo_spring_force(p, 0.4)));
}

TEST(OleoGasSpring, StiffnessStagesAddLinearSpringsFromTheirStart) {
  OleoParams p = sample_oleo();
  const double base_f = oleo_spring_force(p, 0.2);
  const double base_k = oleo_spring_stiffness(p, 0.2);
  p.stiffness_stage_count = 2;
  p.stiffness_stages[0] = {0.15, 2e5};
  p.stiffness_stages[1] = {0.22, 1e6};  // not engaged at 0.2
  EXPECT_NEAR(oleo_spring_force(p, 0.2), base_f + 2e5 * 0.05, 1e-8 * base_f);
  EXPECT_NEAR(oleo_spring_stiffness(p, 0.2), base_k + 2e5, 1e-8 * base_k);
  // Continuous at its start: it adds k (s - start), zero there.
  EXPECT_NEAR(oleo_spring_force(p, 0.15 + 1e-12), oleo_spring_force(p, 0.15 - 1e-12), 1e-3);
}

TEST(OleoLinearSpring, IsKTimesStroke) {
  OleoParams p = sample_oleo();
  p.spring_model = OleoSpringModel::linear;
  p.linear_stiffness_n_m = 4e5;
  p.extension_stiffness_n_m = 4e5;  // same slope: the Hermite cubic reproduces the line exactly
  for (double s : {-0.01, -1e-3, 0.0, 1e-3, 0.1, 0.2}) {
    EXPECT_NEAR(oleo_spring_force(p, s), 4e5 * s, 1e-9) << s;
    EXPECT_NEAR(oleo_spring_stiffness(p, s), 4e5, 1e-6) << s;
  }
}

TEST(OleoDamping, StagesAreContinuousAndFollowTheirLaws) {
  const OleoParams p = sample_oleo();
  // Compression: linear 2e4 v up to 0.3 m/s (6000 N), then 6000 + 5e3 (v^2 - 0.09).
  EXPECT_NEAR(oleo_damping_force(p, 0.1, 0.0), 2000.0, 1e-9);
  EXPECT_NEAR(oleo_damping_force(p, 0.3, 0.0), 6000.0, 1e-9);
  EXPECT_NEAR(oleo_damping_force(p, 2.0, 0.0), 6000.0 + 5e3 * (4.0 - 0.09), 1e-9);
  // Extension (v < 0): 6e4 |v| up to 0.1 m/s, then 6000 + 3e4 (v^2 - 0.01), negative sign.
  EXPECT_NEAR(oleo_damping_force(p, -0.05, 0.0), -3000.0, 1e-9);
  EXPECT_NEAR(oleo_damping_force(p, -1.0, 0.0), -(6000.0 + 3e4 * 0.99), 1e-9);
  EXPECT_EQ(oleo_damping_force(p, 0.0, 0.0), 0.0);
  // Continuity at the breakpoints and at v = 0: a 2e-12 m/s step changes the force by at most
  // the local slope (< 1e5 N s/m) times 2e-12.
  for (double v : {0.3, -0.1, 0.0}) {
    EXPECT_NEAR(oleo_damping_force(p, v + 1e-12, 0.0), oleo_damping_force(p, v - 1e-12, 0.0), 1e-6)
        << v;
  }
}

TEST(OleoDamping, NonIntegerExponentAndThreeStages) {
  OleoParams p = sample_oleo();
  p.compression_damping.stage_count = 3;
  p.compression_damping.stages[2] = {1.0, 1e3, 1.5};
  // F(1) = 6000 + 5e3 (1 - 0.09) = 10550; beyond: + 1e3 (v^1.5 - 1).
  EXPECT_NEAR(oleo_damping_force(p, 4.0, 0.0), 10550.0 + 1e3 * (8.0 - 1.0), 1e-8);
  EXPECT_NEAR(oleo_damping_force(p, 1.0 + 1e-12, 0.0), oleo_damping_force(p, 1.0 - 1e-12, 0.0),
              1e-6);
}

TEST(OleoReliefValve, CapsTheTransmittedForceOnceOpen) {
  OleoParams p = sample_oleo();
  p.compression_damping.relief = {true, 40e3, 3e3};
  const double spring = 20e3;
  // Closed while spring + orifice < crack: at 1 m/s, 6000 + 5e3 * 0.91 = 10550 N, total 30.55 kN.
  EXPECT_NEAR(oleo_damping_force(p, 1.0, spring), 10550.0, 1e-9);
  // Open at 3 m/s: orifice would give 50550 N; the valve passes (40e3 - 20e3) + 3e3 * 3.
  EXPECT_NEAR(oleo_damping_force(p, 3.0, spring), 20e3 + 9e3, 1e-9);
  // Transmitted force never exceeds crack + c_open |v| while the spring is below the crack force.
  for (double v = 0.0; v < 6.0; v += 0.01) {
    EXPECT_LE(spring + oleo_damping_force(p, v, spring), 40e3 + 3e3 * v + 1e-9) << v;
  }
  // Continuous in v across the opening point (slope < 3e4 N s/m: 1e-6 m/s moves it < 0.03 N)
  // and in the spring force that moves that point.
  double previous = oleo_damping_force(p, 0.0, spring);
  for (double v = 1e-6; v < 6.0; v += 1e-6) {
    const double f = oleo_damping_force(p, v, spring);
    ASSERT_NEAR(f, previous, 0.1) << v;
    previous = f;
  }
  EXPECT_NEAR(oleo_damping_force(p, 3.0, spring + 1e-6), oleo_damping_force(p, 3.0, spring), 1e-5);
  // Spring alone above the crack force: only the open-valve slope is left.
  EXPECT_NEAR(oleo_damping_force(p, 3.0, 50e3), 9e3, 1e-9);
}

TEST(OleoReliefValve, ExtensionValveMeasuresTheForceAlongTheExtension) {
  OleoParams p = sample_oleo();
  p.extension_damping.relief = {true, 5e3, 1e3};
  // Extending at 1 m/s the orifice gives 35700 N (pulling the gear together). Measured along
  // the extension, the spring (20 kN pushing apart) contributes -20 kN, so the valve caps the
  // damping at 5e3 + 20e3 + 1e3 * 1: net tension crack + c_open |v|.
  const double spring = 20e3;
  const double damping = oleo_damping_force(p, -1.0, spring);
  EXPECT_NEAR(damping, -(25e3 + 1e3), 1e-9);
  EXPECT_NEAR(-(spring + damping), 5e3 + 1e3, 1e-9);
}

TEST(OleoFriction, RisesFromZeroToTheSealPlusBearingLimit) {
  const OleoParams p = sample_oleo();
  const double normal = 4000.0;
  const double f_max = 500.0 + 0.1 * 4000.0;
  EXPECT_EQ(oleo_friction_force(p, 0.0, normal), 0.0);
  // exp(-100 * 1) = 4e-44: equal to f_max in double precision.
  EXPECT_DOUBLE_EQ(oleo_friction_force(p, 1.0, normal), f_max);
  EXPECT_DOUBLE_EQ(oleo_friction_force(p, -1.0, normal), -f_max);
  EXPECT_NEAR(oleo_friction_force(p, 0.01, normal), f_max * (1.0 - std::exp(-1.0)), 1e-12);
  // Odd in v, and only the magnitude of the normal force counts.
  EXPECT_EQ(oleo_friction_force(p, -0.003, normal), -oleo_friction_force(p, 0.003, normal));
  EXPECT_EQ(oleo_friction_force(p, 0.003, -normal), oleo_friction_force(p, 0.003, normal));
  // Slope at rest alpha f_max (continuous through zero, no jump); the secant over 1e-9 m/s is
  // low by alpha v / 2 = 5e-8 relative.
  EXPECT_NEAR(oleo_friction_force(p, 1e-9, normal) / 1e-9, 100.0 * f_max, 1e-7 * 100.0 * f_max);
}

TEST(OleoForce, TotalIsTheSumOfTheParts) {
  OleoParams p = sample_oleo();
  p.compression_damping.relief = {true, 40e3, 3e3};
  const OleoForces f = oleo_force(p, 0.12, 2.5, 3000.0);
  EXPECT_EQ(f.spring, oleo_spring_force(p, 0.12));
  EXPECT_EQ(f.stiffness, oleo_spring_stiffness(p, 0.12));
  EXPECT_EQ(f.damping, oleo_damping_force(p, 2.5, f.spring));
  EXPECT_EQ(f.friction, oleo_friction_force(p, 2.5, 3000.0));
  EXPECT_EQ(f.total, f.spring + f.damping + f.friction);
}

TEST(OleoForce, AllocatesNothing) {
  const OleoParams p = sample_oleo();
  double sum = 0.0;
  const test::AllocationCounter allocations;
  for (int i = 0; i < 1000; ++i)
    sum += oleo_force(p, -0.01 + 3e-4 * i, 0.01 * (i - 500), 1e3).total;
  EXPECT_EQ(allocations.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(OleoStaticStroke, InvertsTheSpringCurveInEveryRegion) {
  OleoParams p = sample_oleo();
  p.stiffness_stage_count = 1;
  p.stiffness_stages[0] = {0.18, 2e5};
  // Round trip s -> F(s) -> s through extension stop, transition, gas, stage and bottoming.
  // Newton converges to ~1e-14 stroke_max_m; 1e-12 m leaves rounding room in the stiff stops
  // (F eps / k_ext ~ 1e-16 m there).
  for (double s : {-0.01, -1e-3, 0.0, 5e-4, 0.05, 0.12, 0.2, 0.26}) {
    EXPECT_NEAR(oleo_static_stroke(p, oleo_spring_force(p, s)), s, 1e-12) << s;
  }
  // Against the closed-form inverse of the gas law, s = V0/A (1 - (p0 / (F/A + p_atm))^(1/n)).
  const double load = 2000.0 * 9.80665;
  const double expected = 1.5e-3 / 5e-3 * (1.0 - std::pow(3e6 / (load / 5e-3 + kPatm), 1.0 / 1.3));
  EXPECT_NEAR(oleo_static_stroke(p, load), expected, 1e-12);
  EXPECT_TRUE(std::isnan(oleo_static_stroke(p, std::numeric_limits<double>::infinity())));
}

// The single-field rules are the descriptions' (core/oleo.hpp describe(), the same a file is
// read with); the rules between fields name the field to change.
TEST(OleoValidate, AcceptsTheSampleAndNamesFieldValueAndRule) {
  EXPECT_EQ(validate(sample_oleo()), std::nullopt);
  EXPECT_EQ(validate(OleoParams{}), "stroke_max_m = 0: must be in (0, 10]");

  OleoParams p = sample_oleo();
  p.stroke_max_m = -0.1;
  EXPECT_EQ(validate(p), "stroke_max_m = -0.1: must be in (0, 10]");

  p = sample_oleo();
  p.piston_area_m2 = 0.0;
  EXPECT_EQ(validate(p), "piston_area_m2 = 0: must be in (0, 1]");
  p.piston_area_m2 = -5e-3;
  EXPECT_EQ(validate(p), "piston_area_m2 = -0.005: must be in (0, 1]");

  p = sample_oleo();
  p.gas_volume_m3 = 1.25e-3;  // exactly the swept volume
  EXPECT_EQ(validate(p),
            "gas_volume_m3 = 0.00125: must be > piston_area_m2 * stroke_max_m = 0.00125 (the gas "
            "would reach zero volume before full stroke)");

  p = sample_oleo();
  p.compression_damping.stages[1].v_start_m_s = 0.0;
  EXPECT_EQ(validate(p),
            "compression_damping.stages[1].v_start_m_s = 0: must be > the previous stage's "
            "v_start_m_s = 0 (breakpoints must increase)");
  p = sample_oleo();
  p.extension_damping.stage_count = 3;
  p.extension_damping.stages[2] = {0.05, 1e3, 1.0};
  EXPECT_EQ(validate(p),
            "extension_damping.stages[2].v_start_m_s = 0.05: must be > the previous stage's "
            "v_start_m_s = 0.1 (breakpoints must increase)");

  p = sample_oleo();
  p.precharge_pressure_pa = 5e4;  // a gauge value typed into an absolute field
  EXPECT_EQ(validate(p),
            "precharge_pressure_pa = 50000: must be > atmospheric_pressure_pa = 101325 (it is "
            "absolute)");

  p = sample_oleo();
  p.polytropic_exponent = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate(p), "polytropic_exponent = nan: must be finite");

  p = sample_oleo();
  p.transition_m = 0.2;
  EXPECT_EQ(validate(p), "transition_m = 0.2: must be < stroke_max_m / 2 = 0.125");

  p = sample_oleo();
  p.stiffness_stage_count = 5;
  EXPECT_EQ(validate(p), "stiffness_stage_count = 5: must be in [0, 4]");

  p = sample_oleo();
  p.compression_damping.relief = {true, -1.0, 0.0};
  EXPECT_EQ(validate(p), "compression_damping.relief.crack_force_n = -1: must be in (0, 1e+08]");

  // The linear model needs no gas data, only its stiffness.
  p = sample_oleo();
  p.spring_model = OleoSpringModel::linear;
  p.piston_area_m2 = 0.0;
  EXPECT_EQ(validate(p), "linear_stiffness_n_m = 0: must be in (0, 1e+10]");
  p.linear_stiffness_n_m = 4e5;
  EXPECT_EQ(validate(p), std::nullopt);
}

TEST(OleoSpringModelNames, ParseFromTheTable) {
  EXPECT_EQ(parse_oleo_spring_model("gas"), OleoSpringModel::gas);
  EXPECT_EQ(parse_oleo_spring_model("linear"), OleoSpringModel::linear);
  EXPECT_EQ(parse_oleo_spring_model("air"), std::nullopt);
}

}  // namespace
}  // namespace dicamp::core
