#include "core/station_balance.hpp"

#include <array>
#include <limits>

namespace dicamp::core {
namespace {

using namespace state_index;

// Wheel kinematics and tire parts that do not depend on the station rate qd (the force balance
// varies only qd): contact geometry, the hub and patch velocities at qd = 0 (both affine in qd
// with slope J in ship axes), the tire's spring and its horizontal model's fixed part.
struct WheelFrame {
  Vec3 pc_S, pc_E, arm_E, v_rel0, u0;
  double defl;
  TireVerticalSpring vertical;     // the tire's spring at defl
  TireHorizontalFrame horizontal;  // its horizontal model at the wheel plane and force state
};
using WheelFrames = std::array<WheelFrame, kMaxWheelsPerStation>;

// The wheel plane over the deck: its heading, and the heading's rate from the relative angular
// velocity of aircraft and ship.
struct WheelPlane {
  WheelMode mode;
  Vec2 heading;
  double heading_rate;
};

WheelPlane wheel_plane(const DynamicsContext& ctx, const BodyState& B, const StationParams& st) {
  return {wheel_mode(ctx, st), wheel_heading_of(st, B.deck_heading), B.deck_heading_rate};
}

WheelFrames wheel_frames(const DynamicsContext& ctx, const BodyState& B, const StationParams& st,
                         const Vec3& r, const WheelPlane& plane, const State& x, int i) {
  const ShipKinematics& K = B.K;
  WheelFrames wf;
  const Vec3 v_axle0 = B.v + B.w.cross(r);
  for (int j = 0; j < st.wheels; ++j) {
    WheelFrame& f = wf[static_cast<std::size_t>(j)];
    const Vec3 off = B.R * wheel_offset_A(st, j);
    const Vec3 p_w = B.p + r + off;
    const Vec3 v_w0 = v_axle0 + B.w.cross(off);
    const Vec3 r_S = K.R_ES.transpose() * (p_w - K.p_E);
    f.v_rel0 = K.R_ES.transpose() * (v_w0 - K.v_E) - K.w_S.cross(r_S);
    f.defl = r_S.z() + st.tire.radius_m - ctx.deck.z_S;
    f.pc_S = Vec3(r_S.x(), r_S.y(), ctx.deck.z_S);
    f.pc_E = K.p_E + K.R_ES * f.pc_S;
    f.arm_E = f.pc_E - (B.p + r);
    // The contact patch moves with the wheel hub rotated about the body rates (braked wheel).
    const Vec3 v_c_E0 = v_w0 + B.w.cross(f.pc_E - p_w);
    f.u0 = K.R_ES.transpose() * (v_c_E0 - K.v_E) - K.w_S.cross(f.pc_S);
    f.vertical = tire_vertical_spring(st.tire, f.defl);
    f.horizontal = tire_horizontal_frame(st.tire, ctx.deck.friction, plane.mode, plane.heading,
                                         plane.heading_rate,
                                         x.segment<2>(kTire + 2 * (i * kMaxWheelsPerStation + j)));
  }
  return wf;
}

// The deck's force on a station's wheels and its moment about the axle, for a station rate qd.
// The tire-state rates and wheel outputs are stored at each evaluation, so the last
// evaluation's are the ones kept (last_qd says which qd that was).
struct StationGround {
  const DynamicsContext& ctx;
  const ShipKinematics& K;
  const StationParams& st;
  int i;
  const WheelFrames& wf;
  WheelPlane plane;
  Vec3 J_S;  // dr/dq, ship axes: the slope of the wheel velocities in qd
  State& dx;
  Evaluation* eval;
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  double last_qd = std::numeric_limits<double>::quiet_NaN();

  void operator()(double qd) {
    last_qd = qd;
    force.setZero();
    moment.setZero();
    for (int j = 0; j < st.wheels; ++j) {
      const WheelFrame& f = wf[static_cast<std::size_t>(j)];
      const int k = i * kMaxWheelsPerStation + j;
      const Vec3 v_rel = f.v_rel0 + qd * J_S;
      const Vec2 u = f.u0.head<2>() + qd * J_S.head<2>();
      const double fz = tire_vertical_force(st.tire, f.vertical, v_rel.z());
      const TireHorizontal th = tire_horizontal(st.tire, ctx.deck.friction, f.horizontal, u, fz);
      const Vec3 F_E = K.R_ES * Vec3(th.force.x(), th.force.y(), -fz);
      force += F_E;
      moment += f.arm_E.cross(F_E) + K.R_ES.col(2) * th.yaw_moment;
      dx.segment<2>(kTire + 2 * k) = th.f_rate;
      if (eval) record_wheel(eval->stations[i].wheels[j], f, v_rel, fz, th, F_E);
    }
  }

  void record_wheel(WheelState& ws, const WheelFrame& f, const Vec3& v_rel, double fz,
                    const TireHorizontal& th, const Vec3& F_E) const {
    const Vec2& heading = plane.heading;
    ws.contact = fz > 0.0;
    ws.deflection = f.defl;
    ws.deflection_rate = v_rel.z();
    ws.fz = fz;
    ws.fx_wheel = heading.dot(th.force);
    ws.fy_wheel = heading.x() * th.force.y() - heading.y() * th.force.x();
    ws.sliding = th.sliding;
    ws.force_E = F_E;
    ws.contact_S = f.pc_S;
  }
};

// Oleo force at the station rate qd: the spring part (stroke only, once per station) plus the
// rate-dependent parts, the friction from the ground force's share across the strut (bearing).
OleoForces oleo_at(const StationParams& st, const StationGeometry& g, const OleoForces& spring_only,
                   const Vec3& Jn, const Vec3& ground_force, double qd) {
  const Vec3 bearing = ground_force - ground_force.dot(Jn) * Jn;
  return oleo_with_rate(st.oleo, spring_only, g.dstroke_dq * qd, bearing.norm());
}

// Dynaface's force-element station: no unsprung inertia, so the station rate makes the ground's
// generalized force (with the unsprung weight) equal the oleo's:
// J.(Fg(qd) + m_u g) = F_oleo(s, s' qd) s'. The residual falls monotonically with qd (more
// compression rate: less tire, more oleo force), so the bracketed solver finds the unique root.
double force_element_rate(const StationParams& st, const StationForces& s,
                          const OleoForces& spring_only, const Vec3& Jn, StationGround& ground,
                          RootWarmStart& warm, OleoForces& last_oleo) {
  const Vec3 gz(0.0, 0.0, kGravity);
  const double weight_q = st.unsprung_mass_kg * s.J.dot(gz);
  auto residual = [&](double qd) {
    ground(qd);
    last_oleo = oleo_at(st, s.g, spring_only, Jn, ground.force, qd);
    return s.J.dot(ground.force) + weight_q - last_oleo.total * s.g.dstroke_dq;
  };
  // 1e-6 of the spring force (~0.03 N on a main gear): the root's error moves the peak loads by
  // ~5e-5 relative, below the integration error at the campaign's rel_tol 1e-3 (~1e-4), and
  // takes ~half the residuals of 1e-9.
  const double tol = 1e-6 * (std::abs(spring_only.spring) + 1.0);
  return find_falling_root(residual, tol, warm);
}

}  // namespace

StationForces station_forces(const DynamicsContext& ctx, RootWarmStart& warm, const BodyState& B,
                             int i, const State& x, State& dx, Evaluation* eval) {
  const StationParams& st = ctx.model->stations[static_cast<std::size_t>(i)];
  StationForces s;
  s.g = station_geometry(st, x[kStation + i]);
  s.r = B.R * s.g.axle_A;
  s.J = B.R * s.g.J_A;
  const WheelPlane plane = wheel_plane(ctx, B, st);
  const WheelFrames wf = wheel_frames(ctx, B, st, s.r, plane, x, i);
  StationGround ground{ctx, B.K, st, i, wf, plane, B.K.R_ES.transpose() * s.J, dx, eval};
  const Vec3 Jn = s.J.normalized();
  // The gas spring depends on the stroke only: once per station, not per residual.
  const OleoForces spring_only = oleo_spring_part(st.oleo, s.g.stroke);
  double qd = x[kStationRate + i];
  // The residual's last oleo force is the one at the root when the root was its last trial (the
  // usual case): the same inputs, so it is kept instead of computed again.
  OleoForces last_oleo;
  if (ctx.massless_stations && ctx.dofs.station[static_cast<std::size_t>(i)])
    qd = force_element_rate(st, s, spring_only, Jn, ground, warm, last_oleo);
  const bool reuse = ground.last_qd == qd;
  if (!reuse) ground(qd);
  s.q_rate = qd;
  s.ground_force_E = ground.force;
  s.ground_moment_E = ground.moment;
  s.oleo = reuse ? last_oleo : oleo_at(st, s.g, spring_only, Jn, ground.force, qd);
  return s;
}

}  // namespace dicamp::core
