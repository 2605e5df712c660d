#include "campaign/config/aircraft_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"

namespace dicamp::campaign {
namespace {

using core::Vec3;
namespace rg = ranges;

// A point in aircraft axes from the CG (metres), within the aircraft's size.
Vec3 vec3(const TomlTableReader& t, std::string_view key,
          const Rule& rule = rg::aircraft_coordinate_m()) {
  const auto v = t.double_array(key, 3, rule);
  return Vec3(v[0], v[1], v[2]);
}

core::OleoDampingCurve read_damping(const TomlTableReader& t, std::string_view key) {
  core::OleoDampingCurve c;
  const auto stages = t.table_array(key);
  if (stages.size() > static_cast<std::size_t>(core::kMaxOleoStages))
    t.fail(key, "at most " + std::to_string(core::kMaxOleoStages) + " damping stages");
  for (const auto& s : stages) {
    const int k = c.stage_count++;
    read_described(s, c.stages[static_cast<std::size_t>(k)]);
    if (auto f = core::breakpoint_problem(c, k)) s.fail(f->key, f->rule);
    s.finish();
  }
  return c;
}

core::OleoParams read_oleo(const TomlTableReader& t) {
  core::OleoParams o;
  read_described(t, o);
  for (const auto& s : t.table_array("stiffness_stage")) {
    if (o.stiffness_stage_count == core::kMaxOleoStages)
      t.fail("stiffness_stage", "at most 4 stages");
    read_described(s, o.stiffness_stages[static_cast<std::size_t>(o.stiffness_stage_count++)]);
    s.finish();
  }
  o.compression_damping = read_damping(t, "compression_damping");
  o.extension_damping = read_damping(t, "extension_damping");
  for (auto [key, curve] : {std::pair{"compression_relief", &o.compression_damping},
                            std::pair{"extension_relief", &o.extension_damping}}) {
    if (auto r = t.optional_table(key)) {
      curve->relief.enabled = true;
      read_described(*r, curve->relief);
      r->finish();
    }
  }
  if (auto f = core::relation_problem(o)) t.fail(f->key, f->rule);
  if (auto e = core::validate(o)) t.fail("stroke_max_m", *e);  // unreachable: every rule is above
  t.finish();
  return o;
}

core::TireParams read_tire(const TomlTableReader& t) {
  core::TireParams p;
  read_described(t, p);
  const auto stages = t.table_array("stiffness_stage");
  if (stages.empty())
    t.fail("stiffness_stage", "at least one [[...tire.stiffness_stage]] is required");
  if (stages.size() > 4) t.fail("stiffness_stage", "at most 4 stages");
  p.stage_count = 0;
  for (const auto& s : stages) {
    read_described(s, p.stages[static_cast<std::size_t>(p.stage_count++)]);
    s.finish();
  }
  if (auto e = core::validate(p)) t.fail("radius_m", *e);
  t.finish();
  return p;
}

}  // namespace

std::optional<FootprintProblem> footprint_problem(const core::AircraftModel& m) {
  struct Wheel {
    double x, y;
    std::size_t station;
  };
  std::vector<Wheel> w;
  double height = 0.0;  // of the CG above the lowest contact point (z down)
  for (std::size_t i = 0; i < m.stations.size(); ++i) {
    const core::StationParams& s = m.stations[i];
    const Vec3 axle = core::station_geometry(s, 0.0).axle_A;
    height = std::max(height, axle.z() + s.tire.radius_m);
    for (int k = 0; k < s.wheels; ++k)
      w.push_back(
          {axle.x(),
           axle.y() + (s.wheels == 1 ? 0.0 : (k - 0.5 * (s.wheels - 1)) * s.wheel_spacing_m), i});
  }
  auto name = [&](std::size_t i) { return "'" + m.stations[i].name + "'"; };
  // Convex hull, counter-clockwise seen from above (monotone chain; collinear points dropped).
  std::sort(w.begin(), w.end(),
            [](const Wheel& a, const Wheel& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  auto cross = [](const Wheel& o, const Wheel& a, const Wheel& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<Wheel> hull(2 * w.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], w[i]) <= 0) --k;
    hull[k++] = w[i];
  }
  for (std::size_t i = w.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], w[i]) <= 0) --k;
    hull[k++] = w[i];
  }
  hull.resize(k > 1 ? k - 1 : k);
  if (hull.size() < 3) {
    std::size_t last = 0;
    for (const Wheel& x : w) last = std::max(last, x.station);
    return FootprintProblem{
        last,
        "the wheels lie on one line (or one point) seen from above: the aircraft cannot "
        "stand on a level deck (it needs three wheels not in a line around the CG)"};
  }
  // Distance of the CG inside each edge (negative: outside).
  double worst = std::numeric_limits<double>::infinity();
  std::size_t a = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Wheel& p = hull[i];
    const Wheel& q = hull[(i + 1) % hull.size()];
    const double d = cross(p, q, Wheel{0.0, 0.0, 0}) / std::hypot(q.x - p.x, q.y - p.y);
    if (d < worst) {
      worst = d;
      a = i;
    }
  }
  const double min_angle = ranges::kMinStaticTurnoverAngle_deg;
  const double angle = core::rad2deg(std::atan2(worst, height));
  if (worst > 0 && angle >= min_angle) return std::nullopt;
  const std::size_t s1 = hull[a].station, s2 = hull[(a + 1) % hull.size()].station;
  std::ostringstream os;
  os << "the CG is ";
  if (worst > 0)
    os << std::abs(worst) << " m inside";
  else
    os << (worst < 0 ? "outside" : "on the edge of") << " the footprint of the wheels, "
       << std::abs(worst) << " m beyond";
  os << " the line through the wheels of stations " << name(std::min(s1, s2)) << " and "
     << name(std::max(s1, s2)) << " (seen from above), " << height
     << " m above them: a static turnover angle of " << angle << " deg (at least " << min_angle
     << " deg: the aircraft could not stand on a ship's deck)";
  return FootprintProblem{std::max(s1, s2), os.str()};
}

namespace {

// [aircraft] and its [aircraft.inertia].
void read_aircraft_table(const TomlTableReader& root, core::AircraftModel& m) {
  const TomlTableReader a = root.required_table("aircraft");
  m.name = a.required_name("name");
  m.mass_kg = a.required_double("mass_kg", rg::mass_kg());
  const TomlTableReader in = a.required_table("inertia");
  const double ixx = in.required_double("ixx_kg_m2", rg::inertia_kg_m2());
  const double iyy = in.required_double("iyy_kg_m2", rg::inertia_kg_m2());
  const double izz = in.required_double("izz_kg_m2", rg::inertia_kg_m2());
  // Products of inertia as integrals (ixz = int x z dm); the tensor holds their negatives.
  const Rule product = rg::product_of_inertia_kg_m2();
  const double ixy = in.optional_double("ixy_kg_m2", 0.0, product),
               ixz = in.optional_double("ixz_kg_m2", 0.0, product),
               iyz = in.optional_double("iyz_kg_m2", 0.0, product);
  m.inertia_A << ixx, -ixy, -ixz, -ixy, iyy, -iyz, -ixz, -iyz, izz;
  in.finish();
  a.finish();
}

// One [[station]]; its name must differ from those of the stations before it.
core::StationParams read_station(const TomlTableReader& s,
                                 const std::vector<core::StationParams>& before) {
  core::StationParams st;
  st.name = s.required_name("name");
  st.kind = s.optional_enum("kind", core::StationKind::cantilever, core::kStationKindNames);
  st.attach_A = vec3(s, "attach_m");
  st.unsprung_mass_kg = s.required_double("unsprung_mass_kg", rg::unsprung_mass_kg());
  if (st.kind == core::StationKind::cantilever) {
    const Vec3 axis = s.has("axis") ? vec3(s, "axis", rg::direction_component()) : Vec3::UnitZ();
    if (!(axis.norm() > 0)) s.fail("axis", "must not be zero");
    st.axis_A = axis.normalized();
    st.extended_length_m = s.required_double("extended_length_m", rg::gear_length_m());
  } else {
    st.arm_length_m = s.required_double("arm_length_m", rg::gear_length_m());
    st.arm_angle_extended_rad =
        core::deg2rad(s.required_double("arm_angle_extended_deg", Rule::range(-80, 80)));
    st.arm_leading = s.optional_bool("arm_leading", false);
    st.stroke_per_rad_m = s.required_double("stroke_per_rad_m", rg::stroke_per_rad_m());
  }
  st.wheels = static_cast<int>(s.optional_int64("wheels", 1, Rule::range(1, 2)));
  st.wheel_spacing_m = s.optional_double("wheel_spacing_m", 0.0, rg::gear_length_or_zero_m());
  if (st.wheels == 2 && !(st.wheel_spacing_m > 0))
    s.fail("wheel_spacing_m", "must be > 0 for twin wheels");
  st.brakes = s.optional_bool("brakes", false);
  st.swivel = s.optional_enum("swivel", core::Swivel::fixed, core::kSwivelNames);
  st.swivel_angle_rad =
      core::deg2rad(s.optional_double("swivel_angle_deg", 0.0, Rule::range(-180, 180)));
  st.oleo = read_oleo(s.required_table("oleo"));
  st.tire = read_tire(s.required_table("tire"));
  for (const auto& prev : before)
    if (prev.name == st.name) s.fail("name", "\"" + st.name + "\": duplicate station name");
  if (st.kind == core::StationKind::cantilever && !(st.extended_length_m > st.oleo.stroke_max_m))
    s.fail("extended_length_m", "must exceed the oleo's stroke_max_m");
  s.finish();
  return st;
}

void read_probe(const TomlTableReader& pr, core::ProbeParams& p) {
  p.fitted = true;
  p.tip_A = vec3(pr, "tip_m");
  p.vertical_stiffness_n_m = pr.required_double("vertical_stiffness_n_m", rg::stiffness_n_m());
  p.radial_stiffness_n_m = pr.required_double("radial_stiffness_n_m", rg::stiffness_n_m());
  p.vertical_damping_n_s_m = pr.optional_double("vertical_damping_n_s_m", 0.0, rg::damping_n_s_m());
  p.radial_damping_n_s_m = pr.optional_double("radial_damping_n_s_m", 0.0, rg::damping_n_s_m());
  pr.finish();
}

void read_aero(const TomlTableReader& ae, core::AeroParams& aero) {
  aero.frontal_area_m2 = ae.required_double("frontal_area_m2", rg::area_m2());
  aero.side_area_m2 = ae.required_double("side_area_m2", rg::area_m2());
  aero.plan_area_m2 = ae.optional_double("plan_area_m2", 0.0, rg::area_m2());
  aero.cd_frontal = ae.optional_double("cd_frontal", 1.0, rg::drag_coefficient());
  aero.cd_side = ae.optional_double("cd_side", 1.0, rg::drag_coefficient());
  aero.cd_plan = ae.optional_double("cd_plan", 1.0, rg::drag_coefficient());
  aero.center_of_pressure_A = vec3(ae, "center_of_pressure_m");
  ae.finish();
}

void read_rotor(const TomlTableReader& ro, core::RotorParams& r) {
  r.fitted = true;
  r.hub_A = vec3(ro, "hub_m");
  r.max_force_fraction = ro.optional_double("max_force_fraction", 0.3, Rule::range(0.0, 1.0));
  r.reference_wind_speed_m_s =
      core::knots2ms(ro.optional_double("reference_wind_speed_kn", 35.0, rg::wind_speed_kn()));
  r.aoa_saturation_rad = core::deg2rad(ro.optional_double(
      "aoa_saturation_deg", 10.0, Rule{.min = 0.0, .max = 45.0, .min_exclusive = true}));
  ro.finish();
}

void read_limits(const TomlTableReader& li, core::AircraftLimits& l) {
  l.roll_rel_deg = li.optional_double("roll_rel_deg", 0.0, rg::attitude_limit_deg());
  l.pitch_rel_deg = li.optional_double("pitch_rel_deg", 0.0, rg::attitude_limit_deg());
  l.oleo_force_n = li.optional_double("oleo_force_n", 0.0, rg::force_or_zero_n());
  l.tire_fz_n = li.optional_double("tire_fz_n", 0.0, rg::force_or_zero_n());
  l.tire_lateral_deflection_m =
      li.optional_double("tire_lateral_deflection_m", 0.0, rg::gear_length_or_zero_m());
  l.probe_radial_n = li.optional_double("probe_radial_n", 0.0, rg::force_or_zero_n());
  l.probe_vertical_n = li.optional_double("probe_vertical_n", 0.0, rg::force_or_zero_n());
  l.lashing_n = li.optional_double("lashing_n", 0.0, rg::force_or_zero_n());
  l.turnover_roll_deg =
      li.optional_double("turnover_roll_deg", 10.0, Rule::range_above(0.0, 180.0));
  li.finish();
}

void read_points(const TomlTableReader& root, core::AircraftModel& m) {
  for (const auto& pt : root.table_array("point")) {
    core::NamedPoint np{pt.required_name("name"), vec3(pt, "position_m")};
    for (const auto& prev : m.points)
      if (prev.name == np.name) pt.fail("name", "\"" + np.name + "\": duplicate point name");
    pt.finish();
    m.points.push_back(np);
  }
}

}  // namespace

core::AircraftModel read_aircraft(const TomlTableReader& root) {
  core::AircraftModel m;
  read_aircraft_table(root, m);
  const auto stations = root.table_array("station");
  if (stations.empty()) root.fail("station", "at least one [[station]] is required");
  if (stations.size() > static_cast<std::size_t>(core::kMaxStations))
    root.fail("station", "at most 3 suspension stations");
  for (const auto& s : stations) m.stations.push_back(read_station(s, m.stations));
  if (auto p = footprint_problem(m)) stations[p->station].fail("attach_m", p->message);
  if (const auto pr = root.optional_table("probe")) read_probe(*pr, m.probe);
  if (const auto ae = root.optional_table("aero")) read_aero(*ae, m.aero);
  if (const auto ro = root.optional_table("rotor")) read_rotor(*ro, m.rotor);
  if (const auto li = root.optional_table("limits")) read_limits(*li, m.limits);
  read_points(root, m);
  if (auto e = core::validate(m)) root.fail("aircraft", *e);
  return m;
}

std::shared_ptr<const core::AircraftModel> load_aircraft_config(const std::string& path) {
  return load_aircraft_config_text(read_input_file(path), path);
}

std::shared_ptr<const core::AircraftModel> load_aircraft_config_text(const std::string& text,
                                                                     const std::string& path) {
  const TomlDocument doc = TomlDocument::parse_string(text, path);
  const TomlTableReader root = doc.root();
  auto m = std::make_shared<core::AircraftModel>(read_aircraft(root));
  root.finish();
  return m;
}

}  // namespace dicamp::campaign
