#include "core/param.hpp"

#include <cmath>

#include "core/validation.hpp"

namespace dicamp::core {

bool Rule::allows(double v) const {
  if (min && (min_exclusive ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_exclusive ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

std::string Rule::describe() const {
  if (min && max)
    return std::string("must be in ") + (min_exclusive ? "(" : "[") + number_text(*min) + ", " +
           number_text(*max) + (max_exclusive ? ")" : "]");
  if (min) return std::string("must be ") + (min_exclusive ? "> " : ">= ") + number_text(*min);
  if (max) return std::string("must be ") + (max_exclusive ? "< " : "<= ") + number_text(*max);
  return {};
}

std::optional<double> Rule::outside_value() const {
  // Past the upper bound by half its size (or by 1 near 0), which no rounding brings back in
  // and which stays inside a TOML integer for the 2^62 seed bound.
  if (max) return *max + std::max(1.0, 0.5 * std::abs(*max));
  if (min) return *min - std::max(1.0, 0.5 * std::abs(*min));
  return std::nullopt;
}

std::optional<std::string> rule_problem(const Rule& rule, double value) {
  if (!std::isfinite(value)) return std::string("must be finite");
  if (!rule.allows(value)) return rule.describe();
  return std::nullopt;
}

void RuleCheck::check(const Param& p, double v) {
  if (problem) return;
  if (auto e = rule_problem(p.rule, v)) problem = field_message(p.key, v, *e);
}

}  // namespace dicamp::core
