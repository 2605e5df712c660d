#include "postproc/wind_over_deck.hpp"

#include <cmath>
#include <numbers>

namespace dicamp::postproc {
namespace {

double wrap_deg(double a) {
  const double w = a - 360.0 * std::floor(a / 360.0);
  return w >= 360.0 ? 0.0 : w;  // -1e-17 wraps to 360 - 1e-17, which rounds to 360
}

}  // namespace

RelativeWind relative_wind(double true_speed, double true_from_deg, double ship_speed) {
  const double a = true_from_deg * std::numbers::pi / 180.0;
  const double x = true_speed * std::cos(a) + ship_speed, y = true_speed * std::sin(a);
  RelativeWind r;
  r.speed = std::hypot(x, y);
  // Calm over the deck (a tail wind as fast as the ship): no direction; 0 rather than the
  // rounding noise of atan2 on two tiny components.
  const double scale = std::abs(true_speed) + std::abs(ship_speed);
  r.from_deg =
      r.speed <= 1e-12 * scale ? 0.0 : wrap_deg(std::atan2(y, x) * 180.0 / std::numbers::pi);
  return r;
}

double wind_from_bow_deg(double true_from_compass_deg, double ship_heading_compass_deg) {
  return wrap_deg(true_from_compass_deg - ship_heading_compass_deg);
}

}  // namespace dicamp::postproc
