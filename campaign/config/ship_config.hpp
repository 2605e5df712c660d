// Ship description file (configs/ships/*.toml) read into a core::ShipModel (core/ship_model.hpp):
// hull particulars for the parametric RAO model or an RAO table, and named deck points.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "campaign/config/parameter_log.hpp"
#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/sea_state.hpp"
#include "core/ship_model.hpp"

namespace dicamp::campaign {

class TomlOverlay;  // toml_overlay.hpp

class TomlTableReader;

// Described keys (core/param.hpp) of the ship file's tables other than [hull] (core's
// HullParams) and the RAO-file keys beside it (rao_formats.hpp).
struct ShipHeader {  // [ship]
  std::string name;
  double displacement_t = 0.0;
};
template <class V>
void describe(V& v, ShipHeader& s) {
  v.name({"name", "the ship's name in results and reports", {}, core::kRequired}, s.name);
  v.number({"displacement_t", "displacement (0: not given; else Cb is checked against it)",
            core::ranges::displacement_t()},
           s.displacement_t);
}

// [hull] rao_file: a measured RAO table instead of the parametric hull's RAOs (read by its
// extension, rao_formats.hpp, with the RaoFileOptions beside it).
struct HullRaoFile {
  std::string rao_file;
};
template <class V>
void describe(V& v, HullRaoFile& h) {
  v.file({"rao_file",
          "a measured RAO table (.csv, WAMIT .4, Capytaine .nc), relative to this file",
          {},
          false,
          core::KeyUnit::si,
          "none (the parametric hull's RAOs)"},
         h.rao_file);
}

struct DeckSpot {  // [deck]
  core::Vec3 landing_spot = core::Vec3::Zero();
};
template <class V>
void describe(V& v, DeckSpot& d) {
  v.numbers({"landing_spot_m", "the landing spot's centre in ship axes (z: the deck's height)",
             core::ranges::ship_coordinate_m(), core::kRequired},
            core::coordinates(d.landing_spot));
}

// [deck.positions]: named aircraft positions (x, y) a case's [operation] position picks; each
// optional with no default (case_motion_params.hpp: absent, it is not a position of the ship).
struct DeckPositions {
  static constexpr std::array<const char*, 5> kNames{"dla", "traverse", "hangar", "launch",
                                                     "recovery"};
  std::array<std::optional<std::array<double, 2>>, 5> xy;  // by kNames
};
template <class V>
void describe(V& v, DeckPositions& d) {
  namespace rg = core::ranges;
  constexpr std::string_view kNone = "none (not a position of this ship)";
  const auto pos = [&](std::size_t i, std::string_view doc) {
    v.numbers(
        {DeckPositions::kNames[i], doc, rg::ship_coordinate_m(), false, core::KeyUnit::si, kNone},
        d.xy[i]);
  };
  pos(0, "the deck-landing area's aircraft CG position (x, y ship axes, m)");
  pos(1, "a traverse position along the track (x, y ship axes, m)");
  pos(2, "the hangar position (x, y ship axes, m)");
  pos(3, "the launch position (x, y ship axes, m)");
  pos(4, "the recovery position (x, y ship axes, m)");
}

struct DeckPoint {  // [[deck.point]]
  std::string name;
  core::Vec3 position = core::Vec3::Zero();
};
template <class V>
void describe(V& v, DeckPoint& p) {
  v.name(
      {"name", "what a case's deck_point calls it (a lashing eye, the RSD)", {}, core::kRequired},
      p.name);
  v.numbers({"position_m", "ship axes", core::ranges::ship_coordinate_m(), core::kRequired},
            core::coordinates(p.position));
}

struct DeckObject {  // [[deck.object]]
  std::string name;
  core::Vec3 a = core::Vec3::Zero(), b = core::Vec3::Zero();
};
template <class V>
void describe(V& v, DeckObject& o) {
  v.name({"name", "what a case's [[clearance]] object calls it", {}, core::kRequired}, o.name);
  v.numbers({"a_m", "one end of the object's segment, ship axes", core::ranges::ship_coordinate_m(),
             core::kRequired},
            core::coordinates(o.a));
  v.numbers({"b_m", "the other end (a point object without it)", core::ranges::ship_coordinate_m(),
             false, core::KeyUnit::si, "a_m"},
            core::coordinates(o.b));
}

// `log`: where the values read go (a case's parameter log, parameter_log.hpp), if anywhere.
core::ShipModel load_ship_config(const std::string& path, LogTarget log = {});
// The same from text already in memory (a campaign's resolved file); `path` names it in errors
// and is the folder its relative paths (rao_file) are taken from.
core::ShipModel load_ship_config_text(const std::string& text, const std::string& path,
                                      LogTarget log = {},
                                      std::shared_ptr<const TomlOverlay> overlay = nullptr);

// A user sea-state table: [[sea_state]] entries with name, hs_m, tp_s, wind_speed_kn.
std::vector<core::SeaState> read_sea_state_table(const TomlTableReader& root,
                                                 const std::string& key);
std::vector<core::SeaState> load_sea_state_table(const std::string& path);

}  // namespace dicamp::campaign
