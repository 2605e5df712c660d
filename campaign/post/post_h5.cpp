// post.h5, the post set's HDF5 file for users' own tools (README "HDF5 layout"): the set's
// facts as root attributes, then spectra, hotspots, cases, polars and envelopes.
#include "campaign/post/post_h5.hpp"

#include <filesystem>
#include <limits>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;

void h5_root(H5Writer& h5, const PostResult& r, const PostConfig& cfg) {
  h5.set_attr("/", "format", "dicamp post 1");
  h5.set_attr("/", "campaign", r.campaign);
  h5.set_attr("/", "post_config_path", fs::absolute(cfg.path).string());
  h5.set_attr("/", "cycles_per_year", r.cycles_per_year);
  h5.set_attr("/", "design_life_cycles", r.design_life_cycles);
  h5.set_attr("/", "design_life_years", r.design_life_years);
  h5.set_attr("/", "cases_read", r.cases.size());
  h5.set_attr("/", "cases_failed", r.failed.size());
  h5.set_attr("/", "cases_excluded", r.excluded.size());
  h5.set_attr("/", "campaign_file", r.campaign_path);
  h5.set_attr("/", "campaign_hash", r.campaign_hash);
  h5.set_attr("/", "weight_read_share", weight_read_share(r));  // NaN: unknown (no store)
  h5.write_strings("/post_toml", {cfg.text});
}

void h5_spectra(H5Writer& h5, const PostResult& r) {
  for (const auto& s : r.spectra) {
    const std::string g = "/spectra/" + s.channel;
    auto matrix = [&](const std::string& name, const CycleMatrix& m) {
      h5.write(g + "/" + name, m.counts,
               {static_cast<std::size_t>(m.rows.n), static_cast<std::size_t>(m.cols.n)});
      h5.set_attr(g + "/" + name, "rows_lo", m.rows.lo);
      h5.set_attr(g + "/" + name, "rows_hi", m.rows.hi);
      h5.set_attr(g + "/" + name, "cols_lo", m.cols.lo);
      h5.set_attr(g + "/" + name, "cols_hi", m.cols.hi);
      h5.set_attr(g + "/" + name, "clamped", m.clamped);
    };
    matrix("range_mean_year", s.range_mean_year);
    matrix("range_mean_design_life", s.range_mean_life);
    if (s.from_to_year) {
      matrix("from_to_year", *s.from_to_year);
      matrix("from_to_design_life", *s.from_to_life);
    }
    std::vector<double> lv, cy;
    for (const auto& p : s.exceedance_life) lv.push_back(p.level), cy.push_back(p.cycles);
    h5.write(g + "/exceedance_range", lv);
    h5.write(g + "/exceedance_cycles_design_life", cy);
    h5.set_attr(g, "unit", s.unit);
  }
}

void h5_hotspots(H5Writer& h5, const PostResult& r) {
  if (r.hotspots.empty()) return;
  std::vector<std::string> names, channels;
  std::vector<double> dl, dy, ly, lc, del, hw;
  for (const auto& h : r.hotspots) {
    names.push_back(h.name), channels.push_back(h.channel), dl.push_back(h.life.damage),
        dy.push_back(h.year.damage);
    ly.push_back(h.life_years), lc.push_back(h.life_cycles), del.push_back(h.del);
    const postproc::SumInterval& iv = h.life_interval;
    hw.push_back(iv.estimated() ? iv.half_width : std::numeric_limits<double>::quiet_NaN());
  }
  h5.write_strings("/hotspots/name", names);
  h5.write_strings("/hotspots/channel", channels);
  h5.write("/hotspots/damage_design_life", dl);
  h5.write("/hotspots/damage_per_year", dy);
  h5.write("/hotspots/life_years", ly);
  h5.write("/hotspots/life_embarked_cycles", lc);
  h5.write("/hotspots/del_range", del);
  h5.write("/hotspots/damage_half_width_95", hw);
}

void h5_cases(H5Writer& h5, const PostResult& r) {
  std::vector<std::string> ids, ss;
  std::vector<double> w, hd, sp, rep, dmg;
  for (const auto& c : r.cases) {
    ids.push_back(c.id), ss.push_back(c.sea_state), w.push_back(c.weight),
        hd.push_back(c.heading_deg);
    sp.push_back(c.speed_kn), rep.push_back(c.repeats_per_year);
    dmg.insert(dmg.end(), c.damage_life.begin(), c.damage_life.end());
  }
  h5.write_strings("/cases/id", ids);
  h5.write_strings("/cases/sea_state", ss);
  h5.write("/cases/weight", w);
  h5.write("/cases/heading_deg", hd);
  h5.write("/cases/speed_kn", sp);
  h5.write("/cases/repeats_per_year", rep);
  if (!r.hotspots.empty())
    h5.write("/cases/damage_design_life", dmg, {r.cases.size(), r.hotspots.size()});
}

void h5_polars_and_envelopes(H5Writer& h5, const PostResult& r) {
  for (const auto& p : r.polars) {
    const std::string g = "/polars/" + p.name;
    std::vector<double> hdg;
    for (int h = 0; h < p.grid.n_headings; ++h) hdg.push_back(grid_heading_deg(p.grid.headings, h));
    h5.write(g + "/heading_deg", hdg);
    h5.write_strings(g + "/sea_state", p.groups);
    h5.write(g + "/peak", p.grid.peak,
             {static_cast<std::size_t>(p.grid.n_sea_states),
              static_cast<std::size_t>(p.grid.n_headings)});
    h5.set_attr(g, "channel", p.channel);
    h5.set_attr(g, "unit", p.unit);
  }
  for (const auto& e : r.envelopes) {
    const std::string g = "/envelopes/" + e.name;
    if (e.per_group.empty()) continue;
    const auto& env0 = e.per_group.front();
    std::vector<double> hdg, spd;
    for (int h = 0; h < env0.n_headings; ++h) hdg.push_back(grid_heading_deg(env0.headings, h));
    for (int v = 0; v < env0.speeds.n; ++v)
      spd.push_back(env0.speeds.min_kn + v * env0.speeds.step_kn);
    std::vector<std::int64_t> verdict;
    for (const auto& env : e.per_group)
      for (Verdict v : env.cells) verdict.push_back(static_cast<std::int64_t>(v));
    const bool wind = e.axes == EnvelopeAxes::wind_over_deck;
    h5.write(g + (wind ? "/wind_dir_deg" : "/heading_deg"), hdg);
    h5.write(g + (wind ? "/wind_speed_kn" : "/speed_kn"), spd);
    h5.write_strings(g + "/sea_state", e.groups);
    h5.write(g + "/verdict", std::span<const std::int64_t>(verdict),
             {e.groups.size(), static_cast<std::size_t>(env0.n_headings),
              static_cast<std::size_t>(env0.speeds.n)});
    h5.set_attr(g + "/verdict", "meaning", "0 unknown (no case), 1 allowed, 2 forbidden");
    h5.set_attr(g, "limit", e.what);
    if (wind) h5.set_attr(g, "axes", "wind_over_deck");
    if (!e.margins.empty()) {
      std::vector<double> worst;
      for (const auto& m : e.margins) worst.insert(worst.end(), m.worst.begin(), m.worst.end());
      h5.write(g + "/worst_margin", worst,
               {e.groups.size(), static_cast<std::size_t>(env0.n_headings),
                static_cast<std::size_t>(env0.speeds.n)});
      h5.set_attr(g + "/worst_margin", "unit", e.unit);
    }
  }
}

}  // namespace

void write_post_h5(const std::string& h5path, const PostResult& r, const PostConfig& cfg) {
  AtomicFile out(h5path);
  {
    H5Writer h5(out.temp_path());
    h5_root(h5, r, cfg);
    h5_spectra(h5, r);
    h5_hotspots(h5, r);
    h5_cases(h5, r);
    h5_polars_and_envelopes(h5, r);
    h5.close();
  }
  out.commit();
}

}  // namespace dicamp::campaign
