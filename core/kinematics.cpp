#include "core/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace dicamp::core {

Mat3 rotation_from_euler(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 euler_from_rotation(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
              std::atan2(R(1, 0), R(0, 0)));
}

ShipKinematics ship_kinematics(const MotionSample& m) {
  ShipKinematics k;
  const double phi = m.q[kRoll], th = m.q[kPitch], psi = m.q[kYaw];
  const double dphi = m.qd[kRoll], dth = m.qd[kPitch], dpsi = m.qd[kYaw];
  const double ddphi = m.qdd[kRoll], ddth = m.qdd[kPitch], ddpsi = m.qdd[kYaw];
  k.R_ES = rotation_from_euler(phi, th, psi);
  k.p_E = m.q.head<3>();
  k.v_E = m.qd.head<3>();
  k.a_E = m.qdd.head<3>();
  const double sf = std::sin(phi), cf = std::cos(phi), st = std::sin(th), ct = std::cos(th);
  // Body rates from z-y-x Euler rates, and their exact time derivative.
  k.w_S = Vec3(dphi - dpsi * st, dth * cf + dpsi * ct * sf, -dth * sf + dpsi * ct * cf);
  k.dw_S = Vec3(
      ddphi - ddpsi * st - dpsi * ct * dth,
      ddth * cf - dth * sf * dphi + ddpsi * ct * sf - dpsi * st * dth * sf + dpsi * ct * cf * dphi,
      -ddth * sf - dth * cf * dphi + ddpsi * ct * cf - dpsi * st * dth * cf -
          dpsi * ct * sf * dphi);
  return k;
}

ShipKinematics ship_pose_kinematics(const MotionSample& m) {
  ShipKinematics k;
  const double phi = m.q[kRoll], th = m.q[kPitch], psi = m.q[kYaw];
  const double dphi = m.qd[kRoll], dth = m.qd[kPitch], dpsi = m.qd[kYaw];
  k.R_ES = rotation_from_euler(phi, th, psi);
  k.p_E = m.q.head<3>();
  k.v_E = m.qd.head<3>();
  k.a_E.setZero();
  const double sf = std::sin(phi), cf = std::cos(phi), st = std::sin(th), ct = std::cos(th);
  k.w_S = Vec3(dphi - dpsi * st, dth * cf + dpsi * ct * sf, -dth * sf + dpsi * ct * cf);
  k.dw_S.setZero();
  return k;
}

PointKinematics point_kinematics(const ShipKinematics& k, const Vec3& r_S) {
  PointKinematics p;
  const Vec3 wxr = k.w_S.cross(r_S);
  p.v_S = k.R_ES.transpose() * k.v_E + wxr;
  p.a_S = k.R_ES.transpose() * k.a_E + k.dw_S.cross(r_S) + k.w_S.cross(wxr);
  p.p_E = k.p_E + k.R_ES * r_S;
  p.v_E = k.R_ES * p.v_S;
  p.a_E = k.R_ES * p.a_S;
  return p;
}

}  // namespace dicamp::core
