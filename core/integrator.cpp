#include "core/integrator.hpp"

#include "core/number_text.hpp"

namespace dicamp::core {

std::optional<Integrator> parse_integrator(std::string_view name) {
  for (const auto& [text, method] : kIntegratorNames) {
    if (text == name) return method;
  }
  return std::nullopt;
}

std::string_view integrator_name(Integrator method) {
  for (const auto& [text, m] : kIntegratorNames) {
    if (m == method) return text;
  }
  return "unknown";
}

std::string integrator_choices() {
  std::string out;
  for (const auto& [text, method] : kIntegratorNames) {
    if (!out.empty()) out += ", ";
    out += text;
  }
  return out;
}

std::string_view termination_name(Termination termination) {
  for (const auto& [text, t] : kTerminationNames) {
    if (t == termination) return text;
  }
  return "unknown";
}

namespace {

std::string broken(std::string_view field, double value, std::string_view rule) {
  return std::string(field) + " = " + number_text(value) + ": " + std::string(rule);
}

}  // namespace

std::optional<std::string> validate(const IntegratorOptions& o) {
  // Written as !(x > a) so that NaN fails every rule.
  if (!(o.rel_tol >= 1e-13 && o.rel_tol <= 1.0)) {
    return broken("rel_tol", o.rel_tol, "must be in [1e-13, 1] (double precision)");
  }
  if (!(o.abs_tol > 0.0 && std::isfinite(o.abs_tol))) {
    return broken("abs_tol", o.abs_tol, "must be finite and > 0");
  }
  if (!(o.h_min > 0.0 && std::isfinite(o.h_min))) {
    return broken("h_min", o.h_min, "must be finite and > 0");
  }
  if (!(o.h_max >= o.h_min && std::isfinite(o.h_max))) {
    return broken("h_max", o.h_max, "must be finite and >= h_min = " + number_text(o.h_min));
  }
  if (!(o.h_initial > 0.0 && std::isfinite(o.h_initial))) {
    return broken("h_initial", o.h_initial, "must be finite and > 0");
  }
  if (!(o.rk4_step > 0.0 && std::isfinite(o.rk4_step))) {
    return broken("rk4_step", o.rk4_step, "must be finite and > 0");
  }
  if (!(o.max_steps == -1 || o.max_steps > 0)) {
    return "max_steps = " + std::to_string(o.max_steps) + ": must be -1 (unlimited) or > 0";
  }
  if (!(o.safety > 0.0 && o.safety <= 1.0)) {
    return broken("safety", o.safety, "must be in (0, 1]");
  }
  if (!(o.fac_min > 0.0 && o.fac_min < 1.0)) {
    return broken("fac_min", o.fac_min, "must be in (0, 1)");
  }
  if (!(o.fac_max > 1.0 && std::isfinite(o.fac_max))) {
    return broken("fac_max", o.fac_max, "must be finite and > 1");
  }
  if (!(o.pi_beta >= 0.0 && o.pi_beta <= 0.2)) {
    return broken("pi_beta", o.pi_beta, "must be in [0, 0.2]");
  }
  return std::nullopt;
}

namespace integrator_detail {

std::string nonfinite_reason(double t, bool step_control) {
  std::string out = "non-finite state or derivative at t = " + number_text(t) + " s";
  if (step_control) out += " (still there with the step reduced to h_min)";
  return out;
}

std::string underflow_reason(double t, double h_min, double error_norm) {
  return "step size below h_min = " + number_text(h_min) + " s at t = " + number_text(t) +
         " s (error norm " + number_text(error_norm) + " at h_min)";
}

std::string max_steps_reason(double t, std::int64_t max_steps) {
  return "max_steps = " + std::to_string(max_steps) + " reached at t = " + number_text(t) + " s";
}

std::string stopped_reason(double t) { return "stopped by the model at t = " + number_text(t) + " s"; }

void check_interval(double t0, double t1, double output_dt) {
  if (!std::isfinite(t0)) throw InputError("t0 = " + number_text(t0) + ": must be finite");
  if (!(std::isfinite(t1) && t1 >= t0)) {
    throw InputError("t1 = " + number_text(t1) + ": must be finite and >= t0 = " +
                     number_text(t0));
  }
  if (!(std::isfinite(output_dt) && output_dt >= 0.0)) {
    throw InputError("output_dt = " + number_text(output_dt) +
                     ": must be finite and >= 0 (0 = no output)");
  }
}

}  // namespace integrator_detail
}  // namespace dicamp::core
