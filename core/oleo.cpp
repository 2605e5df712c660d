#include "core/oleo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/name_table.hpp"
#include "core/validation.hpp"

namespace dicamp::core {

std::optional<OleoSpringModel> parse_oleo_spring_model(std::string_view name) {
  return find_by_name(kOleoSpringModelNames, name);
}

namespace {

struct SpringValue {
  double force;
  double stiffness;
};

// The gas law (or linear spring) for s >= 0; past full stroke the gas curve continues along its
// tangent, keeping the force finite for any overshoot.
SpringValue primary_spring(const OleoParams& p, double s) {
  if (p.spring_model == OleoSpringModel::linear) {
    return {p.linear_stiffness_n_m * s, p.linear_stiffness_n_m};
  }
  const double s_gas = std::min(s, p.stroke_max_m);
  const double volume = p.gas_volume_m3 - p.piston_area_m2 * s_gas;
  const double pressure =
      p.precharge_pressure_pa * std::pow(p.gas_volume_m3 / volume, p.polytropic_exponent);
  SpringValue v{p.piston_area_m2 * (pressure - p.atmospheric_pressure_pa),
                p.polytropic_exponent * pressure * p.piston_area_m2 * p.piston_area_m2 / volume};
  if (s > p.stroke_max_m) v.force += v.stiffness * (s - p.stroke_max_m);
  return v;
}

SpringValue spring(const OleoParams& p, double s) {
  const double d = p.transition_m;
  SpringValue v{};
  if (s >= 0.0) {
    v = primary_spring(p, s);
  } else {
    const SpringValue extended = primary_spring(p, 0.0);
    const double k_ext = p.extension_stiffness_n_m;
    if (s <= -d) {
      v = {extended.force + k_ext * s, k_ext};
    } else {
      // Cubic Hermite from the extension line at -d to the primary curve at 0.
      const double y0 = extended.force - k_ext * d;
      const double u = (s + d) / d;
      const double w = 1.0 - u;
      v.force = (1.0 + 2.0 * u) * w * w * y0 + u * w * w * d * k_ext +
                u * u * (3.0 - 2.0 * u) * extended.force - u * u * w * d * extended.stiffness;
      v.stiffness = 6.0 * u * (u - 1.0) * (y0 - extended.force) / d +
                    (3.0 * u * u - 4.0 * u + 1.0) * k_ext +
                    (3.0 * u * u - 2.0 * u) * extended.stiffness;
    }
  }
  for (int i = 0; i < p.stiffness_stage_count; ++i) {
    const OleoStiffnessStage& stage = p.stiffness_stages[i];
    if (s > stage.start_m) {
      v.force += stage.stiffness_n_m * (s - stage.start_m);
      v.stiffness += stage.stiffness_n_m;
    }
  }
  if (s > p.stroke_max_m) {
    v.force += p.bottoming_stiffness_n_m * (s - p.stroke_max_m);
    v.stiffness += p.bottoming_stiffness_n_m;
  }
  return v;
}

double power(double x, double exponent) {
  // The common exponents skip std::pow, the one expensive call per damping evaluation.
  if (exponent == 1.0) return x;
  if (exponent == 2.0) return x * x;
  return std::pow(x, exponent);
}

double orifice_force(const OleoDampingCurve& curve, double speed) {
  double force = 0.0;
  for (int k = 0; k < curve.stage_count; ++k) {
    const OleoDampingStage& stage = curve.stages[k];
    const bool last = k + 1 == curve.stage_count;
    const double v_end = last ? speed : std::min(speed, curve.stages[k + 1].v_start_m_s);
    force += stage.coefficient *
             (power(v_end, stage.exponent) - power(stage.v_start_m_s, stage.exponent));
    if (v_end == speed) break;
  }
  return force;
}

}  // namespace

double oleo_spring_force(const OleoParams& params, double stroke_m) {
  return spring(params, stroke_m).force;
}

double oleo_spring_stiffness(const OleoParams& params, double stroke_m) {
  return spring(params, stroke_m).stiffness;
}

double oleo_damping_force(const OleoParams& params, double velocity_m_s, double spring_force_n) {
  if (velocity_m_s == 0.0) return 0.0;
  const bool compressing = velocity_m_s > 0.0;
  const OleoDampingCurve& curve =
      compressing ? params.compression_damping : params.extension_damping;
  const double speed = std::abs(velocity_m_s);
  double magnitude = orifice_force(curve, speed);
  if (curve.relief.enabled) {
    const double spring_along_motion = compressing ? spring_force_n : -spring_force_n;
    magnitude =
        std::min(magnitude, std::max(curve.relief.crack_force_n - spring_along_motion, 0.0) +
                                curve.relief.open_damping_n_s_m * speed);
  }
  return compressing ? magnitude : -magnitude;
}

double oleo_friction_force(const OleoParams& params, double velocity_m_s,
                           double bearing_normal_force_n) {
  const double f_max =
      params.seal_friction_n + params.bearing_friction_coeff * std::abs(bearing_normal_force_n);
  // -expm1(-x) = 1 - exp(-x) without cancellation at small speeds.
  return std::copysign(f_max * -std::expm1(-params.friction_decay_s_m * std::abs(velocity_m_s)),
                       velocity_m_s);
}

OleoForces oleo_spring_part(const OleoParams& params, double stroke_m) {
  const SpringValue s = spring(params, stroke_m);
  OleoForces f;
  f.spring = s.force;
  f.stiffness = s.stiffness;
  f.total = f.spring;
  return f;
}

OleoForces oleo_with_rate(const OleoParams& params, const OleoForces& spring_part,
                          double velocity_m_s, double bearing_normal_force_n) {
  OleoForces f = spring_part;
  f.damping = oleo_damping_force(params, velocity_m_s, f.spring);
  f.friction = oleo_friction_force(params, velocity_m_s, bearing_normal_force_n);
  f.total = f.spring + f.damping + f.friction;
  return f;
}

OleoForces oleo_force(const OleoParams& params, double stroke_m, double velocity_m_s,
                      double bearing_normal_force_n) {
  return oleo_with_rate(params, oleo_spring_part(params, stroke_m), velocity_m_s,
                        bearing_normal_force_n);
}

double oleo_static_stroke(const OleoParams& params, double load_n) {
  if (!std::isfinite(load_n)) return std::numeric_limits<double>::quiet_NaN();
  const double s_max = params.stroke_max_m;
  // Bracket the root; every branch has positive stiffness, so widening terminates.
  double lo = 0.0, hi = s_max;
  for (double span = s_max; spring(params, lo).force > load_n && span < 1e12; span *= 2.0) {
    lo -= span;
  }
  for (double span = s_max; spring(params, hi).force < load_n && span < 1e12; span *= 2.0) {
    hi += span;
  }
  const double tolerance = 1e-14 * s_max;
  double s = 0.5 * (lo + hi);
  for (int i = 0; i < 200 && hi - lo > tolerance; ++i) {
    const SpringValue v = spring(params, s);
    const double residual = v.force - load_n;
    if (residual == 0.0) return s;
    (residual > 0.0 ? hi : lo) = s;
    double next = s - residual / v.stiffness;
    // Newton leaving the bracket (near a stiffness step) falls back to bisection.
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= tolerance) return next;
    s = next;
  }
  return s;
}

namespace {

std::optional<std::string> stage_count(std::string_view field, int count) {
  if (count >= 0 && count <= kMaxOleoStages) return std::nullopt;
  return std::string(field) + " = " + std::to_string(count) + ": must be in [0, " +
         std::to_string(kMaxOleoStages) + "]";
}

// A damping curve's own rules: stage count, each stage's described rules, increasing
// breakpoints from 0, the relief valve's rules. `name` prefixes the field in messages.
std::optional<std::string> validate_damping(std::string_view name, const OleoDampingCurve& c) {
  const std::string prefix(name);
  if (auto e = stage_count(prefix + ".stage_count", c.stage_count)) return e;
  for (int k = 0; k < c.stage_count; ++k) {
    const std::string field = prefix + ".stages[" + std::to_string(k) + "].";
    if (auto e = check_rules(c.stages[k])) return field + *e;
    if (auto f = breakpoint_problem(c, k)) return field + f->message();
  }
  if (c.relief.enabled)
    if (auto e = check_rules(c.relief)) return prefix + ".relief." + *e;
  return std::nullopt;
}

}  // namespace

std::optional<FieldProblem> breakpoint_problem(const OleoDampingCurve& c, int k) {
  const double v = c.stages[k].v_start_m_s;
  if (k == 0) {
    if (v != 0.0)
      return FieldProblem{"v_start_m_s", v, "must be 0 (the first stage starts at rest)"};
    return std::nullopt;
  }
  const double previous = c.stages[k - 1].v_start_m_s;
  if (!(v > previous))
    return FieldProblem{"v_start_m_s", v,
                        "must be > the previous stage's v_start_m_s = " + number_text(previous) +
                            " (breakpoints must increase)"};
  return std::nullopt;
}

std::optional<FieldProblem> relation_problem(const OleoParams& p) {
  if (p.spring_model == OleoSpringModel::gas) {
    if (!(p.precharge_pressure_pa > p.atmospheric_pressure_pa))
      return FieldProblem{"precharge_pressure_pa", p.precharge_pressure_pa,
                          "must be > atmospheric_pressure_pa = " +
                              number_text(p.atmospheric_pressure_pa) + " (it is absolute)"};
    const double swept = p.piston_area_m2 * p.stroke_max_m;
    if (!(p.gas_volume_m3 > swept))
      return FieldProblem{"gas_volume_m3", p.gas_volume_m3,
                          "must be > piston_area_m2 * stroke_max_m = " + number_text(swept) +
                              " (the gas would reach zero volume before full stroke)"};
  }
  if (!(p.transition_m < 0.5 * p.stroke_max_m))
    return FieldProblem{"transition_m", p.transition_m,
                        "must be < stroke_max_m / 2 = " + number_text(0.5 * p.stroke_max_m)};
  return std::nullopt;
}

std::optional<std::string> validate(const OleoParams& p) {
  if (auto e = check_rules(p)) return e;
  if (auto f = relation_problem(p)) return f->message();
  if (auto e = stage_count("stiffness_stage_count", p.stiffness_stage_count)) return e;
  for (int i = 0; i < p.stiffness_stage_count; ++i)
    if (auto e = check_rules(p.stiffness_stages[i]))
      return "stiffness_stages[" + std::to_string(i) + "]." + *e;
  if (auto e = validate_damping("compression_damping", p.compression_damping)) return e;
  if (auto e = validate_damping("extension_damping", p.extension_damping)) return e;
  return std::nullopt;
}

}  // namespace dicamp::core
