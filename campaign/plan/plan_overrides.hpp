// The planner's overrides (README "Campaigns"): a level's or a phase's `set`/`scale` keys, each
// a dotted path into the case template, the aircraft file or the ship file. A case is read with
// them as an overlay (add_to_overlay, toml_overlay.hpp); applied to a copy of the file's TOML
// table (apply_override) they make the text of the case's record. Internal to campaign/plan:
// campaign_plan.hpp is the interface.
#pragma once

// toml++ is configured by its CMake target for every source of dicamp_campaign (see
// toml_reader.cpp for the checks); the planner needs raw nodes to copy override values.
#include <toml++/toml.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "campaign/config/toml_overlay.hpp"

namespace dicamp::campaign::plan_detail {

inline constexpr std::string_view kAircraftPrefix = "aircraft_file.";
inline constexpr std::string_view kShipPrefix = "ship_file.";
inline constexpr std::string_view kAircraftPlaceholder = "@dicamp:resolved-aircraft@";
inline constexpr std::string_view kShipPlaceholder = "@dicamp:resolved-ship@";

std::string hex16(std::uint64_t v);
std::string serialize(const toml::table& t);
int line_of(const toml::node& n, int fallback);

// Where an override comes from: the campaign file's line and the key as the user wrote it.
struct Origin {
  int line = 0;
  std::string display;  // axis[1].levels[0].set."motion.heading_deg"
};

// One path element: a key, optionally indexed into an array of tables ("station[1]").
using PathPart = KeyPart;

struct Override {
  std::string target;           // "case.duration_s", "aircraft_file.station[0].oleo.gas_volume_m3"
  std::vector<PathPart> parts;  // target without the file prefix
  // The target as the case reader names it in its errors (KeyError::key, with the file
  // prefix): its keys quoted where they must be, `motion."a b"` for "motion.a b".
  std::string key_text;
  int file = 0;  // 0 case, 1 aircraft, 2 ship
  bool scale = false;
  const toml::node* value = nullptr;  // set
  double factor = 1.0;                // scale
  Origin origin;
};

// InputError "<file>:<line>: <display>: <what>".
[[noreturn]] void fail_at(const std::string& file, const Origin& o, std::string_view what);

std::vector<PathPart> parse_path(const std::string& file, const Origin& o, std::string_view dotted);

// Flattens a `set` or `scale` table into (dotted key, node): nested tables and quoted dotted
// keys both name paths.
void flatten(const toml::table& t, const std::string& prefix, const std::string& display_prefix,
             std::vector<std::tuple<std::string, std::string, const toml::node*>>& out);

// The override of `target` (with its file prefix) to value `v` (a factor if `scale`), set at
// `line` of campaign file `file`; InputError for a key a level may not set.
Override make_override(const std::string& file, std::string target, std::string display, int line,
                       const toml::node* v, bool scale);

// InputError where the override cannot be applied to `root` (an absent or non-numeric value to
// scale, an index out of range, a key that is not a table or array): the planner checks every
// override against its file once, before a case is read through an overlay (toml_overlay.hpp).
void check_override(const std::string& file, const toml::table& root, const Override& o);
// Applies it (after check_override): walks to the parent table of its last element, creating
// tables when setting.
void apply_override(const std::string& file, toml::table& root, const Override& o);

// The override as an overlay value (set or scale) at its key path, its origin in campaign file
// `file`.
void add_to_overlay(TomlOverlay& overlay, const std::string& file, const Override& o);

// True if the template itself gives the value that case-file override `o` replaces.
bool template_sets(const toml::table* tmpl, const Override& o);

}  // namespace dicamp::campaign::plan_detail
