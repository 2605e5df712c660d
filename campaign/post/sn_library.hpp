// The S-N curve library: standard curves by name (post.toml's sn_curve = "DNV-RP-C203:D:air",
// "EN1993-1-9:71"), their numbers read from configs/sn_curves.toml, embedded at build time so
// that the binary needs no data folder. Names:
//   DNV-RP-C203:<curve>:<air | seawater_cp | free_corrosion>   curve B1, B2, C ... W3, T, T-SCF>10
//   EN1993-1-9:<detail category>[:shear]                       category in MPa, e.g. 71, 36
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "postproc/fatigue.hpp"
#include "postproc/sn_standard.hpp"

namespace dicamp::campaign {

struct SnLibraryEntry {
  std::string id;
  // DNV-RP-C203: the table's lines (stress ranges in MPa); EN 1993-1-9: a Basquin curve.
  bool detail_category = false;
  postproc::StandardSnCurve lines;
  postproc::BasquinParams basquin;
  // As the table states them, for checks: the fatigue limit at 1e7 cycles (0: none given)
  // and the nominal knee (0: one line).
  double fatigue_limit_mpa = 0.0;
  double nominal_knee_cycles = 0.0;
};

// Every curve of configs/sn_curves.toml, parsed once.
const std::vector<SnLibraryEntry>& sn_library();

// True when the name asks for a library curve (starts with "DNV-RP-C203:" or "EN1993-1-9:").
bool is_library_name(std::string_view name);

// The entry, or nullptr.
const SnLibraryEntry* find_library_curve(std::string_view id);

// The names, comma-separated, for messages.
std::string library_names(std::string_view prefix);

// dicamp's curve (amplitudes in Pa) for a detail of the given thickness (<= 0: at or below the
// reference thickness; EN 1993-1-9 curves take no thickness here: give modifiers.size).
postproc::SnCurve make_library_curve(const SnLibraryEntry& e, double thickness_mm = 0.0);

}  // namespace dicamp::campaign
