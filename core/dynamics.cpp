#include "core/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <array>
#include <cmath>

#include "core/station_balance.hpp"

namespace dicamp::core {
namespace {

using namespace state_index;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Smooth 0 -> 1 ramp (C2 quintic) and its first two derivatives.
void ramp(double t, double T, double& r, double& rd, double& rdd) {
  if (T <= 0.0 || t >= T) {
    r = 1.0;
    rd = rdd = 0.0;
    return;
  }
  if (t <= 0.0) {
    r = rd = rdd = 0.0;
    return;
  }
  const double u = t / T;
  r = u * u * u * (10 - 15 * u + 6 * u * u);
  rd = 30 * u * u * (1 - u) * (1 - u) / T;
  rdd = 60 * u * (1 - u) * (1 - 2 * u) / (T * T);
}

// Solves M acc = b for the 9x9 SPD mass matrix. The station block is diagonal, so its Schur
// complement leaves a 6x6 SPD system for the body, factorised by a plain fixed-size Cholesky:
// ~4x fewer operations than a general 9x9 LLT, and no dynamic-size kernels in the hot loop.
Vec9 solve_mass_matrix(const Mat9& M, const Vec9& b) {
  Eigen::Matrix<double, 6, 6> A = M.block<6, 6>(0, 0);
  Eigen::Matrix<double, 6, 1> r = b.head<6>();
  double inv_d[3];
  for (int i = 0; i < 3; ++i) {
    inv_d[i] = 1.0 / M(6 + i, 6 + i);
    const auto Bi = M.block<6, 1>(0, 6 + i);
    A.noalias() -= (Bi * inv_d[i]) * Bi.transpose();
    r -= Bi * (inv_d[i] * b[6 + i]);
  }
  // In-place Cholesky A = L L^T (lower), then forward and back substitution.
  for (int j = 0; j < 6; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    const double l = std::sqrt(d);
    A(j, j) = l;
    for (int i = j + 1; i < 6; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= A(i, k) * A(j, k);
      A(i, j) = v / l;
    }
  }
  for (int i = 0; i < 6; ++i) {
    double v = r[i];
    for (int k = 0; k < i; ++k) v -= A(i, k) * r[k];
    r[i] = v / A(i, i);
  }
  for (int i = 5; i >= 0; --i) {
    double v = r[i];
    for (int k = i + 1; k < 6; ++k) v -= A(k, i) * r[k];
    r[i] = v / A(i, i);
  }
  Vec9 x;
  x.head<6>() = r;
  for (int i = 0; i < 3; ++i) x[6 + i] = inv_d[i] * (b[6 + i] - M.block<6, 1>(0, 6 + i).dot(r));
  return x;
}

}  // namespace

void prepare_context(DynamicsContext& ctx) {
  // The configured mass, CG (the aircraft origin) and inertia are the whole aircraft's; the
  // unsprung point masses sit at the axles (fully extended), so the sprung body's CG lies where
  // the whole CG stays at the origin, and it gets the remaining inertia about its own CG.
  const AircraftModel& m = *ctx.model;
  Vec3 first_moment = Vec3::Zero();
  for (const auto& s : m.stations)
    first_moment += s.unsprung_mass_kg * station_geometry(s, 0.0).axle_A;
  ctx.sprung_cg_A = -first_moment / m.sprung_mass();
  Mat3 I = m.inertia_A;
  if (ctx.massless_stations) {
    ctx.inertia_body_A = I;  // the unsprung inertia rides with the body: whole mass at the origin
    ctx.inertia_body_inv_A = I.inverse();
    return;
  }
  auto parallel_axis = [](double mass, const Vec3& r) {
    return mass * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  };
  for (const auto& s : m.stations)
    I -= parallel_axis(s.unsprung_mass_kg, station_geometry(s, 0.0).axle_A);
  I -= parallel_axis(m.sprung_mass(), ctx.sprung_cg_A);
  ctx.inertia_body_A = I;
  ctx.inertia_body_inv_A = I.inverse();
}

namespace {

// The ramp-in's scaling of a ship-motion sample within ramp_s: q and qd always, qdd and the
// wave where the sample has them (`full`; pose_rate leaves them zero).
void ramp_in(const DynamicsContext& ctx, double t, bool full, MotionSample& m) {
  if (!(ctx.ramp_s > 0.0 && t < ctx.ramp_s)) return;
  double r, rd, rdd;
  ramp(t, ctx.ramp_s, r, rd, rdd);
  const Vec6 q = m.q, qd = m.qd;
  m.q = r * q;
  m.qd = r * qd + rd * q;
  if (!full) return;
  m.qdd = r * m.qdd + 2 * rd * qd + rdd * q;
  m.wave *= r;
}

}  // namespace

MotionSample ship_motion_at(const DynamicsContext& ctx, double t) {
  if (!ctx.motion) return ctx.fixed_ship;
  MotionSample m = (*ctx.motion)(t);
  ramp_in(ctx, t, true, m);
  return m;
}

MotionSample ship_pose_rate_at(const DynamicsContext& ctx, double t) {
  if (!ctx.motion) return ctx.fixed_ship;
  MotionSample m = ctx.motion->pose_rate(t);
  ramp_in(ctx, t, false, m);
  return m;
}

namespace {

// The body's pose and rates from the state, and the ship's kinematics at t (positions and
// velocities: nothing here reads the ship's accelerations).
BodyState body_state(const DynamicsContext& ctx, double t, const State& x) {
  BodyState B;
  B.K = ship_pose_kinematics(ship_pose_rate_at(ctx, t));
  B.p = x.segment<3>(kPosition);
  const Quat quat(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  B.R = quat.normalized().toRotationMatrix();
  B.v = x.segment<3>(kVelocity);
  B.w_A = x.segment<3>(kOmega);
  B.w = B.R * B.w_A;
  // The wheel planes' heading over the deck and its rate, from the relative angular velocity of
  // aircraft and ship.
  const Vec3 x_S = B.K.R_ES.transpose() * B.R.col(0);  // aircraft x axis in ship axes
  B.deck_heading = x_S.head<2>().normalized();
  const Vec3 xd_S = (B.K.R_ES.transpose() * B.w - B.K.w_S).cross(x_S);
  B.deck_heading_rate =
      (x_S.x() * xd_S.y() - x_S.y() * xd_S.x()) / (x_S.x() * x_S.x() + x_S.y() * x_S.y());
  return B;
}

// The sprung body's rows of M acc = b (rows 0-5: translation and rotation about the reference
// point, earth axes). The sprung weight acts at the sprung CG c, offset from the reference point
// (the whole aircraft's CG) so that with the unsprung weights at the axles the whole weight acts
// at the origin. Massless stations: the unsprung inertia rides with the body (whole mass and
// inertia at the origin), while the unsprung weight still acts at the axle through the station
// (add_station), so the oleos carry what they carry in the unsprung-mass model and both models
// share one static equilibrium. Unsprung masses: the sprung body is a rigid body whose CG is c
// from the reference point (Newton-Euler about the reference point).
void add_rigid_body(const DynamicsContext& ctx, const BodyState& B, Mat9& M, Vec9& b) {
  const AircraftModel& model = *ctx.model;
  const Vec3& w = B.w;
  const Vec3 gz(0.0, 0.0, kGravity);
  const Mat3 I_E = B.R * ctx.inertia_body_A * B.R.transpose();
  const double m_s = model.sprung_mass();
  const Vec3 c_E = B.R * ctx.sprung_cg_A;
  const Vec3 W_s = m_s * gz;
  if (ctx.massless_stations) {
    M.block<3, 3>(0, 0) = model.mass_kg * Mat3::Identity();
    M.block<3, 3>(3, 3) = I_E;
    b.segment<3>(0) = W_s;
    b.segment<3>(3) = c_E.cross(W_s) - w.cross(I_E * w);
  } else {
    const Mat3 cx = skew(c_E);
    const Vec3 F_c = W_s - m_s * w.cross(w.cross(c_E));  // gravity less the centripetal share
    M.block<3, 3>(0, 0) = m_s * Mat3::Identity();
    M.block<3, 3>(0, 3) = -m_s * cx;
    M.block<3, 3>(3, 0) = m_s * cx;
    M.block<3, 3>(3, 3) = I_E - m_s * cx * cx;
    b.segment<3>(0) = F_c;
    b.segment<3>(3) = c_E.cross(F_c) - w.cross(I_E * w);
  }
}

void record_station(const State& x, int i, const StationForces& s, Evaluation* eval) {
  if (!eval) return;
  StationState& ss = eval->stations[i];
  ss.q = x[kStation + i];
  ss.q_rate = s.q_rate;
  ss.stroke = s.g.stroke;
  ss.stroke_rate = s.g.dstroke_dq * s.q_rate;
  ss.oleo = s.oleo;
}

// A force-element station's share of b (rows 0-5): the ground force and the unsprung weight at
// the axle. It has no row of its own: its coordinate rate is the force balance's root.
void add_force_element(const DynamicsContext& ctx, int i, const StationForces& s, const State& x,
                       Vec9& b, State& dx, Evaluation* eval) {
  const StationParams& st = ctx.model->stations[static_cast<std::size_t>(i)];
  const Vec3 G = s.ground_force_E + st.unsprung_mass_kg * Vec3(0.0, 0.0, kGravity);
  b.segment<3>(0) += G;
  b.segment<3>(3) += s.r.cross(G) + s.ground_moment_E;
  dx[kStation + i] = ctx.dofs.station[static_cast<std::size_t>(i)] ? s.q_rate : 0.0;
  record_station(x, i, s, eval);
}

// Station i in M acc = b: its unsprung point mass at the axle (none for a force element, whose
// row is an identity with zero acceleration), the ground force and unsprung weight on the body,
// and its own row; a force element's coordinate rate is the force balance's root.
void add_station(const DynamicsContext& ctx, const BodyState& B, int i, const StationForces& s,
                 const State& x, Mat9& M, Vec9& b, State& dx, Evaluation* eval) {
  const StationParams& st = ctx.model->stations[static_cast<std::size_t>(i)];
  const bool massless = ctx.massless_stations;
  const Vec3 gz(0.0, 0.0, kGravity);
  const Vec3& w = B.w;
  const Vec3& r = s.r;
  const Vec3& J = s.J;
  const double qdi = s.q_rate;
  const double mu = massless ? 0.0 : st.unsprung_mass_kg;  // inertia at the axle
  const Vec3 G = s.ground_force_E + st.unsprung_mass_kg * gz;
  const Vec3 dJ = B.R * s.g.dJ_A;  // only this model reads it: not in StationForces
  const Vec3 c = w.cross(w.cross(r)) + 2.0 * w.cross(J * qdi) + dJ * (qdi * qdi);

  const Mat3 rx = skew(r);
  M.block<3, 3>(0, 0) += mu * Mat3::Identity();
  M.block<3, 3>(0, 3) -= mu * rx;
  M.block<3, 3>(3, 0) += mu * rx;
  M.block<3, 3>(3, 3) -= mu * rx * rx;
  M.block<3, 1>(0, 6 + i) = mu * J;
  M.block<1, 3>(6 + i, 0) = mu * J.transpose();
  const Vec3 rJ = r.cross(J);
  M.block<3, 1>(3, 6 + i) = mu * rJ;
  M.block<1, 3>(6 + i, 3) = mu * rJ.transpose();
  M(6 + i, 6 + i) = massless ? 1.0 : mu * J.squaredNorm();
  b.segment<3>(0) += G - mu * c;
  b.segment<3>(3) += r.cross(G) + s.ground_moment_E - mu * r.cross(c);
  b[6 + i] = massless ? 0.0 : J.dot(G) - s.oleo.total * s.g.dstroke_dq - mu * J.dot(c);
  if (massless) dx[kStation + i] = ctx.dofs.station[static_cast<std::size_t>(i)] ? qdi : 0.0;
  record_station(x, i, s, eval);
}

// An external force on the sprung body at r_E from the reference point (earth axes).
void apply_load(Vec9& b, const Vec3& F_E, const Vec3& r_E) {
  b.segment<3>(0) += F_E;
  b.segment<3>(3) += r_E.cross(F_E);
}

void add_rotor(const DynamicsContext& ctx, const BodyState& B, double t, Vec9& b,
               Evaluation* eval) {
  const AircraftModel& model = *ctx.model;
  const double thrust = rotor_thrust_fraction(ctx, t);
  if (!model.rotor.fitted || ctx.rotor.mode == RotorMode::stopped) return;
  const Vec3 r_hub = B.R * model.rotor.hub_A;
  const Vec3 air_A = B.R.transpose() * (ctx.air_velocity_E - B.v - B.w.cross(r_hub));
  const Vec3 F_A = rotor_force(model.rotor, ctx.rotor, model.mass_kg * kGravity, air_A, thrust);
  apply_load(b, B.R * F_A, r_hub);
  if (eval) {
    eval->rotor_force_A = F_A;
    eval->rotor_thrust_fraction = -F_A.z() / (model.mass_kg * kGravity);
  }
}

void add_fuselage_drag(const DynamicsContext& ctx, const BodyState& B, Vec9& b, Evaluation* eval) {
  const AircraftModel& model = *ctx.model;
  const Vec3 r_cp = B.R * model.aero.center_of_pressure_A;
  const Vec3 air_A = B.R.transpose() * (ctx.air_velocity_E - B.v - B.w.cross(r_cp));
  const Vec3 F_A = fuselage_drag(model.aero, air_A);
  apply_load(b, B.R * F_A, r_cp);
  if (eval) {
    eval->aero_force_A = F_A;
    eval->air_velocity_A = air_A;
  }
}

void add_probe(const DynamicsContext& ctx, const BodyState& B, double t, Vec9& b,
               Evaluation* eval) {
  const AircraftModel& model = *ctx.model;
  if (!(model.probe.fitted && ctx.probe.engaged)) return;
  const ShipKinematics& K = B.K;
  const Vec3 r_tip = B.R * model.probe.tip_A;
  const Vec3 tip_S = K.R_ES.transpose() * (B.p + r_tip - K.p_E);
  const Vec3 v_tip_S = K.R_ES.transpose() * (B.v + B.w.cross(r_tip) - K.v_E) - K.w_S.cross(tip_S);
  const Vec3 traverse(ctx.probe.traverse_speed_m_s, 0.0, 0.0);
  const Vec3 d = tip_S - (ctx.probe.anchor_S + traverse * t);
  const ProbeForce pf = probe_force(model.probe, ctx.probe, d, v_tip_S - traverse);
  apply_load(b, K.R_ES * pf.force_S, r_tip);
  if (eval) {
    eval->securing_force_E += K.R_ES * pf.force_S;
    eval->probe = pf;
    eval->probe_deflection_S = d;
  }
}

void add_lashings(const DynamicsContext& ctx, const BodyState& B, Vec9& b, Evaluation* eval) {
  const ShipKinematics& K = B.K;
  for (std::size_t k = 0; k < ctx.lashings.size() && k < static_cast<std::size_t>(kMaxLashings);
       ++k) {
    const LashingParams& l = ctx.lashings[k];
    const Vec3 r_a = B.R * l.aircraft_A;
    const Vec3 deck_E = K.p_E + K.R_ES * l.deck_S;
    const Vec3 v_deck = K.v_E + K.R_ES * K.w_S.cross(l.deck_S);
    const Vec3 span = deck_E - (B.p + r_a);
    const double len = span.norm();
    const Vec3 dir = span / std::max(len, 1e-9);
    const double rate = dir.dot(v_deck - B.v - B.w.cross(r_a));
    const double tension = lashing_tension(l, len, rate);
    apply_load(b, tension * dir, r_a);
    if (eval) {
      eval->securing_force_E += tension * dir;
      eval->lashing_force_S[k] = K.R_ES.transpose() * (tension * dir);
      eval->lashing_tension[k] = tension;
      eval->lashing_length[k] = len;
    }
  }
}

// Frozen DOFs and unused station slots: identity rows, zero acceleration.
void freeze_dofs(const DynamicsContext& ctx, int n_st, Mat9& M, Vec9& b) {
  auto freeze = [&](int k) {
    M.row(k).setZero();
    M.col(k).setZero();
    M(k, k) = 1.0;
    b[k] = 0.0;
  };
  for (int k = 0; k < 3; ++k) {
    if (!ctx.dofs.translation[k]) freeze(k);
    if (!ctx.dofs.rotation[k]) freeze(3 + k);
  }
  for (int i = 0; i < kMaxStations; ++i)
    if (i >= n_st || !ctx.dofs.station[i]) freeze(6 + i);
}

// Rates of the body states from the accelerations (a: CG, earth axes; alpha_A: angular, body
// axes). q' = 1/2 q (x) (0, w_A), plus a gentle pull back onto |q| = 1 against integration drift.
void body_rates(const BodyState& B, const State& x, const Vec3& a, const Vec3& alpha_A, State& dx) {
  dx.segment<3>(kPosition) = B.v;
  dx.segment<3>(kVelocity) = a;
  dx.segment<3>(kOmega) = alpha_A;
  const double qw = x[kQuat], qx = x[kQuat + 1], qy = x[kQuat + 2], qz = x[kQuat + 3];
  const double pw = B.w_A.x(), pq = B.w_A.y(), pr = B.w_A.z();
  const double drift = 1.0 - (qw * qw + qx * qx + qy * qy + qz * qz);
  dx[kQuat] = 0.5 * (-qx * pw - qy * pq - qz * pr) + drift * qw;
  dx[kQuat + 1] = 0.5 * (qw * pw + qy * pr - qz * pq) + drift * qx;
  dx[kQuat + 2] = 0.5 * (qw * pq + qz * pw - qx * pr) + drift * qy;
  dx[kQuat + 3] = 0.5 * (qw * pr + qx * pq - qy * pw) + drift * qz;
}

// Unsprung-mass stations: coordinate and rate states (force elements set theirs in add_station).
void station_rates(const DynamicsContext& ctx, int n_st, const State& x, const Vec9& acc,
                   State& dx) {
  if (ctx.massless_stations) return;
  for (int i = 0; i < n_st; ++i) {
    dx[kStation + i] = ctx.dofs.station[i] ? x[kStationRate + i] : 0.0;
    dx[kStationRate + i] = acc[6 + i];
  }
}

// The loads on the sprung body besides gravity and the stations.
void add_external_loads(const DynamicsContext& ctx, const BodyState& B, double t, Vec9& b,
                        Evaluation* eval) {
  add_rotor(ctx, B, t, b, eval);
  add_fuselage_drag(ctx, B, b, eval);
  add_probe(ctx, B, t, b, eval);
  add_lashings(ctx, B, b, eval);
}

void record_body(const BodyState& B, const Vec3& a, const Vec3& alpha_A, Evaluation* eval) {
  if (!eval) return;
  eval->ship = B.K;
  eval->R_EA = B.R;
  eval->accel_E = a;
  eval->alpha_E = B.R * alpha_A;
}

// Force-element stations carry no inertia, so M is block diagonal (m I, I_E, identity rows for
// the stations) and the accelerations follow from b without a factorisation: a = F / m and
// I_A alpha_A = R^T moment, with I_A^-1 precomputed. A frozen rotation couples the rotation rows
// (I_E is full), so that case takes the general solve.
bool block_diagonal_mass(const DynamicsContext& ctx) {
  const auto& r = ctx.dofs.rotation;
  return ctx.massless_stations && r[0] && r[1] && r[2];
}

void evaluate_force_elements(const DynamicsContext& ctx, DynamicsWorkspace& ws, const BodyState& B,
                             double t, const State& x, State& dx, Evaluation* eval) {
  const AircraftModel& model = *ctx.model;
  Vec9 b = Vec9::Zero();
  const Vec3 W_s = model.sprung_mass() * Vec3(0.0, 0.0, kGravity);
  // The gyroscopic moment w x I_E w, taken in body axes: R (w_A x I_A w_A).
  b.segment<3>(0) = W_s;
  b.segment<3>(3) =
      (B.R * ctx.sprung_cg_A).cross(W_s) - B.R * B.w_A.cross(ctx.inertia_body_A * B.w_A);
  const int n_st = static_cast<int>(model.stations.size());
  for (int i = 0; i < n_st; ++i) {
    RootWarmStart& warm = ws.station_rate[static_cast<std::size_t>(i)];
    add_force_element(ctx, i, station_forces(ctx, warm, B, i, x, dx, eval), x, b, dx, eval);
  }
  add_external_loads(ctx, B, t, b, eval);
  Vec3 a = b.head<3>() / model.mass_kg;
  for (int k = 0; k < 3; ++k)
    if (!ctx.dofs.translation[k]) a[k] = 0.0;
  const Vec3 alpha_A = ctx.inertia_body_inv_A * (B.R.transpose() * b.segment<3>(3));
  body_rates(B, x, a, alpha_A, dx);
  record_body(B, a, alpha_A, eval);
}

}  // namespace

// The body and the unsprung point masses are solved together: M acc = b, 9x9 (body 6, stations
// 3); force-element stations with free rotations skip the solve (evaluate_force_elements).
void evaluate_dynamics(const DynamicsContext& ctx, DynamicsWorkspace& ws, double t, const State& x,
                       State& dx, Evaluation* eval) {
  const BodyState B = body_state(ctx, t, x);
  dx.setZero();
  if (block_diagonal_mass(ctx)) return evaluate_force_elements(ctx, ws, B, t, x, dx, eval);
  Mat9 M = Mat9::Zero();
  Vec9 b = Vec9::Zero();
  add_rigid_body(ctx, B, M, b);
  const int n_st = static_cast<int>(ctx.model->stations.size());
  for (int i = 0; i < n_st; ++i) {
    RootWarmStart& warm = ws.station_rate[static_cast<std::size_t>(i)];
    const StationForces s = station_forces(ctx, warm, B, i, x, dx, eval);
    add_station(ctx, B, i, s, x, M, b, dx, eval);
  }
  add_external_loads(ctx, B, t, b, eval);
  freeze_dofs(ctx, n_st, M, b);

  const Vec9 acc = solve_mass_matrix(M, b);
  const Vec3 a = acc.segment<3>(0), alpha_A = B.R.transpose() * acc.segment<3>(3);
  body_rates(B, x, a, alpha_A, dx);
  station_rates(ctx, n_st, x, acc, dx);
  record_body(B, a, alpha_A, eval);
}

double rotor_thrust_fraction(const DynamicsContext& ctx, double t) {
  if (ctx.rotor.mode != RotorMode::descent) return ctx.rotor.thrust_fraction;
  if (ctx.touchdown_time < 0.0 || t <= ctx.touchdown_time) return ctx.rotor.thrust_fraction;
  return ctx.rotor.thrust_fraction * std::exp(-(t - ctx.touchdown_time) / ctx.rotor.decay_time_s);
}

Vec3 probe_tip_S(const DynamicsContext& ctx, double t, const State& x) {
  const ShipKinematics K = ship_kinematics(ship_motion_at(ctx, t));
  const Pose a = pose_of(x);
  return K.R_ES.transpose() * (a.p + a.R * ctx.model->probe.tip_A - K.p_E);
}

double lashing_length(const DynamicsContext& ctx, double t, const State& x,
                      const LashingParams& l) {
  const ShipKinematics K = ship_kinematics(ship_motion_at(ctx, t));
  const Pose a = pose_of(x);
  return (K.p_E + K.R_ES * l.deck_S - (a.p + a.R * l.aircraft_A)).norm();
}

bool any_wheel_in_contact(const DynamicsContext& ctx, double t, const State& x) {
  const ShipKinematics K = ship_kinematics(ship_motion_at(ctx, t));
  const Pose a = pose_of(x);
  const AircraftModel& m = *ctx.model;
  for (std::size_t i = 0; i < m.stations.size(); ++i) {
    const StationParams& st = m.stations[i];
    const Vec3 axle = a.p + a.R * station_geometry(st, x[kStation + static_cast<int>(i)]).axle_A;
    for (int j = 0; j < st.wheels; ++j) {
      const Vec3 r_S = K.R_ES.transpose() * (axle + a.R * wheel_offset_A(st, j) - K.p_E);
      if (r_S.z() + st.tire.radius_m - ctx.deck.z_S > 0.0) return true;
    }
  }
  return false;
}

}  // namespace dicamp::core
