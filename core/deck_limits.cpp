#include "core/deck_limits.hpp"

#include <cmath>

namespace dicamp::core {
namespace {

double margin_of(const QuasiStaticSample& s, DeckLimitMode mode) {
  switch (mode) {
    case DeckLimitMode::pitchback:
      return s.pitchback_margin_rad;
    case DeckLimitMode::slide:
      return s.slide_margin;
    case DeckLimitMode::turnover:
      break;
  }
  return s.turnover_margin_rad;
}

double margin_at(const QuasiStaticParams& p, const FootprintGeometry& g,
                 const QuasiStaticOperation& op, double direction_rad, double t,
                 DeckLimitMode mode) {
  const MotionSample m = static_deck(t * std::cos(direction_rad), t * std::sin(direction_rad));
  return margin_of(quasistatic_sample(p, g, op, m), mode);
}

}  // namespace

std::string_view mode_name(DeckLimitMode m) {
  switch (m) {
    case DeckLimitMode::pitchback:
      return "pitchback";
    case DeckLimitMode::slide:
      return "slide";
    case DeckLimitMode::turnover:
      break;
  }
  return "turnover";
}

MotionSample static_deck(double roll_rad, double pitch_rad) {
  MotionSample m;
  m.q[kRoll] = roll_rad;
  m.q[kPitch] = pitch_rad;
  return m;
}

DeckLimit mode_limit(const QuasiStaticParams& p, const FootprintGeometry& g,
                     const QuasiStaticOperation& op, double direction_rad, DeckLimitMode mode) {
  DeckLimit r;
  r.mode = mode;
  auto margin = [&](double t) { return margin_at(p, g, op, direction_rad, t, mode); };
  if (margin(0.0) <= 0.0) {  // the wind alone already overturns or slides it on a level deck
    r.angle_rad = 0.0;
    r.found = true;
    return r;
  }
  // The margins are smooth in t: the first scan step that crosses zero brackets the limit
  // (a crossing and a re-crossing within one 0.25 deg step is not resolved).
  double lo = 0.0;
  for (double hi = kDeckLimitScanStepRad; lo < kDeckLimitMaxRad; hi += kDeckLimitScanStepRad) {
    hi = std::min(hi, kDeckLimitMaxRad);
    if (margin(hi) <= 0.0) {
      while (hi - lo > 1e-9) {
        const double mid = 0.5 * (lo + hi);
        (margin(mid) <= 0.0 ? hi : lo) = mid;
      }
      r.angle_rad = hi;
      r.found = true;
      return r;
    }
    lo = hi;
  }
  return r;
}

DeckLimit deck_limit(const QuasiStaticParams& p, const FootprintGeometry& g,
                     const QuasiStaticOperation& op, double direction_rad) {
  DeckLimit best;
  for (DeckLimitMode m : kDeckLimitModes) {
    const DeckLimit l = mode_limit(p, g, op, direction_rad, m);
    if (l.found && (!best.found || l.angle_rad < best.angle_rad)) best = l;
  }
  return best;
}

DeckLimitSet deck_limit_set(const QuasiStaticParams& p, const QuasiStaticOperation& op) {
  const FootprintGeometry g = footprint_geometry(p);
  DeckLimitSet s;
  for (int r = 0; r < 4; ++r) {
    for (int m = 0; m < 3; ++m)
      s.per_mode[r][m] = mode_limit(p, g, op, kDeckLimitRays[r], kDeckLimitModes[m]);
    DeckLimit best;
    for (const DeckLimit& l : s.per_mode[r])
      if (l.found && (!best.found || l.angle_rad < best.angle_rad)) best = l;
    s.governing[r] = best;
  }
  return s;
}

std::vector<DeckLimit> deck_limit_boundary(const QuasiStaticParams& p,
                                           const QuasiStaticOperation& op, int n) {
  const FootprintGeometry g = footprint_geometry(p);
  std::vector<DeckLimit> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k) out.push_back(deck_limit(p, g, op, 2.0 * kPi * k / n));
  return out;
}

}  // namespace dicamp::core
