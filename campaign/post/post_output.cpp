// write_post_outputs: the CSV tables, SVG plots, post.h5 and MANIFEST of a post output set.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "campaign/io/atomic_file.hpp"
#include "campaign/post/post.hpp"
#include "campaign/post/post_envelope_output.hpp"
#include "campaign/post/post_h5.hpp"
#include "campaign/post/post_table.hpp"
#include "campaign/post/post_tables.hpp"
#include "campaign/post/svg_plot.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/simulation.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {

std::string post_detail::safe(const std::string& name) {
  std::string o;
  for (char c : name)
    o +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  return o;
}

using namespace dicamp::postproc;
using namespace post_detail;

Table post_detail::hotspot_table(const PostResult& r) {
  Table t{{"hotspot", "channel", "damage_design_life", "damage_per_year", "life_years",
           "life_embarked_cycles", "cycles_design_life", "cycles_below_endurance",
           "static_failure_cycles", "del_range", "damage_half_width_95", "damage_relative_95",
           "interval_dof"},
          {}};
  for (const auto& h : r.hotspots) {
    // The interval is named "n/a" where it cannot be had (the consistent rule, or no case with
    // two batches), not 0, which would read as an exact damage.
    const postproc::SumInterval& iv = h.life_interval;
    const bool has = iv.estimated();
    const std::string na = "n/a";
    t.rows.push_back({h.name, h.channel, num(h.life.damage), num(h.year.damage), num(h.life_years),
                      num(h.life_cycles), num(h.life.cycles), num(h.life.cycles_below_endurance),
                      num(h.life.static_failure_cycles), num(h.del), has ? num(iv.half_width) : na,
                      has ? num(h.life.damage > 0 ? iv.half_width / h.life.damage : 0.0) : na,
                      has ? num(iv.dof) : na});
  }
  return t;
}

namespace {

Table cases_table(const PostResult& r) {
  Table t{{"case_id", "weight", "sea_state", "heading_deg", "speed_kn", "repeats_per_year",
           "levels", "events"},
          {}};
  for (const auto& h : r.hotspots) t.header.push_back("damage_life." + h.name);
  for (const auto& c : r.cases) {
    std::string ev;
    for (const auto& e : c.events) ev += (ev.empty() ? "" : " ") + e;
    std::vector<std::string> row{c.id,
                                 num(c.weight),
                                 c.sea_state,
                                 num(c.heading_deg),
                                 num(c.speed_kn),
                                 num(c.repeats_per_year),
                                 c.levels,
                                 ev};
    for (double d : c.damage_life) row.push_back(num(d));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<std::size_t> post_detail::worst_case_order(const PostResult& r, std::size_t h, int n) {
  std::vector<std::size_t> idx(r.cases.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return r.cases[a].damage_life[h] > r.cases[b].damage_life[h];
  });
  idx.resize(std::min(idx.size(), static_cast<std::size_t>(std::max(n, 0))));
  return idx;
}

Table post_detail::worst_table(const PostResult& r, int n) {
  Table t{{"hotspot", "rank", "case_id", "share_of_damage_pct", "damage_design_life", "sea_state",
           "heading_deg", "speed_kn", "phases", "levels"},
          {}};
  for (std::size_t h = 0; h < r.hotspots.size(); ++h) {
    const std::vector<std::size_t> idx = worst_case_order(r, h, n);
    const double total = r.hotspots[h].life.damage;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const auto& c = r.cases[idx[k]];
      t.rows.push_back({r.hotspots[h].name, std::to_string(k + 1), c.id,
                        num(total > 0 ? 100 * c.damage_life[h] / total : 0.0),
                        num(c.damage_life[h]), c.sea_state, num(c.heading_deg), num(c.speed_kn),
                        c.phases, c.levels});
    }
  }
  return t;
}

namespace {

Table matrix_table(const CycleMatrix& year, const CycleMatrix& life) {
  const bool rm = year.kind == MatrixKind::range_mean;
  Table t{{rm ? "range_lo" : "from_lo", rm ? "range_hi" : "from_hi", rm ? "mean_lo" : "to_lo",
           rm ? "mean_hi" : "to_hi", "cycles_per_year", "cycles_design_life"},
          {}};
  for (int i = 0; i < year.rows.n; ++i)
    for (int j = 0; j < year.cols.n; ++j)
      t.rows.push_back({num(bin_lower(year.rows, i)), num(bin_lower(year.rows, i + 1)),
                        num(bin_lower(year.cols, j)), num(bin_lower(year.cols, j + 1)),
                        num(year.at(i, j)), num(life.at(i, j))});
  return t;
}

Table polar_table(const PolarResult& p) {
  Table t{{"heading_deg"}, {}};
  for (const auto& g : p.groups) t.header.push_back(g);
  for (int h = 0; h < p.grid.n_headings; ++h) {
    std::vector<std::string> row{num(grid_heading_deg(p.grid.headings, h))};
    for (int g = 0; g < p.grid.n_sea_states; ++g) row.push_back(num(p.grid.at(g, h)));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

std::vector<Figure> post_detail::figures(const PostResult& r) {
  std::vector<Figure> f;
  for (const auto& s : r.spectra) {
    const std::string u = s.unit.empty() ? "" : " (" + s.unit + ")";
    f.push_back({"matrix_" + safe(s.channel) + ".svg",
                 "Rainflow range/mean matrix of " + s.channel + " over the design life",
                 svg::heat_map(s.range_mean_life, {"Range/mean matrix, design life: " + s.channel,
                                                   "mean" + u, "range" + u})});
    svg::Series ex{"design life", {}, {}};
    for (const auto& p : s.exceedance_life)
      if (p.cycles > 0) ex.x.push_back(p.cycles), ex.y.push_back(p.level);
    svg::Series ey{"per year", {}, {}};
    for (const auto& p : exceedance(s.range_mean_year))
      if (p.cycles > 0) ey.x.push_back(p.cycles), ey.y.push_back(p.level);
    f.push_back(
        {"exceedance_" + safe(s.channel) + ".svg", "Range exceedance spectrum of " + s.channel,
         svg::line_chart({ex, ey}, {"Exceedance spectrum: " + s.channel,
                                    "cycles exceeding (weighted)", "range" + u, true, false})});
  }
  if (!r.hotspots.empty()) {
    std::vector<std::string> labels;
    std::vector<double> d;
    for (const auto& h : r.hotspots) labels.push_back(h.name), d.push_back(h.life.damage);
    f.push_back(
        {"damage.svg", "Miner damage per hotspot over the design life (red: D >= 1)",
         svg::bar_chart(labels, d,
                        {"Design-life damage per hotspot", "Miner damage D", "", true, false})});
  }
  for (const auto& p : r.polars) {
    std::vector<svg::Series> ser;
    for (int g = 0; g < p.grid.n_sea_states; ++g) {
      svg::Series sr{"SS " + p.groups[static_cast<std::size_t>(g)], {}, {}};
      for (int h = 0; h < p.grid.n_headings; ++h)
        sr.x.push_back(grid_heading_deg(p.grid.headings, h)), sr.y.push_back(p.grid.at(g, h));
      ser.push_back(std::move(sr));
    }
    f.push_back({"polar_" + safe(p.name) + ".svg",
                 "Peak " + p.channel + " vs heading per sea state",
                 svg::polar_chart(ser, "Peak " + p.channel + " vs heading", p.unit)});
  }
  for (const auto& e : r.envelopes)
    for (auto& fig : envelope_figures(e)) f.push_back(std::move(fig));
  return f;
}

namespace {

// Test hook for the kill-at-every-step test (tests/system/test_post_reliability.cpp):
// DICAMP_POST_KILL_AT=N kills the process with SIGKILL at the N-th step of writing the set.
void fault_point() {
  static int step = 0;
  static const char* at = std::getenv("DICAMP_POST_KILL_AT");
  if (at && *at && ++step == std::atoi(at)) std::raise(SIGKILL);
}

void fsync_path(const fs::path& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) throw RunError(p.string() + ": cannot open to sync: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw RunError(p.string() + ": fsync: " + std::strerror(err));
}

// Removes what earlier killed posts left beside the set (their temporaries and old sets).
void remove_leftovers(const fs::path& parent) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(".post-new-", 0) == 0 || n.rfind(".post-old-", 0) == 0)
      fs::remove_all(e.path(), ec);
  }
}

// Where the file system has no RENAME_EXCHANGE (some network file systems): the old set moves
// aside first, then the new one in; a kill between the two leaves no post/ but the complete
// old set as .post-old-<pid> (the README says so), never a mixture.
void swap_in_two_steps(const fs::path& temp, const fs::path& final) {
  const fs::path old = final.parent_path() / (".post-old-" + std::to_string(::getpid()));
  if (::rename(final.c_str(), old.c_str()) != 0)
    throw RunError(final.string() +
                   ": cannot move the old output set aside: " + std::strerror(errno));
  fault_point();
  if (::rename(temp.c_str(), final.c_str()) != 0)
    throw RunError(final.string() +
                   ": cannot move the new output set into place: " + std::strerror(errno));
  std::error_code ec;
  fs::remove_all(old, ec);
}

// Puts the finished temporary set in place of <parent>/post in one step: renameat2's
// RENAME_EXCHANGE swaps the two folders atomically (the old set then sits under the temporary
// name and is removed); without an old set a plain rename. Either way a reader, or a kill,
// sees the old complete set or the new one.
void swap_in(const fs::path& temp, const fs::path& final) {
  std::error_code ec;
  if (fs::exists(final, ec)) {
    // Test hook: DICAMP_POST_NO_EXCHANGE=1 takes the two-step path as on such file systems.
    static const bool no_exchange = std::getenv("DICAMP_POST_NO_EXCHANGE") != nullptr;
    if (no_exchange) {
      swap_in_two_steps(temp, final);
    } else if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, final.c_str(), RENAME_EXCHANGE) == 0) {
      fault_point();
      fs::remove_all(temp, ec);
    } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
      swap_in_two_steps(temp, final);
    } else {
      throw RunError(final.string() + ": cannot swap in the new output set " + temp.string() +
                     ": " + std::strerror(errno));
    }
  } else {
    if (::rename(temp.c_str(), final.c_str()) != 0)
      throw RunError(final.string() +
                     ": cannot move the new output set into place: " + std::strerror(errno));
  }
  fsync_path(final.parent_path(), O_RDONLY | O_DIRECTORY);
}

std::string manifest(const PostResult& r, const PostConfig& cfg,
                     const std::vector<std::string>& files) {
  std::string m = "format = \"dicamp post set 1\"\n";
  auto kv = [&](const std::string& k, const std::string& v) { m += k + " = \"" + v + "\"\n"; };
  kv("dicamp_version", DICAMP_VERSION);
  kv("model_revision", std::to_string(core::kModelRevision));
  kv("campaign", r.campaign);
  kv("campaign_file", r.campaign_path);
  kv("campaign_hash", r.campaign_hash);
  kv("weights", r.weights_from_plan ? "the campaign file as planned by this post"
                                    : "the result files (no store)");
  kv("post_config", cfg.path);
  kv("post_config_hash", bytes_checksum(cfg.text));
  m += "cases_in_campaign = " + std::to_string(r.cases_total) +
       "\ncases_read = " + std::to_string(r.cases.size()) +
       "\ncases_failed = " + std::to_string(r.failed.size()) +
       "\ncases_pending = " + std::to_string(r.pending) +
       "\ncases_excluded = " + std::to_string(r.excluded.size()) +
       "\nresults_not_in_campaign = " + std::to_string(r.not_in_campaign) + "\n";
  const double share = weight_read_share(r);
  m +=
      "weight_read_share = " + (std::isnan(share) ? std::string("\"unknown\"") : num(share)) + "\n";
  for (const auto& e : r.excluded) m += "excluded = \"" + e.id + ": " + e.reason + "\"\n";
  m += "[files]\n";
  for (const auto& f : files)
    m += "\"" + fs::path(f).filename().string() + "\" = \"" + file_checksum(f) + "\"\n";
  return m;
}

// The files of the temporary set, written one by one (each atomically) in the order they are
// listed in the MANIFEST.
struct SetWriter {
  fs::path dir;
  std::vector<std::string> written;
  void put(const std::string& name, const std::string& text) {
    const std::string p = (dir / name).string();
    write_file_atomically(p, text);
    written.push_back(p);
    fault_point();
  }
};

void put_tables_and_figures(SetWriter& set, const PostResult& r, const PostConfig& cfg) {
  if (!r.hotspots.empty()) set.put("damage.csv", hotspot_table(r).csv());
  if (!r.hotspots.empty()) set.put("worst_cases.csv", worst_table(r, cfg.worst_cases).csv());
  set.put("cases.csv", cases_table(r).csv());
  for (const auto& s : r.spectra) {
    set.put("matrix_" + safe(s.channel) + "_range_mean.csv",
            matrix_table(s.range_mean_year, s.range_mean_life).csv());
    if (s.from_to_year)
      set.put("matrix_" + safe(s.channel) + "_from_to.csv",
              matrix_table(*s.from_to_year, *s.from_to_life).csv());
    Table ex{{"range", "cycles_exceeding_design_life"}, {}};
    for (const auto& p : s.exceedance_life) ex.rows.push_back({num(p.level), num(p.cycles)});
    set.put("exceedance_" + safe(s.channel) + ".csv", ex.csv());
  }
  for (const auto& p : r.polars) set.put("polar_" + safe(p.name) + ".csv", polar_table(p).csv());
  for (const auto& e : r.envelopes)
    set.put("envelope_" + safe(e.name) + ".csv", envelope_table(e).csv());
  for (const auto& f : figures(r)) set.put(f.file, f.svg);
}

}  // namespace

std::vector<std::string> write_post_outputs(const PostResult& r, const PostConfig& cfg,
                                            const std::string& parent_dir) {
  const fs::path parent = parent_dir.empty() ? fs::path(r.dir) : fs::path(parent_dir);
  fs::create_directories(parent);
  remove_leftovers(parent);
  const fs::path final_dir = parent / "post";
  const fs::path dir = parent / (".post-new-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  SetWriter set{dir, {}};
  put_tables_and_figures(set, r, cfg);
  std::vector<std::string>& written = set.written;
  const std::string h5path = (dir / "post.h5").string();
  write_post_h5(h5path, r, cfg);
  written.push_back(h5path);
  fault_point();
  write_file_atomically((dir / "MANIFEST").string(), manifest(r, cfg, written));
  written.push_back((dir / "MANIFEST").string());
  fault_point();
  swap_in(dir, final_dir);
  for (auto& f : written) f = (final_dir / fs::path(f).filename()).string();
  return written;
}

}  // namespace dicamp::campaign
