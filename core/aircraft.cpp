#include "core/aircraft.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "core/number_text.hpp"

namespace dicamp::core {

namespace {

// Station i's own rules (its wheels, masses, geometry, strut and tire), or nullopt.
std::optional<std::string> station_problem(const AircraftModel& m, std::size_t i) {
  std::ostringstream os;
  const StationParams& s = m.stations[i];
  auto at = [&](const std::string& field) {
    os << "stations[" << i << "] (" << s.name << ")." << field;
  };
  auto fail = [&](const std::string& field, const std::string& rest) {
    at(field);
    os << rest;
    return os.str();
  };
  // The single keys' rules are the description's (one rule, as the aircraft file reads it);
  // the rest here are rules over several.
  if (auto e = check_rules(s)) return fail("", *e);
  if (s.wheels == 2 && !(s.wheel_spacing_m > 0)) {
    at("wheel_spacing_m");
    os << " = " << number_text(s.wheel_spacing_m) << ": must be > 0 for twin wheels";
    return os.str();
  }
  if (s.kind == StationKind::cantilever) {
    if (std::abs(s.axis_A.norm() - 1.0) > 1e-6) return fail("axis", ": must be a unit vector");
    if (!(s.extended_length_m > s.oleo.stroke_max_m)) {
      at("extended_length_m");
      os << " = " << number_text(s.extended_length_m) << ": must exceed the oleo's full stroke";
      return os.str();
    }
  }
  if (auto e = validate(s.oleo)) return fail("oleo.", *e);
  if (auto e = validate(s.tire)) return fail("tire.", *e);
  for (std::size_t j = 0; j < i; ++j)
    if (m.stations[j].name == s.name) return fail("name", ": duplicate station name");
  return std::nullopt;
}

}  // namespace

std::optional<FieldProblem> relation_problem(const InertiaParams& i) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_tensor(i));
  if (eig.eigenvalues().minCoeff() > 0) return std::nullopt;
  struct Product {
    const char* key;
    double value, ratio;  // |I_ab| / sqrt(I_aa I_bb)
  };
  const Product all[] = {
      {"ixy_kg_m2", i.ixy_kg_m2, std::abs(i.ixy_kg_m2) / std::sqrt(i.ixx_kg_m2 * i.iyy_kg_m2)},
      {"ixz_kg_m2", i.ixz_kg_m2, std::abs(i.ixz_kg_m2) / std::sqrt(i.ixx_kg_m2 * i.izz_kg_m2)},
      {"iyz_kg_m2", i.iyz_kg_m2, std::abs(i.iyz_kg_m2) / std::sqrt(i.iyy_kg_m2 * i.izz_kg_m2)}};
  const Product* worst = &all[0];
  for (const Product& p : all)
    if (p.ratio > worst->ratio) worst = &p;
  return FieldProblem{worst->key, worst->value,
                      "makes the inertia tensor not positive definite (smallest principal "
                      "moment " +
                          significant_text(eig.eigenvalues().minCoeff(), 6) + " kg m2)"};
}

std::optional<FieldProblem> mass_problem(const AircraftModel& m) {
  if (m.sprung_mass() > 0.5 * m.mass_kg) return std::nullopt;
  return FieldProblem{"mass_kg", m.mass_kg,
                      "must be more than twice the unsprung masses (" +
                          significant_text(m.unsprung_mass(), 6) + " kg)"};
}

std::optional<std::string> validate(const AircraftModel& m) {
  std::ostringstream os;
  if (auto e = check_rules(m)) return e;
  if (m.stations.empty() || m.stations.size() > kMaxStations) {
    os << "stations: " << m.stations.size() << " given, 1 to " << kMaxStations << " allowed";
    return os.str();
  }
  if (auto f = mass_problem(m)) return f->message();
  Eigen::SelfAdjointEigenSolver<Mat3> eig(m.inertia_A);
  if (!(eig.eigenvalues().minCoeff() > 0) ||
      !(m.inertia_A - m.inertia_A.transpose()).isZero(1e-9)) {
    os << "inertia: must be symmetric positive definite";
    return os.str();
  }
  for (std::size_t i = 0; i < m.stations.size(); ++i)
    if (auto e = station_problem(m, i)) return e;
  return std::nullopt;
}

StationGeometry station_geometry(const StationParams& s, double q) {
  StationGeometry g;
  if (s.kind == StationKind::cantilever) {
    g.axle_A = s.attach_A + (s.extended_length_m - q) * s.axis_A;
    g.J_A = -s.axis_A;
    g.dJ_A = Vec3::Zero();
    g.stroke = q;
    g.dstroke_dq = 1.0;
    return g;
  }
  // Arm in the aircraft x-z plane, beta below the horizontal; compression raises the axle.
  const double sigma = s.arm_leading ? 1.0 : -1.0;
  const double beta = s.arm_angle_extended_rad - q;
  const double l = s.arm_length_m;
  g.axle_A = s.attach_A + l * Vec3(sigma * std::cos(beta), 0.0, std::sin(beta));
  g.J_A = l * Vec3(sigma * std::sin(beta), 0.0, -std::cos(beta));  // d(axle)/dq = -d/dbeta
  g.dJ_A = -l * Vec3(sigma * std::cos(beta), 0.0, std::sin(beta));
  g.stroke = s.stroke_per_rad_m * q;
  g.dstroke_dq = s.stroke_per_rad_m;
  return g;
}

}  // namespace dicamp::core
