// Ship description file (configs/ships/*.toml): hull particulars for the parametric RAO model or
// an RAO table, and named deck points.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/rao.hpp"
#include "core/sea_state.hpp"
#include "core/seaway.hpp"
#include "core/types.hpp"

namespace dicamp::campaign {

class TomlTableReader;

struct ShipConfig {
  std::string path;
  std::string name;
  double displacement_kg = 0.0;
  core::HullParams hull;
  std::shared_ptr<const core::RaoTable> rao;  // null: parametric model from `hull`
  std::string rao_file;
  core::Vec3 landing_spot_S = core::Vec3::Zero();
  // Named aircraft positions on deck (x, y in ship axes): dla, traverse point, hangar, ...
  std::vector<std::pair<std::string, core::Vec3>> positions;
  // Named deck fittings (lashing eyes, RSD, grid) and ship objects for clearance (segments).
  std::vector<std::pair<std::string, core::Vec3>> points;
  struct Object {
    std::string name;
    core::Vec3 a = core::Vec3::Zero(), b = core::Vec3::Zero();
  };
  std::vector<Object> objects;
};

ShipConfig load_ship_config(const std::string& path);
// The same from text already in memory (a campaign's resolved file); `path` names it in errors
// and is the folder its relative paths (rao_file) are taken from.
ShipConfig load_ship_config_text(const std::string& text, const std::string& path);

// The ship's RAO lookup: the table when given, else the parametric hull model.
core::RaoFunction rao_function(const ShipConfig& ship);

// A user sea-state table: [[sea_state]] entries with name, hs_m, tp_s, wind_speed_kn.
std::vector<core::SeaState> read_sea_state_table(const TomlTableReader& root,
                                                 const std::string& key);
std::vector<core::SeaState> load_sea_state_table(const std::string& path);

}  // namespace dicamp::campaign
