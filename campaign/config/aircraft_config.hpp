// Aircraft description file (configs/aircraft/*.toml) -> core::AircraftModel, with every error
// naming file, line and key.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "campaign/config/parameter_log.hpp"
#include "core/aircraft.hpp"

namespace dicamp::campaign {

class TomlOverlay;  // toml_overlay.hpp

class TomlTableReader;

core::AircraftModel read_aircraft(const TomlTableReader& root);

// Why the aircraft cannot stand on a ship's deck, or nullopt: its CG (the origin) must lie
// inside the footprint of its wheels (the convex hull, seen from above, of the axles at full
// extension, twin wheels at their spacing) with a static turnover angle of at least
// ranges::kMinStaticTurnoverAngle_deg. `station` is the index of the station the message is
// about (the later one of the edge nearest the CG).
struct FootprintProblem {
  std::size_t station = 0;
  std::string message;
};
std::optional<FootprintProblem> footprint_problem(const core::AircraftModel& m);
// `log`: where the values read go (a case's parameter log, parameter_log.hpp), if anywhere.
std::shared_ptr<const core::AircraftModel> load_aircraft_config(const std::string& path,
                                                                LogTarget log = {});
// The same from text already in memory (a campaign's resolved file); `path` names it in errors.
std::shared_ptr<const core::AircraftModel> load_aircraft_config_text(
    const std::string& text, const std::string& path, LogTarget log = {},
    std::shared_ptr<const TomlOverlay> overlay = nullptr);

}  // namespace dicamp::campaign
