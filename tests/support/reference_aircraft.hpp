// The reference 10 t helicopter (configs/aircraft/helo_10t.toml) as a fresh, shareable model,
// for the solver tests that need a real aircraft.
#pragma once

#include <memory>
#include <string>

#include "campaign/config/aircraft_config.hpp"
#include "core/aircraft.hpp"

namespace dicamp::test {

inline std::shared_ptr<core::AircraftModel> reference_helicopter() {
  return std::make_shared<core::AircraftModel>(*campaign::load_aircraft_config(
      std::string(DICAMP_SOURCE_DIR) + "/configs/aircraft/helo_10t.toml"));
}

}  // namespace dicamp::test
