// Shortest round-trip text for a double, for validation and termination messages: the user must
// see exactly the value that was rejected ("-0.1", not "-0.100000").
#pragma once

#include <array>
#include <charconv>
#include <string>

namespace dicamp::core {

inline std::string number_text(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace dicamp::core
