#include "core/sea_state.hpp"

#include "core/types.hpp"

namespace dicamp::core {

std::span<const SeaState> builtin_sea_states() {
  static const std::vector<SeaState> table = {
      {"0-1", 0.05, 7.5, knots2ms(9.0)}, {"2", 0.30, 7.5, knots2ms(14.0)},
      {"3", 0.88, 7.5, knots2ms(21.5)},  {"4", 1.88, 8.8, knots2ms(27.5)},
      {"5", 3.25, 9.7, knots2ms(35.0)},
  };
  return table;
}

const SeaState* find_sea_state(std::span<const SeaState> table, std::string_view name) {
  for (const auto& s : table)
    if (s.name == name) return &s;
  // "0-1" style ranges: a single number inside the range finds it.
  for (const auto& s : table) {
    const auto dash = s.name.find('-');
    if (dash == std::string::npos) continue;
    if (name == std::string_view(s.name).substr(0, dash) ||
        name == std::string_view(s.name).substr(dash + 1))
      return &s;
  }
  return nullptr;
}

std::string sea_state_names(std::span<const SeaState> table) {
  std::string out;
  for (const auto& s : table) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

}  // namespace dicamp::core
