#include "postproc/validation.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace dicamp::postproc {

// The convention of core/number_text.hpp (std::to_chars' shortest round trip, "nan" for every
// NaN); written out here because postproc is independent of core (README "Layout").
std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

std::string field_name(std::string_view prefix, std::string_view field) {
  if (prefix.empty()) return std::string(field);
  std::string name(prefix);
  name += '.';
  name += field;
  return name;
}

std::string indexed_name(std::string_view prefix, std::string_view field, std::size_t i) {
  return field_name(prefix, field) + "[" + std::to_string(i) + "]";
}

std::string field_error(std::string_view name, double value, std::string_view rule) {
  std::string message(name);
  message += " = ";
  message += number_text(value);
  message += ": ";
  message += rule;
  return message;
}

}  // namespace dicamp::postproc
