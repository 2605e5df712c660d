// Static equilibrium on the deck (declared in core/dynamics.hpp): the starting state of a case,
// the footprint statics of the whole aircraft and the deck-plane shares of the weight.
#include <Eigen/QR>
#include <array>
#include <cmath>
#include <vector>

#include "core/dynamics.hpp"
#include "core/station_balance.hpp"

namespace dicamp::core {

namespace {

// The deck at rest in its t = 0 pose: the settle and the statics see a still ship.
ShipKinematics still_deck(const DynamicsContext& ctx) {
  MotionSample m = ship_motion_at(ctx, 0.0);
  m.qd.setZero();
  m.qdd.setZero();
  m.wave_rate = 0.0;
  return ship_kinematics(m);
}

// 1. Tire load per station (deck normal) from the footprint statics of the whole aircraft about
// its CG (the origin): the normal gravity share, the deck-plane share reacted in the deck plane
// at the CG height h (moments sum N x = h m g_x, sum N y = h m g_y), steady rotor thrust (up),
// probe preload and lashing pretensions (their normal share at the starting pose).
Eigen::VectorXd station_tire_loads(const DynamicsContext& ctx, const Placement& pl,
                                   const Mat3& R_SA, const State& x, const Vec3& g_S, double h) {
  const AircraftModel& model = *ctx.model;
  const int n = static_cast<int>(model.stations.size());
  Eigen::Matrix<double, 3, Eigen::Dynamic> A(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 r = R_SA * station_geometry(model.stations[i], x[state_index::kStation + i]).axle_A;
    A.col(i) << 1.0, r.x(), r.y();
  }
  const double m = model.mass_kg;
  Vec3 rhs(m * g_S.z(), h * m * g_S.x(), h * m * g_S.y());
  auto add_normal = [&](double fz, const Vec3& r_A) {
    const Vec3 r = R_SA * r_A;
    rhs += Vec3(fz, fz * r.x(), fz * r.y());
  };
  if (model.rotor.fitted && ctx.rotor.mode == RotorMode::turning)
    add_normal(-ctx.rotor.thrust_fraction * m * kGravity, model.rotor.hub_A);
  if (model.probe.fitted && ctx.probe.engaged) add_normal(ctx.probe.preload_n, model.probe.tip_A);
  for (const auto& l : ctx.lashings) {
    if (l.mode == LashingMode::slack) continue;
    const Vec3 a = Vec3(pl.x_S, pl.y_S, ctx.deck.z_S - h) + R_SA * l.aircraft_A;
    const Vec3 span = l.deck_S - a;
    if (span.norm() > 0) add_normal(l.pretension_n * span.z() / span.norm(), l.aircraft_A);
  }
  return A.completeOrthogonalDecomposition().solve(rhs);
}

// 2. Station coordinate where the oleo carries the body load B: F(s(q)) s'(q) = -B J_z(q).
double static_station_coordinate(const StationParams& st, double body_load) {
  auto residual = [&](double q) {
    const StationGeometry g = station_geometry(st, q);
    return oleo_spring_force(st.oleo, g.stroke) * g.dstroke_dq + body_load * g.J_A.z();
  };
  const double q_max = st.kind == StationKind::cantilever
                           ? st.oleo.stroke_max_m
                           : st.oleo.stroke_max_m / st.stroke_per_rad_m;
  double lo = -0.05 * q_max, hi = q_max;
  if (residual(hi) < 0) return hi;  // bottomed: the load exceeds the oleo's full-stroke force
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// 3. Height, roll and pitch over the deck (ship axes) putting each axle at its target height
// (Gauss-Newton from `s`).
Vec3 deck_pose(const DynamicsContext& ctx, const Placement& pl, const State& x,
               const std::array<double, kMaxStations>& target_axle_z, Vec3 s) {
  const AircraftModel& model = *ctx.model;
  const int n = static_cast<int>(model.stations.size());
  auto axle_heights = [&](const Vec3& p) {
    const Mat3 R = rotation_from_euler(p.y(), p.z(), pl.yaw_rad);
    Eigen::VectorXd h(n);
    for (int i = 0; i < n; ++i)
      h[i] = p.x() +
             (R * station_geometry(model.stations[i], x[state_index::kStation + i]).axle_A).z() -
             target_axle_z[static_cast<std::size_t>(i)];
    return h;
  };
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd r0 = axle_heights(s);
    Eigen::Matrix<double, Eigen::Dynamic, 3> Jm(n, 3);
    for (int k = 0; k < 3; ++k) {
      Vec3 d = s;
      d[k] += 1e-7;
      Jm.col(k) = (axle_heights(d) - r0) / 1e-7;
    }
    if (!ctx.dofs.rotation[0]) Jm.col(1).setZero();
    if (!ctx.dofs.rotation[1]) Jm.col(2).setZero();
    const Vec3 step = Jm.completeOrthogonalDecomposition().solve(r0);
    s -= step;
    if (step.norm() < 1e-13) break;
  }
  return s;
}

}  // namespace

Vec3 gravity_S(const DynamicsContext& ctx) {
  return still_deck(ctx).R_ES.transpose() * Vec3(0.0, 0.0, kGravity);
}

State static_equilibrium(const DynamicsContext& ctx, const Placement& pl) {
  const AircraftModel& model = *ctx.model;
  const int n = static_cast<int>(model.stations.size());
  const ShipKinematics K = still_deck(ctx);
  const Vec3 g_S = K.R_ES.transpose() * Vec3(0.0, 0.0, kGravity);
  State x = State::Zero();
  Vec3 z_phi_theta(ctx.deck.z_S, 0.0, 0.0);  // CG height (ship z), roll, pitch over the deck
  // The loads depend on the axle positions and the CG height, which depend on the loads: a few
  // fixed-point passes (the first with the extended gear and h = 0) converge to rounding.
  for (int pass = 0; pass < 4; ++pass) {
    const Mat3 R_SA = rotation_from_euler(z_phi_theta.y(), z_phi_theta.z(), pl.yaw_rad);
    const double h = ctx.deck.z_S - z_phi_theta.x();
    const Eigen::VectorXd tire_load = station_tire_loads(ctx, pl, R_SA, x, g_S, h);
    std::array<double, kMaxStations> target_axle_z{};
    for (int i = 0; i < n; ++i) {
      const StationParams& st = model.stations[i];
      const double body_load = tire_load[i] - st.unsprung_mass_kg * g_S.z();
      const double defl = tire_static_deflection(st.tire, tire_load[i] / st.wheels);
      target_axle_z[static_cast<std::size_t>(i)] = ctx.deck.z_S - (st.tire.radius_m - defl);
      x[state_index::kStation + i] = static_station_coordinate(st, body_load);
    }
    z_phi_theta = deck_pose(ctx, pl, x, target_axle_z, z_phi_theta);
  }
  // Deck (ship) axes to earth axes by the ship's pose at t = 0.
  const Mat3 R_SA = rotation_from_euler(z_phi_theta.y(), z_phi_theta.z(), pl.yaw_rad);
  const Quat q(K.R_ES * R_SA);
  x.segment<3>(state_index::kPosition) = K.p_E + K.R_ES * Vec3(pl.x_S, pl.y_S, z_phi_theta.x());
  x[state_index::kQuat] = q.w();
  x[state_index::kQuat + 1] = q.x();
  x[state_index::kQuat + 2] = q.y();
  x[state_index::kQuat + 3] = q.z();
  return x;
}

InplaneLoads inplane_loads(const DynamicsContext& ctx, State& x) {
  const AircraftModel& model = *ctx.model;
  const ShipKinematics K = still_deck(ctx);
  const Pose a = pose_of(x);
  const Vec3 g_S = K.R_ES.transpose() * Vec3(0.0, 0.0, kGravity);
  const Vec2 weight = model.mass_kg * g_S.head<2>();  // deck-plane weight share on the aircraft
  const Vec3 cg_S = K.R_ES.transpose() * (a.p - K.p_E);
  InplaneLoads out;
  // Deck-plane force and yaw moment (about the CG, ship z) the tires must apply.
  Vec2 force = -weight;
  double yaw_moment = 0.0;
  if (model.probe.fitted && ctx.probe.engaged) {
    out.probe_S = Vec3(-weight.x(), -weight.y(), 0.0);
    const Vec3 r = K.R_ES.transpose() * (a.p + a.R * model.probe.tip_A - K.p_E) - cg_S;
    force.setZero();
    yaw_moment = -(r.x() * out.probe_S.y() - r.y() * out.probe_S.x());
  }
  // One column per stiff direction of each wheel: (direction, its yaw moment arm); weight: the
  // wheel's normal load.
  struct Dir {
    int k;
    Vec2 e;
  };
  std::vector<Dir> dirs;
  std::vector<Vec2> arm;
  std::vector<double> load;
  const Vec3 x_S = K.R_ES.transpose() * a.R.col(0);
  for (std::size_t i = 0; i < model.stations.size(); ++i) {
    const StationParams& st = model.stations[i];
    const Vec3 axle =
        a.p + a.R * station_geometry(st, x[state_index::kStation + static_cast<int>(i)]).axle_A;
    const Vec2 h = wheel_heading(st, x_S);
    const WheelMode mode = wheel_mode(ctx, st);
    for (int j = 0; j < st.wheels; ++j) {
      const int k = static_cast<int>(i) * kMaxWheelsPerStation + j;
      const Vec3 r_S = K.R_ES.transpose() * (axle + a.R * wheel_offset_A(st, j) - K.p_E);
      const double fz =
          tire_vertical_force(st.tire, r_S.z() + st.tire.radius_m - ctx.deck.z_S, 0.0);
      if (!(fz > 0.0)) continue;
      auto add = [&](const Vec2& e) {
        dirs.push_back({k, e});
        arm.push_back((r_S - cg_S).head<2>());
        load.push_back(fz);
      };
      if (mode == WheelMode::braked) add(h);
      if (mode != WheelMode::free_castor) add(Vec2(-h.y(), h.x()));
    }
  }
  x.segment<2 * kMaxWheels>(state_index::kTire).setZero();
  if (dirs.empty()) return out;
  const int nd = static_cast<int>(dirs.size());
  Eigen::MatrixXd A(3, nd);
  Eigen::VectorXd w(nd);
  for (int c = 0; c < nd; ++c) {
    const Vec2& e = dirs[static_cast<std::size_t>(c)].e;
    const Vec2& r = arm[static_cast<std::size_t>(c)];
    A.col(c) << e.x(), e.y(), r.x() * e.y() - r.y() * e.x();
    w[c] = load[static_cast<std::size_t>(c)];
  }
  // Least-norm (weighted by the normal loads) shares: a = W A^T (A W A^T)^+ b. Where the
  // directions cannot balance the load (brakes off, castoring), the rest is left to roll.
  const Eigen::MatrixXd AW = A * w.asDiagonal();
  const Eigen::Vector3d b(force.x(), force.y(), yaw_moment);
  const Eigen::VectorXd a_dir =
      AW.transpose() * (AW * A.transpose()).completeOrthogonalDecomposition().solve(b);
  for (int c = 0; c < nd; ++c) {
    const Dir& d = dirs[static_cast<std::size_t>(c)];
    x.segment<2>(state_index::kTire + 2 * d.k) += a_dir[c] * d.e;
  }
  return out;
}

}  // namespace dicamp::core
