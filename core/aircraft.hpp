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
#include "core/param.hpp"
#include "core/physical_ranges.hpp"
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

// A [[station]]'s own keys (core/param.hpp); its [station.oleo] and [station.tire] are
// described beside their structs. `axis` is normalised by the reader (any length but zero).
template <class V>
void describe(V& v, StationParams& s) {
  namespace rg = ranges;
  v.name({"name", "the station's name in channels (gear.<name>.*) and messages", {}, kRequired},
         s.name);
  v.choice({"kind", "strut type: the axle slides along the strut, or swings on an arm"}, s.kind,
           kStationKindNames);
  v.numbers({"attach_m", "cantilever: strut top; arm: arm pivot (aircraft axes from the CG)",
             rg::aircraft_coordinate_m(), kRequired},
            coordinates(s.attach_A));
  v.number({"unsprung_mass_kg", "point mass at the axle (wheels, axle, piston or arm)",
            rg::unsprung_mass_kg(), kRequired},
           s.unsprung_mass_kg);
  v.when(s.kind == StationKind::cantilever, "kind = \"cantilever\"", [&] {
    v.numbers({"axis", "strut direction, downward (any length but zero; normalised)",
               rg::direction_component()},
              coordinates(s.axis_A));
    v.number({"extended_length_m", "strut top to axle at full extension", rg::gear_length_m(),
              kRequired},
             s.extended_length_m);
  });
  v.when(s.kind == StationKind::trailing_arm, "kind = \"trailing_arm\" or \"leading_arm\"", [&] {
    v.number({"arm_length_m", "pivot to axle", rg::gear_length_m(), kRequired}, s.arm_length_m);
    v.number({"arm_angle_extended_deg", "arm below the horizontal at full extension",
              Rule::range(-80.0, 80.0), kRequired, KeyUnit::deg},
             s.arm_angle_extended_rad);
    v.flag({"arm_leading", "the arm points forward of its pivot"}, s.arm_leading);
    v.number({"stroke_per_rad_m", "oleo stroke per radian of arm rotation", rg::stroke_per_rad_m(),
              kRequired},
             s.stroke_per_rad_m);
  });
  v.integer({"wheels", "wheels on the axle", Rule::range(1.0, 2.0)}, s.wheels);
  v.number({"wheel_spacing_m", "lateral distance between twin wheels (> 0 for two)",
            rg::gear_length_or_zero_m()},
           s.wheel_spacing_m);
  v.flag({"brakes", "wheel brakes fitted (applied when a case sets brakes = \"on\")"}, s.brakes);
  v.choice({"swivel", "how the wheel turns about the strut"}, s.swivel, kSwivelNames);
  v.number({"swivel_angle_deg", "locked swivel: wheel heading relative to the aircraft's x",
            Rule::range(-180.0, 180.0), false, KeyUnit::deg},
           s.swivel_angle_rad);
}

// Allowables checked every output sample; 0 = not checked.
struct AircraftLimits {
  double roll_rel_deg = 0.0, pitch_rel_deg = 0.0;
  double oleo_force_n = 0.0, tire_fz_n = 0.0, tire_lateral_deflection_m = 0.0;
  double probe_radial_n = 0.0, probe_vertical_n = 0.0, lashing_n = 0.0;
  double turnover_roll_deg = 10.0;  // relative roll that counts as a turnover event
};

// The aircraft file's [limits] table (core/param.hpp). The angles are kept in degrees, as
// written (KeyUnit::si: no conversion), because they are compared with the channels in degrees.
template <class V>
void describe(V& v, AircraftLimits& l) {
  namespace rg = ranges;
  v.number(
      {"roll_rel_deg", "roll relative to the deck (0 = not checked)", rg::attitude_limit_deg()},
      l.roll_rel_deg);
  v.number(
      {"pitch_rel_deg", "pitch relative to the deck (0 = not checked)", rg::attitude_limit_deg()},
      l.pitch_rel_deg);
  v.number({"oleo_force_n", "oleo axial force (0 = not checked)", rg::force_or_zero_n()},
           l.oleo_force_n);
  v.number({"tire_fz_n", "tire vertical force (0 = not checked)", rg::force_or_zero_n()},
           l.tire_fz_n);
  v.number({"tire_lateral_deflection_m", "tire lateral deflection (0 = not checked)",
            rg::gear_length_or_zero_m()},
           l.tire_lateral_deflection_m);
  v.number({"probe_radial_n", "probe radial load (0 = not checked)", rg::force_or_zero_n()},
           l.probe_radial_n);
  v.number({"probe_vertical_n", "probe hold-down load (0 = not checked)", rg::force_or_zero_n()},
           l.probe_vertical_n);
  v.number({"lashing_n", "tension in any lashing (0 = not checked)", rg::force_or_zero_n()},
           l.lashing_n);
  v.number({"turnover_roll_deg", "relative roll that counts as a turnover event",
            Rule::range_above(0.0, 180.0)},
           l.turnover_roll_deg);
}

struct NamedPoint {
  std::string name;
  Vec3 position = Vec3::Zero();
};

// A [[point]] of the aircraft file: a lashing eye or a clearance point, named for the case file.
template <class V>
void describe(V& v, NamedPoint& p) {
  v.name({"name", "what a case's aircraft_point calls it", {}, kRequired}, p.name);
  v.numbers({"position_m", "aircraft axes from the CG", ranges::aircraft_coordinate_m(), kRequired},
            coordinates(p.position));
}

// [aircraft.inertia]: the moments and the products of inertia as integrals (ixz = int x z dm);
// the tensor holds the products' negatives.
struct InertiaParams {
  double ixx_kg_m2 = 1e4, iyy_kg_m2 = 1e4, izz_kg_m2 = 1e4;
  double ixy_kg_m2 = 0.0, ixz_kg_m2 = 0.0, iyz_kg_m2 = 0.0;
};
inline Mat3 inertia_tensor(const InertiaParams& i) {
  Mat3 m;
  m << i.ixx_kg_m2, -i.ixy_kg_m2, -i.ixz_kg_m2, -i.ixy_kg_m2, i.iyy_kg_m2, -i.iyz_kg_m2,
      -i.ixz_kg_m2, -i.iyz_kg_m2, i.izz_kg_m2;
  return m;
}
template <class V>
void describe(V& v, InertiaParams& i) {
  namespace rg = ranges;
  v.number({"ixx_kg_m2", "roll moment of inertia about the CG (all masses)", rg::inertia_kg_m2(),
            kRequired},
           i.ixx_kg_m2);
  v.number({"iyy_kg_m2", "pitch moment of inertia about the CG", rg::inertia_kg_m2(), kRequired},
           i.iyy_kg_m2);
  v.number({"izz_kg_m2", "yaw moment of inertia about the CG", rg::inertia_kg_m2(), kRequired},
           i.izz_kg_m2);
  v.number(
      {"ixy_kg_m2", "product of inertia, the integral of x y dm", rg::product_of_inertia_kg_m2()},
      i.ixy_kg_m2);
  v.number(
      {"ixz_kg_m2", "product of inertia, the integral of x z dm", rg::product_of_inertia_kg_m2()},
      i.ixz_kg_m2);
  v.number(
      {"iyz_kg_m2", "product of inertia, the integral of y z dm", rg::product_of_inertia_kg_m2()},
      i.iyz_kg_m2);
}

// The tensor of `i` must be positive definite (a rule over all six): named at the product of
// inertia largest against its diagonal terms, the one to change.
std::optional<FieldProblem> relation_problem(const InertiaParams& i);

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

// The [aircraft] table's own keys (its [aircraft.inertia] is InertiaParams).
template <class V>
void describe(V& v, AircraftModel& m) {
  v.name({"name", "the aircraft's name in results and reports", {}, kRequired}, m.name);
  v.number({"mass_kg", "total mass, unsprung masses included", ranges::mass_kg(), kRequired},
           m.mass_kg);
}

std::optional<std::string> validate(const AircraftModel& m);
// The stations' unsprung masses must be under half of mass_kg (a rule over the aircraft and its
// stations): named at mass_kg, the [aircraft]'s or an [operation]'s.
std::optional<FieldProblem> mass_problem(const AircraftModel& m);

// Axle position (aircraft axes, from CG) of a station at generalized coordinate q (stroke in m
// for cantilever, arm rotation in rad for arms; q = 0 fully extended, > 0 compressing), its
// derivative J = d(axle)/dq and dJ/dq, the oleo stroke and d(stroke)/dq.
struct StationGeometry {
  Vec3 axle_A, J_A, dJ_A;
  double stroke, dstroke_dq;
};
StationGeometry station_geometry(const StationParams& s, double q);

}  // namespace dicamp::core
