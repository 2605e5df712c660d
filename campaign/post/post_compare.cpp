#include "campaign/post/post_compare.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using post_detail::num;
using post_detail::Table;

std::string post_h5_of(const std::string& dir) {
  for (const fs::path& p : {fs::path(dir) / "post" / "post.h5", fs::path(dir) / "post.h5"})
    if (fs::is_regular_file(p)) return p.string();
  throw InputError(dir + ": no post/post.h5 (nor post.h5): run `dicamp post " + dir +
                   " --config post.toml` first");
}

std::vector<std::string> members(const H5Reader& r, const std::string& group) {
  return r.exists(group) ? r.list(group) : std::vector<std::string>{};
}

void read_hotspots(const H5Reader& r, PostSummary& s) {
  if (!r.exists("/hotspots/name")) return;
  const auto names = r.read_strings("/hotspots/name");
  const auto channels = r.read_strings("/hotspots/channel");
  const auto damage = r.read_doubles("/hotspots/damage_design_life");
  const auto life = r.read_doubles("/hotspots/life_years");
  for (std::size_t i = 0; i < names.size(); ++i)
    s.hotspots.push_back({names[i], channels.at(i), damage.at(i), life.at(i)});
}

void read_polars(const H5Reader& r, PostSummary& s) {
  for (const std::string& name : members(r, "/polars")) {
    const std::string g = "/polars/" + name;
    PostSummary::Polar p{name,
                         r.attr_string(g, "channel"),
                         r.attr_string(g, "unit"),
                         r.read_doubles(g + "/heading_deg"),
                         r.read_strings(g + "/sea_state"),
                         r.read_doubles(g + "/peak")};
    s.polars.push_back(std::move(p));
  }
}

void read_envelopes(const H5Reader& r, PostSummary& s) {
  for (const std::string& name : members(r, "/envelopes")) {
    const std::string g = "/envelopes/" + name;
    const bool wind = r.exists(g + "/wind_dir_deg");
    PostSummary::Envelope e{name, r.read_doubles(g + (wind ? "/wind_dir_deg" : "/heading_deg")),
                            r.read_doubles(g + (wind ? "/wind_speed_kn" : "/speed_kn")),
                            r.read_strings(g + "/sea_state"), r.read_int64s(g + "/verdict")};
    s.envelopes.push_back(std::move(e));
  }
}

// B / A, with the cases a ratio cannot say spelled out: both zero, or only A zero.
std::string ratio_text(double a, double b) {
  if (a == 0.0 && b == 0.0) return "1";
  if (a == 0.0) return "inf";
  return num(b / a);
}

Table damage_table(const PostSummary& a, const PostSummary& b, std::vector<std::string>& notes) {
  Table t{{"hotspot", "channel_a", "channel_b", "damage_design_life_a", "damage_design_life_b",
           "ratio_b_a", "life_years_a", "life_years_b"},
          {}};
  std::map<std::string, const PostSummary::Hotspot*> in_b;
  for (const auto& h : b.hotspots) in_b[h.name] = &h;
  for (const auto& h : a.hotspots) {
    const auto it = in_b.find(h.name);
    if (it == in_b.end()) {
      notes.push_back("hotspot " + h.name + ": only in A");
      continue;
    }
    const auto& o = *it->second;
    if (o.channel != h.channel)
      notes.push_back("hotspot " + h.name + ": channel " + h.channel + " in A, " + o.channel +
                      " in B");
    t.rows.push_back({h.name, h.channel, o.channel, num(h.damage_design_life),
                      num(o.damage_design_life),
                      ratio_text(h.damage_design_life, o.damage_design_life), num(h.life_years),
                      num(o.life_years)});
    in_b.erase(it);
  }
  for (const auto& [name, h] : in_b) notes.push_back("hotspot " + name + ": only in B");
  return t;
}

// B's item of A's item's name, or null with a note that it is only in A.
template <class Item>
const Item* counterpart(const Item& in_a, const std::vector<Item>& b, const char* what,
                        std::vector<std::string>& notes) {
  for (const Item& x : b)
    if (x.name == in_a.name) return &x;
  notes.push_back(std::string(what) + " " + in_a.name + ": only in A");
  return nullptr;
}

// Peaks per sea state and heading; the grids must agree (same sea states, same headings).
void compare_polars(const PostSummary& a, const PostSummary& b, Comparison& c) {
  for (const auto& pa : a.polars) {
    const PostSummary::Polar* pb = counterpart(pa, b.polars, "polar", c.notes);
    if (!pb) continue;
    if (pa.sea_state != pb->sea_state || pa.heading_deg != pb->heading_deg) {
      c.notes.push_back("polar " + pa.name +
                        ": sea states or headings differ between A and B: not compared");
      continue;
    }
    Table t{{"sea_state", "heading_deg", "peak_a", "peak_b", "ratio_b_a"}, {}};
    const std::size_t nh = pa.heading_deg.size();
    for (std::size_t s = 0; s < pa.sea_state.size(); ++s)
      for (std::size_t h = 0; h < nh; ++h) {
        const double x = pa.peak.at(s * nh + h), y = pb->peak.at(s * nh + h);
        t.rows.push_back({pa.sea_state[s], num(pa.heading_deg[h]), num(x), num(y),
                          std::isfinite(x) && std::isfinite(y) ? ratio_text(x, y) : "nan"});
      }
    c.polars.emplace_back(pa.name, std::move(t));
  }
}

const char* verdict_text(std::int64_t v) {
  return v == 1 ? "allowed" : v == 2 ? "forbidden" : "unknown";
}

// The cells whose verdict differs; the grids must agree.
void compare_envelopes(const PostSummary& a, const PostSummary& b, Comparison& c) {
  for (const auto& ea : a.envelopes) {
    const PostSummary::Envelope* eb = counterpart(ea, b.envelopes, "envelope", c.notes);
    if (!eb) continue;
    if (ea.sea_state != eb->sea_state || ea.heading_deg != eb->heading_deg ||
        ea.speed_kn != eb->speed_kn) {
      c.notes.push_back("envelope " + ea.name +
                        ": sea states, headings or speeds differ between A and B: not compared");
      continue;
    }
    Table t{{"sea_state", "heading_deg", "speed_kn", "verdict_a", "verdict_b"}, {}};
    const std::size_t nh = ea.heading_deg.size(), nv = ea.speed_kn.size();
    for (std::size_t s = 0; s < ea.sea_state.size(); ++s)
      for (std::size_t h = 0; h < nh; ++h)
        for (std::size_t v = 0; v < nv; ++v) {
          const std::size_t k = (s * nh + h) * nv + v;
          if (ea.verdict.at(k) == eb->verdict.at(k)) continue;
          t.rows.push_back({ea.sea_state[s], num(ea.heading_deg[h]), num(ea.speed_kn[v]),
                            verdict_text(ea.verdict[k]), verdict_text(eb->verdict[k])});
        }
    c.envelopes.emplace_back(ea.name, std::move(t));
  }
}

// A's and B's peaks of one polar on one chart, per sea state (A solid, B the next colour).
std::string polar_overlay(const PostSummary& a, const PostSummary& b, const std::string& name) {
  std::vector<svg::Series> series;
  for (const PostSummary* s : {&a, &b})
    for (const auto& p : s->polars) {
      if (p.name != name) continue;
      const std::size_t nh = p.heading_deg.size();
      for (std::size_t k = 0; k < p.sea_state.size(); ++k) {
        svg::Series sr{(s == &a ? "A SS " : "B SS ") + p.sea_state[k], p.heading_deg, {}};
        for (std::size_t h = 0; h < nh; ++h) sr.y.push_back(p.peak.at(k * nh + h));
        series.push_back(std::move(sr));
      }
    }
  std::string unit;
  for (const auto& p : a.polars)
    if (p.name == name) unit = p.unit;
  return "<figure class=\"compare-polar\">" +
         svg::polar_chart(series, "Polar " + name + ": A and B", unit) +
         "<figcaption>Peaks per heading and sea state in A and in B</figcaption></figure>\n";
}

}  // namespace

PostSummary read_post_summary(const std::string& dir) {
  PostSummary s;
  s.file = post_h5_of(dir);
  const H5Reader r(s.file, H5Open::sealed);
  s.campaign = r.attr_string("/", "campaign");
  s.campaign_hash = r.attr_string("/", "campaign_hash");
  s.post_config_path = r.attr_string("/", "post_config_path");
  s.design_life_years = r.attr_double("/", "design_life_years");
  read_hotspots(r, s);
  read_polars(r, s);
  read_envelopes(r, s);
  return s;
}

Comparison compare_posts(const PostSummary& a, const PostSummary& b) {
  Comparison c;
  c.damage = damage_table(a, b, c.notes);
  compare_polars(a, b, c);
  compare_envelopes(a, b, c);
  for (const auto& ea : a.envelopes)
    for (const auto& [name, t] : c.envelopes)
      if (name == ea.name && t.rows.empty()) c.notes.push_back("envelope " + name + ": no change");
  return c;
}

std::string comparison_html(const PostSummary& a, const PostSummary& b, const Comparison& c) {
  return "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>dicamp compare</title>"
         "<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto}"
         "table{border-collapse:collapse;font-size:0.9em;max-width:100%;display:block;"
         "overflow-x:auto}td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
         "svg{max-width:100%;height:auto}</style></head><body>\n" +
         comparison_section(a, b, c) + "</body></html>\n";
}

std::string comparison_section(const PostSummary& a, const PostSummary& b, const Comparison& c,
                               const std::string& preamble) {
  auto esc = [](const std::string& s) { return svg::escape(s); };
  std::string h = "<section id=\"compare\"><h2>Comparison</h2>\n" + preamble;
  h += "<p>A: " + esc(a.campaign) + " (" + esc(a.file) + ", campaign " + esc(a.campaign_hash) +
       ")<br>B: " + esc(b.campaign) + " (" + esc(b.file) + ", campaign " + esc(b.campaign_hash) +
       ")</p>\n<h3>Damage over the design life per hotspot</h3>\n" + c.damage.html();
  for (const auto& [name, t] : c.polars) {
    h += "<h3>Polar " + esc(name) + ": peaks</h3>\n" + polar_overlay(a, b, name) + t.html();
  }
  for (const auto& [name, t] : c.envelopes)
    h += "<h3>Envelope " + esc(name) + ": cells whose verdict changed (" +
         std::to_string(t.rows.size()) + ")</h3>\n" + t.html();
  if (!c.notes.empty()) {
    h += "<h3>Not compared</h3><ul>";
    for (const auto& n : c.notes) h += "<li>" + esc(n) + "</li>";
    h += "</ul>\n";
  }
  return h + "</section>\n";
}

std::vector<std::string> write_comparison(const std::string& out_dir, const PostSummary& a,
                                          const PostSummary& b, const Comparison& c) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw RunError(out_dir + ": cannot create the folder: " + ec.message());
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(out_dir) / name).string();
    write_file_atomically(path, text);
    written.push_back(path);
  };
  put("compare_damage.csv", c.damage.csv());
  for (const auto& [name, t] : c.polars)
    put("compare_polar_" + post_detail::safe(name) + ".csv", t.csv());
  for (const auto& [name, t] : c.envelopes)
    put("compare_envelope_" + post_detail::safe(name) + ".csv", t.csv());
  put("compare.html", comparison_html(a, b, c));
  return written;
}

}  // namespace dicamp::campaign
