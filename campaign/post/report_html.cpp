// render_report: the page, its summary and provenance, and the post set's tables and plots
// (the further sections: report_sections.cpp).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "campaign/io/atomic_file.hpp"
#include "campaign/post/post_envelope_output.hpp"
#include "campaign/post/post_tables.hpp"
#include "campaign/post/report.hpp"
#include "campaign/post/report_sections.hpp"
#include "core/simulation.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace post_detail;

// Tables wrap their cells (long ids and paths break anywhere) and figures scale down, so that no
// element is wider than the page: the browser test measures it at 1280 px.
constexpr const char* kStyle =
    "<style>*{box-sizing:border-box}"
    "body{font-family:sans-serif;max-width:1200px;margin:20px auto;padding:0 16px;color:#222;"
    "overflow-wrap:anywhere}"
    "table{border-collapse:collapse;margin:8px 0 18px;max-width:100%}"
    "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:left;"
    "overflow-wrap:anywhere;word-break:break-word}"
    "th{background:#eee;overflow-wrap:normal;word-break:normal}"
    "td.n{text-align:right;white-space:nowrap}td.k{white-space:nowrap}"
    "figure{display:inline-block;margin:8px;vertical-align:top;max-width:calc(100% - 16px)}"
    "svg{max-width:100%;height:auto}"
    "figure.ts{display:block}figure.ts svg{width:49%;min-width:280px}"
    "figcaption{font-size:13px;color:#555;max-width:900px}"
    "pre{white-space:pre-wrap;overflow-wrap:anywhere;font-size:12px}"
    ".factors{display:flex;flex-wrap:wrap;gap:0 18px;align-items:flex-start}"
    ".bad{color:#b00}.ok{color:#070}.note{color:#555}</style>";

std::string esc(const std::string& s) { return svg::escape(s); }

std::string utc_text(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

std::string utc_now() { return utc_text(std::time(nullptr)); }

Table hotspot_verdicts(const PostResult& r) {
  Table t{{"hotspot", "channel", "damage over the design life", "life (years)", "verdict"}, {}};
  for (const auto& h : r.hotspots)
    t.rows.push_back({h.name, h.channel, num(h.life.damage), num(h.life_years),
                      h.life_years >= r.design_life_years
                          ? "meets the design life of " + num(r.design_life_years) + " years"
                          : "SHORT of the design life of " + num(r.design_life_years) + " years"});
  return t;
}

// The report's hotspot table: damage.csv's figures to 4 significant digits (the CSV keeps 10),
// and the interval as one cell, "+-42% (6 dof)", so that the 13 columns fit the page (the browser
// test measures it at 1280 px); the absolute half-width stays in damage.csv and post.h5.
Table hotspot_report_table(const PostResult& r) {
  Table t{
      {"hotspot", "channel", "damage over the design life", "95% interval (records' scatter)",
       "damage per year", "life (years)", "life (embarked cycles)", "cycles over the design life",
       "cycles below endurance", "static-failure cycles", "DEL range"},
      {}};
  const auto short_num = [](double v) { return core::significant_text(v, 4); };
  for (const auto& h : r.hotspots) {
    const postproc::SumInterval& iv = h.life_interval;
    const std::string interval =
        !iv.estimated()
            ? "n/a"
            : "+-" + short_num(h.life.damage > 0 ? 100.0 * iv.half_width / h.life.damage : 0.0) +
                  "% (" + short_num(iv.dof) + " dof)";
    t.rows.push_back({h.name, h.channel, short_num(h.life.damage), interval,
                      short_num(h.year.damage), short_num(h.life_years), short_num(h.life_cycles),
                      short_num(h.life.cycles), short_num(h.life.cycles_below_endurance),
                      short_num(h.life.static_failure_cycles), short_num(h.del)});
  }
  return t;
}

Table envelope_verdicts(const PostResult& r) {
  Table t{{"envelope", "limit", "cells allowed", "cells forbidden", "cells without a case"}, {}};
  for (const auto& e : r.envelopes) {
    std::size_t n[3] = {0, 0, 0};
    for (const auto& g : e.per_group)
      for (auto v : g.cells) ++n[static_cast<int>(v)];
    t.rows.push_back(
        {e.name, e.what, std::to_string(n[1]), std::to_string(n[2]), std::to_string(n[0])});
  }
  return t;
}

// A limit's bound: "none" for the +-1e300 (or infinite) of a side the limit leaves open.
std::string bound(double v) { return std::isfinite(v) && std::abs(v) < 1e300 ? num(v) : "none"; }

// The campaign's limits ([[campaign.limit]], recorded per case in /limits): per channel and
// bounds, how many cases broke them and the extremes reached.
Table limit_verdicts(const PostResult& r) {
  struct Count {
    std::size_t cases = 0, exceeded = 0;
    double lo = INFINITY, hi = -INFINITY;
  };
  std::map<std::tuple<std::string, double, double>, Count> by;
  for (const auto& c : r.cases)
    for (const auto& l : c.limits) {
      Count& k = by[{l.channel, l.min, l.max}];
      ++k.cases;
      k.exceeded += l.exceeded ? 1 : 0;
      k.lo = std::min(k.lo, l.value_min);
      k.hi = std::max(k.hi, l.value_max);
    }
  Table t{{"channel", "min", "max", "cases exceeding", "cases", "lowest value", "highest value"},
          {}};
  for (const auto& [key, k] : by)
    t.rows.push_back({std::get<0>(key), bound(std::get<1>(key)), bound(std::get<2>(key)),
                      std::to_string(k.exceeded), std::to_string(k.cases), num(k.lo), num(k.hi)});
  return t;
}

std::string summary_html(const PostResult& r) {
  std::string h = "<section id=\"summary\"><h2>Summary</h2>\n<p>Campaign <b>" + esc(r.campaign) +
                  "</b>: " + std::to_string(r.cases_total) + " cases, " +
                  std::to_string(r.cases.size()) + " done and read, " +
                  std::to_string(r.failed.size()) + " failed, " + std::to_string(r.pending) +
                  " pending, " + std::to_string(r.excluded.size()) +
                  " damaged or missing. Design life " + num(r.design_life_years) + " years (" +
                  num(r.design_life_cycles) + " embarked cycles).</p>\n";
  if (!r.hotspots.empty()) {
    Table t = hotspot_verdicts(r);
    std::string rows = t.html();
    h += "<h3>Hotspots</h3>\n" + rows;
    for (const auto& hs : r.hotspots)
      if (hs.life_years < r.design_life_years)
        h += "<p class=\"bad\">Hotspot " + esc(hs.name) + " does not reach the design life.</p>\n";
  }
  h += "<h3>Limits</h3>\n";
  if (r.envelopes.empty())
    h += "<p class=\"note\">post.toml states no envelope.</p>\n";
  else
    h += envelope_verdicts(r).html();
  const Table lim = limit_verdicts(r);
  h += lim.rows.empty()
           ? "<p class=\"note\">The campaign states no limit ([[campaign.limit]]) "
             "or its results do not record them.</p>\n"
           : "<p>Campaign limits ([[campaign.limit]]), over the cases read:</p>\n" + lim.html();
  return h + "</section>\n";
}

// "5 (40 cases), 4 (8 cases)" of a per-case text.
template <class Get>
std::string tally(const PostResult& r, Get get) {
  std::map<std::string, std::size_t> n;
  for (const auto& c : r.cases) ++n[get(c).empty() ? std::string("not recorded") : get(c)];
  std::string s;
  for (const auto& [v, k] : n)
    s += (s.empty() ? "" : ", ") + v + " (" + std::to_string(k) + (k == 1 ? " case)" : " cases)");
  return s;
}

// The folder's post set as the last `dicamp post` left it: when, and with which post config.
std::string post_set_facts(const PostResult& r, const PostConfig& cfg) {
  const fs::path m = fs::path(r.dir) / "post" / "MANIFEST";
  std::error_code ec;
  if (!fs::is_regular_file(m, ec)) return "none (this report ran post itself)";
  std::ifstream in(m);
  std::ostringstream all;
  all << in.rdbuf();
  const bool same = all.str().find("post_config_hash = \"" + bytes_checksum(cfg.text) + "\"") !=
                    std::string::npos;
  struct stat st {};
  const std::string when = ::stat(m.c_str(), &st) == 0 ? utc_text(st.st_mtime) : "(unknown)";
  return m.string() + " written " + when +
         (same ? ", with the same post config" : ", with another post config than this report's");
}

std::string provenance_html(const PostResult& r, const PostConfig& cfg, const ReportOptions& o) {
  Table t{{"input", "value"}, {}};
  t.rows = {
      {"report and post by", std::string("dicamp ") + DICAMP_VERSION + " (commit " +
                                 DICAMP_GIT_COMMIT + "), model revision " +
                                 std::to_string(core::kModelRevision)},
      {"results written by",
       "dicamp " + tally(r, [](const CaseFacts& c) { return c.dicamp_version; })},
      {"results' model revision", tally(r, [](const CaseFacts& c) { return c.model_revision; })},
      {"campaign file", r.campaign_path.empty() ? "none (no store: weights from the result files)"
                                                : r.campaign_path},
      {"campaign file content hash", r.campaign_hash.empty() ? "-" : r.campaign_hash},
      {"post config", cfg.path},
      {"post config content hash", bytes_checksum(cfg.text)},
      {"campaign folder", r.dir},
      {"post computed", (o.post_time.empty() ? utc_now() : o.post_time) + " by this report, in " +
                            num(r.seconds) + " s"},
      {"the folder's post set", post_set_facts(r, cfg)}};
  std::string h = "<section id=\"provenance\"><h2>Provenance</h2>\n" + t.html();
  for (const auto& c : r.cases)
    if (!c.model_revision.empty() && c.model_revision != std::to_string(core::kModelRevision)) {
      h += "<p class=\"bad\">Some results are of another model revision than this dicamp's: "
           "rerun them before comparing with new results.</p>\n";
      break;
    }
  return h + "</section>\n";
}

Table campaign_facts(const PostResult& r, const PostConfig& cfg) {
  Table facts{{"fact", "value"}, {}};
  facts.rows = {
      {"campaign folder", r.dir},
      {"post config", cfg.path},
      {"cases in campaign", std::to_string(r.cases_total)},
      {"cases read (done)", std::to_string(r.cases.size())},
      {"failed cases", std::to_string(r.failed.size())},
      {"pending cases", std::to_string(r.pending)},
      {"damaged or missing results (not used)", std::to_string(r.excluded.size())},
      {"results no longer in the campaign (ignored)", std::to_string(r.not_in_campaign)},
      {"weight share of the cases read",
       std::isnan(weight_read_share(r)) ? "unknown (no store)" : num(weight_read_share(r))},
      {"weights and exposure from", r.weights_from_plan
                                        ? "the campaign file " + r.campaign_path + " as it is now"
                                        : "the result files (no store)"},
      {"embarked cycles per year", num(r.cycles_per_year)},
      {"design life (embarked cycles)", num(r.design_life_cycles)},
      {"design life (years)", num(r.design_life_years)},
      {"post-processing time (s)", num(r.seconds)}};
  return facts;
}

std::string incomplete_html(const PostResult& r) {
  std::string h;
  if (!r.failed.empty() || r.pending || !r.excluded.empty())
    h += "<p class=\"bad\">Results are incomplete: " + std::to_string(r.failed.size()) +
         " failed, " + std::to_string(r.pending) + " pending and " +
         std::to_string(r.excluded.size()) +
         " damaged or missing cases are not in the totals below (the cases read carry " +
         (r.weight_total > 0 ? num(100.0 * r.weight_read / r.weight_total) : std::string("-")) +
         " % of the campaign's weight).</p>\n";
  if (!r.excluded.empty()) {
    Table xt{{"case_id", "file", "why not used"}, {}};
    for (const auto& e : r.excluded) xt.rows.push_back({e.id, e.file, e.reason});
    h += "<h2>Damaged or missing results</h2>\n" + xt.html(200);
  }
  return h;
}

std::string plots_html(const PostResult& r) {
  std::string h = "<section id=\"plots\"><h2>Plots</h2>\n";
  for (const auto& f : figures(r))
    h += "<figure>" + f.svg + "<figcaption>" + esc(f.caption) + "</figcaption></figure>\n";
  for (const auto& e : r.envelopes) h += deck_limits_html(e);
  return h + "</section>\n";
}

}  // namespace

std::string render_report(const PostResult& r, const PostConfig& cfg, const ReportOptions& o) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width\"><title>dicamp report: " +
      esc(r.campaign) + "</title>\n" + kStyle + "</head><body>\n";
  h += "<h1>dicamp campaign report: " + esc(r.campaign) + "</h1>\n";
  h += summary_html(r) + incomplete_html(r);
  if (!r.hotspots.empty()) {
    h += "<h2>Fatigue damage and life per hotspot</h2>\n" + hotspot_report_table(r).html();
    h += "<p class=\"note\">95% interval: the confidence half-width of the design-life damage "
         "from the scatter of the wave records (the batches of each case's record; not the S-N "
         "curve's scatter, not the model), over the damage, with its degrees of freedom; n/a "
         "where there is none (consistent Miner rule). damage.csv holds these figures to 10 "
         "digits and the half-width itself (damage_half_width_95).</p>\n";
    h += contributions_html(r, cfg);
    h += "<h2>Worst cases (share of each hotspot's design-life damage)</h2>\n" +
         worst_table(r, cfg.worst_cases).html();
    h += worst_series_html(r, cfg);
  }
  h += plots_html(r);
  if (!o.compare_dir.empty()) h += compare_html(r, cfg, o.compare_dir);
  h += "<h2>Campaign</h2>\n" + campaign_facts(r, cfg).html();
  if (!r.failed.empty()) {
    Table ft{{"case_id", "termination", "error"}, {}};
    for (const auto& f : r.failed) ft.rows.push_back({f.id, f.termination, f.error});
    h += "<h2>Failed cases</h2>\n" + ft.html(200);
  }
  h += provenance_html(r, cfg, o);
  h += "<h2>post.toml</h2>\n<pre>" + esc(cfg.text) + "</pre>\n</body></html>\n";
  return h;
}

}  // namespace dicamp::campaign
