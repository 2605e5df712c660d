// The SHOL-style polar charts: verdicts per (direction, speed) cell, and the worst margin per
// cell on a continuous colour scale with the limit contour (margin = 0) drawn between cells.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "campaign/post/svg_detail.hpp"
#include "campaign/post/svg_plot.hpp"

namespace dicamp::campaign::svg {
namespace {

using namespace detail;

constexpr double kHole = 0.12;  // of the radius: the middle left empty

double ring_radius(int v, int ns) { return kRad * kHole + (kRad - kRad * kHole) * v / ns; }

// The ring sector of cell (direction a0..a1, ring v) as an SVG path.
std::string sector_path(double a0, double a1, double ri, double ro) {
  const auto [x0, y0] = polar_xy(a0, ri);
  const auto [x1, y1] = polar_xy(a0, ro);
  const auto [x2, y2] = polar_xy(a1, ro);
  const auto [x3, y3] = polar_xy(a1, ri);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "M" + std::string.
  std::string d("M");
  d.append(px(x0)).append(" ").append(px(y0)).append(" L").append(px(x1)).append(" ");
  d.append(px(y1)).append(" A").append(px(ro)).append(" ").append(px(ro)).append(" 0 0 1 ");
  d.append(px(x2)).append(" ").append(px(y2)).append(" L").append(px(x3)).append(" ");
  d.append(px(y3)).append(" A").append(px(ri)).append(" ").append(px(ri)).append(" 0 0 0 ");
  return d.append(px(x0)).append(" ").append(px(y0)).append(" Z");
}

std::string direction_labels_and_speeds(const postproc::SpeedGrid& speeds) {
  std::string s;
  for (int h = 0; h < 360; h += 30) {
    const auto [tx, ty] = polar_xy(h, kRad + 16);
    s += text(tx, ty + 4, std::to_string(h));
  }
  const int ns = speeds.n;
  for (int v = 0; v <= ns; v += std::max(1, ns / 4))
    s += text(kCx + 3, kCy - ring_radius(v, ns) - 2,
              num(speeds.min_kn + (v - 0.5) * speeds.step_kn) + " kn", "start");
  return s;
}

// Red (margin -below or less) through white (0) to green (+above or more); -inf darkest red.
// Each side has its own scale, so that one far outlier does not wash out the other side.
struct MarginScale {
  double below = 1.0, above = 1.0;  // largest |margin| under and over 0 (1 when none)
};

std::string margin_colour(double m, const MarginScale& k) {
  const double t = std::clamp(m < 0 ? m / k.below : m / k.above, -1.0, 1.0);
  const double r = t < 0 ? 1.0 - 0.35 * (-t) : 1.0 - 0.7 * t;
  const double g = t < 0 ? 1.0 - 0.8 * (-t) : 1.0 - 0.3 * t;
  const double b = t < 0 ? 1.0 - 0.8 * (-t) : 1.0 - 0.7 * t;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(r * 255),
                static_cast<int>(g * 255), static_cast<int>(b * 255));
  return buf;
}

MarginScale margin_scale(const std::vector<double>& worst) {
  MarginScale k{0.0, 0.0};
  for (double m : worst)
    if (std::isfinite(m))
      (m < 0 ? k.below : k.above) = std::max(m < 0 ? k.below : k.above, std::abs(m));
  if (!(k.below > 0)) k.below = 1.0;
  if (!(k.above > 0)) k.above = 1.0;
  return k;
}

bool within(double m) { return m >= 0.0; }  // NaN: no case, neither side of the contour

// The contour between cells within the limit and cells beyond it: radial edges between angular
// neighbours, arcs between radial ones.
std::string limit_contour(const postproc::MarginEnvelope& env) {
  const int nh = env.n_headings, ns = env.speeds.n;
  const double step = env.headings.step_deg;
  std::string d;
  auto differs = [](double a, double b) {
    return !std::isnan(a) && !std::isnan(b) && within(a) != within(b);
  };
  for (int h = 0; h < nh; ++h)
    for (int v = 0; v < ns; ++v) {
      const double a1 = postproc::grid_heading_deg(env.headings, h) + step / 2;
      const double ri = ring_radius(v, ns), ro = ring_radius(v + 1, ns);
      if (nh > 1 && differs(env.at(h, v), env.at((h + 1) % nh, v))) {
        const auto [x0, y0] = polar_xy(a1, ri);
        const auto [x1, y1] = polar_xy(a1, ro);
        d.append("M").append(px(x0)).append(" ").append(px(y0)).append(" L").append(px(x1));
        d.append(" ").append(px(y1)).append(" ");
      }
      if (v + 1 < ns && differs(env.at(h, v), env.at(h, v + 1))) {
        const auto [x0, y0] = polar_xy(a1 - step, ro);
        const auto [x1, y1] = polar_xy(a1, ro);
        d.append("M").append(px(x0)).append(" ").append(px(y0)).append(" A").append(px(ro));
        d.append(" ").append(px(ro)).append(" 0 0 1 ").append(px(x1)).append(" ").append(px(y1));
        d.append(" ");
      }
    }
  if (d.empty()) return "";
  return "<path class=\"limit\" d=\"" + d +
         "\" fill=\"none\" stroke=\"#000\" stroke-width=\"2.5\"/>\n";
}

}  // namespace

std::string shol_chart(const postproc::OperatingEnvelope& env, const std::string& title,
                       const std::string& axis_note) {
  std::string s = open_svg(640, 540, title);
  const int nh = env.n_headings, ns = env.speeds.n;
  const double step = env.headings.step_deg;
  for (int h = 0; h < nh; ++h)
    for (int v = 0; v < ns; ++v) {
      const postproc::Verdict vd = env.at(h, v);
      const char* fill = vd == postproc::Verdict::allowed     ? "#4caf50"
                         : vd == postproc::Verdict::forbidden ? "#e53935"
                                                              : "#e0e0e0";
      const char* cls = vd == postproc::Verdict::allowed     ? "allowed"
                        : vd == postproc::Verdict::forbidden ? "forbidden"
                                                             : "unknown";
      const double a0 = postproc::grid_heading_deg(env.headings, h) - step / 2;
      s += "<path class=\"" + std::string(cls) + "\" d=\"" +
           sector_path(a0, a0 + step, ring_radius(v, ns), ring_radius(v + 1, ns)) + "\" fill=\"" +
           fill + "\" stroke=\"white\" stroke-width=\"0.5\"><title>" +
           num(postproc::grid_heading_deg(env.headings, h)) + " deg, " +
           num(env.speeds.min_kn + v * env.speeds.step_kn) + " kn: " + cls + "</title></path>\n";
    }
  s += direction_labels_and_speeds(env.speeds);
  s += "<rect x=\"500\" y=\"60\" width=\"14\" height=\"14\" fill=\"#4caf50\"/>" +
       text(520, 72, "allowed", "start");
  s += "<rect x=\"500\" y=\"80\" width=\"14\" height=\"14\" fill=\"#e53935\"/>" +
       text(520, 92, "forbidden", "start");
  s += "<rect x=\"500\" y=\"100\" width=\"14\" height=\"14\" fill=\"#e0e0e0\"/>" +
       text(520, 112, "no case", "start");
  s += text(kCx, 530, axis_note);
  return s + "</svg>\n";
}

std::string margin_chart(const postproc::MarginEnvelope& env, const std::string& title,
                         const std::string& unit, const std::string& axis_note) {
  std::string s = open_svg(640, 540, title);
  const int nh = env.n_headings, ns = env.speeds.n;
  const double step = env.headings.step_deg;
  const MarginScale scale = margin_scale(env.worst);
  const std::string u = unit.empty() ? "" : " " + unit;
  for (int h = 0; h < nh; ++h)
    for (int v = 0; v < ns; ++v) {
      const double m = env.at(h, v);
      const double a0 = postproc::grid_heading_deg(env.headings, h) - step / 2;
      const std::string fill = std::isnan(m) ? std::string("#e0e0e0") : margin_colour(m, scale);
      const char* cls = std::isnan(m) ? "unknown" : within(m) ? "allowed" : "forbidden";
      s += "<path class=\"" + std::string(cls) + "\" d=\"" +
           sector_path(a0, a0 + step, ring_radius(v, ns), ring_radius(v + 1, ns)) + "\" fill=\"" +
           fill + "\" stroke=\"#fff\" stroke-width=\"0.3\"><title>" +
           num(postproc::grid_heading_deg(env.headings, h)) + " deg, " +
           num(env.speeds.min_kn + v * env.speeds.step_kn) + " kn: worst margin " +
           (std::isnan(m) ? std::string("no case") : num(m) + u) + "</title></path>\n";
    }
  s += limit_contour(env);
  s += direction_labels_and_speeds(env.speeds);
  // Colour key: five steps from the largest margin to the most negative, and the contour.
  for (int k = 0; k < 5; ++k) {
    const double m = k < 2    ? scale.above * (1.0 - 0.5 * k)
                     : k == 2 ? 0.0
                              : -scale.below * 0.5 * (k - 2);
    s += "<rect x=\"500\" y=\"" + px(60 + 18 * k) + "\" width=\"14\" height=\"14\" fill=\"" +
         margin_colour(m, scale) + "\" stroke=\"#999\" stroke-width=\"0.5\"/>" +
         text(520, 72 + 18 * k, num(m) + u, "start");
  }
  s += "<rect x=\"500\" y=\"150\" width=\"14\" height=\"14\" fill=\"#e0e0e0\"/>" +
       text(520, 162, "no case", "start");
  s += line(500, 177, 514, 177, "#000", 2.5) + text(520, 181, "limit (margin 0)", "start");
  s += text(kCx, 530, axis_note);
  return s + "</svg>\n";
}

}  // namespace dicamp::campaign::svg
