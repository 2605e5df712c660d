// The prescribed ship motion of a case: core builds it (core/ship_model.hpp); a measured record
// is read from its file here first, since core opens no file.
#pragma once

#include "core/ship_model.hpp"

namespace dicamp::campaign {

// core::build_ship_motion, with spec.measured_file read for kind == measured and a seaway's
// energy band from known_energy_band().
core::BuiltMotion build_motion(const core::MotionSpec& spec, const core::ShipModel& ship);

// core::energy_band(s), remembered per spectrum (by the bits of its parameters) for the life of
// the process: a campaign reads and builds thousands of cases over a handful of sea states, and
// the two quantiles cost ~4 ms. Thread-safe.
core::EnergyBand known_energy_band(const core::SpectrumParams& s);

}  // namespace dicamp::campaign
