#include "postproc/validation.hpp"

#include <array>
#include <charconv>

namespace dicamp::postproc {

std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string text(buffer.data(), result.ptr);
  // "3e+08" -> "3e8": the exponent without '+' and leading zeros still reads back exactly.
  const auto e = text.find('e');
  if (e == std::string::npos) return text;
  std::size_t digits = e + 1;
  if (digits < text.size() && text[digits] == '+') text.erase(digits, 1);
  if (digits < text.size() && text[digits] == '-') ++digits;
  while (digits + 1 < text.size() && text[digits] == '0') text.erase(digits, 1);
  return text;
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
