// Landing-period designator ([FERRIER12], "LPD" / energy index).
//
// The index dicamp defines (README "Landing-period index"): for each deck-motion quantity x with
// limit L and mean zero-crossing frequency w = std(dx/dt) / std(x) over the record,
//     e_x(t) = (x^2 + (dx/dt)^2 / w^2) / L^2,
// the squared amplitude of the oscillation x is in at t, as a fraction of its limit squared
// (for a pure sinusoid of amplitude A it is the constant (A/L)^2: phase-free, smooth). The
// quantities are roll and pitch of the ship and the vertical velocity of the landing spot
//     EI(t) = max(e_roll, e_pitch, e_heave_rate).
// EI <= 1 means every quantity oscillates within its limit. A quiescent window is an interval
// where EI stays at or below the threshold for at least the minimum duration.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace dicamp::core {

struct EnergyIndexParams {
  double roll_limit_rad = 0.0436;     // 2.5 deg
  double pitch_limit_rad = 0.0262;    // 1.5 deg
  double heave_rate_limit_m_s = 1.0;  // landing-spot vertical velocity
  double threshold = 1.0;
  double min_window_s = 30.0;
};

std::optional<std::string> validate(const EnergyIndexParams& p);

// All spans share the uniform time base t (seconds). The *_acc series are the derivatives of
// the *_rate series (heave: vertical acceleration of the landing spot).
std::vector<double> energy_index(const EnergyIndexParams& p, std::span<const double> roll,
                                 std::span<const double> roll_rate, std::span<const double> pitch,
                                 std::span<const double> pitch_rate,
                                 std::span<const double> heave_rate,
                                 std::span<const double> heave_acc);

struct QuiescentWindow {
  double t_start, t_end;
};
std::vector<QuiescentWindow> quiescent_windows(const EnergyIndexParams& p,
                                               std::span<const double> t,
                                               std::span<const double> index);

}  // namespace dicamp::core
