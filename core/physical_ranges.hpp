// Physical ranges of the numeric keys of the aircraft, ship and case files (README "Ranges"),
// used by the parameter descriptions (core/param.hpp) and the campaign readers.
// A value outside its range is bad input (exit 2, "file:line: key = v: must be in [lo, hi]"),
// said once when the file is read (plan time for a campaign), instead of every case diverging
// at t = 0 or running for ever. The bounds are deliberately wide: they hold every aircraft that
// can land on a ship and every ship it can land on, with margin, and stop only values no such
// system can have (1e308, 9.2e18 N/m), which otherwise overflow the model or shrink the step to
// nothing. NaN and +-inf are rejected by the reader for every number.
//
// Units are those of the key names. Each bound states its reason.
#pragma once

#include "core/param.hpp"

namespace dicamp::core::ranges {

// (lo, hi]: strictly positive quantities with an upper bound.
inline Rule positive_up_to(double hi) { return {.min = 0.0, .max = hi, .min_exclusive = true}; }

// ---- mass and inertia ----------------------------------------------------------------------
// 1 kg (a model UAV) to 100 t (twice the heaviest ship-borne helicopter, the CH-53K at 39 t).
inline Rule mass_kg() { return Rule::range(1.0, 1e5); }
// Unsprung mass of one station: up to 10 t (a tenth of the heaviest aircraft).
inline Rule unsprung_mass_kg() { return positive_up_to(1e4); }
// Moments of inertia: 100 t at a 10 m radius of gyration is 1e7 kg m^2.
inline Rule inertia_kg_m2() { return positive_up_to(1e7); }
// Products of inertia: bounded by the moments.
inline Rule product_of_inertia_kg_m2() { return Rule::range(-1e7, 1e7); }

// ---- geometry ------------------------------------------------------------------------------
// Aircraft points from the CG (gear, probe, rotor hub, centre of pressure, named points): an
// aircraft is smaller than 100 m.
inline Rule aircraft_coordinate_m() { return Rule::range(-100.0, 100.0); }
// Ship points from the ship's reference point (landing spot, deck points, objects, positions):
// a ship is shorter than 500 m.
inline Rule ship_coordinate_m() { return Rule::range(-500.0, 500.0); }
// A direction (normalised by the reader): components bounded so that the norm cannot overflow.
inline Rule direction_component() { return Rule::range(-1e3, 1e3); }
// Gear lengths (leg, arm, stroke, wheel spacing, max deflection): landing gear is under 10 m.
inline Rule gear_length_m() { return positive_up_to(10.0); }
inline Rule gear_length_or_zero_m() { return Rule::range(0.0, 10.0); }
// Oleo stroke per radian of a trailing arm: a 10 m arm at most.
inline Rule stroke_per_rad_m() { return positive_up_to(10.0); }
// Start of a stiffness stage (stroke or tire deflection): within a 10 m gear.
inline Rule stage_start_m() { return Rule::range(0.0, 10.0); }
// Smoothing lengths (oleo transition, tire damping ramp): up to 1 m.
inline Rule smoothing_m() { return positive_up_to(1.0); }
// Tire radius: 5 cm (a model wheel) to 5 m (larger than any aircraft wheel).
inline Rule tire_radius_m() { return Rule::range(0.05, 5.0); }

// Static stability: seen from above (aircraft level, gear at full extension) the CG must lie
// inside the footprint of the wheels by at least tan(5 deg) times its height above their
// contact points: a static turnover angle of 5 deg or more. Ship-borne aircraft have 20-35 deg;
// below 5 deg an aircraft tips over when the deck heels that far (a frigate in sea state 3).
// (A main gear's y set to 0 left the CG 4 cm inside, 1.3 deg: the case turned over in its
// ramp-in and ended "diverged", exit 1.)
inline constexpr double kMinStaticTurnoverAngle_deg = 5.0;

// ---- gas spring ----------------------------------------------------------------------------
// Piston area up to 1 m^2 (a 1.1 m diameter piston), gas volume up to 10 m^3.
inline Rule piston_area_m2() { return positive_up_to(1.0); }
inline Rule gas_volume_m3() { return positive_up_to(10.0); }
// Pre-charge up to 1e8 Pa (1000 bar: above any oleo, 100-200 bar typical).
inline Rule pressure_pa() { return positive_up_to(1e8); }
// Atmospheric pressure: 0 (vacuum) to 2 bar.
inline Rule atmospheric_pressure_pa() { return Rule::range(0.0, 2e5); }

// ---- stiffness, damping, force -------------------------------------------------------------
// Linear stiffness up to 1e10 N/m (a steel bar of 1 m^2 section and 20 m length): stiffer
// elements only shrink the explicit integrator's step (9.2e18 N/m ran for ever).
inline Rule stiffness_n_m() { return positive_up_to(1e10); }
// A stop that may be absent (0): the oleo's bottoming stiffness in closed-form validations.
inline Rule stiffness_or_zero_n_m() { return Rule::range(0.0, 1e10); }
// Progressive tire terms: at 1 cm of deflection they may add up to 1e10 N/m.
inline Rule stiffness_n_m2() { return Rule::range(-1e12, 1e12); }
inline Rule stiffness_n_m3() { return Rule::range(-1e14, 1e14); }
// Viscous damping up to 1e9 N s/m (and the orifice coefficient, N (s/m)^n, alike): 1e308 ran
// for ever.
inline Rule damping_n_s_m() { return Rule::range(0.0, 1e9); }
// Forces (relief crack force, seal friction, preload, pretension, limits): up to 1e8 N (10,000 t).
inline Rule force_n() { return positive_up_to(1e8); }
inline Rule force_or_zero_n() { return Rule::range(0.0, 1e8); }
// Stroke velocity where a damping stage starts: up to 100 m/s (gear impacts are below 10 m/s).
inline Rule stroke_speed_m_s() { return Rule::range(0.0, 100.0); }
// Friction decay (1/velocity scale): up to 1e6 s/m (a 1 um/s velocity scale).
inline Rule friction_decay_s_m() { return positive_up_to(1e6); }

// ---- aerodynamics --------------------------------------------------------------------------
inline Rule area_m2() { return Rule::range(0.0, 1e4); }  // a 100 m x 100 m plate
inline Rule drag_coefficient() { return Rule::range(0.0, 10.0); }
inline Rule wind_speed_kn() { return positive_up_to(200.0); }  // above any hurricane
// Attitude limits (roll, pitch, turnover): at most half a turn.
inline Rule attitude_limit_deg() { return Rule::range(0.0, 180.0); }

// ---- ship ----------------------------------------------------------------------------------
inline Rule displacement_t() { return Rule::range(0.0, 1e6); }  // above the largest tankers
inline Rule hull_length_m() { return positive_up_to(500.0); }
inline Rule hull_beam_m() { return positive_up_to(100.0); }
inline Rule hull_draught_m() { return positive_up_to(50.0); }
inline Rule gm_m() { return positive_up_to(50.0); }

// ---- RAO tables (CSV columns, in the column's own unit; rad columns scale the deg bounds) ----
// Wave frequency: up to 100 rad/s. Full-scale tables end near 3 rad/s, model-scale ones (the
// Wigley hull of tests/data, 1:~50) at 7 rad/s; 1e308 rad/s was accepted before.
inline Rule rao_omega_rad_s() { return positive_up_to(100.0); }
// Forward speed: up to 60 kn (hull.rao_speed_kn's bound; the fastest naval ships make 40 kn).
inline Rule rao_speed_kn() { return Rule::range(0.0, 60.0); }
// Translation per metre of wave amplitude (a ratio, the same at any scale): 1 in long waves, a
// few at resonance; 100 is far above. 1e308 m/m diverged the case at t = 0 (exit 1).
inline Rule rao_translation_m_per_m() { return Rule::range(0.0, 100.0); }
// Rotation per metre of wave amplitude: it grows with the wave slope, so model-scale tables
// reach hundreds of deg/m (the Wigley hull: 216 deg/m); 1e4 deg/m holds a 1:100 model.
inline Rule rao_rotation_deg_per_m() { return Rule::range(0.0, 1e4); }
// Phase: within ten turns either way (tables give +-180 or 0-360 deg, unwrapped ones a few
// turns); beyond, it is a wrong unit or column, and the phase of 1e308 deg means nothing.
inline Rule rao_phase_deg() { return Rule::range(-3600.0, 3600.0); }

// ---- case ----------------------------------------------------------------------------------
// Simulated duration: up to 1e6 s (11.6 days; a case is minutes). 1e308 ran for ever.
inline Rule duration_s() { return positive_up_to(1e6); }
// Ramp-in: up to 1e4 s (a ramp is tens of seconds).
inline Rule ramp_s() { return Rule::range(0.0, 1e4); }
// Time constants (thrust decay): up to 1e4 s.
inline Rule time_constant_s() { return positive_up_to(1e4); }
// Significant wave height: up to 30 m (above the highest measured sea state).
inline Rule wave_height_m() { return positive_up_to(30.0); }
// Wave periods: up to 100 s (swell is below 30 s; the lower end is the omega check's).
inline Rule wave_period_s() { return positive_up_to(100.0); }
// JONSWAP spectral widths.
inline Rule spectral_width() { return positive_up_to(1.0); }
// Spreading exponent: up to 1000 (a long-crested sea).
inline Rule spreading_s() { return Rule::range(0.0, 1e3); }
// Prescribed sinusoidal motion: amplitude up to 100 m or 90 deg, period from 0.2 s (the
// shortest ship-motion wave, kMaxWaveOmega) to 1e4 s.
inline Rule motion_amplitude_m() { return Rule::range(-100.0, 100.0); }
inline Rule motion_amplitude_deg() { return Rule::range(-90.0, 90.0); }
inline Rule motion_period_s() { return Rule::range(0.2, 1e4); }
inline Rule phase_deg() { return Rule::range(-360.0, 360.0); }
// CG offset of an operation: within 10 m of the file's CG.
inline Rule cg_offset_m() { return Rule::range(-10.0, 10.0); }
// Landing start height: up to 100 m above the deck.
inline Rule height_m() { return Rule::range(0.0, 100.0); }
// Slide threshold, lashing slack, peak window.
inline Rule slide_threshold_m() { return positive_up_to(100.0); }
inline Rule slack_m() { return Rule::range(0.0, 100.0); }
inline Rule peak_window_s() { return Rule::range(0.0, 1e6); }

// ---- campaign -----------------------------------------------------------------------------
// Embarked on-deck cycles a year: up to 1e6 (one every 30 s, day and night; a busy ship has
// thousands). Over the design life: up to 1e9 (1e6 a year for a thousand years).
inline Rule cycles_per_year() { return positive_up_to(1e6); }
inline Rule design_life_cycles() { return positive_up_to(1e9); }
// Time of an operating phase per on-deck cycle: up to 1e7 s (115 days on deck per cycle).
inline Rule phase_time_s() { return positive_up_to(1e7); }
// A channel value in its SI unit (limits, derived-channel factors and offsets): no channel of
// the model reaches 1e15 (forces are below 1e9 N, stresses below 1e12 Pa, lengths below 1e3 m).
// A wider value is a typo, or a limit meant to be off, which is written by leaving it out.
inline Rule channel_value() { return Rule::range(-1e15, 1e15); }
inline Rule channel_magnitude() { return Rule::range(0.0, 1e15); }
inline Rule duration_or_zero_s() { return Rule::range(0.0, 1e6); }

// ---- post (S-N curves, hotspots, envelopes) -------------------------------------------------
// Stresses up to 1e12 Pa (1000 GPa: above the strength of any engineering material).
inline Rule stress_pa() { return positive_up_to(1e12); }
inline Rule stress_or_zero_pa() { return Rule::range(0.0, 1e12); }
inline Rule stress_offset_pa() { return Rule::range(-1e12, 1e12); }
// Cycle counts on an S-N curve: 1 to 1e15 (beyond any gigacycle test).
inline Rule sn_cycles() { return Rule::range(1.0, 1e15); }
inline Rule sn_cycles_or_zero() { return Rule::range(0.0, 1e15); }
// S-N slopes (Basquin exponents): up to 100 (steel 3-20; above 100 the curve is flat).
inline Rule sn_slope() { return positive_up_to(100.0); }
// Stress per channel unit (Pa per N, per Pa, per m): up to 1e12 either sign.
inline Rule stress_factor() { return Rule::range(-1e12, 1e12); }
// Fatigue modifiers (surface, size, ... factors) and the life reduction: up to 1000.
inline Rule fatigue_factor() { return positive_up_to(1e3); }

// ---- solver --------------------------------------------------------------------------------
inline Rule h_initial_s() { return positive_up_to(1.0); }
inline Rule h_min_s() { return Rule::range(1e-15, 1.0); }
inline Rule h_max_s() { return positive_up_to(10.0); }
// rk4's step: at least 1 us (finer steps only take longer), at most 1 s.
inline Rule rk4_step_s() { return Rule::range(1e-6, 1.0); }
// Time budget of one case (wall clock): up to 1e6 s.
inline Rule max_wall_s() { return positive_up_to(1e6); }
// Step budget: -1 (unlimited) or 1 .. 1e12 attempted steps.
inline Rule max_steps() { return Rule::range(-1.0, 1e12); }

}  // namespace dicamp::core::ranges
