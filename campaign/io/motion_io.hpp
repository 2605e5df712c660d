// Readers for ship-motion inputs: RAO tables and measured 6-DOF records (CSV, units in the
// header), turned into core structs in SI units.
#pragma once

#include <string>

#include "core/rao.hpp"
#include "core/ship_motion.hpp"

namespace dicamp::campaign {

// RAO table CSV. Columns (any order, names carry the unit):
//   omega_rad_s, heading_deg, [speed_kn],
//   then for each DOF surge, sway, heave, roll, pitch, yaw: <dof>_amp_<unit>, <dof>_phase_<deg|rad>
//   with translation units m_per_m and rotation units deg_per_m or rad_per_m.
// Rows are grouped by speed, then heading, with omega strictly increasing inside each group;
// the groups must form a full grid. Headings within [0, 180] only: port/starboard symmetry.
core::RaoTable read_rao_csv(const std::string& path);

// Measured motion CSV: time_s, surge_m, sway_m, heave_m, roll_<deg|rad>, pitch_<deg|rad>,
// yaw_<deg|rad>, optional wave_m; other columns are ignored (so `dicamp seaway` output reads back).
// Times strictly increasing, at least 4 rows.
core::MeasuredMotion read_motion_csv(const std::string& path);

}  // namespace dicamp::campaign
