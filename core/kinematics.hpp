// Ship rigid-body kinematics from a motion sample, and the kinematics of any deck point.
//
// Frames: E is the inertial frame translating with the ship's MEAN velocity (x along the mean
// course, y starboard, z down; constant velocity keeps it inertial and positions small). S is the
// ship frame at the reference point. R_ES = Rz(yaw) Ry(pitch) Rx(roll) (z-y-x Euler angles).
#pragma once

#include "core/ship_motion.hpp"
#include "core/types.hpp"

namespace dicamp::core {

struct ShipKinematics {
  Mat3 R_ES;  // ship -> earth rotation
  Vec3 p_E;   // reference point position in E
  Vec3 v_E;   // its velocity in E
  Vec3 a_E;   // its acceleration in E
  Vec3 w_S;   // ship angular velocity, ship axes
  Vec3 dw_S;  // ship angular acceleration, ship axes
};

Mat3 rotation_from_euler(double roll, double pitch, double yaw);
// The inverse: (roll, pitch, yaw) of R = Rz(yaw) Ry(pitch) Rx(roll), pitch in [-90, 90] deg.
Vec3 euler_from_rotation(const Mat3& R);
ShipKinematics ship_kinematics(const MotionSample& m);
// R_ES, p_E, v_E and w_S alone (bit for bit ship_kinematics'; a_E and dw_S left zero): what the
// equations of motion read (core/dynamics.cpp).
ShipKinematics ship_pose_kinematics(const MotionSample& m);

struct PointKinematics {
  Vec3 p_E, v_E, a_E;  // earth axes
  Vec3 v_S, a_S;       // the same velocity and acceleration, expressed in ship axes
};

// Kinematics of a point fixed in the ship at r_S (from the reference point, ship axes):
// v = v_ref + R (w x r), a = a_ref + R (dw x r + w x (w x r)).
PointKinematics point_kinematics(const ShipKinematics& k, const Vec3& r_S);

}  // namespace dicamp::core
