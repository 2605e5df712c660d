// Relative wind over the deck: the wind a ship-borne observer (and the aircraft on the deck)
// feels, from the true wind and the ship's own motion through the air (the "apparent wind" of
// [BOWDITCH], the wind triangle). Pure function, no units beyond "the same speed unit
// in and out" and degrees.
//
// Convention (README "Post-processing", the frame of core/simulation's air velocity): ship axes
// x forward, y to starboard; a direction is where the wind blows FROM, relative to the bow,
// positive from starboard (0 = on the bow, 90 = from starboard, 180 = from astern). The true
// wind blowing from theta_t at V_t moves the air at -V_t (cos theta_t, sin theta_t) over the
// ground; the ship moving ahead at U adds -U x in its own frame, so the relative wind comes from
// the vector (V_t cos theta_t + U, V_t sin theta_t):
//     V_r = sqrt(V_t^2 + U^2 + 2 V_t U cos theta_t),
//     theta_r = atan2(V_t sin theta_t, V_t cos theta_t + U)   (wrapped into [0, 360)).
// (The quasi-static check and the dynamic model form the same vector from the case's [wind]
// and the ship's speed: cli_quasistatic's wind_from_flags, core/simulation.cpp.)
#pragma once

namespace dicamp::postproc {

struct RelativeWind {
  double speed = 0.0;     // in the unit of the inputs (kn in post)
  double from_deg = 0.0;  // [0, 360); 0 when the relative wind is calm (no direction)
};

// true_from_deg: the true wind's direction relative to the bow (any angle, wrapped);
// ship_speed: through the water (negative: going astern).
RelativeWind relative_wind(double true_speed, double true_from_deg, double ship_speed);

// The true wind's direction relative to the bow from compass directions: the direction it
// blows from and the ship's heading (both clockwise from north), wrapped into [0, 360).
double wind_from_bow_deg(double true_from_compass_deg, double ship_heading_compass_deg);

}  // namespace dicamp::postproc
