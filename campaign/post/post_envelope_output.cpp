#include "campaign/post/post_envelope_output.hpp"

#include <cmath>

namespace dicamp::campaign::post_detail {
namespace {

using namespace dicamp::postproc;

const char* verdict_name(Verdict v) {
  return v == Verdict::allowed ? "allowed" : v == Verdict::forbidden ? "forbidden" : "unknown";
}

bool wind(const EnvelopeResult& e) { return e.axes == EnvelopeAxes::wind_over_deck; }

std::string axis_note(const EnvelopeResult& e) {
  return wind(e) ? "relative wind from (deg, 0 = bow, 90 = starboard) around, speed (kn) out"
                 : "heading (deg) around, ship speed (kn) outwards";
}

// The calm static roll-pitch boundary with each chart's box of ship roll and pitch peaks
// (+-roll x +-pitch): the dynamic results of the campaign against the static limits.
Figure deck_motion_figure(const EnvelopeResult& e) {
  svg::Series limit{"static limit, calm", {}, {}};
  for (const DeckBoundaryPoint& p : e.calm_boundary)
    limit.x.push_back(p.roll_deg), limit.y.push_back(p.pitch_deg);
  std::vector<svg::Series> series{limit};
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    const double r = e.roll_peak_deg[g], p = e.pitch_peak_deg[g];
    if (!std::isfinite(r) || !std::isfinite(p)) continue;
    series.push_back({"SS " + e.groups[g] + " peaks", {r, -r, -r, r, r}, {p, p, -p, -p, p}});
  }
  return {
      "deck_motion_" + safe(e.name) + ".svg",
      "Static deck-motion limit (calm, quasi-static DI) of '" + e.name +
          "' with each chart's box of ship roll and pitch peaks",
      svg::line_chart(series, {"Deck motion against the static limit: " + e.name,
                               "ship roll (deg, + starboard down)", "ship pitch (deg, + bow up)"})};
}

}  // namespace

Table envelope_table(const EnvelopeResult& e) {
  Table t{{"sea_state", wind(e) ? "wind_dir_deg" : "heading_deg",
           wind(e) ? "wind_speed_kn" : "speed_kn", "verdict"},
          {}};
  const bool margins = !e.margins.empty();
  if (margins) t.header.push_back("worst_margin");
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    const auto& env = e.per_group[g];
    for (int h = 0; h < env.n_headings; ++h)
      for (int v = 0; v < env.speeds.n; ++v) {
        t.rows.push_back({e.groups[g], num(grid_heading_deg(env.headings, h)),
                          num(env.speeds.min_kn + v * env.speeds.step_kn),
                          verdict_name(env.at(h, v))});
        if (margins) t.rows.back().push_back(num(e.margins[g].at(h, v)));
      }
  }
  return t;
}

std::vector<Figure> envelope_figures(const EnvelopeResult& e) {
  std::vector<Figure> f;
  const std::string kind = wind(e) ? "Wind-over-deck envelope '" : "Operating envelope '";
  for (std::size_t g = 0; g < e.groups.size(); ++g) {
    const std::string ss = e.groups[g];
    f.push_back({"shol_" + safe(e.name) + "_" + safe(ss) + ".svg",
                 kind + e.name + "' (" + e.what + "), sea state " + ss,
                 wind(e) ? svg::shol_chart(e.per_group[g], e.name + ": " + e.what + ", SS " + ss,
                                           axis_note(e))
                         : svg::shol_chart(e.per_group[g], e.name + ": " + e.what + ", SS " + ss)});
    if (g < e.margins.size())
      f.push_back({"margin_" + safe(e.name) + "_" + safe(ss) + ".svg",
                   kind + e.name + "': worst margin (allowable - value" +
                       (e.unit.empty() ? "" : ", " + e.unit) +
                       ") per cell with the limit contour, "
                       "sea state " +
                       ss,
                   svg::margin_chart(e.margins[g], e.name + ": worst margin, SS " + ss, e.unit,
                                     axis_note(e))});
  }
  if (!e.calm_boundary.empty()) f.push_back(deck_motion_figure(e));
  return f;
}

std::string deck_limits_html(const EnvelopeResult& e) {
  if (e.deck_limits.empty()) return "";
  Table lim{{"relative wind (kn)", "roll starboard down (deg)", "roll port down (deg)",
             "pitch bow up (deg)", "pitch bow down (deg)"},
            {}};
  for (const DeckLimitRow& r : e.deck_limits) {
    std::vector<std::string> row{num(r.wind_kn)};
    for (int k = 0; k < 4; ++k)
      row.push_back(core::fixed_text(r.limit_deg[k], 2) + " (" + r.mode[k] + ")");
    lim.rows.push_back(std::move(row));
  }
  // Calm: the first row (the smallest wind speed of the file, 0 kn from --limits).
  const DeckLimitRow& calm = e.deck_limits.front();
  const double roll_limit = std::min(calm.limit_deg[0], calm.limit_deg[1]),
               pitch_limit = std::min(calm.limit_deg[2], calm.limit_deg[3]);
  Table dyn{{"sea state (configuration)", "significant roll (deg)", "share of the roll limit",
             "largest roll peak (deg)", "share", "significant pitch (deg)",
             "share of the pitch limit", "largest pitch peak (deg)", "share"},
            {}};
  for (std::size_t g = 0; g < e.groups.size(); ++g)
    dyn.rows.push_back({e.groups[g], num(e.roll_significant_deg[g]),
                        num(e.roll_significant_deg[g] / roll_limit), num(e.roll_peak_deg[g]),
                        num(e.roll_peak_deg[g] / roll_limit), num(e.pitch_significant_deg[g]),
                        num(e.pitch_significant_deg[g] / pitch_limit), num(e.pitch_peak_deg[g]),
                        num(e.pitch_peak_deg[g] / pitch_limit)});
  return "<h3>Deck-motion limits beside '" + svg::escape(e.name) + "'</h3>\n<p>Static deck " +
         "angles at which turnover, pitchback or slide begins (quasi-static DI, [FERRIER12] eqs "
         "4-15; the smallest over the relative wind directions, with the mode), from " +
         svg::escape(e.deck_limits_file) + ":</p>\n" + lim.html() +
         "<p>The sea states' ship motion against the calm limits (" + num(roll_limit) +
         " deg roll, " + num(pitch_limit) +
         " deg pitch): per sea state, the largest significant amplitude (2 sigma of a case's "
         "record after the ramp-in, the mean of its highest third of amplitudes [LEWIS89]) and "
         "the largest peak |roll| and |pitch| over its cases (a dynamic peak against a static "
         "limit: a share near 1 calls for the dynamic margins above).</p>\n" +
         dyn.html();
}

}  // namespace dicamp::campaign::post_detail
