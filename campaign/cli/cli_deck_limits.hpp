// `dicamp quasistatic --limits DIR` (cli_deck_limits.cpp): the static deck-motion limits of the
// case's aircraft configuration (core/deck_limits.hpp) over a grid of relative winds, as CSV
// and an SVG chart.
#pragma once

#include <string>

#include "campaign/config/case_config.hpp"
#include "core/deck_limits.hpp"

namespace dicamp::campaign {

// Writes DIR/deck_limits.csv (pure roll and pitch limits per wind, per mode and governing),
// DIR/deck_boundary.csv (the combined roll-pitch boundary per wind) and DIR/deck_limits.svg
// (the boundary that holds for every wind direction, per wind speed), each atomically. `op`:
// the placement (its yaw matters); its wind is replaced by the grid's. Prints the calm limits.
void write_deck_limits(const std::string& dir, const CaseSpec& spec,
                       const core::QuasiStaticParams& params, core::QuasiStaticOperation op,
                       const core::DeckLimitInputs& grid);

}  // namespace dicamp::campaign
