// Deck-motion limits from the quasi-static DI check ([FERRIER12] eqs 4-15, core/quasistatic.hpp):
// the static deck inclinations (ship roll and pitch, no motion) at which turnover, pitchback or
// slide begins for an aircraft configuration standing on the deck, in a steady relative wind.
// These are the "static deck limits of ship roll and pitch" of a SHOL ([FERRIER12], the
// securing configuration's load factors at a still, inclined deck).
//
// Method: a static deck at roll phi and pitch theta is a MotionSample with q = (0, 0, 0, phi,
// theta, 0) and no rates, so the load at the CG is gravity alone, m R_ES^T g, and the wind is
// that of the operation (steady, relative to the ship). Along a ray of the roll-pitch plane,
// (phi, theta) = t (cos a, sin a), the limit of a mode is the smallest t >= 0 at which its margin
// from quasistatic_sample reaches zero: scanned in kDeckLimitScanStepRad steps up to
// kDeckLimitMaxRad (just below 90 deg), then bisected to 1e-9 rad. Pure roll is a = 0 (starboard
// down) and pi (port down), pure pitch a = pi/2 (bow up: pitchback over the mains) and -pi/2 (bow
// down). The combined roll-pitch boundary is the ray limit for a fan of angles a.
//
// Hand values (tests/unit/test_deck_limits.cpp): without wind, a footprint edge parallel to the
// centreline at a lateral distance b from the CG gives a roll limit atan(b / h); the slide limit
// is atan(mu) whatever the footprint; pitchback begins at atan(PBD / h). A lateral wind force
// F_w at the centre of pressure h_cp shifts the roll limit to atan(b / h) +- asin(F_w h_cp /
// (W sqrt(h^2 + b^2))) (the moment balance about the tip line) and the slide limit to
// atan(mu) +- asin((F_w / W) / sqrt(1 + mu^2)).
//
// The limits do not depend on where the aircraft stands (a still deck has no accelerations);
// its yaw on the deck matters (the footprint turns with it), and the wind's direction does.
#pragma once

#include <string_view>
#include <vector>

#include "core/param.hpp"
#include "core/quasistatic.hpp"

namespace dicamp::core {

inline constexpr double kDeckLimitScanStepRad = 0.25 * kPi / 180.0;
// The scan stops just short of 90 deg: on a deck on its side the load no longer presses the
// aircraft onto it, and every margin is negative by the quasi-static check's convention (a
// lift-off), which is no limit of a mode.
inline constexpr double kDeckLimitMaxRad = 0.5 * kPi * (1.0 - 1e-6);

enum class DeckLimitMode { turnover, pitchback, slide };
inline constexpr DeckLimitMode kDeckLimitModes[] = {DeckLimitMode::turnover,
                                                    DeckLimitMode::pitchback, DeckLimitMode::slide};
std::string_view mode_name(DeckLimitMode m);

// The limit along one ray: t (rad) and the mode that reaches zero first. `found` false: no
// mode reaches zero below kDeckLimitMaxRad (t is then kDeckLimitMaxRad).
struct DeckLimit {
  double angle_rad = kDeckLimitMaxRad;
  DeckLimitMode mode = DeckLimitMode::turnover;
  bool found = false;
};

// The static deck pose (roll, pitch) as a motion sample.
MotionSample static_deck(double roll_rad, double pitch_rad);

// The limit of one mode along the ray `direction_rad` of the roll-pitch plane. `geometry` must
// be footprint_geometry(p); `op` gives the yaw on the deck and the wind.
DeckLimit mode_limit(const QuasiStaticParams& p, const FootprintGeometry& geometry,
                     const QuasiStaticOperation& op, double direction_rad, DeckLimitMode mode);

// The governing limit along a ray: the smallest over the three modes.
DeckLimit deck_limit(const QuasiStaticParams& p, const FootprintGeometry& geometry,
                     const QuasiStaticOperation& op, double direction_rad);

// Pure roll and pitch limits, per mode and governing, for one wind.
struct DeckLimitSet {
  // [ray][mode]: rays starboard down, port down, bow up, bow down; modes as kDeckLimitModes.
  DeckLimit per_mode[4][3];
  DeckLimit governing[4];
};
inline constexpr double kDeckLimitRays[4] = {0.0, kPi, 0.5 * kPi, -0.5 * kPi};
inline constexpr std::string_view kDeckLimitRayNames[4] = {"roll_stbd", "roll_port", "pitch_up",
                                                           "pitch_down"};

DeckLimitSet deck_limit_set(const QuasiStaticParams& p, const QuasiStaticOperation& op);

// The combined boundary: deck_limit for `n` rays a = 2 pi k / n, k = 0..n-1.
std::vector<DeckLimit> deck_limit_boundary(const QuasiStaticParams& p,
                                           const QuasiStaticOperation& op, int n);

// The wind grid of `dicamp quasistatic --limits` (its flags): relative wind speeds 0, step, ...
// up to max, directions every dir step from 0 (the last below 360), and the rays of the
// combined boundary. Kept in the flags' units, kn and deg.
struct DeckLimitInputs {
  double limits_wind_max_kn = 50.0;
  double limits_wind_step_kn = 10.0;
  double limits_dir_step_deg = 30.0;
  int limits_rays = 72;
};

template <class V>
void describe(V& v, DeckLimitInputs& d) {
  v.number({"limits_wind_max_kn", "--limits: largest relative wind speed of the grid",
            Rule::range(0.0, 150.0), false, KeyUnit::si},
           d.limits_wind_max_kn);
  v.number({"limits_wind_step_kn", "--limits: relative wind speed step", Rule::range(0.1, 150.0),
            false, KeyUnit::si},
           d.limits_wind_step_kn);
  v.number({"limits_dir_step_deg", "--limits: relative wind direction step (from the bow)",
            Rule::range(1.0, 360.0), false, KeyUnit::si},
           d.limits_dir_step_deg);
  v.integer(
      {"limits_rays", "--limits: rays of the combined roll-pitch boundary", Rule::range(4, 3600)},
      d.limits_rays);
}

}  // namespace dicamp::core
