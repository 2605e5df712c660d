// One suspension station's loads at an evaluation of the equations of motion (core/dynamics.hpp):
// the wheels' contact with the deck (ground force and moment, tire-state rates) for a station
// rate, and, for a station modelled as a massless force element (Dynaface), the station rate at
// which the ground's generalized force balances the oleo's ([DYNAFACE] "Governing
// dynamics"). Internal to core's dynamics (dynamics.cpp, deck_statics.cpp), which also share
// the pose and wheel helpers below.
#pragma once

#include <cmath>

#include "core/dynamics.hpp"
#include "core/root_finder.hpp"

namespace dicamp::core {

// The aircraft body at one evaluation: the ship's kinematics, and the reference point's position
// p, velocity v, attitude R (body -> earth) and angular velocity (w_A body axes, w earth axes).
struct BodyState {
  ShipKinematics K;
  Vec3 p, v, w_A, w;
  Mat3 R;
  // The aircraft's x axis over the deck, the same for every station's wheel plane: its unit
  // direction in the deck plane (ship axes) and the rate of its angle.
  Vec2 deck_heading;
  double deck_heading_rate = 0.0;
};

// What a station puts into the body's equations.
struct StationForces {
  StationGeometry g;     // at the state's station coordinate q
  Vec3 r, J;             // axle from the reference point and its q-derivative, earth axes
  double q_rate = 0.0;   // the state's rate, or the force balance's root (force element)
  Vec3 ground_force_E;   // deck on the wheels
  Vec3 ground_moment_E;  // of the deck's forces about the axle (plus the tires' yaw moments)
  OleoForces oleo;
};

// Station i's loads at the state x. Writes the wheels' tire-state rates into dx and, with
// `eval`, the wheel outputs; `warm` is this station's force-balance warm start (read and
// updated only for a force-element station whose DOF is free).
StationForces station_forces(const DynamicsContext& ctx, RootWarmStart& warm, const BodyState& body,
                             int i, const State& x, State& dx, Evaluation* eval);

// The body's position and attitude (body -> earth) at a state, for the geometric queries and
// the statics.
struct Pose {
  Vec3 p;
  Mat3 R;
};
inline Pose pose_of(const State& x) {
  using namespace state_index;
  const Quat q(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  return {x.segment<3>(kPosition), q.normalized().toRotationMatrix()};
}

// Wheel j's offset from the axle, aircraft axes: a twin-wheel station's wheels sit half the
// spacing to port and starboard.
inline Vec3 wheel_offset_A(const StationParams& s, int j) {
  if (s.wheels < 2) return Vec3::Zero();
  return Vec3(0.0, (j == 0 ? -0.5 : 0.5) * s.wheel_spacing_m, 0.0);
}

// Unit direction of the wheel plane over the deck from the aircraft's unit heading h there (its
// x axis projected onto the deck plane), turned by a locked swivel's angle.
inline Vec2 wheel_heading_of(const StationParams& s, const Vec2& h) {
  if (s.swivel != Swivel::locked) return h;
  const double c = std::cos(s.swivel_angle_rad), sn = std::sin(s.swivel_angle_rad);
  return Vec2(c * h.x() - sn * h.y(), sn * h.x() + c * h.y());
}
// The same from the aircraft's x axis in ship axes.
inline Vec2 wheel_heading(const StationParams& s, const Vec3& x_S) {
  return wheel_heading_of(s, x_S.head<2>().normalized());
}

inline WheelMode wheel_mode(const DynamicsContext& ctx, const StationParams& s) {
  if (s.swivel == Swivel::free_castor) return WheelMode::free_castor;
  return ctx.brakes_on && s.brakes ? WheelMode::braked : WheelMode::free_rolling;
}

}  // namespace dicamp::core
