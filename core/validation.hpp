// Building blocks for validate(): every message names the field, its value and the rule it broke
// ("stroke_max_m = -0.1: must be > 0", STYLE.md 8). The value is printed in shortest round-trip
// form (core/number_text.hpp), so the user sees exactly what was rejected.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "core/number_text.hpp"

namespace dicamp::core {

inline std::string field_message(std::string_view field, double value, std::string_view rule) {
  return std::string(field) + " = " + number_text(value) + ": " + std::string(rule);
}

// nullopt when value is finite and rule_holds; NaN and infinities are reported as such.
inline std::optional<std::string> check_finite(std::string_view field, double value,
                                               bool rule_holds, std::string_view rule) {
  if (!std::isfinite(value)) return field_message(field, value, "must be finite");
  if (!rule_holds) return field_message(field, value, rule);
  return std::nullopt;
}

inline std::optional<std::string> check_positive(std::string_view field, double value) {
  return check_finite(field, value, value > 0.0, "must be > 0");
}

inline std::optional<std::string> check_non_negative(std::string_view field, double value) {
  return check_finite(field, value, value >= 0.0, "must be >= 0");
}

}  // namespace dicamp::core
