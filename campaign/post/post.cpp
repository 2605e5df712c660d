// run_post: the weighted fatigue chain and envelopes over a campaign's result files.
#include "campaign/post/post.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "campaign/io/atomic_file.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;
using namespace result_schema;

constexpr std::size_t kReadBlock = 65536;    // turning points read at a time
constexpr std::size_t kCycleBlock = 4096;    // stress cycles per miner_damage call

struct CaseFile {
  std::string id, file;
  double weight = 0.0, exposure_s_per_cycle = 0.0;  // the plan's (with a store)
};

// The store's done row checked against its file: size first (cheap), then the checksum (one
// read of the file, FNV-1a at ~1 GB/s); "" when it holds, else why not.
std::string verify_result(const std::string& file, const CaseRow& row) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return "missing";
  const auto size = fs::file_size(file, ec);
  if (ec) return "cannot read its size: " + ec.message();
  if (row.result_bytes >= 0 && static_cast<std::int64_t>(size) != row.result_bytes)
    return std::to_string(size) + " bytes, the store recorded " + std::to_string(row.result_bytes) + " (truncated or changed)";
  if (row.checksum.empty()) return "";
  std::string sum;
  try {
    sum = file_checksum(file);
  } catch (const std::exception& e) {
    return std::string("cannot be read: ") + e.what();
  }
  if (sum != row.checksum) return "checksum " + sum + " differs from the store's " + row.checksum + " (damaged)";
  return "";
}

// The campaign as it now stands: planned from its file (the store's record unless given).
CampaignPlan current_plan(const std::string& dir, const CampaignStore& store, const PostOptions& opt) {
  const std::string path = opt.campaign_path.empty() ? store.campaign_path() : opt.campaign_path;
  if (path.empty()) throw InputError(dir + ": the store records no campaign file: give --campaign FILE");
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(dir + ": the campaign file " + path +
                     (opt.campaign_path.empty() ? " (recorded in the store) is not there: give --campaign FILE"
                                                : ": no such file"));
  return plan_campaign(path);
}

// The campaign's done rows from one folder, or from the folders of its shards together
// (`dicamp run --shard I/N` into one folder each): each must hold the same campaign (name and
// seed, so the same case ids), no case may be in two of them, and each shard at most once.
std::vector<CaseFile> cases_from_store(const std::vector<std::string>& dirs, const PostOptions& opt, PostResult& res) {
  const std::string& dir = dirs.front();
  const CampaignStore store(dir, StoreAccess::read_only);
  res.campaign = store.campaign_name();
  const CampaignPlan plan = current_plan(dir, store, opt);
  res.campaign_path = plan.path;
  res.campaign_hash = plan.config_hash;
  res.weights_from_plan = true;
  res.cycles_per_year = plan.cycles_per_year;
  res.design_life_cycles = plan.design_life_cycles;
  struct Row {
    CaseRow row;
    std::string dir;
  };
  std::map<std::string, Row> rows;
  std::map<std::string, std::string> shards;  // shard -> folder
  for (const std::string& d : dirs) {
    if (!CampaignStore::exists(d)) throw InputError(d + ": no campaign.sqlite: not a campaign output folder");
    const CampaignStore s(d, StoreAccess::read_only);
    if (s.campaign_name() != res.campaign || s.campaign_seed() != store.campaign_seed())
      throw InputError(d + ": holds campaign '" + s.campaign_name() + "' (seed " + std::to_string(s.campaign_seed()) +
                       "), " + dir + " holds '" + res.campaign + "' (seed " + std::to_string(store.campaign_seed()) +
                       "): post reads the folders of one campaign only");
    if (dirs.size() > 1) {
      const std::string sh = s.shard().empty() ? "the whole campaign" : "shard " + s.shard();
      if (auto [it, fresh] = shards.emplace(sh, d); !fresh)
        throw InputError(d + " and " + it->second + " both hold " + sh + ": give each folder once");
    }
    for (CaseRow& r : s.cases()) {
      const auto it = rows.find(r.id);
      if (it == rows.end()) {
        const std::string id = r.id;
        rows.emplace(id, Row{std::move(r), d});
        continue;
      }
      // The same case in two folders: the shards overlap (a whole run beside one of its
      // shards, or two partitions), and which result counts would be a guess.
      if (it->second.row.status != "pending" || r.status != "pending")
        throw InputError("case " + r.id + " is in both " + it->second.dir + " and " + d +
                         ": the folders' shards overlap (each case must come from one folder)");
    }
  }
  const auto v0 = std::chrono::steady_clock::now();
  std::vector<CaseFile> out;
  std::set<std::string> planned;
  for (const PlannedCase& pc : plan.cases) {
    planned.insert(pc.id);
    ++res.cases_total;
    res.weight_total += pc.weight;
    const auto it = rows.find(pc.id);
    if (it == rows.end() || (it->second.row.status != "done" && it->second.row.status != "failed")) {
      ++res.pending;
      continue;
    }
    const CaseRow& r = it->second.row;
    if (r.status == "failed") {
      res.failed.push_back({r.id, r.termination, r.error});
      continue;
    }
    const std::string file = (fs::path(it->second.dir) / r.result_file).string();
    if (const std::string why = verify_result(file, r); !why.empty()) {
      res.excluded.push_back({r.id, file, why, pc.weight});
      continue;
    }
    out.push_back({r.id, file, pc.weight, pc.exposure_s_per_cycle});
  }
  for (const auto& [id, r] : rows)
    if (r.row.status == "done" && !planned.count(id)) ++res.not_in_campaign;
  res.verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
  return out;
}

// Without a store: every cases/*.h5, with the weights and exposure written into it. No store
// records their checksums, so each must carry an intact seal (h5_io.hpp) before HDF5 reads it;
// one that does not is excluded like a damaged result, its weight unknown (NaN).
std::vector<CaseFile> cases_from_files(const std::string& dir, PostResult& res) {
  std::vector<CaseFile> listed, out;
  std::error_code ec;
  // cases/ab/<id>.h5, and cases/<id>.h5 of folders written before the subfolders.
  for (auto it = fs::recursive_directory_iterator(fs::path(dir) / kCasesFolder, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (!it->is_regular_file() || p.extension() != kExtension || name.find(".tmp-") != std::string::npos) continue;
    listed.push_back({p.stem().string(), p.string(), -1.0, -1.0});
  }
  std::sort(listed.begin(), listed.end(),
            [](const CaseFile& a, const CaseFile& b) { return a.id != b.id ? a.id < b.id : a.file < b.file; });
  // One case in two files (a flat cases/<id>.h5 of an older dicamp beside cases/<ab>/<id>.h5):
  // counting both would double its weight, and which one is right is a guess.
  for (std::size_t i = 1; i < listed.size(); ++i)
    if (listed[i].id == listed[i - 1].id)
      throw InputError(dir + ": case " + listed[i].id + " has two result files, " + listed[i - 1].file + " and " +
                       listed[i].file + ": remove the one that does not belong");
  res.cases_total = listed.size();
  const auto v0 = std::chrono::steady_clock::now();
  for (CaseFile& f : listed) {
    if (const std::string why = h5_seal_problem(f.file); !why.empty())
      res.excluded.push_back({f.id, f.file, why, std::numeric_limits<double>::quiet_NaN()});
    else
      out.push_back(std::move(f));
  }
  res.verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
  return out;
}

std::vector<CaseFile> list_cases(const std::string& dir, const PostOptions& opt, PostResult& res) {
  std::vector<std::string> dirs{dir};
  dirs.insert(dirs.end(), opt.more_dirs.begin(), opt.more_dirs.end());
  if (dirs.size() > 1 && !CampaignStore::exists(dir))
    throw InputError(dir + ": no campaign.sqlite: several folders are read together through their stores");
  return CampaignStore::exists(dir) ? cases_from_store(dirs, opt, res) : cases_from_files(dir, res);
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

void add_scaled(DamageResult& total, const DamageResult& part, double w) {
  total.damage += w * part.damage;
  total.cycles += w * part.cycles;
  total.cycles_below_endurance += w * part.cycles_below_endurance;
  total.static_failure_cycles += w * part.static_failure_cycles;
}

double statistic(PeakStatistic s, std::size_t i, const std::vector<double>& peak,
                 const std::vector<double>& mx, const std::vector<double>& mn) {
  switch (s) {
    case PeakStatistic::max: return mx[i];
    case PeakStatistic::min: return mn[i];
    case PeakStatistic::peak: break;
  }
  return peak[i];
}

std::string format_hs(double hs) {
  char b[32];
  std::snprintf(b, sizeof b, "Hs %.2f m", hs);
  return b;
}

// What the envelopes and polars need of one case, kept for the second pass.
struct CaseEnvelopeData {
  std::vector<double> polar_value;    // per polar
  std::vector<double> limit_value;    // per envelope: NaN = no result
  std::vector<bool> event_seen;       // per envelope
};

}  // namespace

PostResult run_post(const std::string& dir, const PostConfig& cfg, const PostOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  PostResult res;
  res.dir = dir;
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such campaign output folder");
  const std::vector<CaseFile> files = list_cases(dir, opt, res);
  // A damaged result is never used silently: without --allow-missing nothing is computed.
  if (!res.excluded.empty() && !opt.allow_missing)
    throw RunError(excluded_summary(res) + "\n(rerun `dicamp run --verify` to recompute them, or give --allow-missing)");
  if (files.empty() && !res.excluded.empty()) throw RunError(excluded_summary(res) + "\n(no result left to use)");
  if (files.empty())
    throw InputError(dir + ": empty campaign: no finished case results (" + std::to_string(res.cases_total) +
                     " cases, " + std::to_string(res.failed.size()) + " failed, " + std::to_string(res.pending) +
                     " pending)");

  // Check the channels against the first case's stored channels.
  {
    H5Reader first(files.front().file);
    const std::vector<std::string> tp = first.exists(kTurningPoints.path) ? first.list(kTurningPoints.path)
                                                                        : std::vector<std::string>{};
    const std::vector<std::string> summary = first.read_strings(kSummaryChannel.path);
    auto need_tp = [&](const std::string& ch, const std::string& where) {
      if (std::find(tp.begin(), tp.end(), ch) == tp.end())
        throw InputError(where + " = \"" + ch + "\": unknown channel (" + files.front().file +
                         " stores turning points of: " + joined(tp) + ")");
    };
    auto need_summary = [&](const std::string& ch, const std::string& where) {
      if (std::find(summary.begin(), summary.end(), ch) == summary.end())
        throw InputError(where + " = \"" + ch + "\": unknown channel (" + files.front().file +
                         " has: " + joined(summary) + ")");
    };
    for (const auto& s : cfg.spectra) need_tp(s.channel, s.where);
    for (const auto& h : cfg.hotspots) need_tp(h.channel, h.where);
    for (const auto& p : cfg.polars) need_summary(p.channel, p.where);
    for (const auto& e : cfg.envelopes)
      if (!e.channel.empty()) need_summary(e.channel, e.where);
    if (res.campaign.empty() && first.has_attr(kCampaign.object, kCampaign.name))
      res.campaign = first.attr_string(kCampaign.object, kCampaign.name);
  }

  // Campaign-level exposure: embarked cycles a year and over the design life, from post.toml,
  // else the campaign (with a store), else the result files.
  double cpy = cfg.cycles_per_year.value_or(res.cycles_per_year), dlc = cfg.design_life_cycles.value_or(res.design_life_cycles);
  for (const CaseFile& f : files) {
    if (cpy > 0 && dlc > 0) break;
    H5Reader r(f.file);
    const double w = r.attr_double(kWeight.object, kWeight.name);
    if (!(w > 0)) continue;
    if (!(cpy > 0)) cpy = r.attr_double(kCyclesPerYear.object, kCyclesPerYear.name) / w;
    if (!(dlc > 0)) dlc = r.attr_double(kCyclesDesignLife.object, kCyclesDesignLife.name) / w;
  }
  if (!(cpy > 0) || !(dlc > 0))
    throw InputError(dir + ": no case has a positive weight: cannot derive cycles_per_year and design_life_cycles "
                           "(give them in [post])");
  res.cycles_per_year = cpy;
  res.design_life_cycles = dlc;
  res.design_life_years = dlc / cpy;

  // Which analyses consume each stored channel.
  std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> consumers;
  for (std::size_t k = 0; k < cfg.spectra.size(); ++k) consumers[cfg.spectra[k].channel].first.push_back(k);
  for (std::size_t k = 0; k < cfg.hotspots.size(); ++k) consumers[cfg.hotspots[k].channel].second.push_back(k);

  res.spectra.resize(cfg.spectra.size());
  std::vector<CycleMatrix> case_rm(cfg.spectra.size()), case_ft(cfg.spectra.size());
  for (std::size_t k = 0; k < cfg.spectra.size(); ++k) {
    const PostSpectrum& s = cfg.spectra[k];
    SpectrumResult& sr = res.spectra[k];
    sr.channel = s.channel;
    sr.range_mean_year = make_range_mean_matrix(s.range, s.mean);
    case_rm[k] = sr.range_mean_year;
    if (s.levels) {
      sr.from_to_year = make_from_to_matrix(*s.levels);
      case_ft[k] = *sr.from_to_year;
    }
  }
  std::vector<FatigueModel> models;
  for (const auto& h : cfg.hotspots) {
    models.push_back({h.mean_stress, cfg.sn_curves[h.sn].curve, cfg.sn_curves[h.sn].modifiers});
    HotspotResult hr;
    hr.name = h.name;
    hr.channel = h.channel;
    res.hotspots.push_back(hr);
  }
  std::vector<double> del_sum(cfg.hotspots.size(), 0.0);

  std::vector<CaseEnvelopeData> env_data;
  for (const CaseFile& f : files) {
    H5Reader r(f.file);
    CaseFacts c;
    c.id = f.id;
    c.file = f.file;
    c.weight = res.weights_from_plan ? f.weight : r.attr_double(kWeight.object, kWeight.name);
    res.weight_read += c.weight;
    c.levels = r.has_attr(kLevels.object, kLevels.name) ? r.attr_string(kLevels.object, kLevels.name) : "";
    c.phases = r.has_attr(kPhases.object, kPhases.name) ? r.attr_string(kPhases.object, kPhases.name) : "";
    const double exposure = res.weights_from_plan ? f.exposure_s_per_cycle : r.attr_double(kExposure.object, kExposure.name);
    const double t_end = r.read_doubles(kTEnd.path).at(0);
    const double from_t = r.exists(kTurningPoints.path) && r.has_attr(kTpFromT.object, kTpFromT.name)
                              ? r.attr_double(kTpFromT.object, kTpFromT.name)
                              : 0.0;
    const double record_s = t_end - from_t;
    c.repeats_per_year = record_s > 0 ? cpy * exposure / record_s : 0.0;

    // Operating point from the resolved case.
    {
      const TomlDocument doc = TomlDocument::parse_string(r.read_strings(kCaseToml.path).at(0), f.file + ":" + kCaseToml.path);
      const TomlTableReader root = doc.root();
      if (const auto m = root.optional_table("motion")) {
        if (m->has("sea_state")) c.sea_state = m->required_string("sea_state");
        else if (m->has("hs_m")) c.sea_state = format_hs(m->required_double("hs_m"));
        c.heading_deg = m->optional_double("heading_deg", 0.0);
        c.speed_kn = m->optional_double("speed_kn", 0.0);
      }
      if (c.sea_state.empty()) c.sea_state = "-";
    }
    if (r.exists(kEventName.path)) c.events = r.read_strings(kEventName.path);

    // Fatigue: one streaming rainflow pass per stored channel, shared by its consumers.
    c.damage_life.assign(cfg.hotspots.size(), 0.0);
    for (const auto& [channel, consumer] : consumers) {
      const auto& use = consumer;  // clang < 16 cannot capture a structured binding in a lambda
      const std::string path = turning_points(channel);
      if (!r.exists(path)) throw RunError(f.file + ": " + path + ": missing (the first case has it)");
      for (std::size_t k : use.first) {
        std::fill(case_rm[k].counts.begin(), case_rm[k].counts.end(), 0.0);
        case_rm[k].clamped = 0.0;
        if (cfg.spectra[k].levels) {
          std::fill(case_ft[k].counts.begin(), case_ft[k].counts.end(), 0.0);
          case_ft[k].clamped = 0.0;
        }
        if (res.spectra[k].unit.empty() && r.has_attr(path, kUnitAttr)) res.spectra[k].unit = r.attr_string(path, kUnitAttr);
      }
      std::vector<CycleMatrixSink> rm_sinks, ft_sinks;
      for (std::size_t k : use.first) {
        rm_sinks.emplace_back(case_rm[k]);
        if (cfg.spectra[k].levels) ft_sinks.emplace_back(case_ft[k]);
      }
      std::vector<DamageResult> case_damage(use.second.size());
      std::vector<double> case_del(use.second.size(), 0.0);
      // Stress cycles are buffered per hotspot (kCycleBlock at most): memory does not grow with
      // the record length.
      std::vector<std::vector<StressCycle>> buffers(use.second.size());
      auto flush = [&](std::size_t j) {
        const DamageResult d = miner_damage(buffers[j], models[use.second[j]]);
        add_scaled(case_damage[j], d, 1.0);
        buffers[j].clear();
      };
      auto sink = [&](const Cycle& cy) {
        for (auto& s : rm_sinks) s(cy);
        for (auto& s : ft_sinks) s(cy);
        for (std::size_t j = 0; j < use.second.size(); ++j) {
          const PostHotspot& h = cfg.hotspots[use.second[j]];
          buffers[j].push_back(stress_cycle(cy, h.pa_per_unit, h.offset_pa));
          if (h.del) case_del[j] += cy.count * std::pow(cy.range, h.del->slope);
          if (buffers[j].size() == kCycleBlock) flush(j);
        }
      };
      RainflowCounter counter(cfg.residual);
      r.read_doubles_blocked(path, kReadBlock, [&](std::span<const double> block) { counter.push(block, sink); });
      counter.finish(sink);
      for (std::size_t j = 0; j < use.second.size(); ++j) flush(j);

      const double w_year = c.repeats_per_year;
      for (std::size_t k : use.first) {
        if (auto e = accumulate(res.spectra[k].range_mean_year, case_rm[k], w_year)) throw RunError(*e);
        if (cfg.spectra[k].levels)
          if (auto e = accumulate(*res.spectra[k].from_to_year, case_ft[k], w_year)) throw RunError(*e);
      }
      for (std::size_t j = 0; j < use.second.size(); ++j) {
        const std::size_t h = use.second[j];
        add_scaled(res.hotspots[h].year, case_damage[j], w_year);
        del_sum[h] += w_year * case_del[j];
        c.damage_life[h] = w_year * res.design_life_years * case_damage[j].damage;
      }
    }

    // Envelopes and polars: the case's summary statistics and events.
    CaseEnvelopeData ed;
    if (!cfg.polars.empty() || !cfg.envelopes.empty()) {
      const auto names = r.read_strings(kSummaryChannel.path);
      const auto peak = r.read_doubles(kSummaryPeak.path), mx = r.read_doubles(kSummaryMax.path),
                 mn = r.read_doubles(kSummaryMin.path);
      auto value_of = [&](const std::string& ch, PeakStatistic st) {
        const auto it = std::find(names.begin(), names.end(), ch);
        if (it == names.end()) return std::numeric_limits<double>::quiet_NaN();
        return statistic(st, static_cast<std::size_t>(it - names.begin()), peak, mx, mn);
      };
      for (const auto& p : cfg.polars) ed.polar_value.push_back(value_of(p.channel, p.statistic));
      for (const auto& e : cfg.envelopes) {
        ed.limit_value.push_back(e.channel.empty() ? 0.0 : value_of(e.channel, e.statistic));
        ed.event_seen.push_back(!e.event.empty() &&
                                std::find(c.events.begin(), c.events.end(), e.event) != c.events.end());
      }
      if (res.polars.empty())
        for (const auto& p : cfg.polars) {
          PolarResult pr;
          pr.name = p.name;
          pr.channel = p.channel;
          if (r.exists(kSummaryUnit.path)) {
            const auto units = r.read_strings(kSummaryUnit.path);
            const auto it = std::find(names.begin(), names.end(), p.channel);
            if (it != names.end()) pr.unit = units[static_cast<std::size_t>(it - names.begin())];
          }
          res.polars.push_back(pr);
        }
    }
    env_data.push_back(std::move(ed));
    res.cases.push_back(std::move(c));
  }

  // Design-life totals and life.
  for (std::size_t k = 0; k < res.spectra.size(); ++k) {
    SpectrumResult& s = res.spectra[k];
    s.range_mean_life = s.range_mean_year;
    scale(s.range_mean_life, res.design_life_years);
    if (s.from_to_year) {
      s.from_to_life = *s.from_to_year;
      scale(*s.from_to_life, res.design_life_years);
    }
    s.exceedance_life = exceedance(s.range_mean_life);
  }
  for (std::size_t h = 0; h < res.hotspots.size(); ++h) {
    HotspotResult& hr = res.hotspots[h];
    add_scaled(hr.life, hr.year, res.design_life_years);
    hr.life_years = fatigue_life(res.design_life_years, hr.life);
    hr.life_cycles = fatigue_life(res.design_life_cycles, hr.life);
    const auto& del = cfg.hotspots[h].del;
    hr.del = del ? std::pow(res.design_life_years * del_sum[h] / del->reference_cycles, 1.0 / del->slope)
                 : std::numeric_limits<double>::quiet_NaN();
  }

  // Polars and envelopes, grouped by sea state.
  std::set<std::string> group_set;
  for (const auto& c : res.cases) group_set.insert(c.sea_state);
  const std::vector<std::string> groups(group_set.begin(), group_set.end());
  auto group_of = [&](const std::string& g) {
    return static_cast<int>(std::lower_bound(groups.begin(), groups.end(), g) - groups.begin());
  };
  for (std::size_t p = 0; p < cfg.polars.size(); ++p) {
    std::vector<PeakRecord> recs;
    for (std::size_t i = 0; i < res.cases.size(); ++i)
      recs.push_back({group_of(res.cases[i].sea_state), res.cases[i].heading_deg, res.cases[i].speed_kn,
                      env_data[i].polar_value[p]});
    res.polars[p].groups = groups;
    res.polars[p].grid = polar_peak_grid(recs, static_cast<int>(groups.size()), cfg.polars[p].headings);
  }
  for (std::size_t e = 0; e < cfg.envelopes.size(); ++e) {
    const PostEnvelope& pe = cfg.envelopes[e];
    EnvelopeResult er;
    er.name = pe.name;
    if (!pe.event.empty()) {
      er.what = "no " + pe.event + " event";
    } else {
      char b[64];
      std::snprintf(b, sizeof b, " <= %g", pe.allowable);
      er.what = std::string(pe.statistic == PeakStatistic::peak ? "peak" : pe.statistic == PeakStatistic::max ? "max" : "min") +
                " " + pe.channel + b;
    }
    er.groups = groups;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<LimitRecord> recs;
      for (std::size_t i = 0; i < res.cases.size(); ++i) {
        if (res.cases[i].sea_state != groups[g]) continue;
        const auto& c = res.cases[i];
        if (!pe.event.empty())
          recs.push_back({c.heading_deg, c.speed_kn, !env_data[i].event_seen[e]});
        else
          recs.push_back(limit_record(c.heading_deg, c.speed_kn, env_data[i].limit_value[e], pe.allowable));
      }
      er.per_group.push_back(operating_envelope(recs, pe.headings, pe.speeds));
    }
    res.envelopes.push_back(std::move(er));
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

double weight_read_share(const PostResult& r) {
  if (r.weight_total > 0) return r.weight_read / r.weight_total;
  return r.excluded.empty() ? 1.0 : std::numeric_limits<double>::quiet_NaN();
}

std::string excluded_summary(const PostResult& r) {
  if (r.excluded.empty()) return "";
  double w = 0.0;
  for (const auto& e : r.excluded) w += e.weight;
  char share[96];
  if (std::isnan(w))  // a folder without a store: the weights are in the files that cannot be read
    std::snprintf(share, sizeof share, "unknown: no store to plan the weights from");
  else
    std::snprintf(share, sizeof share, "%.6g %%", r.weight_total > 0 ? 100.0 * w / r.weight_total : 0.0);
  std::string s = "post: " + std::to_string(r.excluded.size()) + " of " + std::to_string(r.cases_total) +
                  " results damaged or missing (weight share " + share + "), not used:";
  for (const auto& e : r.excluded) s += "\n  " + e.id + " (" + e.file + "): " + e.reason;
  return s;
}

}  // namespace dicamp::campaign
