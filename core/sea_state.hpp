// Sea-state tables. The built-in table is Table 1 of the probe-fatigue reference study
// ([PROBE]): significant wave height (mean of the sea state), modal period
// (most probable value) and wind speed, for sea states 0-1 to 5.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::core {

struct SeaState {
  std::string name;             // "0-1", "2", ... ("0" and "1" also find "0-1")
  double hs_m = 0.0;            // significant wave height
  double tp_s = 0.0;            // modal (peak) period
  double wind_speed_m_s = 0.0;  // true wind speed
};

// One [[sea_state]] of a user's sea-state table (`dicamp seaway --sea-state-table FILE`),
// described (core/param.hpp): read by campaign/config/ship_config.cpp, listed in
// docs/config-reference.md.
template <class V>
void describe(V& v, SeaState& s) {
  v.name({"name", "the sea state's name, as --sea-state gives it", {}, kRequired}, s.name);
  v.number({"hs_m", "significant wave height", ranges::wave_height_m(), kRequired}, s.hs_m);
  v.number({"tp_s", "modal (peak) period", ranges::wave_period_s(), kRequired}, s.tp_s);
  v.number({"wind_speed_kn", "true wind speed", Rule::range(0.0, 200.0), false, KeyUnit::kn},
           s.wind_speed_m_s);
}

std::span<const SeaState> builtin_sea_states();

// Finds a sea state by name in a table; nullptr if absent.
const SeaState* find_sea_state(std::span<const SeaState> table, std::string_view name);

// "0-1, 2, 3, 4, 5" for error messages.
std::string sea_state_names(std::span<const SeaState> table);

}  // namespace dicamp::core
