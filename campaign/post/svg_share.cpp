// share_map: the report's heat map of damage shares (heading x sea state).
#include <algorithm>
#include <cmath>

#include "campaign/post/svg_detail.hpp"
#include "campaign/post/svg_plot.hpp"

namespace dicamp::campaign::svg {
namespace {

using namespace detail;

constexpr double kMapW = 640, kMapL = 90, kMapR = 80, kMapT = 40, kMapB = 60;

std::string percent(double share) { return num(100.0 * share) + " %"; }

std::string cell(double x, double y, double w, double h, double v, double vmax,
                 const std::string& tip) {
  const std::string fill = v > 0 ? heat_colour(vmax > 0 ? v / vmax : 0.0) : "#ffffff";
  std::string s = "<rect class=\"share\" x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(w) +
                  "\" height=\"" + px(h) + "\" fill=\"" + fill + "\" stroke=\"#ccc\"><title>" +
                  escape(tip) + "</title></rect>\n";
  // 34 px holds "12.3 %" at the 12 px font; narrower cells keep the number in the tooltip.
  // White on the dark end of the scale, so that the number stays legible.
  if (w >= 34 && h >= 14)
    s += (vmax > 0 && v / vmax > 0.6 ? "<g fill=\"#fff\">" : "<g>") +
         text(x + w / 2, y + h / 2 + 4, num(100.0 * v)) + "</g>\n";
  return s;
}

}  // namespace

std::string share_map(const std::vector<std::string>& rows, const std::vector<std::string>& cols,
                      const std::vector<double>& values, const Axes& a) {
  const double nr = static_cast<double>(std::max<std::size_t>(rows.size(), 1));
  const double nc = static_cast<double>(std::max<std::size_t>(cols.size(), 1));
  const double ch = std::clamp(300.0 / nr, 14.0, 40.0), cw = (kMapW - kMapL - kMapR) / nc;
  const double h = kMapT + kMapB + ch * nr;
  double vmax = 0;
  for (double v : values) vmax = std::max(vmax, std::isfinite(v) ? v : 0.0);
  std::string s = open_svg(kMapW, h, a.title);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double y = kMapT + ch * static_cast<double>(r);
    s += text(kMapL - 8, y + ch / 2 + 4, rows[r], "end");
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double v = values.at(r * cols.size() + c);
      s += cell(kMapL + cw * static_cast<double>(c), y, cw, ch, v, vmax,
                a.y_label + " " + rows[r] + ", " + a.x_label + " " + cols[c] + ": " + percent(v));
    }
  }
  // Column labels: every k-th, so that they do not overlap (about 36 px a label).
  const std::size_t every = static_cast<std::size_t>(std::ceil(36.0 / cw));
  for (std::size_t c = 0; c < cols.size(); c += std::max<std::size_t>(every, 1))
    s += text(kMapL + cw * (static_cast<double>(c) + 0.5), kMapT + ch * nr + 16, cols[c]);
  s += text((kMapL + kMapW - kMapR) / 2, h - 18, a.x_label);
  s += text(20, kMapT + ch * nr / 2, a.y_label, "middle", -90);
  // Colour bar: 0 to the largest share.
  const double bx = kMapW - kMapR + 20, bh = ch * nr;
  for (int k = 0; k < 20; ++k)
    s += "<rect x=\"" + px(bx) + "\" y=\"" + px(kMapT + bh * (19 - k) / 20.0) +
         "\" width=\"14\" height=\"" + px(bh / 20.0 + 0.5) + "\" fill=\"" + heat_colour(k / 19.0) +
         "\"/>\n";
  s += text(bx + 7, kMapT - 6, percent(vmax)) + text(bx + 7, kMapT + bh + 14, "0");
  s += text(bx + 36, kMapT + bh / 2, "share of damage (%)", "middle", 90);
  return s + "</svg>\n";
}

}  // namespace dicamp::campaign::svg
