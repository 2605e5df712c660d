#include "campaign/config/parameter_log.hpp"

#include "core/number_text.hpp"

namespace dicamp::campaign {

void ParameterLog::erase(std::string_view key) {
  if (const auto it = values_.find(key); it != values_.end()) values_.erase(it);
}

void ParameterLog::merge(const ParameterLog& other) {
  for (const auto& [key, v] : other.values_) values_.insert_or_assign(key, v);
}

// Quoted, so that the string "1" and the number 1 differ, and escaped as TOML escapes them.
std::string quoted_text(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number_list_text(std::span<const double> v) {
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + core::number_text(v[i]);
  return text + "]";
}

std::string logged_text(const LoggedValue& v) {
  switch (v.kind) {
    case LoggedValue::integer:
      return std::to_string(v.integer_value);
    case LoggedValue::number:
      return core::number_text(v.number_value);
    case LoggedValue::string:
      return quoted_text(v.text_value);
    case LoggedValue::literal:
      break;
  }
  return v.text_value;
}

std::string ParameterLog::canonical_text() const {
  std::string out;
  for (const auto& [key, v] : values_) out += key + " = " + logged_text(v) + "\n";
  return out;
}

}  // namespace dicamp::campaign
