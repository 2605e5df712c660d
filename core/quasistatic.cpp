#include "core/quasistatic.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/oleo.hpp"
#include "core/tire.hpp"
#include "core/validation.hpp"

namespace dicamp::core {
namespace {

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Convex hull (Andrew's monotone chain), vertex indices in order; collinear points dropped, so a
// twin wheel lying on an edge does not split it into two tip lines.
std::vector<int> convex_hull(const std::vector<ContactPoint>& c) {
  std::vector<int> idx(c.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) {
    const Vec2 &p = c[static_cast<std::size_t>(a)].r_D, &q = c[static_cast<std::size_t>(b)].r_D;
    return p.x() < q.x() || (p.x() == q.x() && p.y() < q.y());
  });
  double extent = 0.0;
  for (const auto& p : c) extent = std::max(extent, p.r_D.cwiseAbs().maxCoeff());
  const double eps = 1e-12 * (1.0 + extent * extent);
  auto at = [&](int i) -> const Vec2& { return c[static_cast<std::size_t>(i)].r_D; };
  std::vector<int> h(2 * idx.size());
  std::size_t k = 0;
  for (int i : idx) {  // lower chain
    while (k >= 2 && cross2(at(h[k - 1]) - at(h[k - 2]), at(i) - at(h[k - 2])) <= eps) --k;
    h[k++] = i;
  }
  for (std::size_t j = idx.size() - 1, lower = k + 1; j-- > 0;) {  // upper chain
    const int i = idx[j];
    while (k >= lower && cross2(at(h[k - 1]) - at(h[k - 2]), at(i) - at(h[k - 2])) <= eps) --k;
    h[k++] = i;
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

struct HullEdge {
  int a, b;
  Vec2 normal_in;
  double tod;
};

std::vector<HullEdge> hull_edges(const std::vector<ContactPoint>& c) {
  const std::vector<int> h = convex_hull(c);
  std::vector<HullEdge> edges;
  if (h.size() < 3) return edges;
  Vec2 centroid = Vec2::Zero();
  for (int i : h) centroid += c[static_cast<std::size_t>(i)].r_D;
  centroid /= static_cast<double>(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) {
    const int a = h[k], b = h[(k + 1) % h.size()];
    const Vec2& pa = c[static_cast<std::size_t>(a)].r_D;
    const Vec2 d = (c[static_cast<std::size_t>(b)].r_D - pa).normalized();
    Vec2 n(-d.y(), d.x());
    if (n.dot(centroid - pa) < 0) n = -n;
    edges.push_back({a, b, n, -n.dot(pa)});
  }
  return edges;
}

// Signed resultant angle about a line with inward normal n: the angle from the deck normal of
// the load at the CG whose moment about the line equals that of the body load (at the CG) plus
// the wind (at the centre of pressure). Positive tips the aircraft outwards over the line.
double resultant_angle(const Vec2& n, const Vec3& body, const Vec3& wind, double h, double h_cp) {
  const double u_body = -n.dot(body.head<2>()), u_wind = -n.dot(wind.head<2>());
  const double beta = std::atan2(u_body * h + u_wind * h_cp, body.z() * h);
  // A load that does not press the aircraft onto the deck lifts it whichever way it leans: fold
  // the angle to the outward side so that every line reports a negative margin.
  return body.z() > 0.0 ? beta : std::abs(beta);
}

void track_minimum(MarginMinimum& m, double value, double t, bool first) {
  if (first || value < m.value) {
    m.value = value;
    m.t = t;
  }
  if (value <= 0.0 && m.samples_at_or_below_zero++ == 0) m.first_t_at_or_below_zero = t;
}

}  // namespace

std::optional<std::string> validate(const QuasiStaticParams& p) {
  if (auto e = check_positive("mass_kg", p.mass_kg)) return e;
  if (auto e = check_positive("cg_height_m", p.cg_height_m)) return e;
  if (p.contacts.size() < 3)
    return "contacts: at least 3 contact points are required (got " +
           std::to_string(p.contacts.size()) + ")";
  for (std::size_t i = 0; i < p.contacts.size(); ++i)
    for (int a = 0; a < 2; ++a) {
      const std::string f = "contacts[" + std::to_string(i) + "].r_D." + (a == 0 ? "x" : "y");
      if (auto e = check_finite(f, p.contacts[i].r_D[a], true, "")) return e;
    }
  const auto edges = hull_edges(p.contacts);
  if (edges.empty())
    return std::string("contacts: the contact points are collinear (no footprint area)");
  for (const auto& e : edges)
    if (!(e.tod > 0.0))
      return "contacts: the CG's foot point is not inside the footprint (" + number_text(e.tod) +
             " m inside the line " + p.contacts[static_cast<std::size_t>(e.a)].name + " - " +
             p.contacts[static_cast<std::size_t>(e.b)].name + ")";
  for (int a = 0; a < 2; ++a) {
    const char* axis = a == 0 ? ".x" : ".y";
    if (auto e = check_finite(std::string("main_left_D") + axis, p.main_left_D[a], true, ""))
      return e;
    if (auto e = check_finite(std::string("main_right_D") + axis, p.main_right_D[a], true, ""))
      return e;
  }
  if (auto e =
          check_finite("main_right_D.y", p.main_right_D.y(), p.main_right_D.y() > p.main_left_D.y(),
                       "must be > main_left_D.y = " + number_text(p.main_left_D.y()) +
                           " (the right main gear lies to starboard of the left)"))
    return e;
  if (auto e = check_non_negative("cp_height_m", p.cp_height_m)) return e;
  if (auto e = check_non_negative("lateral_area_m2", p.lateral_area_m2)) return e;
  if (auto e = check_non_negative("frontal_area_m2", p.frontal_area_m2)) return e;
  if (auto e = check_non_negative("drag_coefficient", p.drag_coefficient)) return e;
  if (p.frontal_drag_coefficient)
    if (auto e = check_non_negative("frontal_drag_coefficient", *p.frontal_drag_coefficient))
      return e;
  if (auto e = check_positive("gear_stiffness_n_m", p.gear_stiffness_n_m)) return e;
  if (auto e = check_positive("mu", p.mu)) return e;
  return std::nullopt;
}

std::optional<std::string> validate(const QuasiStaticOperation& o) {
  if (auto e = check_finite("placement.x_S", o.placement.x_S, true, "")) return e;
  if (auto e = check_finite("placement.y_S", o.placement.y_S, true, "")) return e;
  if (auto e = check_finite("placement.yaw_rad", o.placement.yaw_rad, true, "")) return e;
  if (auto e = check_finite("deck_z_S", o.deck_z_S, true, "")) return e;
  if (auto e = check_non_negative("wind_speed_m_s", o.wind_speed_m_s)) return e;
  if (auto e = check_finite("wind_from_rad", o.wind_from_rad, true, "")) return e;
  return std::nullopt;
}

AeroParams wind_aero(const QuasiStaticParams& p) {
  AeroParams a;
  a.frontal_area_m2 = p.frontal_area_m2;
  a.side_area_m2 = p.lateral_area_m2;
  a.cd_side = p.drag_coefficient;
  a.cd_frontal = p.frontal_drag_coefficient.value_or(p.drag_coefficient);
  return a;
}

std::vector<double> station_loads(const QuasiStaticParams& p, const Vec3& body_D,
                                  const Vec3& wind_D) {
  int n = 0;
  for (const auto& c : p.contacts) n = std::max(n, c.station + 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, n);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(n);
  for (const auto& c : p.contacts) {
    if (c.station < 0) continue;
    A.col(c.station) += Eigen::Vector3d(1.0, c.r_D.x(), c.r_D.y());
    count[c.station] += 1.0;
  }
  for (int i = 0; i < n; ++i)
    if (count[i] > 0) A.col(i) /= count[i];
  const double h = p.cg_height_m, h_cp = p.cp_height_m;
  const Eigen::Vector3d rhs(body_D.z() + wind_D.z(), h * body_D.x() + h_cp * wind_D.x(),
                            h * body_D.y() + h_cp * wind_D.y());
  const Eigen::VectorXd N = A.completeOrthogonalDecomposition().solve(rhs);
  return std::vector<double>(N.data(), N.data() + N.size());
}

FootprintGeometry footprint_geometry(const QuasiStaticParams& p) {
  FootprintGeometry g;
  const double h = p.cg_height_m;
  const Vec2 d = (p.main_right_D - p.main_left_D).normalized();
  Vec2 hn(-d.y(), d.x());
  Vec2 centroid = Vec2::Zero();
  for (const auto& c : p.contacts) centroid += c.r_D;
  centroid /= static_cast<double>(std::max<std::size_t>(p.contacts.size(), 1));
  if (hn.dot(centroid - p.main_left_D) < 0) hn = -hn;
  g.hinge_normal_in = hn;
  g.pbd_m = -hn.dot(p.main_left_D);
  g.pitchback_angle_rad = std::atan2(g.pbd_m, h);
  g.track_m = std::abs(p.main_right_D.y() - p.main_left_D.y());

  double extent = 0.0;
  for (const auto& c : p.contacts) extent = std::max(extent, c.r_D.norm());
  const double on_line = 1e-9 * (1.0 + extent);
  g.tor_rad = g.tol_rad = kPi / 2;
  for (const HullEdge& e : hull_edges(p.contacts)) {
    const Vec2& pa = p.contacts[static_cast<std::size_t>(e.a)].r_D;
    const Vec2& pb = p.contacts[static_cast<std::size_t>(e.b)].r_D;
    // The hinge line is pitchback's, not a turnover line.
    if (std::abs(hn.dot(pa - p.main_left_D)) < on_line &&
        std::abs(hn.dot(pb - p.main_left_D)) < on_line)
      continue;
    TipLine t;
    t.a = e.a;
    t.b = e.b;
    t.normal_in = e.normal_in;
    t.tod_m = e.tod;
    t.angle_rad = std::atan2(e.tod, h);
    const double out_y = -e.normal_in.y();
    t.side = out_y > 1e-9    ? TipLine::Side::right
             : out_y < -1e-9 ? TipLine::Side::left
                             : TipLine::Side::fore_aft;
    if (t.side == TipLine::Side::right) g.tor_rad = std::min(g.tor_rad, t.angle_rad);
    if (t.side == TipLine::Side::left) g.tol_rad = std::min(g.tol_rad, t.angle_rad);
    g.tip_lines.push_back(t);
  }
  return g;
}

QuasiStaticSample quasistatic_sample(const QuasiStaticParams& p, const FootprintGeometry& geo,
                                     const QuasiStaticOperation& op, const MotionSample& motion) {
  QuasiStaticSample s;
  const double h = p.cg_height_m, weight = p.mass_kg * kGravity;
  const ShipKinematics k = ship_kinematics(motion);
  const Vec3 r_cg_S(op.placement.x_S, op.placement.y_S, op.deck_z_S - h);
  const Vec3 a_S = point_kinematics(k, r_cg_S).a_S;
  const Vec3 g_S = k.R_ES.transpose() * Vec3(0.0, 0.0, kGravity);
  const Mat3 R_DS = Eigen::AngleAxisd(-op.placement.yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 body_S = p.mass_kg * (g_S - a_S);
  s.inertial_D = -p.mass_kg * (R_DS * a_S);
  s.body_D = R_DS * body_S;
  s.level = rotation_from_euler(motion.q[kRoll], motion.q[kPitch], 0.0) * body_S;
  s.normal_load_factor = s.body_D.z() / weight;

  const Vec3 air_S =
      -op.wind_speed_m_s * Vec3(std::cos(op.wind_from_rad), std::sin(op.wind_from_rad), 0.0);
  const Vec3 air_D = R_DS * air_S;
  const Vec3 wind = fuselage_drag(wind_aero(p), air_D);
  s.wind_D = Vec3(wind.x(), wind.y(), 0.0);

  const double h_cp = p.cp_height_m;
  s.turnover_margin_rad = s.turnover_right_margin_rad = s.turnover_left_margin_rad =
      std::numeric_limits<double>::infinity();
  for (const TipLine& t : geo.tip_lines) {
    const double m = t.angle_rad - resultant_angle(t.normal_in, s.body_D, s.wind_D, h, h_cp);
    s.turnover_margin_rad = std::min(s.turnover_margin_rad, m);
    if (t.side == TipLine::Side::right)
      s.turnover_right_margin_rad = std::min(s.turnover_right_margin_rad, m);
    if (t.side == TipLine::Side::left)
      s.turnover_left_margin_rad = std::min(s.turnover_left_margin_rad, m);
  }
  // A side without a tip line (never for a footprint around the CG) cannot turn over: report the
  // largest possible margin rather than infinity, which CSV readers choke on.
  for (double* m :
       {&s.turnover_margin_rad, &s.turnover_right_margin_rad, &s.turnover_left_margin_rad})
    if (!std::isfinite(*m)) *m = kPi;
  s.pitchback_margin_rad =
      geo.pitchback_angle_rad - resultant_angle(geo.hinge_normal_in, s.body_D, s.wind_D, h, h_cp);

  const Vec3 total = s.body_D + s.wind_D;
  const double horizontal = total.head<2>().norm();
  s.slide_ratio = total.z() > 0.0 && horizontal < kMaxSlideRatio * total.z()
                      ? horizontal / total.z()
                      : kMaxSlideRatio;
  s.slide_margin = p.mu - s.slide_ratio;

  s.fmg_right_wind_n = s.wind_D.y() * h_cp / geo.track_m;
  s.fmg_right_inertia_n = s.body_D.y() * h / geo.track_m;
  const double kb = p.gear_stiffness_n_m * 0.5 * geo.track_m;
  s.roll_wind_rad = std::atan(s.fmg_right_wind_n / kb);
  s.roll_inertia_rad = std::atan(s.fmg_right_inertia_n / kb);
  s.roll_total_rad = s.roll_wind_rad + s.roll_inertia_rad;
  return s;
}

QuasiStaticSeries quasistatic_series(const QuasiStaticParams& p, const QuasiStaticOperation& op,
                                     std::span<const double> t,
                                     std::span<const MotionSample> motion) {
  if (t.size() != motion.size())
    throw std::invalid_argument("quasistatic_series: " + std::to_string(t.size()) + " times but " +
                                std::to_string(motion.size()) + " motion samples");
  if (auto e = validate(p)) throw InputError("quasi-static parameters: " + *e);
  if (auto e = validate(op)) throw InputError("quasi-static operation: " + *e);
  const FootprintGeometry geo = footprint_geometry(p);
  QuasiStaticSeries r;
  const std::size_t n = t.size();
  for (auto* v : {&r.turnover_margin_rad, &r.turnover_right_margin_rad, &r.turnover_left_margin_rad,
                  &r.pitchback_margin_rad, &r.slide_margin, &r.slide_ratio, &r.normal_load_factor,
                  &r.body_x_n, &r.body_y_n, &r.body_z_n, &r.level_x_n, &r.level_y_n, &r.level_z_n,
                  &r.wind_y_n, &r.fmg_right_wind_n, &r.fmg_right_inertia_n, &r.roll_wind_rad,
                  &r.roll_inertia_rad, &r.roll_total_rad})
    v->reserve(n);
  r.t.assign(t.begin(), t.end());
  QuasiStaticSummary& m = r.summary;
  for (std::size_t i = 0; i < n; ++i) {
    const QuasiStaticSample s = quasistatic_sample(p, geo, op, motion[i]);
    r.turnover_margin_rad.push_back(s.turnover_margin_rad);
    r.turnover_right_margin_rad.push_back(s.turnover_right_margin_rad);
    r.turnover_left_margin_rad.push_back(s.turnover_left_margin_rad);
    r.pitchback_margin_rad.push_back(s.pitchback_margin_rad);
    r.slide_margin.push_back(s.slide_margin);
    r.slide_ratio.push_back(s.slide_ratio);
    r.normal_load_factor.push_back(s.normal_load_factor);
    r.body_x_n.push_back(s.body_D.x());
    r.body_y_n.push_back(s.body_D.y());
    r.body_z_n.push_back(s.body_D.z());
    r.level_x_n.push_back(s.level.x());
    r.level_y_n.push_back(s.level.y());
    r.level_z_n.push_back(s.level.z());
    r.wind_y_n.push_back(s.wind_D.y());
    r.fmg_right_wind_n.push_back(s.fmg_right_wind_n);
    r.fmg_right_inertia_n.push_back(s.fmg_right_inertia_n);
    r.roll_wind_rad.push_back(s.roll_wind_rad);
    r.roll_inertia_rad.push_back(s.roll_inertia_rad);
    r.roll_total_rad.push_back(s.roll_total_rad);
    const bool first = i == 0;
    track_minimum(m.turnover, s.turnover_margin_rad, t[i], first);
    track_minimum(m.turnover_right, s.turnover_right_margin_rad, t[i], first);
    track_minimum(m.turnover_left, s.turnover_left_margin_rad, t[i], first);
    track_minimum(m.pitchback, s.pitchback_margin_rad, t[i], first);
    track_minimum(m.slide, s.slide_margin, t[i], first);
  }
  return r;
}

QuasiStaticParams quasistatic_params(const AircraftModel& model, const QuasiStaticAero& aero,
                                     double mu) {
  DynamicsContext ctx;
  ctx.model = &model;
  ctx.deck.z_S = 0.0;
  prepare_context(ctx);
  using namespace state_index;
  const State x = static_equilibrium(ctx, Placement{});
  const Vec3 cg_E = x.segment<3>(kPosition);
  const Mat3 R_EA =
      Quat(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]).normalized().toRotationMatrix();
  const Vec3 y_E = R_EA * Vec3::UnitY();

  QuasiStaticParams p;
  p.mass_kg = model.mass_kg;
  p.cg_height_m = -cg_E.z();  // deck at z = 0, z down
  p.cp_height_m = aero.cp_height_m.value_or(p.cg_height_m);
  p.lateral_area_m2 = aero.lateral_area_m2;
  p.frontal_area_m2 = aero.frontal_area_m2;
  p.drag_coefficient = aero.drag_coefficient;
  p.frontal_drag_coefficient = aero.frontal_drag_coefficient;
  p.mu = mu;

  int left = -1, right = -1, mains = 0;
  double stiffness_sum = 0.0;
  for (std::size_t i = 0; i < model.stations.size(); ++i) {
    const StationParams& st = model.stations[i];
    const StationGeometry g = station_geometry(st, x[kStation + static_cast<int>(i)]);
    const Vec3 axle_E = R_EA * g.axle_A;  // from the CG
    for (int w = 0; w < st.wheels; ++w) {
      const double offset = st.wheels == 1 ? 0.0 : (w - 0.5 * (st.wheels - 1)) * st.wheel_spacing_m;
      p.contacts.push_back({st.wheels == 1 ? st.name : st.name + "." + std::to_string(w),
                            (axle_E + offset * y_E).head<2>(), static_cast<int>(i)});
    }
    if (st.name.rfind("main", 0) != 0) continue;
    ++mains;
    (axle_E.y() < 0 ? left : right) = static_cast<int>(i);
    (axle_E.y() < 0 ? p.main_left_D : p.main_right_D) = axle_E.head<2>();
    // Vertical stiffness of the main gear: gas spring referred to vertical axle motion, in
    // series with its tires at the static deflection.
    const double jz = std::max(std::abs(g.J_A.z()), 1e-6);
    const double k_oleo = oleo_spring_stiffness(st.oleo, g.stroke) * std::pow(g.dstroke_dq / jz, 2);
    const double deflection = st.tire.radius_m + cg_E.z() + axle_E.z();
    const double k_tire = st.wheels * tire_vertical_stiffness(st.tire, deflection);
    stiffness_sum += 1.0 / (1.0 / k_oleo + 1.0 / k_tire);
  }
  if (mains != 2 || left < 0 || right < 0)
    throw InputError("aircraft " + model.name +
                     ": the quasi-static check needs exactly two main-gear stations (named main*), "
                     "one each side of the CG (found " +
                     std::to_string(mains) + ")");
  p.gear_stiffness_n_m = stiffness_sum / 2.0;
  return p;
}

}  // namespace dicamp::core
