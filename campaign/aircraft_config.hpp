// Aircraft description file (configs/aircraft/*.toml) -> core::AircraftModel, with every error
// naming file, line and key.
#pragma once

#include <memory>
#include <string>

#include "core/aircraft.hpp"

namespace dicamp::campaign {

class TomlTableReader;

core::AircraftModel read_aircraft(const TomlTableReader& root);
std::shared_ptr<const core::AircraftModel> load_aircraft_config(const std::string& path);
// The same from text already in memory (a campaign's resolved file); `path` names it in errors.
std::shared_ptr<const core::AircraftModel> load_aircraft_config_text(const std::string& text,
                                                                     const std::string& path);

}  // namespace dicamp::campaign
