// Aircraft-on-deck model parameters (immutable, shared between threads; STYLE.md 1).
// Aircraft axes A: origin at the sprung-body centre of gravity, x forward, y starboard, z down.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/aero.hpp"
#include "core/oleo.hpp"
#include "core/probe.hpp"
#include "core/rotor.hpp"
#include "core/tire.hpp"
#include "core/types.hpp"

namespace dicamp::core {

inline constexpr int kMaxStations = 3;
inline constexpr int kMaxWheelsPerStation = 2;
inline constexpr int kMaxWheels = kMaxStations * kMaxWheelsPerStation;

enum class StationKind { cantilever, trailing_arm };
inline constexpr std::array<std::pair<std::string_view, StationKind>, 3> kStationKindNames{
    {{"cantilever", StationKind::cantilever},
     {"trailing_arm", StationKind::trailing_arm},
     {"leading_arm", StationKind::trailing_arm}}};  // leading = trailing with the arm forward

enum class Swivel { fixed, free_castor, locked };
inline constexpr std::array<std::pair<std::string_view, Swivel>, 3> kSwivelNames{
    {{"fixed", Swivel::fixed}, {"free_castor", Swivel::free_castor}, {"locked", Swivel::locked}}};

struct StationParams {
  std::string name;  // "nose", "main_left", ...
  StationKind kind = StationKind::cantilever;
  // Cantilever: oleo top attachment; trailing/leading arm: arm pivot. Aircraft axes, from CG.
  Vec3 attach_A = Vec3::Zero();
  Vec3 axis_A = Vec3::UnitZ();          // cantilever strut direction (unit, pointing down/outward)
  double extended_length_m = 0.8;       // cantilever: attachment to axle at full extension
  double arm_length_m = 0.5;            // arm: pivot to axle
  double arm_angle_extended_rad = 0.6;  // arm below the horizontal at full extension
  bool arm_leading = false;             // arm points forward of the pivot (leading arm)
  double stroke_per_rad_m = 0.4;        // arm: oleo stroke per radian of arm rotation
  double unsprung_mass_kg = 60.0;       // point mass at the axle (wheels, axle, piston or arm)
  int wheels = 1;
  double wheel_spacing_m = 0.0;  // lateral distance between twin wheels
  bool brakes = false;           // wheel brakes fitted (used when the case sets brakes on)
  Swivel swivel = Swivel::fixed;
  double swivel_angle_rad = 0.0;  // locked swivel angle (wheel heading relative to aircraft x)
  OleoParams oleo;
  TireParams tire;
};

// Allowables checked every output sample; 0 = not checked.
struct AircraftLimits {
  double roll_rel_deg = 0.0, pitch_rel_deg = 0.0;
  double oleo_force_n = 0.0, tire_fz_n = 0.0, tire_lateral_deflection_m = 0.0;
  double probe_radial_n = 0.0, probe_vertical_n = 0.0, lashing_n = 0.0;
  double turnover_roll_deg = 10.0;  // relative roll that counts as a turnover event
};

struct NamedPoint {
  std::string name;
  Vec3 position = Vec3::Zero();
};

struct AircraftModel {
  std::string name;
  double mass_kg = 10000.0;                 // total, unsprung masses included
  Mat3 inertia_A = Mat3::Identity() * 1e4;  // total inertia about the CG, aircraft axes
  std::vector<StationParams> stations;
  ProbeParams probe;
  AeroParams aero;
  RotorParams rotor;
  AircraftLimits limits;
  std::vector<NamedPoint> points;  // named airframe points: lashing eyes, clearance points

  double unsprung_mass() const {
    double m = 0;
    for (const auto& s : stations) m += s.unsprung_mass_kg;
    return m;
  }
  double sprung_mass() const { return mass_kg - unsprung_mass(); }
  int wheel_count() const {
    int n = 0;
    for (const auto& s : stations) n += s.wheels;
    return n;
  }
};

std::optional<std::string> validate(const AircraftModel& m);

// Axle position (aircraft axes, from CG) of a station at generalized coordinate q (stroke in m
// for cantilever, arm rotation in rad for arms; q = 0 fully extended, > 0 compressing), its
// derivative J = d(axle)/dq and dJ/dq, the oleo stroke and d(stroke)/dq.
struct StationGeometry {
  Vec3 axle_A, J_A, dJ_A;
  double stroke, dstroke_dq;
};
StationGeometry station_geometry(const StationParams& s, double q);

}  // namespace dicamp::core
