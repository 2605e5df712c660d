#include "campaign/config/motion_setup.hpp"

#include "campaign/io/motion_io.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

// The parametric hull's quadratic roll damping linearised for this sea state, heading and speed
// (from the same wave components the record is synthesised from); other ships as they are.
ShipConfig sea_state_ship(const ShipConfig& ship, const std::vector<core::WaveComponent>& waves,
                          const MotionSpec& spec) {
  if (ship.rao || !(ship.hull.roll_quadratic_damping > 0)) return ship;
  ShipConfig s = ship;
  s.hull = core::linearise_roll_damping(ship.hull, waves, spec.seaway.speed_m_s);
  return s;
}

}  // namespace

BuiltMotion build_motion(const MotionSpec& spec, const ShipConfig& ship) {
  BuiltMotion m;
  switch (spec.kind) {
    case MotionKind::seaway: {
      if (auto e = core::validate(spec.seaway)) throw InputError(*e);
      const auto waves = core::discretize_seaway(spec.seaway);
      m.harmonics = core::ship_response(waves, rao_function(sea_state_ship(ship, waves, spec)),
                                        spec.seaway.speed_m_s);
      m.source = std::make_shared<core::HarmonicSource>(m.harmonics, spec.node_interval_s);
      break;
    }
    case MotionKind::sinusoidal:
      m.harmonics = core::sinusoidal_motion(spec.sinusoids);
      m.source = std::make_shared<core::HarmonicSource>(m.harmonics, spec.node_interval_s);
      break;
    case MotionKind::measured: {
      MeasuredMotion rec = read_motion_csv(spec.measured_file);
      m.source = std::make_shared<core::SampledSource>(std::move(rec.t), std::move(rec.dofs),
                                                       std::move(rec.wave));
      break;
    }
  }
  return m;
}

}  // namespace dicamp::campaign
