// Response amplitude operators: complex motion per unit wave amplitude, for the six ship DOFs,
// as functions of wave frequency, wave heading and ship speed.
//
// Conventions (README "Seaway and ship motion"):
// - wave elevation zeta (up positive) at the ship reference point: zeta = Re{a e^{i(we t + eps)}};
// - DOF j responds as x_j = Re{H_j a e^{i(we t + eps)}}: |H_j| amplitude per metre of wave
//   amplitude (m/m, rad/m), arg(H_j) phase lead over the wave elevation at the reference point;
// - heading 0 = head seas (waves from the bow), 90 = from starboard, 180 = following.
// - heave is positive DOWN (z down), roll starboard down, pitch bow up, yaw bow to starboard.
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace dicamp::core {

using Complex = std::complex<double>;
using Rao6 = std::array<Complex, 6>;

// Encounter frequency for a ship at speed U (m/s) in waves of frequency omega from `heading`
// (0 = head seas): we = omega + omega^2 U cos(heading) / g, which is the classical
// we = omega - omega^2 U cos(mu) / g with mu = 180 deg - heading. Signed: negative in
// following seas when the ship overtakes the waves.
double encounter_frequency(double omega, double speed_m_s, double heading_rad);
double wave_number(double omega);  // deep water: k = omega^2 / g

// Tabulated RAOs (from CSV). Values are stored [speed][heading][omega][dof].
struct RaoTable {
  std::vector<double> omega;    // rad/s, strictly increasing
  std::vector<double> heading;  // rad, strictly increasing, within [0, 2 pi]
  std::vector<double> speed;    // m/s, strictly increasing (one level = speed-independent)
  std::vector<Complex> values;
  // Headings cover only 0..180 deg: heading h in (180, 360) uses 360 - h with sway, roll and
  // yaw sign-reversed (port/starboard symmetry of the hull).
  bool starboard_only = true;

  const Complex& at(std::size_t is, std::size_t ih, std::size_t iw, int dof) const {
    return values[((is * heading.size() + ih) * omega.size() + iw) * 6 + dof];
  }
  Complex& at(std::size_t is, std::size_t ih, std::size_t iw, int dof) {
    return values[((is * heading.size() + ih) * omega.size() + iw) * 6 + dof];
  }
};

std::optional<std::string> validate(const RaoTable& t);

// Linear interpolation in frequency, heading and speed of amplitude and (shortest-arc) phase,
// which keeps amplitude exact where a DOF changes phase quickly; outside the frequency range
// the end values hold; speeds are clamped to the table range.
Rao6 interpolate(const RaoTable& t, double omega, double heading_rad, double speed_m_s);

// Main particulars for the parametric monohull model.
struct HullParams {
  double length_m = 109.0;             // length between perpendiculars
  double beam_m = 14.8;                // moulded beam
  double draught_m = 4.1;
  double block_coefficient = 0.472;
  double waterplane_coefficient = 0.0;  // 0: estimated as (1 + 2 Cb)/3
  double gm_m = 1.1;                    // transverse metacentric height
  double roll_damping_ratio = 0.08;     // added viscous roll damping / critical (bilge keels...)
  double roll_period_s = 0.0;           // 0: IMO A.685 estimate 2 f B / sqrt(GM)
  double roll_aft_beam_ratio = 0.0;     // Jensen's kappa in [0, Cwp]; 0: Cwp (uniform section)
};

std::optional<std::string> validate(const HullParams& h);
double roll_natural_period(const HullParams& h);

// Closed-form RAOs of Jensen, Mansour & Olsen (2004, Ocean Eng. 31:61-85) for heave, pitch and
// roll; surge, sway and yaw from long-wave Froude-Krylov (water-particle) estimates with the same
// length-averaging. Phases: heave and pitch from the damped-oscillator form of Jensen's
// expressions, roll from a single-DOF oscillator driven in phase with the wave slope.
Rao6 parametric_rao(const HullParams& h, double omega, double heading_rad, double speed_m_s);

}  // namespace dicamp::core
