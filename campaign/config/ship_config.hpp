// Ship description file (configs/ships/*.toml) read into a core::ShipModel (core/ship_model.hpp):
// hull particulars for the parametric RAO model or an RAO table, and named deck points.
#pragma once

#include <string>
#include <vector>

#include "campaign/config/parameter_log.hpp"
#include "core/sea_state.hpp"
#include "core/ship_model.hpp"

namespace dicamp::campaign {

class TomlTableReader;

// `log`: where the values read go (a case's parameter log, parameter_log.hpp), if anywhere.
core::ShipModel load_ship_config(const std::string& path, LogTarget log = {});
// The same from text already in memory (a campaign's resolved file); `path` names it in errors
// and is the folder its relative paths (rao_file) are taken from.
core::ShipModel load_ship_config_text(const std::string& text, const std::string& path,
                                      LogTarget log = {});

// A user sea-state table: [[sea_state]] entries with name, hs_m, tp_s, wind_speed_kn.
std::vector<core::SeaState> read_sea_state_table(const TomlTableReader& root,
                                                 const std::string& key);
std::vector<core::SeaState> load_sea_state_table(const std::string& path);

}  // namespace dicamp::campaign
