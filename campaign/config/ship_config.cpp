#include "campaign/config/ship_config.hpp"

#include <cmath>

#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/rao_formats.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "campaign/io/motion_io.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {

namespace rg = ranges;

core::ShipModel load_ship_config(const std::string& path, LogTarget log) {
  return load_ship_config_text(read_input_file(path), path, std::move(log));
}

namespace {

void read_hull(const TomlTableReader& hull, core::ShipModel& s) {
  auto& h = s.hull;
  read_described(hull, h);
  // A measured table when rao_file is given: a path from the file's folder that must exist,
  // logged by its content; the options beside it are read only then.
  HullRaoFile measured;
  read_described(hull, measured);
  if (!measured.rao_file.empty()) {
    s.rao_file = measured.rao_file;
    RaoFileOptions opt;
    read_described(hull, opt);
    s.rao = std::make_shared<core::RaoTable>(read_rao_file(s.rao_file, opt));
  }
  if (auto e = core::validate(h)) {
    // validate() starts its message with the field's key: point the error at that line.
    const std::string key = e->substr(0, e->find(' '));
    hull.fail(hull.has(key) ? key : std::string("length_m"), *e);
  }
  if (s.displacement_kg > 0) {
    const double from_hull =
        core::kSeawaterDensity * h.length_m * h.beam_m * h.draught_m * h.block_coefficient;
    if (std::abs(from_hull / s.displacement_kg - 1.0) > 0.05) {
      // The masses are derived: six significant digits say all a 5% check needs.
      hull.fail("block_coefficient",
                "= " + core::number_text(h.block_coefficient) +
                    ": rho L B T Cb = " + core::significant_text(from_hull / 1000.0, 6) +
                    " t differs from ship.displacement_t = " +
                    core::significant_text(s.displacement_kg / 1000.0, 6) + " t by more than 5%");
    }
  }
  hull.finish();
}

void read_deck_points(const TomlTableReader& deck, core::ShipModel& s) {
  for (const auto& pt : deck.table_array("point")) {
    DeckPoint p;
    read_described(pt, p);
    for (const auto& prev : s.points)
      if (prev.first == p.name) pt.fail("name", "\"" + p.name + "\": duplicate deck point name");
    s.points.emplace_back(std::move(p.name), p.position);
    pt.finish();
  }
  for (const auto& ob : deck.table_array("object")) {
    DeckObject d;
    // b_m defaults to a_m (a point object): the default is set from a_m before b_m is read.
    TomlParams in(ob);
    in.numbers({"a_m", "", rg::ship_coordinate_m(), core::kRequired}, core::coordinates(d.a));
    d.b = d.a;
    describe(in, d);
    ob.finish();
    s.objects.push_back({std::move(d.name), d.a, d.b});
  }
}

void read_deck(const TomlTableReader& deck, core::ShipModel& s) {
  DeckSpot spot;
  read_described(deck, spot);
  s.landing_spot_S = spot.landing_spot;
  if (const auto pos = deck.optional_table("positions")) {
    DeckPositions named;
    read_described(*pos, named);
    for (std::size_t i = 0; i < named.xy.size(); ++i)
      if (const auto& xy = named.xy[i])
        s.positions.emplace_back(DeckPositions::kNames[i],
                                 core::Vec3((*xy)[0], (*xy)[1], s.landing_spot_S.z()));
    pos->finish();
  }
  read_deck_points(deck, s);
  deck.finish();
}

}  // namespace

core::ShipModel load_ship_config_text(const std::string& text, const std::string& path,
                                      LogTarget log, std::shared_ptr<const TomlOverlay> overlay) {
  const TomlDocument doc =
      TomlDocument::parse_string(text, path, std::move(log), std::move(overlay));
  TomlTableReader root = doc.root();
  core::ShipModel s;
  s.source_path = path;
  {
    TomlTableReader ship = root.required_table("ship");
    ShipHeader h;
    read_described(ship, h);
    s.name = std::move(h.name);
    s.displacement_kg = 1000.0 * h.displacement_t;
    ship.finish();
  }
  read_hull(root.required_table("hull"), s);
  if (auto deck = root.optional_table("deck")) read_deck(*deck, s);
  root.finish();
  return s;
}

std::vector<core::SeaState> read_sea_state_table(const TomlTableReader& root,
                                                 const std::string& key) {
  std::vector<core::SeaState> out;
  for (auto& t : root.table_array(key)) {
    core::SeaState s;
    read_described(t, s);
    for (const auto& prev : out)
      if (prev.name == s.name) t.fail("name", "\"" + s.name + "\": duplicate sea state name");
    t.finish();
    out.push_back(s);
  }
  return out;
}

std::vector<core::SeaState> load_sea_state_table(const std::string& path) {
  const TomlDocument doc = TomlDocument::parse_file(path);
  TomlTableReader root = doc.root();
  auto table = read_sea_state_table(root, "sea_state");
  if (table.empty()) root.fail("sea_state", "no [[sea_state]] entries");
  root.finish();
  return table;
}

}  // namespace dicamp::campaign
