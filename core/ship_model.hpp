// The ship of a case and its prescribed motion: hull particulars for the parametric RAO model or
// an RAO table, the named deck points, and the builder of the 6-DOF motion source (seaway
// synthesis through the RAOs, a measured record, or sinusoids per DOF). Files are read by
// campaign (campaign/config/ship_config, campaign/io/motion_io) and handed over as these structs.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/rao.hpp"
#include "core/seaway.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

namespace dicamp::core {

struct ShipModel {
  // Where the model came from, for the user only (core opens neither): the ship file, and the
  // RAO file `rao` was read from ("" when parametric).
  std::string source_path;
  std::string rao_file;
  std::string name;
  double displacement_kg = 0.0;  // 0 = not given
  HullParams hull;
  std::shared_ptr<const RaoTable> rao;  // null: parametric model from `hull`
  Vec3 landing_spot_S = Vec3::Zero();
  // Named aircraft positions on deck (x, y in ship axes): dla, traverse point, hangar, ...
  std::vector<std::pair<std::string, Vec3>> positions;
  // Named deck fittings (lashing eyes, RSD, grid) and ship objects for clearance (segments).
  std::vector<std::pair<std::string, Vec3>> points;
  struct Object {
    std::string name;
    Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  };
  std::vector<Object> objects;
};

// The ship's RAO lookup: the table when given, else the parametric hull model.
RaoFunction rao_function(const ShipModel& ship);

enum class MotionKind { seaway, measured, sinusoidal };

struct MotionSpec {
  MotionKind kind = MotionKind::seaway;
  SeawayParams seaway;                  // kind == seaway
  std::string measured_file;            // kind == measured: the record campaign reads
  std::array<Sinusoid, 6> sinusoids{};  // kind == sinusoidal
  double node_interval_s = 0.0;         // 0 = automatic
};

struct BuiltMotion {
  std::shared_ptr<const MotionSource> source;
  std::vector<Harmonic> harmonics;  // empty for measured records
};

// The motion source of `spec`. kind == measured uses `measured`, the record read from
// spec.measured_file (core opens no file); the other kinds ignore it. A seaway that fails
// validate(SeawayParams) is an InputError. `band`, when given, is energy_band() of the seaway's
// spectrum, found once by a caller of many cases (the same record, without the ~4 ms search).
BuiltMotion build_ship_motion(const MotionSpec& spec, const ShipModel& ship,
                              MeasuredMotion measured = {}, const EnergyBand* band = nullptr);

}  // namespace dicamp::core
