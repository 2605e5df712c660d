// Minimal SVG charts written by hand (no plotting library): a heat map of a cycle matrix, line
// charts with linear or log axes, a bar chart, a polar line chart and a SHOL-style polar
// envelope. Each function returns one complete <svg> element (UTF-8 text), usable as a file or
// inline in HTML.
#pragma once

#include <string>
#include <vector>

#include "postproc/cycle_matrix.hpp"
#include "postproc/envelope.hpp"

namespace dicamp::campaign::svg {

struct Series {
  std::string label;
  std::vector<double> x, y;
};

struct Axes {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
};

// Cells coloured by log10(count); empty cells left white. Rows on the y axis, columns on x.
std::string heat_map(const postproc::CycleMatrix& m, const Axes& axes);
// Step or polyline chart of several series (non-positive values are dropped on a log axis).
std::string line_chart(const std::vector<Series>& series, const Axes& axes);
// Horizontal bars, one per label (log x when axes.log_x; non-positive values drawn empty).
std::string bar_chart(const std::vector<std::string>& labels, const std::vector<double>& values,
                      const Axes& axes);
// Polar chart: one closed curve per series, angle = heading (0 at the top, clockwise, as seen
// from above: waves from the bow at the top, from starboard at the right), radius = value.
// NaN values break the curve.
std::string polar_chart(const std::vector<Series>& series, const std::string& title,
                        const std::string& unit);
// SHOL-style polar envelope (svg_shol.cpp): ring sectors per (heading, speed) cell, green
// allowed, red forbidden, grey unknown; speed increases outwards. The same chart over relative
// wind direction and speed is the classic SHOL chart. axis_note: the line under the chart.
std::string shol_chart(
    const postproc::OperatingEnvelope& env, const std::string& title,
    const std::string& axis_note = "heading (deg) around, ship speed (kn) outwards");
// The worst margin per cell, red below 0 through white to green above, grey where no case fell,
// with the limit contour (margin 0) drawn between cells on either side of it.
std::string margin_chart(const postproc::MarginEnvelope& env, const std::string& title,
                         const std::string& unit, const std::string& axis_note);

// Shares (0 to 1) over two categorical axes (svg_share.cpp): rows on y (the first at the top),
// columns on x, values[row * cols.size() + col]; colour by share relative to the largest, the
// percentage written in the cells wide enough for it and in each cell's tooltip.
std::string share_map(const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                      const std::vector<double>& values, const Axes& axes);

std::string escape(const std::string& text);  // XML text escaping

}  // namespace dicamp::campaign::svg
