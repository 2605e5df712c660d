// Builds the prescribed ship motion of a case from its description: seaway synthesis through the
// ship's RAOs, a measured record, or sinusoids per DOF (incident reconstruction).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "campaign/config/ship_config.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"

namespace dicamp::campaign {

enum class MotionKind { seaway, measured, sinusoidal };

struct MotionSpec {
  MotionKind kind = MotionKind::seaway;
  core::SeawayParams seaway;                  // kind == seaway
  std::string measured_file;                  // kind == measured
  std::array<core::Sinusoid, 6> sinusoids{};  // kind == sinusoidal
  double node_interval_s = 0.0;               // 0 = automatic
};

struct BuiltMotion {
  std::shared_ptr<const core::MotionSource> source;
  std::vector<core::Harmonic> harmonics;  // empty for measured records
};

BuiltMotion build_motion(const MotionSpec& spec, const ShipConfig& ship);

}  // namespace dicamp::campaign
