// Sea-state tables. The built-in table is Table 1 of the probe-fatigue reference study
// ([PROBE]): significant wave height (mean of the sea state), modal period
// (most probable value) and wind speed, for sea states 0-1 to 5.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dicamp::core {

struct SeaState {
  std::string name;       // "0-1", "2", ... ("0" and "1" also find "0-1")
  double hs_m;            // significant wave height
  double tp_s;            // modal (peak) period
  double wind_speed_m_s;  // true wind speed
};

std::span<const SeaState> builtin_sea_states();

// Finds a sea state by name in a table; nullptr if absent.
const SeaState* find_sea_state(std::span<const SeaState> table, std::string_view name);

// "0-1, 2, 3, 4, 5" for error messages.
std::string sea_state_names(std::span<const SeaState> table);

}  // namespace dicamp::core
