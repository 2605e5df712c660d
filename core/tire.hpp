// Tire model for the dynamic interface ([DYNAFACE], "Tire forces"):
// multistage cubic vertical stiffness with linear damping; longitudinal and lateral stiffness
// with contact-point tracking; sliding when the horizontal resultant reaches the friction limit;
// lift-off releases the residual deformation and touchdown starts from none; brakes on =
// longitudinal stiffness, brakes off = free rolling with rolling resistance; free castor.
//
// Contact-point tracking is written in force form (an elastoplastic friction element): the state
// f is the elastic horizontal force the deck applies to the tire, in DECK axes (the anchor point
// is fixed on the deck, so the state must not turn with the wheel). While sticking
// df/dt = -K u (u: contact-point velocity relative to the deck); approaching the friction circle
// |f| = mu Fz the outward part of that rate is blended out smoothly, so |f| stays on the circle
// and the contact point slides; if the circle shrinks (load drops, lift-off) f relaxes onto it
// with a short time constant. No discontinuity reaches the integrator, so step control never
// stalls on stick/slip.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "core/param.hpp"
#include "core/physical_ranges.hpp"

namespace dicamp::core {

using Vec2 = Eigen::Vector2d;

struct TireStage {
  double start_m = 0.0;                 // deflection where the stage begins
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  // F = F(start) + k1 d + k2 d^2 + k3 d^3, d = defl - start
};

struct TireParams {
  double radius_m = 0.3;  // unloaded rolling radius
  std::array<TireStage, 4> stages{{{0.0, 8.0e5, 0.0, 0.0}}};
  int stage_count = 1;
  double vertical_damping_n_s_m = 3000.0;
  double damping_ramp_m = 0.002;  // damping fades in over the first mm of deflection: no force
                                  // jump at touchdown
  double longitudinal_stiffness_n_m = 4.0e5;
  double lateral_stiffness_n_m = 3.0e5;
  double longitudinal_damping_n_s_m = 0.0;
  double lateral_damping_n_s_m = 0.0;
  double rolling_resistance = 0.02;  // Fx / Fz when rolling free
  double max_deflection_m = 0.15;    // for limit checks and validation
};

std::optional<std::string> validate(const TireParams& p);
// The rules over several fields, each named at the field to change (so that a reader reports
// it at that key's line): max_deflection_m below radius_m; and stiffness stage k's start (0 for
// the first, above the previous one's) and its stiffness, positive over the stage (named at
// the term that turns it negative).
std::optional<FieldProblem> relation_problem(const TireParams& p);
std::optional<FieldProblem> stage_problem(const TireParams& p, int k);

// ---- descriptions (core/param.hpp): the stages are a table array of their own
// ([[...tire.stiffness_stage]], 1 to 4, the first at 0).
template <class V>
void describe(V& v, TireStage& p) {
  v.number({"start_m", "deflection where the stage begins", ranges::stage_start_m(), kRequired},
           p.start_m);
  v.number({"k1_n_m", "linear term of F(d) = F(start) + k1 d + k2 d^2 + k3 d^3",
            ranges::stiffness_n_m(), kRequired},
           p.k1);
  v.number({"k2_n_m2", "quadratic term", ranges::stiffness_n_m2()}, p.k2);
  v.number({"k3_n_m3", "cubic term", ranges::stiffness_n_m3()}, p.k3);
}

template <class V>
void describe(V& v, TireParams& p) {
  v.number({"radius_m", "unloaded rolling radius", ranges::tire_radius_m(), kRequired}, p.radius_m);
  v.number({"vertical_damping_n_s_m", "vertical damping, faded in over damping_ramp_m",
            ranges::damping_n_s_m()},
           p.vertical_damping_n_s_m);
  v.number({"damping_ramp_m", "deflection over which the damping fades in (no jump at touchdown)",
            ranges::smoothing_m()},
           p.damping_ramp_m);
  v.number({"longitudinal_stiffness_n_m", "horizontal stiffness along the wheel",
            ranges::stiffness_n_m(), kRequired},
           p.longitudinal_stiffness_n_m);
  v.number({"lateral_stiffness_n_m", "horizontal stiffness across the wheel",
            ranges::stiffness_n_m(), kRequired},
           p.lateral_stiffness_n_m);
  v.number(
      {"longitudinal_damping_n_s_m", "horizontal damping along the wheel", ranges::damping_n_s_m()},
      p.longitudinal_damping_n_s_m);
  v.number(
      {"lateral_damping_n_s_m", "horizontal damping across the wheel", ranges::damping_n_s_m()},
      p.lateral_damping_n_s_m);
  v.number({"rolling_resistance", "Fx / Fz when rolling free", Rule::range(0.0, 0.5)},
           p.rolling_resistance);
  v.number({"max_deflection_m", "deflection limit (< radius_m), for limit checks",
            ranges::gear_length_m(), kRequired},
           p.max_deflection_m);
}

// Vertical force (>= 0, N) for a deflection (m, > 0 in contact) and its rate (m/s).
double tire_vertical_force(const TireParams& p, double deflection, double deflection_rate);
// The same in two parts, for a deflection held while its rate varies (the station force
// balance varies only the rates): what depends on the deflection alone, then the force at a rate
// (bit for bit tire_vertical_force).
struct TireVerticalSpring {
  bool contact = false;  // deflection > 0
  double spring = 0.0;   // the stiffness curve's force
  double fade = 0.0;     // the damping's fade-in over damping_ramp_m
};
TireVerticalSpring tire_vertical_spring(const TireParams& p, double deflection);
double tire_vertical_force(const TireParams& p, const TireVerticalSpring& s,
                           double deflection_rate);
double tire_vertical_stiffness(const TireParams& p, double deflection);  // dF/d(deflection)
double tire_vertical_energy(const TireParams& p, double deflection);     // integral of F(d) dd
// Deflection carrying a static load (Newton on the stiffness curve).
double tire_static_deflection(const TireParams& p, double load_n);

enum class DeckSurface { dry, wet, oily };
inline constexpr std::array<std::pair<std::string_view, DeckSurface>, 3> kDeckSurfaceNames{
    {{"dry", DeckSurface::dry}, {"wet", DeckSurface::wet}, {"oily", DeckSurface::oily}}};

struct DeckFriction {
  double mu_static = 0.8;
  double mu_dynamic = 0.7;
  double stribeck_velocity_m_s = 0.02;  // mu falls from static to dynamic over this slip speed
  double relaxation_s = 0.005;          // time constant pulling f back onto a shrinking circle
  // Time constant releasing the deformation in a direction without stiffness (brakes released,
  // free castor) and of a wheel in the air. Slower than the circle's: the force it releases is
  // not applied (airborne) or is small, and as an eigenvalue -1/release_s of the tire states it
  // bounds the explicit step (DOPRI5: h < 3.3 release_s), so 5 ms halved the steps of every
  // brakes-off case. A tire's own relaxation length over a traverse's rolling speed is longer
  // still.
  double release_s = 0.05;
};
// Typical non-skid flight-deck coefficients (assumed; see README): dry 0.80/0.70,
// wet 0.60/0.50, oily 0.35/0.30 (static/dynamic).
DeckFriction deck_friction(DeckSurface s);
std::optional<std::string> validate(const DeckFriction& f);

enum class WheelMode { braked, free_rolling, free_castor };

struct TireHorizontal {
  Vec2 force;         // on the tire from the deck, deck axes (N): elastic + damping + rolling
  double yaw_moment;  // about the deck normal (z down), N m: the work of anisotropic stiffness
  Vec2 f_rate;        // d(state)/dt
  bool sliding;       // at the friction limit and slipping
};

// heading: unit vector of the wheel plane's direction in the deck plane (deck axes: cos, sin of
// the heading angle; passed as a vector so the hot loop needs no trigonometry), heading_rate
// the angle's rate.
// u: contact-point velocity relative to the deck, deck axes. f: the elastic-force state.
// With longitudinal and lateral stiffness unequal, a wheel that yaws over its fixed anchor
// changes the stored energy: the state rate carries the rotation of the deformation into wheel
// axes, and yaw_moment = f_x f_y (1/k_x - 1/k_y) is the couple that does that work, so the
// element is exactly conservative while it sticks.
TireHorizontal tire_horizontal(const TireParams& p, const DeckFriction& deck, WheelMode mode,
                               const Vec2& heading, double heading_rate, const Vec2& f,
                               const Vec2& u, double fz);

// tire_horizontal in two parts: what does not depend on the contact-point velocity u or the
// normal load fz (wheel axes, stiffnesses, the elastic state's components, the rotation of the
// deformation with the wheel, the release of directions without stiffness), fixed while the
// station force balance varies u and fz; then the force at (u, fz), bit for bit the one-call
// result.
struct TireHorizontalFrame {
  WheelMode mode;
  Vec2 f, ex, ey;
  double kx, ky, fx, fy;
  Vec2 turn;                  // heading_rate (kx - ky) (dy ex + dx ey)
  Vec2 release_x, release_y;  // fx / release_s ex, fy / release_s ey (used where k = 0)
  double fn;                  // |f|
  Vec2 n;                     // f / |f| (fn > 0)
  double yaw_moment;
  double tx, ty;  // damping time constants along ex, ey
};
TireHorizontalFrame tire_horizontal_frame(const TireParams& p, const DeckFriction& deck,
                                          WheelMode mode, const Vec2& heading, double heading_rate,
                                          const Vec2& f);
TireHorizontal tire_horizontal(const TireParams& p, const DeckFriction& deck,
                               const TireHorizontalFrame& frame, const Vec2& u, double fz);

}  // namespace dicamp::core
