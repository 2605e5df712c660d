#include "campaign/cli/cli_deck_limits.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "campaign/io/atomic_file.hpp"
#include "campaign/post/svg_plot.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {
namespace {

using core::DeckLimit;
using core::rad2deg;

std::string num(double v) { return core::significant_text(v, 10); }

// A limit in degrees, "" when no mode reaches zero below 90 deg.
std::string limit_text(const DeckLimit& l) { return l.found ? num(rad2deg(l.angle_rad)) : ""; }

struct WindPoint {
  double kn = 0.0, dir_deg = 0.0;
};

std::vector<WindPoint> wind_grid(const core::DeckLimitInputs& g) {
  std::vector<WindPoint> out;
  const int speeds =
      static_cast<int>(std::floor(g.limits_wind_max_kn / g.limits_wind_step_kn + 1e-9)) + 1;
  const int dirs = static_cast<int>(std::ceil(360.0 / g.limits_dir_step_deg - 1e-9));
  for (int s = 0; s < speeds; ++s)
    for (int d = 0; d < dirs; ++d)
      out.push_back({s * g.limits_wind_step_kn, d * g.limits_dir_step_deg});
  return out;
}

core::QuasiStaticOperation with_wind(core::QuasiStaticOperation op, const WindPoint& w) {
  op.wind_speed_m_s = core::knots2ms(w.kn);
  op.wind_from_rad = core::deg2rad(w.dir_deg);
  return op;
}

std::string limits_csv(const core::QuasiStaticParams& p, const core::QuasiStaticOperation& op,
                       const std::vector<WindPoint>& winds) {
  std::string s = "wind_speed_kn,wind_dir_deg";
  for (std::string_view ray : core::kDeckLimitRayNames) {
    const std::string r(ray);
    s += "," + r + "_deg," + r + "_mode";
    for (core::DeckLimitMode m : core::kDeckLimitModes)
      s += "," + r + "_" + std::string(core::mode_name(m)) + "_deg";
  }
  s += "\n";
  for (const WindPoint& w : winds) {
    const core::DeckLimitSet set = core::deck_limit_set(p, with_wind(op, w));
    s += num(w.kn) + "," + num(w.dir_deg);
    for (int r = 0; r < 4; ++r) {
      const DeckLimit& g = set.governing[r];
      // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "," + std::string.
      s.append(",").append(limit_text(g)).append(",");
      s.append(g.found ? core::mode_name(g.mode) : std::string_view("none"));
      for (const DeckLimit& l : set.per_mode[r]) s.append(",").append(limit_text(l));
    }
    s += "\n";
  }
  return s;
}

// The boundary per wind, and per wind speed the boundary that holds for every direction (the
// smallest limit over the directions on each ray) for the chart.
struct Boundaries {
  std::string csv;
  std::vector<svg::Series> any_direction;
};

Boundaries boundaries(const core::QuasiStaticParams& p, const core::QuasiStaticOperation& op,
                      const std::vector<WindPoint>& winds, int rays) {
  Boundaries b;
  b.csv = "wind_speed_kn,wind_dir_deg,ray_deg,limit_deg,roll_deg,pitch_deg,mode\n";
  std::vector<double> worst;
  double speed = -1.0;
  auto flush = [&] {
    if (worst.empty()) return;
    svg::Series sr{num(speed) + " kn, any direction", {}, {}};
    for (int k = 0; k <= rays; ++k) {
      const double a = 2.0 * core::kPi * (k % rays) / rays,
                   t = worst[static_cast<std::size_t>(k % rays)];
      sr.x.push_back(rad2deg(t * std::cos(a)));
      sr.y.push_back(rad2deg(t * std::sin(a)));
    }
    b.any_direction.push_back(std::move(sr));
  };
  for (const WindPoint& w : winds) {
    if (w.kn != speed) {
      flush();
      speed = w.kn;
      worst.assign(static_cast<std::size_t>(rays), core::kDeckLimitMaxRad);
    }
    const auto limits = core::deck_limit_boundary(p, with_wind(op, w), rays);
    for (int k = 0; k < rays; ++k) {
      const DeckLimit& l = limits[static_cast<std::size_t>(k)];
      const double a = 2.0 * core::kPi * k / rays;
      worst[static_cast<std::size_t>(k)] =
          std::min(worst[static_cast<std::size_t>(k)], l.angle_rad);
      b.csv += num(w.kn) + "," + num(w.dir_deg) + "," + num(rad2deg(a)) + "," + limit_text(l) +
               "," + num(rad2deg(l.angle_rad * std::cos(a))) + "," +
               num(rad2deg(l.angle_rad * std::sin(a))) + "," +
               (l.found ? std::string(core::mode_name(l.mode)) : "none") + "\n";
    }
  }
  flush();
  return b;
}

void print_calm(const core::QuasiStaticParams& p, const core::QuasiStaticOperation& op) {
  const core::DeckLimitSet set = core::deck_limit_set(p, with_wind(op, {}));
  std::printf("static deck limits, calm (deg):\n");
  for (int r = 0; r < 4; ++r) {
    const DeckLimit& g = set.governing[r];
    std::printf("  %-10s %8s  (%s)\n", std::string(core::kDeckLimitRayNames[r]).c_str(),
                g.found ? core::fixed_text(rad2deg(g.angle_rad), 2).c_str() : "> 90",
                g.found ? std::string(core::mode_name(g.mode)).c_str() : "none");
  }
}

}  // namespace

void write_deck_limits(const std::string& dir, const CaseSpec& spec,
                       const core::QuasiStaticParams& params, core::QuasiStaticOperation op,
                       const core::DeckLimitInputs& grid) {
  const std::vector<WindPoint> winds = wind_grid(grid);
  const std::string limits = limits_csv(params, op, winds);
  const Boundaries b = boundaries(params, op, winds, grid.limits_rays);
  const std::string chart = svg::line_chart(
      b.any_direction, {"Static deck limits: " + spec.aircraft->name + ", mu " +
                            core::significant_text(params.mu, 3),
                        "ship roll (deg, + starboard down)", "ship pitch (deg, + bow up)"});
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/deck_limits.csv", limits);
  write_file_atomically(dir + "/deck_boundary.csv", b.csv);
  write_file_atomically(dir + "/deck_limits.svg", chart);
  print_calm(params, op);
  std::printf(
      "deck limits for %zu winds written to %s (deck_limits.csv, deck_boundary.csv, "
      "deck_limits.svg)\n",
      winds.size(), dir.c_str());
}

}  // namespace dicamp::campaign
