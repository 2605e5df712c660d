#include "campaign/config/aircraft_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "campaign/config/param_toml.hpp"
#include "campaign/config/physical_ranges.hpp"
#include "campaign/config/toml_reader.hpp"
#include "campaign/io/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {
namespace {

using core::Vec3;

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
  if (auto f = core::relation_problem(p)) t.fail(f->key, f->rule);
  for (int k = 0; k < p.stage_count; ++k)
    if (auto f = core::stage_problem(p, k))
      stages[static_cast<std::size_t>(k)].fail(f->key, f->rule);
  if (auto e = core::validate(p)) t.fail("radius_m", *e);  // unreachable: every rule is above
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
  // Computed distances and angles: 6 digits, as a human reads them.
  const auto num = [](double v) { return core::significant_text(v, 6); };
  std::string text = "the CG is ";
  if (worst > 0)
    text += num(std::abs(worst)) + " m inside";
  else
    text += std::string(worst < 0 ? "outside" : "on the edge of") +
            " the footprint of the wheels, " + num(std::abs(worst)) + " m beyond";
  text += " the line through the wheels of stations " + name(std::min(s1, s2)) + " and " +
          name(std::max(s1, s2)) + " (seen from above), " + num(height) +
          " m above them: a static turnover angle of " + num(angle) + " deg (at least " +
          num(min_angle) + " deg: the aircraft could not stand on a ship's deck)";
  return FootprintProblem{std::max(s1, s2), text};
}

namespace {

// [aircraft] and its [aircraft.inertia].
void read_aircraft_table(const TomlTableReader& root, core::AircraftModel& m) {
  const TomlTableReader a = root.required_table("aircraft");
  read_described(a, m);
  const TomlTableReader in = a.required_table("inertia");
  core::InertiaParams inertia;
  read_described(in, inertia);
  if (auto f = core::relation_problem(inertia)) in.fail(f->key, f->rule);
  m.inertia_A = core::inertia_tensor(inertia);
  in.finish();
  a.finish();
}

// One [[station]]; its name must differ from those of the stations before it.
core::StationParams read_station(const TomlTableReader& s,
                                 const std::vector<core::StationParams>& before) {
  core::StationParams st;
  read_described(s, st);
  if (st.kind == core::StationKind::cantilever) {
    if (!(st.axis_A.norm() > 0)) s.fail("axis", "must not be zero");
    st.axis_A.normalize();
  }
  if (st.wheels == 2 && !(st.wheel_spacing_m > 0))
    s.fail("wheel_spacing_m", "must be > 0 for twin wheels");
  st.oleo = read_oleo(s.required_table("oleo"));
  st.tire = read_tire(s.required_table("tire"));
  for (const auto& prev : before)
    if (prev.name == st.name) s.fail("name", "\"" + st.name + "\": duplicate station name");
  if (st.kind == core::StationKind::cantilever && !(st.extended_length_m > st.oleo.stroke_max_m))
    s.fail("extended_length_m", "must exceed the oleo's stroke_max_m");
  s.finish();
  return st;
}

// [probe], [aero], [rotor], [limits]: one described table each; a present [probe] or [rotor]
// fits it, and [aero] or [limits] left out are their defaults, read (and logged) as such.
template <class P>
void read_optional(const TomlTableReader& root, std::string_view key, P& p) {
  if constexpr (requires { p.fitted; }) {
    if (const auto t = root.optional_table(key)) {
      read_described(*t, p);
      p.fitted = true;
      t->finish();
    }
  } else {
    const TomlTableReader t = root.table_or_defaults(key);
    read_described(t, p);
    t.finish();
  }
}

void read_points(const TomlTableReader& root, core::AircraftModel& m) {
  for (const auto& pt : root.table_array("point")) {
    core::NamedPoint np;
    read_described(pt, np);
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
  if (auto f = core::mass_problem(m)) root.required_table("aircraft").fail(f->key, f->rule);
  if (auto p = footprint_problem(m)) stations[p->station].fail("attach_m", p->message);
  read_optional(root, "probe", m.probe);
  read_optional(root, "aero", m.aero);
  read_optional(root, "rotor", m.rotor);
  read_optional(root, "limits", m.limits);
  read_points(root, m);
  if (auto e = core::validate(m)) root.fail("aircraft", *e);  // unreachable: every rule is above
  return m;
}

std::shared_ptr<const core::AircraftModel> load_aircraft_config(const std::string& path,
                                                                LogTarget log) {
  return load_aircraft_config_text(read_input_file(path), path, std::move(log));
}

std::shared_ptr<const core::AircraftModel> load_aircraft_config_text(
    const std::string& text, const std::string& path, LogTarget log,
    std::shared_ptr<const TomlOverlay> overlay) {
  const TomlDocument doc =
      TomlDocument::parse_string(text, path, std::move(log), std::move(overlay));
  const TomlTableReader root = doc.root();
  auto m = std::make_shared<core::AircraftModel>(read_aircraft(root));
  root.finish();
  return m;
}

}  // namespace dicamp::campaign
