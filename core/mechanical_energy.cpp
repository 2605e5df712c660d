// The aircraft's mechanical energy at a state (core/dynamics.hpp): the energy balance the drop
// and energy-drift tests check against the integrated dissipation.
#include <cmath>

#include "core/dynamics.hpp"
#include "core/station_balance.hpp"

namespace dicamp::core {

double mechanical_energy(const DynamicsContext& ctx, const State& x) {
  using namespace state_index;
  const AircraftModel& model = *ctx.model;
  const Vec3 p = x.segment<3>(kPosition), v = x.segment<3>(kVelocity), w_A = x.segment<3>(kOmega);
  const Quat quat(x[kQuat], x[kQuat + 1], x[kQuat + 2], x[kQuat + 3]);
  const Mat3 R = quat.normalized().toRotationMatrix();
  const Vec3 w = R * w_A;
  const Vec3 c_E = R * ctx.sprung_cg_A;  // sprung CG from the reference point
  double e = 0.5 * model.sprung_mass() * (v + w.cross(c_E)).squaredNorm() +
             0.5 * w_A.dot(ctx.inertia_body_A * w_A) -
             model.sprung_mass() * kGravity * (p + c_E).z();
  const ShipKinematics K = ship_kinematics(ship_motion_at(ctx, 0.0));
  for (std::size_t i = 0; i < model.stations.size(); ++i) {
    const StationParams& st = model.stations[i];
    const double qi = x[kStation + i], qdi = x[kStationRate + i];
    const StationGeometry g = station_geometry(st, qi);
    const Vec3 r = R * g.axle_A;
    const Vec3 v_axle = v + w.cross(r) + R * g.J_A * qdi;
    e += 0.5 * st.unsprung_mass_kg * v_axle.squaredNorm() -
         st.unsprung_mass_kg * kGravity * (p + r).z();
    // Oleo spring energy by Gauss-Legendre (8 points per 1 mm panel): exact to ~1e-12 for these
    // smooth curves.
    const double s = g.stroke;
    const int panels = std::max(1, static_cast<int>(std::ceil(std::abs(s) / 1e-3)));
    static const double gx[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                 0.9602898564975363};
    static const double gw[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                 0.1012285362903763};
    const double h = s / panels;
    for (int k = 0; k < panels; ++k) {
      const double mid = (k + 0.5) * h;
      for (int j = 0; j < 4; ++j)
        for (double sgn : {-1.0, 1.0})
          e += 0.5 * h * gw[j] * oleo_spring_force(st.oleo, mid + sgn * 0.5 * h * gx[j]);
    }
    for (int j = 0; j < st.wheels; ++j) {
      const int k = static_cast<int>(i) * kMaxWheelsPerStation + j;
      const Vec3 off = R * wheel_offset_A(st, j);
      const Vec3 r_S = K.R_ES.transpose() * (p + r + off - K.p_E);
      e += tire_vertical_energy(st.tire, r_S.z() + st.tire.radius_m - ctx.deck.z_S);
      // Horizontal elastic energy 1/2 f^T K^-1 f (wheel axes).
      const Vec2 heading = wheel_heading(st, K.R_ES.transpose() * R.col(0));
      const Vec2 f = x.segment<2>(kTire + 2 * k);
      const double fx = heading.dot(f);
      const double fy = heading.x() * f.y() - heading.y() * f.x();
      const WheelMode mode = wheel_mode(ctx, st);
      if (mode == WheelMode::braked) e += 0.5 * fx * fx / st.tire.longitudinal_stiffness_n_m;
      if (mode != WheelMode::free_castor) e += 0.5 * fy * fy / st.tire.lateral_stiffness_n_m;
    }
  }
  return e;
}

}  // namespace dicamp::core
