#include "core/number_text.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace dicamp::core {
namespace {

// Room for the longest fixed text: 309 integer digits of DBL_MAX, sign, point, 17 decimals.
using Buffer = std::array<char, 352>;

template <class... Format>
std::string chars(double value, Format... format) {
  if (std::isnan(value)) return "nan";
  Buffer b{};
  const auto r = std::to_chars(b.data(), b.data() + b.size(), value, format...);
  return std::string(b.data(), r.ptr);
}

}  // namespace

std::string number_text(double value) { return chars(value); }

std::string significant_text(double value, int digits) {
  return chars(value, std::chars_format::general, digits);
}

std::string fixed_text(double value, int decimals) {
  return chars(value, std::chars_format::fixed, decimals);
}

}  // namespace dicamp::core
