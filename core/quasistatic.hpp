// Quasi-static dynamic-interface check: the aircraft treated as a rigid extension of the ship
// ([FERRIER12], "Aircraft/Ship Interface Simulation (DI)", eqs 4-15). Per sample of
// the ship motion it forms the load at the CG (gravity + inertia + wind), and tells how close that
// load is to turning the aircraft over, pitching it back about the main gear, or sliding it.
//
// Frames. Deck axes D: origin at the CG's foot point on the deck (the point of the deck plane
// straight "below" the CG along the deck normal), x along the aircraft's centreline (forward),
// y to the aircraft's starboard, z along the deck normal, down. The deck is the ship's x-y plane
// at z_S = deck_z_S, so R_SD = Rz(placement yaw).
//
// Method and the choices where the paper's extracted text is garbled or silent:
//  * Eq 4, inertial loads: Fi = -m a_cg (d'Alembert), a_cg the acceleration of the CG point fixed
//    in the ship (point_kinematics: rotation terms included), in ship axes; plus gravity
//    m R_ES^T g. Their sum F_b ("body load") is what the footprint must react. The paper writes
//    Fi = W * A_cg with A_cg in g; ours is the same with the sign of a load on the gear.
//  * Eq 5, level axes: (X, Y, Z) = R_LS F_b with R_LS = Ry(pitch) Rx(roll) (heading-aligned,
//    horizontal/vertical axes). Reported only: the footprint lies in the DECK, so every margin and
//    gear force below uses deck-axes components. (With level-axes Y a static heel would give no
//    lateral gear load and no incremental roll, which is not what the gear sees.)
//  * Eq 6, wind: the paper's FW_y = 3.5 Ay (VWlat/100)^2 is lbf, ft^2 and knots. dicamp uses the
//    SI drag form FW_i = 0.5 rho Cd_i A_i V_i|V_i| per axis (rho = 1.225 kg/m^3), the dynamic
//    model's fuselage_drag (core/aero.hpp, where the choice is argued): lateral with the
//    lateral area, and (an extension, 0 unless given) longitudinal with the frontal area.
//    Eq 6 IS that form with Cd = 3.5 [lbf/ft^2] / q(100 kn) = 3.5 / 33.855 = 0.1034
//    (q = 0.5 * 0.0023769 slug/ft^3 * (168.78 ft/s)^2); kEq6DragCoefficient reproduces eq 6
//    exactly. That Cd is about ten times below a bluff fuselage side's (~1.0-1.2), so the default
//    is Cd = 1.0 and eq 6 is not conservative. Wind is steady and relative to the ship (the
//    paper's constant wind), in the deck plane, and acts at the centre of pressure, cp_height_m
//    above the deck over the CG's foot point.
//  * Turnover (eqs 13-14, generalised to an N-point footprint): the tip-over lines are the edges
//    of the convex hull of the tire contact points. For edge i with inward unit normal n_i, the
//    CG's distance TOD_i = n_i . (0 - e_i) and the turnover angle TO_i = atan(TOD_i / h), h the
//    CG height above the deck (TOR/TOL: the smallest TO_i on the starboard/port side). The
//    tipping moment about edge i is M_i = u_b h + u_w h_cp - F_bz TOD_i with u = -n_i . F_xy the
//    outward horizontal components; the resultant angle is beta_i = atan2(u_b h + u_w h_cp, F_bz h)
//    (the angle from the deck normal of the moment-equivalent load at the CG; without wind just
//    the load's angle) and the margin is TO_i - beta_i. It is zero exactly when M_i = 0, i.e.
//    when the line of action crosses the deck on edge i, negative when it crosses outside. With
//    F_bz <= 0 (the load pulling the aircraft off the deck) beta_i is taken as |atan2(...)|, in
//    [90, 180] deg, on every line, so each margin is negative: margin <= 0 means turnover (or
//    lift-off) in every case.
//    Turnover margin = min over the hull edges other than the pitchback hinge line; the right and
//    left margins take the edges whose outward normal points to starboard / port. The margins
//    are for the rigid footprint; the spring roll of eqs 8-12 is reported beside them, not in them
//    (so a static heel equal to TOR gives margin 0 exactly).
//  * Pitchback (eq 15): hinge line through the two main gears (station centres). PBD = signed
//    distance of the CG's foot from the hinge line towards the rest of the footprint (= CGx - MGx
//    for mains square to the centreline); pitchback angle atan(PBD / h); margin = that minus the
//    resultant angle about the hinge, defined as for turnover. Contacts behind the hinge (a tail
//    wheel) are ignored: conservative.
//  * Slide: margin = mu - |F_xy| / F_z of the total load (body + wind) in deck axes; while
//    F_z <= |F_xy| / kMaxSlideRatio (lift-off included) the ratio is held at kMaxSlideRatio, so
//    the margin stays finite and negative.
//  * Main-gear axial forces and incremental roll (eqs 7-12), compression positive, right main:
//    wind (eq 7) F = FW_y h_cp / track; inertia (eq 9) F = F_by h / track, F_by the deck-axes
//    lateral body load (inertia and the heel's gravity share); left = -right (eq 10, perfect
//    rocking). Incremental roll (eqs 8, 11) atan(F / (K b)) with b = track / 2 (the paper's LBL
//    for a symmetric gear: each main deflects F/K, the pair rolls 2F/K over the track), positive
//    starboard down; total (eq 12) their sum. The track is the lateral distance between the main
//    gears; K is the common vertical spring constant of one main gear.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/aircraft.hpp"
#include "core/dynamics.hpp"
#include "core/param.hpp"
#include "core/physical_ranges.hpp"
#include "core/ship_motion.hpp"
#include "core/types.hpp"

namespace dicamp::core {

using Vec2 = Eigen::Vector2d;

// Eq 6 in SI: the drag coefficient that makes 0.5 rho Cd A V^2 equal 3.5 A (V/100)^2 in lbf,
// ft^2 and knots (derivation in the header comment).
inline constexpr double kEq6DragCoefficient = 0.10338118;
inline constexpr double kMaxSlideRatio = 100.0;

struct ContactPoint {
  std::string name;         // "main_left", "nose.0", ... (for messages and output)
  Vec2 r_D = Vec2::Zero();  // from the CG's foot point, deck axes (m)
  int station = -1;         // gear station it belongs to (station_loads); -1: none
};

// The aircraft as the quasi-static check sees it (immutable, validated).
struct QuasiStaticParams {
  double mass_kg = 0.0;                // weight W = m g
  double cg_height_m = 0.0;            // CG above the deck along the deck normal (WLW - WLG)
  std::vector<ContactPoint> contacts;  // tire contact points: the footprint (>= 3, not collinear)
  Vec2 main_left_D = Vec2::Zero();     // main-gear station centres: hinge line, track, eqs 7-11
  Vec2 main_right_D = Vec2::Zero();
  double cp_height_m = 0.0;       // centre of pressure above the deck (WLCP - WLG)
  double lateral_area_m2 = 0.0;   // projected side area (the paper's Ay)
  double frontal_area_m2 = 0.0;   // projected frontal area (0: no longitudinal wind, as eq 6)
  double drag_coefficient = 1.0;  // Cd of the lateral area (and of the frontal area unless
                                  // frontal_drag_coefficient is set); kEq6DragCoefficient
                                  // reproduces eq 6
  std::optional<double> frontal_drag_coefficient;  // Cd of the frontal area
  double gear_stiffness_n_m = 0.0;                 // K: vertical spring constant of one main gear
  double mu = 0.0;                                 // deck friction coefficient (static)
};

// nullopt if valid, else "field = value: rule".
std::optional<std::string> validate(const QuasiStaticParams& p);

// The wind areas and drag coefficients as the dynamic model's AeroParams (no plan area: the
// quasi-static wind lies in the deck plane), for fuselage_drag.
AeroParams wind_aero(const QuasiStaticParams& p);

// Static normal load per gear station (N, along the deck normal; model station order, the
// contacts' `station` indices) for the load at the CG `body_D` (deck axes, as
// QuasiStaticSample::body_D) and the wind `wind_D` at the centre of pressure: footprint statics
// about the CG's foot point with each station at the centroid of its contacts (the lever rule
// for a tricycle gear; least-norm for more stations). Deck-plane loads are reacted in the deck
// plane: sum N_i x_i = h F_x + h_cp W_x, sum N_i y_i = h F_y + h_cp W_y.
std::vector<double> station_loads(const QuasiStaticParams& p, const Vec3& body_D,
                                  const Vec3& wind_D = Vec3::Zero());

// Where the aircraft stands and the wind over the deck.
struct QuasiStaticOperation {
  Placement placement;          // CG's foot point on the deck (ship axes) and yaw to the ship
  double deck_z_S = 0.0;        // deck plane height in ship axes (z down)
  double wind_speed_m_s = 0.0;  // relative to the ship
  double wind_from_rad = 0.0;   // direction it blows FROM, relative to the bow, + to starboard
};

std::optional<std::string> validate(const QuasiStaticOperation& o);

// Aerodynamic data the aircraft model does not carry, for quasistatic_params().
struct QuasiStaticAero {
  double lateral_area_m2 = 0.0;
  double frontal_area_m2 = 0.0;
  std::optional<double> cp_height_m;  // default: the CG height
  double drag_coefficient = 1.0;      // lateral (and frontal unless given below)
  std::optional<double> frontal_drag_coefficient;
};

// The wind over the deck and the wind areas as `dicamp quasistatic` takes them (its flags;
// README "Quasi-static DI check"), before they become a QuasiStaticOperation and a
// QuasiStaticAero. Kept in the units of the keys, kn and deg (KeyUnit::si: no conversion),
// because the command prints and records them as given and converts them once. The defaults
// depend on the case and its aircraft file (default_doc); cp_height_m and drag_coefficient given
// as flags replace what the aircraft file implies (the CG-height rule, cd_side and cd_frontal).
struct QuasiStaticWindInputs {
  double wind_speed_kn = 0.0;
  double wind_dir_deg = 0.0;
  double lateral_area_m2 = 0.0;
  double frontal_area_m2 = 0.0;
  double cp_height_m = 0.0;
  double drag_coefficient = 1.0;
};

template <class V>
void describe(V& v, QuasiStaticWindInputs& w) {
  namespace rg = ranges;
  Rule calm_or_wind = rg::wind_speed_kn();  // 0 allowed: no wind
  calm_or_wind.min_exclusive = false;
  v.number({"wind_speed_kn", "wind over the deck, relative to the ship", calm_or_wind, false,
            KeyUnit::si,
            "the case's apparent wind: its [wind] true wind (the sea state's by default) plus "
            "the ship's speed"},
           w.wind_speed_kn);
  v.number({"wind_dir_deg", "direction the wind blows from, relative to the bow, + to starboard",
            Rule::range(-360.0, 360.0), false, KeyUnit::si, "that of the case's apparent wind"},
           w.wind_dir_deg);
  v.number({"lateral_area_m2", "aircraft side area (required > 0 with wind)", rg::area_m2(), false,
            KeyUnit::si, "the aircraft file's [aero] side_area_m2, else 0"},
           w.lateral_area_m2);
  v.number(
      {"frontal_area_m2", "aircraft frontal area (0: lateral wind only, as the paper)",
       rg::area_m2(), false, KeyUnit::si, "the aircraft file's [aero] frontal_area_m2, else 0"},
      w.frontal_area_m2);
  v.number({"cp_height_m", "centre of pressure above the deck", rg::height_m(), false, KeyUnit::si,
            "the CG height less the z of the aircraft file's [aero] center_of_pressure_m, else "
            "the CG height"},
           w.cp_height_m);
  v.number({"drag_coefficient",
            "Cd of both areas (0.1034 reproduces the paper's eq 6); drag law 0.5 rho Cd_i A_i "
            "V_i|V_i| per axis, the dynamic model's",
            rg::drag_coefficient(), false, KeyUnit::si,
            "the aircraft file's [aero] cd_side for the side area and cd_frontal for the frontal "
            "area, else 1.0"},
           w.drag_coefficient);
}

// Quasi-static parameters of an aircraft model, from the dynamic model's static equilibrium on a
// level deck (static_equilibrium: oleo strokes, tire deflections and the attitude they give):
//  * contact points: each wheel's axle (twin wheels +- spacing/2 along the axle) projected on the
//    deck; the contact patch is taken straight below the axle (tire lean and patch size ignored);
//  * CG height: of the equilibrium state; the small static pitch/roll of the body is kept in the
//    contact positions (deck axes), not in the axes themselves;
//  * main gears: the stations named main* (exactly one each side of the centreline);
//  * K: mean over the two mains of the oleo's gas-spring stiffness at the static stroke (referred
//    to vertical axle motion) in series with the tires' vertical stiffness at the static
//    deflection.
// Throws InputError when the model has no such pair of main gears.
QuasiStaticParams quasistatic_params(const AircraftModel& model, const QuasiStaticAero& aero,
                                     double mu);

// Footprint geometry, computed once per aircraft.
struct TipLine {
  int a = 0, b = 0;               // contact indices of the edge's ends
  Vec2 normal_in = Vec2::Zero();  // unit, towards the footprint's interior
  double tod_m = 0.0;             // CG's distance inside the line (TOD)
  double angle_rad = 0.0;         // turnover angle atan(TOD / h)
  enum class Side { right, left, fore_aft } side = Side::fore_aft;
};

struct FootprintGeometry {
  std::vector<TipLine> tip_lines;       // hull edges except the pitchback hinge
  double tor_rad = 0.0, tol_rad = 0.0;  // eqs 13-14 (pi/2 when a side has no edge)
  Vec2 hinge_normal_in = Vec2::Zero();  // pitchback hinge (main gears), unit normal inwards
  double pbd_m = 0.0;                   // eq 15
  double pitchback_angle_rad = 0.0;     // atan(PBD / h)
  double track_m = 0.0;                 // lateral distance between the main gears
};

FootprintGeometry footprint_geometry(const QuasiStaticParams& p);

struct QuasiStaticSample {
  Vec3 inertial_D = Vec3::Zero();    // eq 4: -m a_cg (N)
  Vec3 body_D = Vec3::Zero();        // inertia + gravity (N)
  Vec3 level = Vec3::Zero();         // eq 5: body load in level axes (N)
  Vec3 wind_D = Vec3::Zero();        // eq 6 (N)
  double normal_load_factor = 0.0;   // body_D.z / W
  double fmg_right_wind_n = 0.0;     // eq 7 (left: eq 10, the negative)
  double fmg_right_inertia_n = 0.0;  // eq 9
  double roll_wind_rad = 0.0, roll_inertia_rad = 0.0, roll_total_rad = 0.0;  // eqs 8, 11, 12
  double turnover_margin_rad = 0.0;  // min over the tip lines
  double turnover_right_margin_rad = 0.0, turnover_left_margin_rad = 0.0;
  double pitchback_margin_rad = 0.0;
  double slide_ratio = 0.0;   // |F_xy| / F_z
  double slide_margin = 0.0;  // mu - slide_ratio
};

// One sample. `geometry` must be footprint_geometry(p).
QuasiStaticSample quasistatic_sample(const QuasiStaticParams& p, const FootprintGeometry& geometry,
                                     const QuasiStaticOperation& op, const MotionSample& motion);

struct MarginMinimum {
  double value = 0.0, t = 0.0;  // the smallest margin and its (first) time
  std::size_t samples_at_or_below_zero = 0;
  double first_t_at_or_below_zero = 0.0;  // meaningful when samples_at_or_below_zero > 0
};

struct QuasiStaticSummary {
  MarginMinimum turnover, turnover_right, turnover_left, pitchback, slide;  // angles in rad
};

struct QuasiStaticSeries {
  std::vector<double> t;
  std::vector<double> turnover_margin_rad, turnover_right_margin_rad, turnover_left_margin_rad;
  std::vector<double> pitchback_margin_rad, slide_margin, slide_ratio, normal_load_factor;
  std::vector<double> body_x_n, body_y_n, body_z_n;     // deck axes
  std::vector<double> level_x_n, level_y_n, level_z_n;  // eq 5
  std::vector<double> wind_y_n;
  std::vector<double> fmg_right_wind_n, fmg_right_inertia_n;
  std::vector<double> roll_wind_rad, roll_inertia_rad, roll_total_rad;
  QuasiStaticSummary summary;
};

// The whole record: t and motion of equal length (throws std::invalid_argument otherwise).
QuasiStaticSeries quasistatic_series(const QuasiStaticParams& p, const QuasiStaticOperation& op,
                                     std::span<const double> t,
                                     std::span<const MotionSample> motion);

}  // namespace dicamp::core
