#include "campaign/config/rao_convention.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "core/number_text.hpp"

// Sources for the conventions converted here (checked 2026, through the project's search tool):
// - Capytaine docs, docs/user_manual/conventions.rst ("Conventions and differences to other
//   codes"): Capytaine phasors are x(t) = Re(X e^{-i omega t}), WAMIT's Re(X_W e^{+i omega t});
//   incoming potential Phi_0 = -i g/omega e^{kz} e^{i k (x cos beta + y sin beta)} in Capytaine
//   and Phi_0,W = conj(Phi_0) in WAMIT (citing WAMIT Manual v7.2 eq. 15.4), so excitation and
//   motions are complex conjugates between the two.
// - Capytaine capytaine/io/wamit.py (WAMIT export): writes PER = -1 for omega = infinity (zero
//   period) and PER = 0 for omega = 0 (infinite period); beta is written unchanged (same axes,
//   same direction angle, only converted to degrees) and complex values are conjugated.
// - Capytaine capytaine/io/xarray.py separate_complex_values: a complex variable becomes a real
//   one with an extra dimension 'complex' whose coordinate is ['re', 'im'] (leading in older
//   versions, trailing "(..., 2)" per docs/user_manual/export_output.rst); post_pro/rao.py: the
//   RAO has dims (omega, wave_direction, radiating_dof), rotations in rad per m.
// - Flexcom manual, "RAO Conversions > WAMIT": WAMIT heading 0 is incident on the stern (waves
//   travel to +x), rotations in radians per unit length, positive phase = LEAD.
// - WAMIT User Manual v7 ch. 4/5 numeric output file .4: PER BETA I Mod Pha Re Im, translations
//   per A, rotations per A/ULEN, phase in degrees.
//
// Derivations (both codes: x forward, y to port, z up; dicamp: x forward, y starboard, z down).
//
// Phase: with the WAMIT incident potential above, the free-surface elevation
//   eta = -(1/g) dPhi/dt at z = 0 is Re{A e^{-ik(x cos beta + y sin beta)} e^{i omega t}}:
//   at the origin Re{A e^{i omega t}}, a crest at t = 0, travelling along (cos beta, sin beta).
//   So X_W/A is already the phase lead over the elevation at the origin, dicamp's definition.
//   Capytaine: eta = Re{A e^{ik(...)} e^{-i omega t}} = Re{conj(...) e^{+i omega t}}, again a
//   crest at the origin at t = 0; x = Re{X e^{-i omega t}} = Re{conj(X) e^{+i omega t}}, so
//   dicamp's H = conj(X)/A.
//
// Axes: dicamp = R * solver with R = diag(1, -1, -1), a proper rotation (180 deg about x).
//   Translations: surge +, sway -, heave -. Rotations are axial vectors and a proper rotation
//   maps them like vectors: roll +, pitch -, yaw -. Check on the sense: the solver's roll about
//   +x turns +y (port) towards +z (up): port up = starboard down, dicamp's positive roll; its
//   pitch about +y (port) turns +z towards +x then x towards -z: bow down, so dicamp's bow-up
//   pitch is its negative; its yaw about +z (up) turns the bow to port: negated.
//
// Heading: dicamp heading h = the direction the waves come FROM, measured from the bow towards
//   starboard; they travel along -(cos h, sin h) in dicamp axes = (-cos h, +sin h) in solver
//   axes (y flipped). beta is the travel direction (cos beta, sin beta) in solver axes, so
//   cos beta = -cos h, sin beta = sin h: beta = 180 deg - h, and h = 180 deg - beta (mod 360).
//   beta = 180 -> h = 0 (head seas); beta = 0 -> h = 180 (following); beta = 90 (travelling to
//   port) -> h = 90 (from starboard); beta = 270 or -90 -> h = 270 (from port).

namespace dicamp::campaign::rao_detail {

namespace {
constexpr std::array<double, 6> kSolverToDicampSign = {1.0, -1.0, -1.0, 1.0, -1.0, -1.0};
}  // namespace

double wrap_angle(double a, double period) {
  a = std::fmod(a, period);
  if (a < 0) a += period;
  if (period - a < 1e-9 * period) a = 0.0;
  return a;
}
double dicamp_heading_deg(double beta_deg) { return wrap_angle(180.0 - beta_deg, 360.0); }
double dicamp_heading_rad(double beta_rad) {
  return wrap_angle(core::kPi - beta_rad, core::kTwoPi);
}

core::Complex to_dicamp(core::Complex solver_value, int dof) {
  return kSolverToDicampSign[dof] * solver_value;
}

Axis sorted_axis(const std::vector<double>& v) {
  Axis a;
  a.source.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) a.source[i] = i;
  std::sort(a.source.begin(), a.source.end(), [&](auto i, auto j) { return v[i] < v[j]; });
  for (std::size_t i : a.source) a.values.push_back(v[i]);
  return a;
}
std::optional<std::pair<std::size_t, std::size_t>> first_duplicate(const Axis& a) {
  for (std::size_t i = 1; i < a.values.size(); ++i)
    if (a.values[i] == a.values[i - 1]) return std::pair{a.source[i - 1], a.source[i]};
  return std::nullopt;
}

core::RaoTable empty_table(const Axis& omega, const Axis& heading, double speed_kn) {
  core::RaoTable t;
  t.omega = omega.values;
  t.heading = heading.values;
  t.speed = {core::knots2ms(speed_kn)};
  t.values.resize(t.omega.size() * t.heading.size() * 6);
  // Headings past 180 deg mean the file covers the port side too: a full-circle table.
  t.starboard_only = t.heading.back() <= core::kPi + 1e-12;
  return t;
}

void check_valid(const core::RaoTable& t, const std::string& path) {
  if (auto e = core::validate(t)) throw InputError(path + ": " + *e);
}

void check_speed(double speed_kn, const std::string& path) {
  if (!(speed_kn >= 0.0) || !std::isfinite(speed_kn)) {
    throw InputError(path + ": speed_kn = " + core::number_text(speed_kn) +
                     ": must be a finite value >= 0");
  }
}

}  // namespace dicamp::campaign::rao_detail
