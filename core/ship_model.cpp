#include "core/ship_model.hpp"

#include "core/error.hpp"

namespace dicamp::core {
namespace {

// The parametric hull's quadratic roll damping linearised for this sea state, heading and speed
// (from the same wave components the record is synthesised from); other ships as they are.
ShipModel sea_state_ship(const ShipModel& ship, const std::vector<WaveComponent>& waves,
                         double speed_m_s) {
  if (ship.rao || !(ship.hull.roll_quadratic_damping > 0)) return ship;
  ShipModel s = ship;
  s.hull = linearise_roll_damping(ship.hull, waves, speed_m_s);
  return s;
}

}  // namespace

RaoFunction rao_function(const ShipModel& ship) {
  if (ship.rao) {
    auto tab = ship.rao;
    return [tab](double w, double h, double u) { return interpolate(*tab, w, h, u); };
  }
  const HullParams hull = ship.hull;
  const HullStrips strips = hull_strips(hull);  // once, not per component
  return [hull, strips](double w, double h, double u) {
    return parametric_rao(hull, strips, w, h, u);
  };
}

BuiltMotion build_ship_motion(const MotionSpec& spec, const ShipModel& ship,
                              MeasuredMotion measured, const EnergyBand* band) {
  BuiltMotion m;
  switch (spec.kind) {
    case MotionKind::seaway: {
      if (auto e = band ? validate(spec.seaway, band->upper) : validate(spec.seaway))
        throw InputError(*e);
      const auto waves =
          band ? discretize_seaway(spec.seaway, *band) : discretize_seaway(spec.seaway);
      m.harmonics =
          ship_response(waves, rao_function(sea_state_ship(ship, waves, spec.seaway.speed_m_s)),
                        spec.seaway.speed_m_s);
      m.source = std::make_shared<HarmonicSource>(m.harmonics, spec.node_interval_s);
      break;
    }
    case MotionKind::sinusoidal:
      m.harmonics = sinusoidal_motion(spec.sinusoids);
      m.source = std::make_shared<HarmonicSource>(m.harmonics, spec.node_interval_s);
      break;
    case MotionKind::measured:
      m.source = std::make_shared<SampledSource>(std::move(measured.t), std::move(measured.dofs),
                                                 std::move(measured.wave));
      break;
  }
  return m;
}

}  // namespace dicamp::core
