// Equations of motion of the aircraft on a moving deck ([DYNAFACE], "Governing
// dynamics"; [PROBE] eqs 1-4): ship 6 DOF prescribed, aircraft 6 DOF rigid body,
// one generalized coordinate per suspension station (stroke, or arm angle) carrying the
// unsprung point mass at the axle, plus two tire-deformation states per wheel.
//
// The rigid body and the unsprung point masses are solved together (a 9x9 symmetric mass matrix
// assembled per evaluation and factorised by Cholesky): the exact Newton-Euler equations of the
// multibody, so the energy balance holds to integration accuracy. Forces are free functions of
// the parameters and the state (STYLE.md 1); nothing allocates.
#pragma once

#include <array>
#include <vector>

#include "core/aircraft.hpp"
#include "core/kinematics.hpp"
#include "core/lashing.hpp"
#include "core/oleo.hpp"
#include "core/root_finder.hpp"
#include "core/ship_motion.hpp"
#include "core/tire.hpp"

namespace dicamp::core {

// State layout. Pose and velocity are kept as separate blocks (STYLE.md 2): the quaternion is
// only ever advanced through its kinematic equation, never added to a velocity.
namespace state_index {
inline constexpr int kPosition = 0;  // CG position, earth axes (3)
inline constexpr int kQuat = 3;      // body->earth unit quaternion w, x, y, z (4)
inline constexpr int kVelocity = 7;  // CG velocity, earth axes (3)
inline constexpr int kOmega = 10;    // angular velocity, body axes (3)
inline constexpr int kStation = 13;  // generalized coordinate per station (3)
inline constexpr int kStationRate = 16;
inline constexpr int kTire = 19;  // elastic horizontal tire force per wheel, deck axes (2 x 6)
inline constexpr int kSize = 31;
}  // namespace state_index

using State = Eigen::Matrix<double, state_index::kSize, 1>;

// DOF subsets: drop tests (ship fixed, aircraft vertical only), gagged oleos, aircraft fixed.
struct DofMask {
  std::array<bool, 3> translation{true, true, true};  // earth x, y, z
  std::array<bool, 3> rotation{true, true, true};     // about earth x, y, z
  std::array<bool, kMaxStations> station{true, true, true};
};

struct DeckParams {
  double z_S = 0.0;  // deck plane height in ship axes (z down): flat deck z_S = const
  DeckFriction friction;
};

// What the dynamics needs besides the model: operating configuration and the ship.
struct DynamicsContext {
  const AircraftModel* model = nullptr;
  DeckParams deck;
  DofMask dofs;
  bool brakes_on = true;
  MotionEvaluator* motion = nullptr;  // null: ship fixed at `fixed_ship`
  MotionSample fixed_ship;
  double ramp_s = 0.0;                         // ship motion fades in over [0, ramp_s]
  Mat3 inertia_body_A = Mat3::Identity();      // sprung-body inertia about its own CG (precomputed)
  Mat3 inertia_body_inv_A = Mat3::Identity();  // its inverse (precomputed)
  // Sprung-body CG, aircraft axes from the aircraft origin (the WHOLE aircraft's CG, unsprung
  // masses included, with the gear fully extended): -sum m_u r_axle / m_sprung (precomputed).
  Vec3 sprung_cg_A = Vec3::Zero();
  ProbeEngagement probe;
  std::vector<LashingParams> lashings;  // rest lengths resolved at the start
  RotorSetup rotor;
  double touchdown_time = -1.0;        // first wheel contact (rotor thrust decay starts)
  Vec3 air_velocity_E = Vec3::Zero();  // true wind plus the ship's mean speed, earth axes
  // Stations as massless force elements (Dynaface): the station rate follows from the force
  // balance between tire and oleo instead of the unsprung mass's inertia, which removes the
  // stiff unsprung modes. The last root is the next evaluation's starting guess
  // (DynamicsWorkspace).
  bool massless_stations = false;
};

// What evaluate_dynamics carries from one evaluation to the next, owned by whoever drives the
// evaluations (the simulation's integration loop): the force-element stations' warm starts (the
// last station rate and residual slope; rate and slope change little between evaluations).
// Fixed-size, so it never allocates. Results depend on it only within the root tolerance; a
// sequence of evaluations is reproduced bit for bit from the same workspace.
struct DynamicsWorkspace {
  std::array<RootWarmStart, kMaxStations> station_rate{};
};

inline constexpr int kMaxLashings = 8;

// Fills the precomputed parts of the context: the sprung body's CG (offset so that the whole
// aircraft's CG stays at the aircraft origin) and its inertia about that CG (the configured
// whole-aircraft inertia less the point masses' and the offset's parallel-axis shares).
void prepare_context(DynamicsContext& ctx);

struct WheelState {
  bool contact = false;
  double deflection = 0.0, deflection_rate = 0.0;
  double fz = 0.0;                        // N, >= 0
  double fx_wheel = 0.0, fy_wheel = 0.0;  // horizontal force in wheel axes (long, lat)
  bool sliding = false;
  Vec3 force_E = Vec3::Zero();    // on the tire from the deck
  Vec3 contact_S = Vec3::Zero();  // contact point, ship axes
};

struct StationState {
  double q = 0.0, q_rate = 0.0, stroke = 0.0, stroke_rate = 0.0;
  OleoForces oleo{};
  std::array<WheelState, kMaxWheelsPerStation> wheels{};
};

// Everything an output sample needs, computed along with the derivative.
struct Evaluation {
  ShipKinematics ship;  // positions and velocities (a_E and dw_S are not evaluated: zero)
  Mat3 R_EA;
  Vec3 accel_E = Vec3::Zero(), alpha_E = Vec3::Zero();
  std::array<StationState, kMaxStations> stations{};
  ProbeForce probe;
  Vec3 probe_deflection_S = Vec3::Zero();
  Vec3 securing_force_E = Vec3::Zero();  // probe + lashings on the aircraft
  std::array<double, kMaxLashings> lashing_tension{};
  std::array<Vec3, kMaxLashings> lashing_force_S{};  // on the aircraft, ship axes
  std::array<double, kMaxLashings> lashing_length{};
  Vec3 aero_force_A = Vec3::Zero(), rotor_force_A = Vec3::Zero();
  Vec3 air_velocity_A = Vec3::Zero();  // apparent wind at the centre of pressure
  double rotor_thrust_fraction = 0.0;
};

// Thrust fraction of weight at t (descent: constant until touchdown, then exponential decay).
double rotor_thrust_fraction(const DynamicsContext& ctx, double t);
// Positions of the probe tip and the lashing ends at a state (ship axes), for resolving anchors
// and rest lengths at the start.
Vec3 probe_tip_S(const DynamicsContext& ctx, double t, const State& x);
double lashing_length(const DynamicsContext& ctx, double t, const State& x, const LashingParams& l);
bool any_wheel_in_contact(const DynamicsContext& ctx, double t, const State& x);

MotionSample ship_motion_at(const DynamicsContext& ctx, double t);
// The same with q and qd alone (bit for bit; qdd, wave and wave_rate zero for a moving ship):
// what the equations of motion read (MotionEvaluator::pose_rate).
MotionSample ship_pose_rate_at(const DynamicsContext& ctx, double t);

// dx/dt at (t, x); `eval` (optional) receives the forces and kinematics. Reads and updates the
// warm starts in `ws`.
void evaluate_dynamics(const DynamicsContext& ctx, DynamicsWorkspace& ws, double t, const State& x,
                       State& dxdt, Evaluation* eval = nullptr);

// Total mechanical energy (kinetic + gravity + oleo springs + tire springs) for a FIXED ship:
// the conserved quantity of the energy-drift validation.
double mechanical_energy(const DynamicsContext& ctx, const State& x);

struct Placement {
  double x_S = 0.0, y_S = 0.0;  // aircraft CG over the deck, ship axes
  double yaw_rad = 0.0;         // alignment relative to the ship centreline
};

// Static equilibrium on the deck at its t = 0 pose (ship_motion_at(ctx, 0)), heeled and trimmed
// or level: station loads from the footprint statics of the whole aircraft (weight at the
// aircraft origin, the whole CG; gravity resolved in ship axes, its deck-plane share reacted in
// the deck plane at the CG's height), tire deflections and oleo strokes from the force curves,
// attitude and height over the deck from the axle heights, then mapped into earth axes by the
// ship's pose. The deck-plane (tire and probe) forces are not set here: see inplane_loads.
State static_equilibrium(const DynamicsContext& ctx, const Placement& placement);

// Gravity in ship axes at the deck's t = 0 pose (m/s^2): its x, y components are the share the
// deck plane must react.
Vec3 gravity_S(const DynamicsContext& ctx);

// Deck-plane statics of a state from static_equilibrium: with the probe engaged it carries the
// whole deck-plane weight component (probe_S, ship axes, on the aircraft) and the tires only the
// couple that balances the yaw moment of the probe force about the CG; otherwise the tires carry
// it all. Tire shares: the least-squares distribution (weighted by the normal load) over the
// directions in which each tire has stiffness (braked: both; free rolling: lateral; castor: none).
// Writes the tires' elastic-force states into x.
struct InplaneLoads {
  Vec3 probe_S = Vec3::Zero();
};
InplaneLoads inplane_loads(const DynamicsContext& ctx, State& x);

}  // namespace dicamp::core
