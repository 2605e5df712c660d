// The report's damage contributions, worst-case time series and comparison sections.
#include "campaign/post/report_sections.hpp"

#include <cmath>

#include "campaign/post/post_compare.hpp"
#include "campaign/post/post_contributions.hpp"
#include "campaign/post/post_table.hpp"
#include "campaign/post/post_tables.hpp"
#include "campaign/post/report.hpp"
#include "campaign/post/report_timeseries.hpp"
#include "campaign/post/svg_plot.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign::post_detail {
namespace {

std::string esc(const std::string& s) { return svg::escape(s); }

// Shares: four significant digits, as the charts label them.
std::string svg_num(double v) { return core::significant_text(v, 4); }

Table factor_table(const FactorShares& f) {
  Table t{{f.factor, "cases", "damage over the design life", "share (%)"}, {}};
  for (const auto& l : f.levels)
    t.rows.push_back({l.level == "-" ? "- (axis does not apply)" : l.level, std::to_string(l.cases),
                      num(l.damage), svg_num(100.0 * l.share)});
  return t;
}

std::string hotspot_contributions(const HotspotContributions& hc, const HotspotResult& h,
                                  const PostHotspot& ph) {
  std::string s = "<h3>Hotspot " + esc(hc.hotspot) + ": where its damage comes from</h3>\n";
  if (!(hc.case_sum > 0))
    return s + "<p class=\"note\">No case damages this hotspot: nothing to apportion.</p>\n";
  if (ph.miner == postproc::MinerRule::consistent)
    s += "<p class=\"note\">This hotspot's total (D = " + num(h.life.damage) +
         ") follows the consistent Miner rule, which is not a sum over cases: the shares below "
         "are of its cases' original-rule damages (sum D = " +
         num(hc.case_sum) + ").</p>\n";
  s += "<div class=\"factors\">\n";
  for (const auto& f : hc.factors) s += "<div>" + factor_table(f).html() + "</div>\n";
  s += "</div>\n";
  const std::string svg =
      svg::share_map(hc.sea_states, hc.headings, hc.grid_share,
                     {"Share of design-life damage: " + hc.hotspot, "heading (deg)", "sea state"});
  s += "<figure class=\"share-map\">" + svg + "<figcaption>Share of " + esc(hc.hotspot) +
       "'s design-life damage per sea state and heading (%, of the sum over its cases)"
       "</figcaption></figure>\n";
  return s;
}

// "sea state 5, heading 60 deg, 15 kn, phase recovery (levels ...)".
std::string case_factors(const CaseFacts& c) {
  std::string s = "sea state " + c.sea_state + ", heading " + num(c.heading_deg) + " deg, speed " +
                  num(c.speed_kn) + " kn, phase " + c.phases;
  if (!c.levels.empty()) s += " (" + c.levels + ")";
  if (!c.events.empty()) {
    s += "; events:";
    for (const auto& e : c.events) s += " " + e;
  }
  return s;
}

std::string window_charts(const PeakWindow& w, const std::string& id) {
  std::string s;
  for (const auto& ch : w.channels) {
    std::vector<svg::Series> series{{ch.name, ch.t, ch.v}};
    if (ch.name == w.centre && !ch.v.empty()) {
      double lo = ch.v.front(), hi = lo;
      for (double v : ch.v) lo = std::min(lo, v), hi = std::max(hi, v);
      series.push_back({"peak", {w.t_peak, w.t_peak}, {lo, hi}});
    }
    const std::string unit = ch.unit.empty() ? "" : " (" + ch.unit + ")";
    s += svg::line_chart(series, {id + ": " + ch.name, "time (s)", ch.name + unit});
  }
  return s;
}

std::string worst_case_figure(const CaseFacts& c, std::size_t rank, std::size_t h,
                              const PostResult& r) {
  const HotspotResult& hs = r.hotspots[h];
  const double total = hs.life.damage;
  // append: GCC 12 reports a false -Wrestrict for a literal + std::to_string.
  const std::string head = std::string("#").append(std::to_string(rank)) + " " + c.id + ": " +
                           case_factors(c) + "; D = " + num(c.damage_life[h]) + " (" +
                           svg_num(total > 0 ? 100.0 * c.damage_life[h] / total : 0.0) +
                           " % of the hotspot's damage)";
  const PeakWindow w = read_peak_window(c.file, hs.channel, kReportWindowS);
  if (!w.note.empty())
    return "<p class=\"no-series\">" + esc(head) + ". " + esc(w.note) + ".</p>\n";
  std::string cap = head + ". The " + num(w.t_to - w.t_from) + " s from t = " + num(w.t_from) +
                    " to " + num(w.t_to) + " s around the peak of " + w.centre + " (" +
                    num(w.value_peak) + " at t = " + num(w.t_peak) + " s)";
  if (!w.hotspot_stored)
    cap += "; the hotspot's channel " + hs.channel +
           " is not stored as a time series, so the window is centred on " + w.centre + "'s peak";
  if (w.not_shown) cap += "; " + std::to_string(w.not_shown) + " more stored channels not shown";
  return "<figure class=\"ts\">" + window_charts(w, c.id) + "<figcaption>" + esc(cap) +
         ".</figcaption></figure>\n";
}

}  // namespace

std::string contributions_html(const PostResult& r, const PostConfig& cfg) {
  std::string s =
      "<section id=\"contributions\"><h2>Damage contributions by sea state, heading, speed and "
      "phase</h2>\n";
  const std::vector<HotspotContributions> all = damage_contributions(r);
  for (std::size_t h = 0; h < all.size(); ++h)
    s += hotspot_contributions(all[h], r.hotspots[h], cfg.hotspots.at(h));
  return s + "</section>\n";
}

std::string worst_series_html(const PostResult& r, const PostConfig& cfg) {
  std::string s =
      "<section id=\"worst-series\"><h2>Worst cases: the stored time series around the "
      "peak</h2>\n";
  for (std::size_t h = 0; h < r.hotspots.size(); ++h) {
    s += "<h3>Hotspot " + esc(r.hotspots[h].name) + "</h3>\n";
    const auto order = worst_case_order(r, h, cfg.worst_cases);
    std::size_t shown = 0;
    for (std::size_t k = 0; k < order.size(); ++k)
      if (r.cases[order[k]].damage_life[h] > 0)
        s += worst_case_figure(r.cases[order[k]], k + 1, h, r), ++shown;
    if (!shown) s += "<p class=\"note\">No case damages this hotspot.</p>\n";
  }
  return s + "</section>\n";
}

std::string compare_html(const PostResult& r, const PostConfig& cfg, const std::string& other_dir) {
  const PostSummary a = read_post_summary(r.dir);
  const PostSummary b = read_post_summary(other_dir);
  std::string notes;
  if (a.post_config_path != cfg.path)
    notes += "<p class=\"bad\">A is the folder's post set " + esc(a.file) +
             ", made with the post config " + esc(a.post_config_path) + ", not this report's " +
             esc(cfg.path) + ".</p>\n";
  if (!r.campaign_hash.empty() && a.campaign_hash != r.campaign_hash)
    notes += "<p class=\"bad\">A's post set was made from another campaign file (" +
             esc(a.campaign_hash) + ") than this report's (" + esc(r.campaign_hash) + ").</p>\n";
  return comparison_section(a, b, compare_posts(a, b), notes);
}

}  // namespace dicamp::campaign::post_detail
