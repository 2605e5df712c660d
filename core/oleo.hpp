// Landing-gear shock strut (oleo): gas or linear spring with an extension stop, a bottoming
// stop and extra stiffness stages; multistage compression/extension damping with relief valves;
// seal and bearing friction. Source: the Dynaface paper ([DYNAFACE], "suspension
// model"): ideal-gas compression, stiff linear extension, cubic transition, multistage damping
// whose breakpoints move with the transmitted force, friction
//   F_f = sign(v) F_fmax (1 - exp(-alpha |v|)),  F_fmax = F_seal + mu F_N.
//
// Conventions, all along the strut axis:
//   stroke s (m)    compression from full extension: 0 fully extended, stroke_max_m full stroke,
//                   s < 0 into the extension stop;
//   velocity v (m/s) ds/dt, > 0 while compressing;
//   force (N)       > 0 pushes the two ends of the gear apart (the strut in compression).
// Damping and friction therefore have the sign of v: they resist the motion.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::core {

enum class OleoSpringModel {
  gas,     // polytropic gas law, the production model
  linear,  // k s, for validation against closed-form solutions and for simple struts
};

inline constexpr std::array<std::pair<std::string_view, OleoSpringModel>, 2> kOleoSpringModelNames{
    {{"gas", OleoSpringModel::gas}, {"linear", OleoSpringModel::linear}}};

std::optional<OleoSpringModel> parse_oleo_spring_model(std::string_view name);

// Fixed capacity keeps OleoParams trivially copyable: one memcpy per case, no heap.
inline constexpr int kMaxOleoStages = 4;

// Adds stiffness_n_m * (s - start_m) for s > start_m (a secondary chamber or spring engaging).
struct OleoStiffnessStage {
  double start_m = 0.0;
  double stiffness_n_m = 0.0;
};

// Stage k covers |v| from stages[k].v_start_m_s to stages[k+1].v_start_m_s (the last one to
// infinity), with F(|v|) = F(v_start) + coefficient * (|v|^exponent - v_start^exponent): continuous
// at every breakpoint. exponent 1 is a linear damper, 2 an orifice.
struct OleoDampingStage {
  double v_start_m_s = 0.0;  // stage 0 must start at 0
  double coefficient = 0.0;  // N / (m/s)^exponent
  double exponent = 1.0;
};

// Limits the force transmitted by the strut in the valve's direction of motion (spring +
// damping, measured along that direction) to crack_force_n + open_damping_n_s_m |v|:
//   |F_damp| = min(F_orifice(|v|), max(crack_force_n - d F_spring, 0) + open_damping_n_s_m |v|),
// d = +1 compressing, -1 extending. The min of two continuous functions is continuous in v and s;
// the breakpoint where the valve opens moves with the spring force, as the paper requires. When
// the spring alone already exceeds the crack force, the valve passes only open_damping |v|.
struct OleoReliefValve {
  bool enabled = false;
  double crack_force_n = 0.0;
  double open_damping_n_s_m = 0.0;
};

struct OleoDampingCurve {
  std::array<OleoDampingStage, kMaxOleoStages> stages{};
  int stage_count = 0;  // 0 = no damping in this direction
  OleoReliefValve relief{};
};

// Aircraft-specific fields default to 0 so that an unset strut fails validate() instead of
// running with made-up numbers.
struct OleoParams {
  double stroke_max_m = 0.0;
  OleoSpringModel spring_model = OleoSpringModel::gas;

  // Gas spring: F_gas(s) = A (p0 (V0 / (V0 - A s))^n - p_atm). p0 is ABSOLUTE (the polytropic
  // law holds for absolute pressure); atmosphere acts on the outside of the piston, hence the
  // -p_atm A. Set atmospheric_pressure_pa = 0 to treat p0 as a gauge pressure-force source.
  double piston_area_m2 = 0.0;                // A
  double precharge_pressure_pa = 0.0;         // p0, absolute, at full extension
  double gas_volume_m3 = 0.0;                 // V0 at full extension; V0 > A stroke_max_m
  double polytropic_exponent = 1.3;           // n: 1 isothermal ... 1.4 adiabatic (N2)
  double atmospheric_pressure_pa = 101325.0;  // p_atm

  // Linear spring (spring_model = linear): F(s) = linear_stiffness_n_m * s.
  double linear_stiffness_n_m = 0.0;

  // Extension stop for s < 0: F = F(0) + extension_stiffness_n_m * s. A cubic over
  // [-transition_m, 0] joins it to the primary curve, matching force and stiffness at both ends,
  // so F and dF/ds are continuous everywhere. The band lies wholly in the extension stop: the
  // primary (gas) curve is exact for every s >= 0, and the cubic is monotone and stays between
  // the stop line and F(0) (its secant slope equals the stop stiffness, its end slopes are the
  // stop's and the gas's).
  double extension_stiffness_n_m = 0.0;
  double transition_m = 1e-3;

  // Beyond full stroke: bottoming_stiffness_n_m * (s - stroke_max_m) is added (continuous
  // force, stiffness steps up). The gas curve itself is continued by its tangent at full
  // stroke, so an overshoot never reaches the singular volume V0 - A s = 0.
  double bottoming_stiffness_n_m = 0.0;

  std::array<OleoStiffnessStage, kMaxOleoStages> stiffness_stages{};
  int stiffness_stage_count = 0;

  OleoDampingCurve compression_damping{};  // used while v > 0
  OleoDampingCurve extension_damping{};    // used while v < 0 (rebound)

  double seal_friction_n = 0.0;         // F_seal
  double bearing_friction_coeff = 0.0;  // mu, on the bearing normal force supplied per call
  double friction_decay_s_m = 100.0;    // alpha: 63 % of F_fmax at |v| = 1/alpha
};
static_assert(std::is_trivially_copyable_v<OleoParams>);

// ---- descriptions (core/param.hpp): the one place each key, default, rule and doc is written

template <class V>
void describe(V& v, OleoStiffnessStage& p) {
  v.number({"start_m", "stroke at which the stage engages", ranges::stage_start_m(), kRequired},
           p.start_m);
  v.number({"stiffness_n_m", "stiffness added beyond start_m", ranges::stiffness_n_m(), kRequired},
           p.stiffness_n_m);
}

template <class V>
void describe(V& v, OleoDampingStage& p) {
  v.number({"v_start_m_s", "stroke speed where the stage begins (the first at 0)",
            ranges::stroke_speed_m_s(), kRequired},
           p.v_start_m_s);
  v.number({"coefficient", "N / (m/s)^exponent", ranges::damping_n_s_m(), kRequired},
           p.coefficient);
  v.number({"exponent", "1 a linear damper, 2 an orifice", Rule::range(0.5, 3.0)}, p.exponent);
}

template <class V>
void describe(V& v, OleoReliefValve& p) {
  v.number(
      {"crack_force_n", "transmitted force at which the valve opens", ranges::force_n(), kRequired},
      p.crack_force_n);
  v.number({"open_damping_n_s_m", "damping of the open valve", ranges::damping_n_s_m(), kRequired},
           p.open_damping_n_s_m);
}

// The strut's scalar keys; the stage arrays and relief valves are tables of their own
// (stiffness_stage, compression_damping, extension_damping, compression_relief,
// extension_relief), described above.
template <class V>
void describe(V& v, OleoParams& p) {
  v.choice({"spring", "gas (polytropic law) or linear"}, p.spring_model, kOleoSpringModelNames);
  v.number({"stroke_max_m", "full stroke from full extension", ranges::gear_length_m(), kRequired},
           p.stroke_max_m);
  v.when(p.spring_model == OleoSpringModel::gas, "spring = \"gas\"", [&] {
    v.number({"piston_area_m2", "gas piston area A", ranges::piston_area_m2(), kRequired},
             p.piston_area_m2);
    v.number({"precharge_pressure_pa", "absolute gas pressure at full extension",
              ranges::pressure_pa(), kRequired},
             p.precharge_pressure_pa);
    v.number({"gas_volume_m3", "gas volume at full extension (> A stroke_max_m)",
              ranges::gas_volume_m3(), kRequired},
             p.gas_volume_m3);
    v.number(
        {"polytropic_exponent", "1 isothermal ... 1.4 adiabatic (nitrogen)", Rule::range(1.0, 1.4)},
        p.polytropic_exponent);
    v.number({"atmospheric_pressure_pa", "outside pressure on the piston (0: p0 is gauge)",
              ranges::atmospheric_pressure_pa()},
             p.atmospheric_pressure_pa);
  });
  v.when(p.spring_model == OleoSpringModel::linear, "spring = \"linear\"", [&] {
    v.number({"linear_stiffness_n_m", "spring stiffness k of F = k s", ranges::stiffness_n_m(),
              kRequired},
             p.linear_stiffness_n_m);
  });
  v.number({"extension_stiffness_n_m", "stiffness of the extension stop (s < 0)",
            ranges::stiffness_n_m(), kRequired},
           p.extension_stiffness_n_m);
  v.number(
      {"transition_m", "width of the cubic joining the stop to the spring (< stroke_max_m / 2)",
       ranges::smoothing_m()},
      p.transition_m);
  v.number({"bottoming_stiffness_n_m", "stiffness added beyond full stroke (0: no stop)",
            ranges::stiffness_or_zero_n_m(), kRequired},
           p.bottoming_stiffness_n_m);
  v.number({"seal_friction_n", "seal friction force F_seal", ranges::force_or_zero_n()},
           p.seal_friction_n);
  v.number({"bearing_friction_coeff", "bearing friction coefficient on the normal force",
            Rule::range(0.0, 1.0)},
           p.bearing_friction_coeff);
  v.number({"friction_decay_s_m", "alpha: 63 % of the friction force at |v| = 1/alpha",
            ranges::friction_decay_s_m()},
           p.friction_decay_s_m);
}

struct OleoForces {
  double spring = 0.0;     // N
  double damping = 0.0;    // N
  double friction = 0.0;   // N
  double total = 0.0;      // N, spring + damping + friction
  double stiffness = 0.0;  // N/m, d(spring)/ds
};

// Names the first field that breaks its rule: "stroke_max_m = -0.1: must be in (0, 10]": the
// described rules first, then those between fields. The force functions assume validate()
// returned nullopt.
std::optional<std::string> validate(const OleoParams& params);
// The rules between fields of the strut's own table (precharge above atmosphere, gas volume
// above the swept volume, transition below half the stroke), named at the key to change.
std::optional<FieldProblem> relation_problem(const OleoParams& params);
// Stage k's breakpoint: 0 for the first stage, above the previous stage's for the others.
std::optional<FieldProblem> breakpoint_problem(const OleoDampingCurve& curve, int k);

// bearing_normal_force_n: the bearings' side-load reaction (its magnitude is used).
OleoForces oleo_force(const OleoParams& params, double stroke_m, double velocity_m_s,
                      double bearing_normal_force_n);
// oleo_force in two parts, for callers that vary only the rate at one stroke (the force-element
// station's balance): the spring part (spring, stiffness; total = spring), then the same forces
// with the rate-dependent damping and friction added to it.
OleoForces oleo_spring_part(const OleoParams& params, double stroke_m);
OleoForces oleo_with_rate(const OleoParams& params, const OleoForces& spring_part,
                          double velocity_m_s, double bearing_normal_force_n);

double oleo_spring_force(const OleoParams& params, double stroke_m);
double oleo_spring_stiffness(const OleoParams& params, double stroke_m);
// Signed damping force; spring_force_n sets the relief valves' opening point.
double oleo_damping_force(const OleoParams& params, double velocity_m_s, double spring_force_n);
double oleo_friction_force(const OleoParams& params, double velocity_m_s,
                           double bearing_normal_force_n);

// Stroke at which the spring carries load_n (N), for starting a case at static equilibrium.
// The spring curve rises strictly and without bound both ways, so the root is unique; a load
// below F(0) gives a (small) negative stroke into the extension stop. Safeguarded Newton, to
// ~1e-14 stroke_max_m. NaN for a non-finite load.
double oleo_static_stroke(const OleoParams& params, double load_n);

}  // namespace dicamp::core
