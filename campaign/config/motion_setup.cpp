#include "campaign/config/motion_setup.hpp"

#include "campaign/io/motion_io.hpp"

namespace dicamp::campaign {

core::BuiltMotion build_motion(const core::MotionSpec& spec, const core::ShipModel& ship) {
  if (spec.kind != core::MotionKind::measured) return core::build_ship_motion(spec, ship);
  return core::build_ship_motion(spec, ship, read_motion_csv(spec.measured_file));
}

}  // namespace dicamp::campaign
