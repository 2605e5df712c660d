// Fixed-size Eigen types, physical constants and unit conversions shared by every core module.
// SI inside: m, s, kg, N, rad. Frames are right-handed, x forward, y starboard, z down.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace dicamp::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Standard gravity; all g-dependent formulas (dispersion, encounter frequency) use this value.
inline constexpr double kGravity = 9.80665;
inline constexpr double kKnot = 1852.0 / 3600.0;    // m/s per knot
inline constexpr double kSeawaterDensity = 1025.0;  // kg/m^3
inline constexpr double kAirDensity = 1.225;        // kg/m^3, ISA sea level

constexpr double deg2rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad2deg(double rad) { return rad * (180.0 / kPi); }
constexpr double knots2ms(double kn) { return kn * kKnot; }
constexpr double ms2knots(double ms) { return ms / kKnot; }

// Ship degrees of freedom in the order used by RAO tables, motion records and Vec6 states.
// Translations of the ship reference point in earth axes (m); rotations are Euler angles
// roll (about x, starboard down +), pitch (about y, bow up +), yaw (about z, bow to starboard +).
enum Dof : int { kSurge = 0, kSway = 1, kHeave = 2, kRoll = 3, kPitch = 4, kYaw = 5 };
inline constexpr const char* kDofNames[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

}  // namespace dicamp::core
