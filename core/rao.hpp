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

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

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
  double length_m = 109.0;  // length between perpendiculars
  double beam_m = 14.8;     // moulded beam
  double draught_m = 4.1;
  double block_coefficient = 0.472;
  double waterplane_coefficient = 0.0;  // 0: estimated as (1 + 2 Cb)/3
  double gm_m = 1.1;                    // transverse metacentric height
  // Roll inertia: dry radius of gyration about G (0: 0.38 B, the middle of the 0.35-0.40 B that
  // frigates and destroyers have, [LEWIS89] ch. VIII) and added inertia as a fraction of the dry
  // inertia ([BHATTA78] 10-30 %). A given roll_period_s overrides both (inertia from the period).
  double roll_gyradius_m = 0.0;
  double roll_added_inertia_ratio = 0.2;
  double roll_period_s = 0.0;  // 0: from GM and the inertia above
  // Viscous roll damping (bilge keels, appendages, eddies, skin friction) beyond the potential
  // radiation damping: a linear part as a fraction of critical, and a quadratic coefficient B2
  // (moment B2 |p| p, N m s^2) that linearise_roll_damping() turns into an equivalent linear
  // coefficient for each sea state. Ikeda's lift damping adds the forward-speed effect.
  double roll_damping_ratio = 0.08;
  double roll_quadratic_damping = 0.0;  // N m s^2
  bool roll_lift_damping = true;
  double roll_aft_beam_ratio = 0.0;  // Jensen's kappa in [0, Cwp]; 0: Cwp (uniform section)
  // Set by linearise_roll_damping() for one sea state: sqrt(8/pi) B2 sigma(roll rate), N m s.
  // Not a ship-file key.
  double roll_linearised_damping = 0.0;
};

std::optional<std::string> validate(const HullParams& h);

// The ship file's [hull] keys (core/param.hpp); rao_file and its options are read by the ship
// reader. Dimensions are required (the initialisers are the reference frigate's, for code).
template <class V>
void describe(V& v, HullParams& h) {
  v.number({"length_m", "length between perpendiculars", ranges::hull_length_m(), kRequired},
           h.length_m);
  v.number({"beam_m", "moulded beam", ranges::hull_beam_m(), kRequired}, h.beam_m);
  v.number({"draught_m", "draught at the design waterline", ranges::hull_draught_m(), kRequired},
           h.draught_m);
  v.number({"block_coefficient", "Cb, checked against ship.displacement_t (5 %)",
            Rule::range(0.3, 1.0), kRequired},
           h.block_coefficient);
  v.number(
      {"waterplane_coefficient", "Cwp (0: estimated as (1 + 2 Cb) / 3)", Rule::range(0.0, 1.0)},
      h.waterplane_coefficient);
  v.number({"gm_m", "transverse metacentric height", ranges::gm_m(), kRequired}, h.gm_m);
  v.number({"roll_damping_ratio", "linear viscous roll damping as a fraction of critical",
            Rule::range(0.0, 0.99)},
           h.roll_damping_ratio);
  v.number({"roll_period_s", "natural roll period (0: from GM and the inertia)",
            Rule::range(0.0, 100.0)},
           h.roll_period_s);
  v.number({"roll_gyradius_m", "dry roll radius of gyration about G (0: 0.38 B)",
            Rule::range(0.0, 200.0)},
           h.roll_gyradius_m);
  v.number({"roll_added_inertia_ratio", "added roll inertia as a fraction of the dry inertia",
            Rule::range(0.0, 1.0)},
           h.roll_added_inertia_ratio);
  v.number({"roll_quadratic_damping_nms2", "quadratic roll damping B2 (moment B2 |p| p)",
            Rule::range(0.0, 1e15)},
           h.roll_quadratic_damping);
  v.flag({"roll_lift_damping", "Ikeda's lift damping at forward speed"}, h.roll_lift_damping);
  v.number({"roll_aft_beam_ratio", "Jensen's kappa in [0, Cwp] (0: Cwp, a uniform section)",
            Rule::range(0.0, 1.0)},
           h.roll_aft_beam_ratio);
}
double roll_natural_period(const HullParams& h);

// The single-DOF roll oscillator of the parametric hull about G, at ship speed U:
// (I + A) p'' + B(we) p' + C p = M(w, heading). Radiation damping depends on the encounter
// frequency; the viscous, lift and linearised parts do not.
struct RollOscillator {
  double inertia = 0.0;          // dry + added, kg m^2
  double stiffness = 0.0;        // rho g V GM, N m/rad
  double viscous_damping = 0.0;  // linear viscous + lift + linearised quadratic, N m s
};
RollOscillator roll_oscillator(const HullParams& h, double speed_m_s);
double roll_radiation_damping(const HullParams& h, double omega_e);  // N m s
double roll_lift_damping(const HullParams& h, double speed_m_s);     // N m s
// Total damping as a fraction of critical, 2 sqrt((I + A) C), at encounter frequency we.
double roll_damping_ratio_at(const HullParams& h, double omega_e, double speed_m_s);
// The parametric hull form: at u = 2x/L in [-1, 1] the waterline beam B (1 - |u|^nw) and the
// sectional area Cm B T (1 - |u|^np), with nw = Cw / (1 - Cw) and np = Cp / (1 - Cp) so that they
// integrate to the waterplane area and the displacement; a section is a box of that beam and
// area (its draught at most T).
struct HullSection {
  double beam_m = 0.0, draught_m = 0.0;
};
HullSection hull_section(const HullParams& h, double u);
// The hull form's strips along its length (midpoint rule over u = 2x/L in [0, 1], the hull being
// symmetric fore and aft): 48 strips resolve waves down to ~L/6 along the hull to 1e-3 of the
// long-wave moment (checked against 480). They depend on the hull alone: a record's RAOs find
// them once (rao_function, core/ship_model.hpp) instead of 190 times per wave component; the
// overloads taking them give the same bits as those that find them.
inline constexpr int kHullStrips = 48;
struct HullStrips {
  std::array<HullSection, kHullStrips> section{};
  double zg = 0.0;  // depth of G below the waterline that gives the strips the ship's GM
};
HullStrips hull_strips(const HullParams& h);
RollOscillator roll_oscillator(const HullParams& h, const HullStrips& strips, double speed_m_s);
double roll_lift_damping(const HullParams& h, const HullStrips& strips, double speed_m_s);
// Roll exciting moment per unit wave amplitude divided by (C k sin(heading)): the effective
// wave-slope factor (Froude-Krylov pressure on the strips of the hull form about G), -> 1 for
// long waves.
double roll_effective_slope(const HullParams& h, double omega, double heading_rad);
double roll_effective_slope(const HullParams& h, const HullStrips& strips, double omega,
                            double heading_rad);

// Closed-form RAOs. Heave and pitch: Jensen, Mansour & Olsen [JENSEN04]. Roll: the oscillator
// above, excited at the WAVE frequency by the Froude-Krylov moment and responding at the
// ENCOUNTER frequency (README "Parametric roll"). Surge, sway, yaw: long-wave Froude-Krylov
// (water-particle) estimates with length averaging.
Rao6 parametric_rao(const HullParams& h, double omega, double heading_rad, double speed_m_s);
Rao6 parametric_rao(const HullParams& h, const HullStrips& strips, double omega, double heading_rad,
                    double speed_m_s);

struct WaveComponent;
// Statistical (Gaussian) linearisation of the quadratic roll damping for one sea state: iterates
// B_eq = sqrt(8/pi) B2 sigma(p') with sigma from the given wave components through the RAO, to a
// relative change below 1e-8 (at most 100 iterations; a fixed point exists because sigma falls
// as B_eq grows). Returns h with roll_linearised_damping set; h unchanged when B2 = 0.
HullParams linearise_roll_damping(HullParams h, const std::vector<WaveComponent>& waves,
                                  double speed_m_s);

}  // namespace dicamp::core
