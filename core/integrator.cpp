#include "core/integrator.hpp"

#include "core/name_table.hpp"
#include "core/validation.hpp"

namespace dicamp::core {

std::optional<Integrator> parse_integrator(std::string_view name) {
  return find_by_name(kIntegratorNames, name);
}

std::string_view integrator_name(Integrator method) { return name_of(kIntegratorNames, method); }

std::string integrator_choices() { return joined_names(kIntegratorNames); }

std::string_view termination_name(Termination termination) {
  return name_of(kTerminationNames, termination);
}

std::optional<std::string> validate(const IntegratorOptions& o) {
  if (auto e = check_finite("rel_tol", o.rel_tol, o.rel_tol >= 1e-13 && o.rel_tol <= 1.0,
                            "must be in [1e-13, 1] (double precision)")) {
    return e;
  }
  if (auto e = check_positive("abs_tol", o.abs_tol)) return e;
  if (auto e = check_positive("h_min", o.h_min)) return e;
  if (auto e = check_finite("h_max", o.h_max, o.h_max >= o.h_min,
                            "must be >= h_min = " + number_text(o.h_min))) {
    return e;
  }
  if (auto e = check_positive("h_initial", o.h_initial)) return e;
  if (auto e = check_positive("rk4_step", o.rk4_step)) return e;
  if (!(o.max_steps == -1 || o.max_steps > 0)) {
    return "max_steps = " + std::to_string(o.max_steps) + ": must be -1 (unlimited) or > 0";
  }
  if (auto e = check_finite("safety", o.safety, o.safety > 0.0 && o.safety <= 1.0,
                            "must be in (0, 1]")) {
    return e;
  }
  if (auto e = check_finite("fac_min", o.fac_min, o.fac_min > 0.0 && o.fac_min < 1.0,
                            "must be in (0, 1)")) {
    return e;
  }
  if (auto e = check_finite("fac_max", o.fac_max, o.fac_max > 1.0, "must be > 1")) return e;
  if (auto e = check_finite("pi_beta", o.pi_beta, o.pi_beta >= 0.0 && o.pi_beta <= 0.2,
                            "must be in [0, 0.2]")) {
    return e;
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

std::string stopped_reason(double t) {
  return "stopped by the model at t = " + number_text(t) + " s";
}

void check_interval(double t0, double t1, double output_dt) {
  if (!std::isfinite(t0)) throw InputError("t0 = " + number_text(t0) + ": must be finite");
  if (!(std::isfinite(t1) && t1 >= t0)) {
    throw InputError("t1 = " + number_text(t1) + ": must be finite and >= t0 = " + number_text(t0));
  }
  if (!(std::isfinite(output_dt) && output_dt >= 0.0)) {
    throw InputError("output_dt = " + number_text(output_dt) +
                     ": must be finite and >= 0 (0 = no output)");
  }
}

}  // namespace integrator_detail
}  // namespace dicamp::core
