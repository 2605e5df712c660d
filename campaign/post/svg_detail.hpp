// Drawing helpers shared by the SVG chart files (svg_plot.cpp, svg_shol.cpp): number and
// coordinate text, the <svg> opening, text and line elements, and the polar charts' geometry.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>

#include "campaign/post/svg_plot.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::svg::detail {

// Labels: four significant digits are what a chart can show. Coordinates: hundredths of a pixel.
inline std::string num(double v) { return core::significant_text(v, 4); }
inline std::string px(double v) { return core::fixed_text(v, 2); }

inline std::string open_svg(double w, double h, const std::string& title) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(w) + "\" height=\"" + px(h) +
         "\" viewBox=\"0 0 " + px(w) + " " + px(h) +
         "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
         "fill=\"white\"/>\n"
         "<text x=\"" +
         px(w / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + escape(title) +
         "</text>\n";
}

inline std::string text(double x, double y, const std::string& s, const char* anchor = "middle",
                        double rotate = 0) {
  std::string t = "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" + anchor + "\"";
  if (rotate != 0) t += " transform=\"rotate(" + px(rotate) + " " + px(x) + " " + px(y) + ")\"";
  return t + ">" + escape(s) + "</text>\n";
}

inline std::string line(double x1, double y1, double x2, double y2, const char* stroke = "#000",
                        double width = 1) {
  return "<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" + px(y2) +
         "\" stroke=\"" + stroke + "\" stroke-width=\"" + px(width) + "\"/>\n";
}

// White -> yellow -> red -> dark red for t in [0, 1].
inline std::string heat_colour(double t) {
  t = std::clamp(t, 0.0, 1.0);
  double r, g, b;
  if (t < 0.5) {
    r = 1.0;
    g = 1.0 - 0.2 * t / 0.5;
    b = 0.6 * (1 - t / 0.5);
  } else {
    r = 1.0 - 0.5 * (t - 0.5) / 0.5;
    g = 0.8 * (1 - (t - 0.5) / 0.5);
    b = 0.0;
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(r * 255),
                static_cast<int>(g * 255), static_cast<int>(b * 255));
  return buf;
}

// Polar charts: centre and outer radius (px); heading 0 at the top, clockwise.
inline constexpr double kCx = 260, kCy = 270, kRad = 200;
inline std::pair<double, double> polar_xy(double heading_deg, double r) {
  const double a = heading_deg * std::numbers::pi / 180.0;
  return {kCx + r * std::sin(a), kCy - r * std::cos(a)};
}

}  // namespace dicamp::campaign::svg::detail
