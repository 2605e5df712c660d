// The prescribed ship motion of a case: core builds it (core/ship_model.hpp); a measured record
// is read from its file here first, since core opens no file.
#pragma once

#include "core/ship_model.hpp"

namespace dicamp::campaign {

// core::build_ship_motion, with spec.measured_file read for kind == measured.
core::BuiltMotion build_motion(const core::MotionSpec& spec, const core::ShipModel& ship);

}  // namespace dicamp::campaign
