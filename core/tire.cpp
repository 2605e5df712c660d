#include "core/tire.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/number_text.hpp"

namespace dicamp::core {
namespace {

// Force and stiffness at the end of each stage, so a deflection evaluates in O(stages).
double stage_force(const TireStage& s, double d) { return d * (s.k1 + d * (s.k2 + d * s.k3)); }
double stage_stiffness(const TireStage& s, double d) {
  return s.k1 + d * (2 * s.k2 + 3 * d * s.k3);
}
double stage_energy(const TireStage& s, double d) {
  return d * d * (s.k1 / 2 + d * (s.k2 / 3 + d * s.k3 / 4));
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

std::optional<FieldProblem> relation_problem(const TireParams& p) {
  if (!(p.max_deflection_m < p.radius_m))
    return FieldProblem{"max_deflection_m", p.max_deflection_m,
                        "must be < radius_m = " + number_text(p.radius_m)};
  return std::nullopt;
}

std::optional<FieldProblem> stage_problem(const TireParams& p, int k) {
  const TireStage& s = p.stages[static_cast<std::size_t>(k)];
  if (k == 0 && s.start_m != 0.0)
    return FieldProblem{"start_m", s.start_m, "must be 0 (the first stage starts at contact)"};
  if (k > 0) {
    const double previous = p.stages[static_cast<std::size_t>(k - 1)].start_m;
    if (!(s.start_m > previous))
      return FieldProblem{"start_m", s.start_m,
                          "must be > the previous stage's start_m = " + number_text(previous) +
                              " (stage starts must increase)"};
  }
  // Stiffness must stay positive over the stage (checked at its ends and a few points); named
  // at the term that turns it negative, k1 where none of the others is negative.
  const double end = k + 1 < p.stage_count
                         ? p.stages[static_cast<std::size_t>(k + 1)].start_m - s.start_m
                         : std::max(p.max_deflection_m - s.start_m, 1e-3);
  for (int i = 0; i <= 8; ++i) {
    const double d = end * i / 8.0;
    if (!(stage_stiffness(s, d) > 0)) {
      const auto [key, value] = s.k3 < 0   ? std::pair{"k3_n_m3", s.k3}
                                : s.k2 < 0 ? std::pair{"k2_n_m2", s.k2}
                                           : std::pair{"k1_n_m", s.k1};
      return FieldProblem{
          key, value,
          "the stiffness k1 + 2 k2 d + 3 k3 d^2 = " + significant_text(stage_stiffness(s, d), 6) +
              " at d = " + significant_text(d, 6) + " m into the stage: must be > 0"};
    }
  }
  return std::nullopt;
}

std::optional<std::string> validate(const TireParams& p) {
  // The single keys' rules are the descriptions' (one rule, as the aircraft file reads it); the
  // stage count and the relations are the rest.
  if (auto e = check_rules(p)) return e;
  if (p.stage_count < 1 || p.stage_count > 4)
    return "stages: " + std::to_string(p.stage_count) + " given, 1 to 4 allowed";
  for (int i = 0; i < p.stage_count; ++i)
    if (auto e = check_rules(p.stages[static_cast<std::size_t>(i)]))
      return "stages[" + std::to_string(i) + "]." + *e;
  if (auto f = relation_problem(p)) return f->message();
  for (int i = 0; i < p.stage_count; ++i)
    if (auto f = stage_problem(p, i)) return "stages[" + std::to_string(i) + "]." + f->message();
  return std::nullopt;
}

namespace {
// Index of the stage holding deflection d and the force accumulated before it.
int stage_of(const TireParams& p, double d, double& f0) {
  f0 = 0.0;
  int i = 0;
  while (i + 1 < p.stage_count && d > p.stages[i + 1].start_m) {
    f0 += stage_force(p.stages[i], p.stages[i + 1].start_m - p.stages[i].start_m);
    ++i;
  }
  return i;
}
}  // namespace

double tire_vertical_force(const TireParams& p, double d, double rate) {
  return tire_vertical_force(p, tire_vertical_spring(p, d), rate);
}

TireVerticalSpring tire_vertical_spring(const TireParams& p, double d) {
  TireVerticalSpring s;
  if (d <= 0.0) return s;
  double f0;
  const int i = stage_of(p, d, f0);
  s.contact = true;
  s.spring = f0 + stage_force(p.stages[i], d - p.stages[i].start_m);
  s.fade = smoothstep(d / p.damping_ramp_m);
  return s;
}

double tire_vertical_force(const TireParams& p, const TireVerticalSpring& s, double rate) {
  if (!s.contact) return 0.0;
  const double damping = p.vertical_damping_n_s_m * rate * s.fade;
  return std::max(0.0, s.spring + damping);  // the deck never pulls the tire down
}

double tire_vertical_stiffness(const TireParams& p, double d) {
  if (d <= 0.0) return 0.0;
  double f0;
  const int i = stage_of(p, d, f0);
  return stage_stiffness(p.stages[i], d - p.stages[i].start_m);
}

double tire_vertical_energy(const TireParams& p, double d) {
  if (d <= 0.0) return 0.0;
  double e = 0.0, f0 = 0.0;
  int i = 0;
  while (i + 1 < p.stage_count && d > p.stages[i + 1].start_m) {
    const double len = p.stages[i + 1].start_m - p.stages[i].start_m;
    e += f0 * len + stage_energy(p.stages[i], len);
    f0 += stage_force(p.stages[i], len);
    ++i;
  }
  const double x = d - p.stages[i].start_m;
  return e + f0 * x + stage_energy(p.stages[i], x);
}

double tire_static_deflection(const TireParams& p, double load) {
  if (load <= 0.0) return 0.0;
  double d = load / std::max(p.stages[0].k1, 1.0);
  for (int it = 0; it < 60; ++it) {
    const double r = tire_vertical_force(p, d, 0.0) - load;
    const double k = std::max(tire_vertical_stiffness(p, d), 1e-6);
    const double step = r / k;
    d = std::max(d - step, 0.5 * d);
    if (std::abs(step) < 1e-14 * std::max(d, 1e-6)) break;
  }
  return d;
}

DeckFriction deck_friction(DeckSurface s) {
  switch (s) {
    case DeckSurface::dry:
      return {0.80, 0.70};
    case DeckSurface::wet:
      return {0.60, 0.50};
    case DeckSurface::oily:
      return {0.35, 0.30};
  }
  return {};
}

std::optional<std::string> validate(const DeckFriction& f) {
  std::ostringstream os;
  if (!(f.mu_static > 0 && f.mu_static <= 3))  // [operation] mu_static's description
    os << "mu_static = " << number_text(f.mu_static) << ": must be in (0, 3]";
  else if (!(f.mu_dynamic > 0 && f.mu_dynamic <= f.mu_static))
    os << "mu_dynamic = " << number_text(f.mu_dynamic) << ": must be in (0, mu_static]";
  else if (!(f.stribeck_velocity_m_s > 0))
    os << "stribeck_velocity_m_s: must be > 0";
  else if (!(f.relaxation_s > 0))
    os << "relaxation_s: must be > 0";
  else if (!(f.release_s > 0))
    os << "release_s: must be > 0";
  else
    return std::nullopt;
  return os.str();
}

TireHorizontal tire_horizontal(const TireParams& p, const DeckFriction& deck, WheelMode mode,
                               const Vec2& heading, double heading_rate, const Vec2& f,
                               const Vec2& u, double fz) {
  return tire_horizontal(p, deck, tire_horizontal_frame(p, deck, mode, heading, heading_rate, f), u,
                         fz);
}

TireHorizontalFrame tire_horizontal_frame(const TireParams& p, const DeckFriction& deck,
                                          WheelMode mode, const Vec2& heading, double heading_rate,
                                          const Vec2& f) {
  TireHorizontalFrame w;
  w.mode = mode;
  w.f = f;
  w.ex = heading;
  w.ey = Vec2(-heading.y(), heading.x());  // wheel axes in deck axes
  w.kx = mode == WheelMode::braked ? p.longitudinal_stiffness_n_m : 0.0;
  w.ky = mode == WheelMode::free_castor ? 0.0 : p.lateral_stiffness_n_m;
  const double kx = w.kx, ky = w.ky;
  const Vec2 &ex = w.ex, &ey = w.ey;
  w.fx = ex.dot(f);
  w.fy = ey.dot(f);
  const double fx = w.fx, fy = w.fy;
  const double dx = kx > 0 ? fx / kx : 0.0, dy = ky > 0 ? fy / ky : 0.0;  // -d in wheel axes
  w.turn = heading_rate * (kx - ky) * (dy * ex + dx * ey);
  w.release_x = fx / deck.release_s * ex;
  w.release_y = fy / deck.release_s * ey;
  w.fn = f.norm();
  w.n = w.fn > 0.0 ? Vec2(f / w.fn) : Vec2::Zero();
  w.yaw_moment = kx > 0.0 && ky > 0.0 ? fx * fy * (1.0 / kx - 1.0 / ky) : 0.0;
  w.tx = kx > 0 ? p.longitudinal_damping_n_s_m / kx : 0.0;
  w.ty = ky > 0 ? p.lateral_damping_n_s_m / ky : 0.0;
  return w;
}

TireHorizontal tire_horizontal(const TireParams& p, const DeckFriction& deck,
                               const TireHorizontalFrame& w, const Vec2& u, double fz) {
  TireHorizontal out{Vec2::Zero(), 0.0, Vec2::Zero(), false};
  const Vec2 &ex = w.ex, &ey = w.ey, &f = w.f;
  const double kx = w.kx, ky = w.ky;
  const double ux = ex.dot(u), uy = ey.dot(u);
  // Sticking rate in deck axes: f = -K d with d the contact point's displacement from its anchor
  // and K = kx ex ex^T + ky ey ey^T, so df/dt = -K u - dK/dt d.
  Vec2 rate = -(kx * ux) * ex - (ky * uy) * ey;
  rate += w.turn;
  // A direction without stiffness holds no force (free rolling: longitudinal).
  if (kx == 0.0) rate -= w.release_x;
  if (ky == 0.0) rate -= w.release_y;

  if (!(fz > 0.0)) {
    // Airborne: no contact force at all, and the residual deformation is released so that a
    // touchdown starts from none.
    out.f_rate = -f / deck.release_s;
    return out;
  }
  const double fn = w.fn;
  // Elastic up to 90% of the limit, then the outward rate is blended out over the last 10%.
  constexpr double kElastic = 0.9;
  // Inside 99% of that elastic bound for the smallest limit (mu_dynamic Fz) the blend is
  // exactly 0 and the circle far, at any slip speed: the Stribeck law's exp is skipped there,
  // bit for bit the same force and rate (the margin keeps the ratio's rounding below 0.9).
  if (fn > 0.0 && !(fn <= 0.99 * kElastic * deck.mu_dynamic * fz)) {
    const double mu = deck.mu_dynamic + (deck.mu_static - deck.mu_dynamic) *
                                            std::exp(-u.norm() / deck.stribeck_velocity_m_s);
    const double limit = mu * std::max(fz, 0.0);
    const Vec2& n = w.n;
    const double ratio = limit > 0.0 ? fn / limit : 2.0;
    const double alpha = smoothstep((ratio - kElastic) / (1.0 - kElastic));
    const double outward = n.dot(rate);
    if (outward > 0.0) rate -= alpha * outward * n;
    if (fn > limit) rate -= (fn - limit) / deck.relaxation_s * n;
    out.sliding = alpha > 0.5 && u.norm() > deck.stribeck_velocity_m_s;
  }
  out.f_rate = rate;
  out.yaw_moment = w.yaw_moment;
  // Damping acts on the deformation rate (so a sliding tire is not loaded beyond mu Fz).
  out.force = f + w.tx * ex.dot(rate) * ex + w.ty * ey.dot(rate) * ey;
  // Rolling resistance opposes rolling (smoothed through zero speed).
  constexpr double kRollSmoothing = 0.05;  // m/s
  if (w.mode == WheelMode::free_rolling && fz > 0) {
    out.force -= p.rolling_resistance * fz * std::tanh(ux / kRollSmoothing) * ex;
  } else if (w.mode == WheelMode::free_castor && fz > 0) {
    out.force -= p.rolling_resistance * fz /
                 std::sqrt(u.squaredNorm() + kRollSmoothing * kRollSmoothing) * u;
  }
  return out;
}

}  // namespace dicamp::core
