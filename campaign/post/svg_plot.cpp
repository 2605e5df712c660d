#include "campaign/post/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "campaign/post/svg_detail.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::svg {
namespace {

using namespace detail;

constexpr double kW = 640, kH = 420;                  // canvas
constexpr double kL = 90, kR = 20, kT = 40, kB = 60;  // plot margins
const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

// A linear or log axis mapping data to pixels.
struct Scale {
  double lo = 0, hi = 1, p0 = 0, p1 = 1;
  bool log = false;
  double operator()(double v) const {
    const double a = log ? std::log10(v) : v, l = log ? std::log10(lo) : lo,
                 h = log ? std::log10(hi) : hi;
    return p0 + (a - l) / (h - l) * (p1 - p0);
  }
  std::vector<double> ticks() const {
    std::vector<double> t;
    if (log) {
      for (double e = std::floor(std::log10(lo)); e <= std::ceil(std::log10(hi)); e += 1) {
        const double v = std::pow(10.0, e);
        if (v >= lo * 0.999 && v <= hi * 1.001) t.push_back(v);
      }
      return t;
    }
    const double span = hi - lo, raw = span / 6, mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * span; v += step) t.push_back(v);
    return t;
  }
};

Scale make_scale(double lo, double hi, double p0, double p1, bool log) {
  if (!(hi > lo)) {
    const double d = log ? lo * 0.5 : (lo == 0 ? 1 : std::abs(lo) * 0.1);
    lo = log ? lo / 2 : lo - d;
    hi = log ? hi * 2 : hi + d;
  }
  if (log) {
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
  }
  return Scale{lo, hi, p0, p1, log};
}

std::string frame(const Scale& x, const Scale& y, const Axes& a) {
  std::string s = "<rect x=\"" + px(kL) + "\" y=\"" + px(kT) + "\" width=\"" + px(kW - kL - kR) +
                  "\" height=\"" + px(kH - kT - kB) + "\" fill=\"none\" stroke=\"#000\"/>\n";
  for (double t : x.ticks()) {
    s += line(x(t), kH - kB, x(t), kH - kB + 5);
    s += text(x(t), kH - kB + 18, num(t));
  }
  for (double t : y.ticks()) {
    s += line(kL - 5, y(t), kL, y(t));
    s += line(kL, y(t), kW - kR, y(t), "#ddd");
    s += text(kL - 8, y(t) + 4, num(t), "end");
  }
  s += text((kL + kW - kR) / 2, kH - 18, a.x_label);
  s += text(20, (kT + kH - kB) / 2, a.y_label, "middle", -90);
  return s;
}

}  // namespace

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string heat_map(const postproc::CycleMatrix& m, const Axes& a) {
  std::string s = open_svg(kW, kH, a.title);
  const auto& rows = m.rows;
  const auto& cols = m.cols;
  const Scale x = make_scale(cols.lo, cols.hi, kL, kW - kR - 70, false);
  const Scale y = make_scale(rows.lo, rows.hi, kH - kB, kT, false);
  double cmax = 0, cmin = std::numeric_limits<double>::infinity();
  for (double c : m.counts)
    if (c > 0) cmax = std::max(cmax, c), cmin = std::min(cmin, c);
  const double l0 = cmax > 0 ? std::log10(cmin) : 0, l1 = cmax > 0 ? std::log10(cmax) : 1;
  s += "<g class=\"cells\">\n";
  for (int i = 0; i < rows.n; ++i)
    for (int j = 0; j < cols.n; ++j) {
      const double c = m.at(i, j);
      if (!(c > 0)) continue;
      const double x0 = x(postproc::bin_lower(cols, j)), x1 = x(postproc::bin_lower(cols, j + 1));
      const double y0 = y(postproc::bin_lower(rows, i + 1)), y1 = y(postproc::bin_lower(rows, i));
      const double t = l1 > l0 ? (std::log10(c) - l0) / (l1 - l0) : 1.0;
      s += "<rect x=\"" + px(x0) + "\" y=\"" + px(y0) + "\" width=\"" + px(std::max(0.5, x1 - x0)) +
           "\" height=\"" + px(std::max(0.5, y1 - y0)) + "\" fill=\"" + heat_colour(t) +
           "\"><title>" + num(c) + " cycles</title></rect>\n";
    }
  s += "</g>\n";
  // Frame over the plot width without the colour bar.
  const double right = kW - kR - 70;
  s += "<rect x=\"" + px(kL) + "\" y=\"" + px(kT) + "\" width=\"" + px(right - kL) +
       "\" height=\"" + px(kH - kT - kB) + "\" fill=\"none\" stroke=\"#000\"/>\n";
  for (double t : x.ticks())
    s += line(x(t), kH - kB, x(t), kH - kB + 5) + text(x(t), kH - kB + 18, num(t));
  for (double t : y.ticks())
    s += line(kL - 5, y(t), kL, y(t)) + text(kL - 8, y(t) + 4, num(t), "end");
  s += text((kL + right) / 2, kH - 18, a.x_label);
  s += text(20, (kT + kH - kB) / 2, a.y_label, "middle", -90);
  // Colour bar (log10 cycles).
  const double bx = kW - kR - 45, bh = kH - kT - kB;
  for (int k = 0; k < 20; ++k)
    s += "<rect x=\"" + px(bx) + "\" y=\"" + px(kT + bh * (19 - k) / 20.0) +
         "\" width=\"14\" height=\"" + px(bh / 20.0 + 0.5) + "\" fill=\"" + heat_colour(k / 19.0) +
         "\"/>\n";
  s += text(bx + 7, kT - 6, cmax > 0 ? num(cmax) : "0", "middle");
  s += text(bx + 7, kH - kB + 14, cmax > 0 ? num(cmin) : "0", "middle");
  s += text(bx + 30, (kT + kH - kB) / 2, "cycles (log)", "middle", 90);
  return s + "</svg>\n";
}

std::string line_chart(const std::vector<Series>& series, const Axes& a) {
  double xl = std::numeric_limits<double>::infinity(), xh = -xl, yl = xl, yh = -xl;
  auto ok = [](double v, bool log) { return std::isfinite(v) && (!log || v > 0); };
  for (const auto& sr : series)
    for (std::size_t i = 0; i < sr.x.size(); ++i)
      if (ok(sr.x[i], a.log_x) && ok(sr.y[i], a.log_y)) {
        xl = std::min(xl, sr.x[i]);
        xh = std::max(xh, sr.x[i]);
        yl = std::min(yl, sr.y[i]);
        yh = std::max(yh, sr.y[i]);
      }
  if (!std::isfinite(xl))
    xl = a.log_x ? 1 : 0, xh = a.log_x ? 10 : 1, yl = a.log_y ? 1 : 0, yh = a.log_y ? 10 : 1;
  const Scale x = make_scale(xl, xh, kL, kW - kR, a.log_x),
              y = make_scale(yl, yh, kH - kB, kT, a.log_y);
  std::string s = open_svg(kW, kH, a.title) + frame(x, y, a);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& sr = series[k];
    std::string pts;
    for (std::size_t i = 0; i < sr.x.size(); ++i)
      if (ok(sr.x[i], a.log_x) && ok(sr.y[i], a.log_y))
        pts += px(x(sr.x[i])) + "," + px(y(sr.y[i])) + " ";
    const char* colour = kPalette[k % 10];
    s += "<polyline class=\"series\" fill=\"none\" stroke=\"" + std::string(colour) +
         "\" stroke-width=\"2\" points=\"" + pts + "\"/>\n";
    s += "<rect x=\"" + px(kW - kR - 180) + "\" y=\"" + px(kT + 8 + 16 * k) +
         "\" width=\"12\" height=\"3\" fill=\"" + colour + "\"/>" +
         text(kW - kR - 164, kT + 13 + 16 * k, sr.label, "start");
  }
  return s + "</svg>\n";
}

std::string bar_chart(const std::vector<std::string>& labels, const std::vector<double>& values,
                      const Axes& a) {
  const double left = 200,
               h = std::max(160.0, 60.0 + 26.0 * static_cast<double>(labels.size()) + kB);
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double v : values)
    if (std::isfinite(v) && v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(hi > 0)) lo = 1e-3, hi = 1;
  const Scale x = a.log_x ? make_scale(lo, std::max(hi, 1.0), left, kW - kR, true)
                          : make_scale(0, hi * 1.1, left, kW - kR, false);
  std::string s = open_svg(kW, h, a.title);
  const double bottom = h - kB;
  s += line(left, kT, left, bottom) + line(left, bottom, kW - kR, bottom);
  for (double t : x.ticks())
    s += line(x(t), bottom, x(t), bottom + 5) + line(x(t), kT, x(t), bottom, "#ddd") +
         text(x(t), bottom + 18, num(t));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double yc = kT + 14 + 26.0 * static_cast<double>(i);
    s += text(left - 8, yc + 4, labels[i], "end");
    const double v = values[i];
    if (std::isfinite(v) && v > 0) {
      const double x1 = std::min(x(v), kW - kR);
      s += "<rect class=\"bar\" x=\"" + px(left) + "\" y=\"" + px(yc - 9) + "\" width=\"" +
           px(std::max(1.0, x1 - left)) + "\" height=\"18\" fill=\"" +
           std::string(v >= 1 ? "#d62728" : "#1f77b4") + "\"><title>" + num(v) +
           "</title></rect>\n";
      s += text(std::min(x1 + 4, kW - kR - 40), yc + 4, num(v), "start");
    } else {
      s += text(left + 4, yc + 4, v == 0 ? "0" : "n/a", "start");
    }
  }
  if (a.log_x && hi >= 1e-12) s += line(x(1.0), kT, x(1.0), bottom, "#d62728", 1.5);
  s += text((left + kW - kR) / 2, h - 18, a.x_label);
  return s + "</svg>\n";
}

namespace {
std::string polar_grid(double outer, const std::string& unit) {
  std::string s;
  for (int k = 1; k <= 4; ++k) {
    const double r = kRad * k / 4.0;
    s += "<circle cx=\"" + px(kCx) + "\" cy=\"" + px(kCy) + "\" r=\"" + px(r) +
         "\" fill=\"none\" stroke=\"#ccc\"/>\n";
    s += text(kCx + 4, kCy - r - 2, num(outer * k / 4.0) + (k == 4 ? " " + unit : ""), "start");
  }
  for (int h = 0; h < 360; h += 30) {
    const auto [x, y] = polar_xy(h, kRad);
    const auto [tx, ty] = polar_xy(h, kRad + 16);
    s += line(kCx, kCy, x, y, "#ccc") + text(tx, ty + 4, std::to_string(h));
  }
  return s;
}
}  // namespace

std::string polar_chart(const std::vector<Series>& series, const std::string& title,
                        const std::string& unit) {
  double vmax = 0;
  for (const auto& sr : series)
    for (double v : sr.y)
      if (std::isfinite(v)) vmax = std::max(vmax, std::abs(v));
  if (!(vmax > 0)) vmax = 1;
  const Scale tick = make_scale(0, vmax, 0, 1, false);
  const auto ticks = tick.ticks();
  const double outer =
      ticks.empty()
          ? vmax
          : std::max(vmax, ticks.back() < vmax
                               ? ticks.back() + (ticks.size() > 1 ? ticks[1] - ticks[0] : vmax)
                               : ticks.back());
  std::string s = open_svg(640, 540, title) + polar_grid(outer, unit);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& sr = series[k];
    const char* colour = kPalette[k % 10];
    // Closed curve through the headings, broken at NaN.
    std::string d;
    bool pen = false, all = true;
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (!std::isfinite(sr.y[i])) {
        pen = false;
        all = false;
        continue;
      }
      const auto [x, y] = polar_xy(sr.x[i], kRad * std::abs(sr.y[i]) / outer);
      d.append(pen ? "L" : "M").append(px(x)).append(" ").append(px(y)).append(" ");
      pen = true;
    }
    if (all && !d.empty()) d += "Z";
    s += "<path class=\"series\" d=\"" + d + "\" fill=\"none\" stroke=\"" + colour +
         "\" stroke-width=\"2\"/>\n";
    for (std::size_t i = 0; i < sr.x.size(); ++i)
      if (std::isfinite(sr.y[i])) {
        const auto [x, y] = polar_xy(sr.x[i], kRad * std::abs(sr.y[i]) / outer);
        s += "<circle cx=\"" + px(x) + "\" cy=\"" + px(y) + "\" r=\"2.5\" fill=\"" + colour +
             "\"><title>" + num(sr.x[i]) + " deg: " + num(sr.y[i]) + "</title></circle>\n";
      }
    s += "<rect x=\"500\" y=\"" + px(60 + 18 * k) + "\" width=\"14\" height=\"4\" fill=\"" +
         colour + "\"/>" + text(520, 66 + 18 * k, sr.label, "start");
  }
  s += text(kCx, 530, "heading (deg, 0 = head seas, 90 = waves from starboard)");
  return s + "</svg>\n";
}

}  // namespace dicamp::campaign::svg
