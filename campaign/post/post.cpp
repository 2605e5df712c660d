// run_post: the weighted fatigue chain and envelopes over a campaign's result files (found and
// checked by post_cases.cpp). Each case's operating point comes from its /case group.
#include "campaign/post/post.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/post/post_cases.hpp"
#include "campaign/post/post_envelopes.hpp"
#include "campaign/post/post_groups.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"
#include "postproc/wind_over_deck.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace dicamp::postproc;
using namespace result_schema;
using post_detail::CaseEnvelopeData;
using post_detail::envelope_data;
using post_detail::polars_and_envelopes;

constexpr std::size_t kReadBlock = 65536;  // turning points read at a time
constexpr std::size_t kCycleBlock = 4096;  // stress cycles per miner_damage call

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

// The spectra and hotspots being summed over the cases, and each case's scratch matrices.
struct FatigueSums {
  // Which analyses consume each stored channel: (spectra, hotspots).
  std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<std::size_t>>> consumers;
  std::vector<CycleMatrix> case_rm, case_ft;  // per spectrum, one case's counts
  std::vector<FatigueModel> models;           // per hotspot
  std::vector<double> del_sum;                // per hotspot
  // Per hotspot with miner = "consistent": the campaign's weighted spectrum.
  std::vector<std::optional<ConsistentMinerSpectrum>> consistent;
  // Per hotspot: the design-life damage's batches over the cases, for its interval.
  std::vector<WeightedBatchSum> life_interval;
};

// Checks the channels against the first case's stored channels.
void check_channels(const std::string& file, const PostConfig& cfg, PostResult& res) {
  H5Reader first(file);
  const std::vector<std::string> tp = first.exists(kTurningPoints.path)
                                          ? first.list(kTurningPoints.path)
                                          : std::vector<std::string>{};
  const std::vector<std::string> summary = first.read_strings(kSummaryChannel.path);
  auto need_tp = [&](const std::string& ch, const std::string& where) {
    if (std::find(tp.begin(), tp.end(), ch) == tp.end())
      throw InputError(where + " = \"" + ch + "\": unknown channel (" + file +
                       " stores turning points of: " + joined(tp) + ")");
  };
  auto need_summary = [&](const std::string& ch, const std::string& where) {
    if (std::find(summary.begin(), summary.end(), ch) == summary.end())
      throw InputError(where + " = \"" + ch + "\": unknown channel (" + file +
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
void campaign_exposure(const std::string& dir, const std::vector<CaseFile>& files,
                       const PostConfig& cfg, PostResult& res) {
  double cpy = cfg.cycles_per_year.value_or(res.cycles_per_year),
         dlc = cfg.design_life_cycles.value_or(res.design_life_cycles);
  for (const CaseFile& f : files) {
    if (cpy > 0 && dlc > 0) break;
    H5Reader r(f.file);
    const double w = r.attr_double(kWeight.object, kWeight.name);
    if (!(w > 0)) continue;
    if (!(cpy > 0)) cpy = r.attr_double(kCyclesPerYear.object, kCyclesPerYear.name) / w;
    if (!(dlc > 0)) dlc = r.attr_double(kCyclesDesignLife.object, kCyclesDesignLife.name) / w;
  }
  if (!(cpy > 0) || !(dlc > 0))
    throw InputError(
        dir +
        ": no case has a positive weight: cannot derive cycles_per_year and design_life_cycles "
        "(give them in [post])");
  res.cycles_per_year = cpy;
  res.design_life_cycles = dlc;
  res.design_life_years = dlc / cpy;
}

FatigueSums start_sums(const PostConfig& cfg, PostResult& res) {
  FatigueSums sums;
  for (std::size_t k = 0; k < cfg.spectra.size(); ++k)
    sums.consumers[cfg.spectra[k].channel].first.push_back(k);
  for (std::size_t k = 0; k < cfg.hotspots.size(); ++k)
    sums.consumers[cfg.hotspots[k].channel].second.push_back(k);
  res.spectra.resize(cfg.spectra.size());
  sums.case_rm.resize(cfg.spectra.size());
  sums.case_ft.resize(cfg.spectra.size());
  for (std::size_t k = 0; k < cfg.spectra.size(); ++k) {
    const PostSpectrum& s = cfg.spectra[k];
    SpectrumResult& sr = res.spectra[k];
    sr.channel = s.channel;
    sr.range_mean_year = make_range_mean_matrix(s.range, s.mean);
    sums.case_rm[k] = sr.range_mean_year;
    if (s.levels) {
      sr.from_to_year = make_from_to_matrix(*s.levels);
      sums.case_ft[k] = *sr.from_to_year;
    }
  }
  for (const auto& h : cfg.hotspots) {
    sums.models.push_back(
        {h.mean_stress, cfg.sn_curves[h.sn].curve, cfg.sn_curves[h.sn].modifiers});
    sums.consistent.emplace_back();
    if (h.miner == MinerRule::consistent)
      sums.consistent.back().emplace(sums.models.back(), h.consistent);
    HotspotResult hr;
    hr.name = h.name;
    hr.channel = h.channel;
    res.hotspots.push_back(hr);
  }
  sums.del_sum.assign(cfg.hotspots.size(), 0.0);
  sums.life_interval.resize(cfg.hotspots.size());
  return sums;
}

// The case's campaign limits and the dicamp of its run (both only shown by the report).
void case_limits_and_run(const H5Reader& r, CaseFacts& c) {
  if (r.exists(kLimitChannel.path)) {
    const auto ch = r.read_strings(kLimitChannel.path);
    const auto lo = r.read_doubles(kLimitMin.path), hi = r.read_doubles(kLimitMax.path);
    const auto vlo = r.read_doubles(kLimitValueMin.path), vhi = r.read_doubles(kLimitValueMax.path);
    const auto ex = r.read_int64s(kLimitExceeded.path);
    for (std::size_t i = 0; i < ch.size(); ++i)
      c.limits.push_back({ch[i], lo.at(i), hi.at(i), vlo.at(i), vhi.at(i), ex.at(i) != 0});
  }
  if (r.has_attr(kDicampVersion.object, kDicampVersion.name))
    c.dicamp_version = r.attr_string(kDicampVersion.object, kDicampVersion.name);
  if (r.has_attr(kModelRevision.object, kModelRevision.name))
    c.model_revision = std::to_string(r.attr_int(kModelRevision.object, kModelRevision.name));
}

// A case's weight, levels, phases, operating point (from /case), repeats a year and events.
CaseFacts case_facts(const H5Reader& r, const CaseFile& f, const PostResult& res) {
  const ResultCase rc = read_result_case(r);
  CaseFacts c;
  c.id = f.id;
  c.file = f.file;
  c.weight = res.weights_from_plan ? f.weight : rc.weight;
  c.levels = rc.levels_text();
  c.phases = rc.phases;
  const double exposure = res.weights_from_plan ? f.exposure_s_per_cycle : rc.exposure_s_per_cycle;
  // The counted record: from the ramp's end to t_end, or to where a converged record length
  // ended it (to_t_s: the case's own length, not duration_s, so that a 3,000 s record's cycles
  // stand for its exposure as a 10,000 s record's do).
  const bool tp = r.exists(kTurningPoints.path);
  const double t_end = tp && r.has_attr(kTpToT.object, kTpToT.name)
                           ? r.attr_double(kTpToT.object, kTpToT.name)
                           : r.read_doubles(kTEnd.path).at(0);
  const double from_t = tp && r.has_attr(kTpFromT.object, kTpFromT.name)
                            ? r.attr_double(kTpFromT.object, kTpFromT.name)
                            : 0.0;
  const double record_s = t_end - from_t;
  c.record_s = record_s;
  c.repeats_per_year = record_s > 0 ? res.cycles_per_year * exposure / record_s : 0.0;
  c.sea_state = rc.sea_state;
  c.heading_deg = rc.heading_deg;
  c.speed_kn = rc.speed_kn;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.true_wind_kn = rc.true_wind_speed_kn.value_or(nan);
  c.true_wind_from_deg = rc.true_wind_from_deg.value_or(nan);
  const RelativeWind rw = relative_wind(c.true_wind_kn, c.true_wind_from_deg, c.speed_kn);
  c.relative_wind_kn = rw.speed;
  c.relative_wind_from_deg = std::isnan(c.true_wind_kn) ? nan : rw.from_deg;
  if (r.exists(kEventName.path)) c.events = r.read_strings(kEventName.path);
  case_limits_and_run(r, c);
  return c;
}

// post.toml's method and residue over a stored channel's turning points, each cycle with the
// indices of its reversals. The stored points are turning points (the case run's gate); the
// gate-0 pass only guarantees the counter strict reversals.
void count_indexed(const H5Reader& r, const std::string& path, const PostConfig& cfg,
                   const IndexedSink& sink) {
  MethodCounter counter(cfg.method, cfg.residual);
  IndexedTurningPoints reversals(0.0);
  std::vector<IndexedPoint> points;
  auto count = [&] {
    for (const IndexedPoint& p : points) counter.push(p, sink);
    points.clear();
  };
  std::size_t index = 0;
  r.read_doubles_blocked(path, kReadBlock, [&](std::span<const double> block) {
    reversals.push(block, index, points);
    index += block.size();
    count();
  });
  reversals.finish(points);
  count();
  counter.finish(sink);
}

// One pass of post.toml's counting (method, residue) over a stored channel's turning points.
template <class Sink>
void count_points(const H5Reader& r, const std::string& path, const PostConfig& cfg, Sink& sink) {
  if (cfg.method == CountingMethod::astm) {
    RainflowCounter counter(cfg.residual);
    r.read_doubles_blocked(path, kReadBlock,
                           [&](std::span<const double> block) { counter.push(block, sink); });
    counter.finish(sink);
  } else {
    count_indexed(r, path, cfg, [&](const IndexedCycle& ic) { sink(ic.cycle); });
  }
}

// Equal-count batches of a case's turning points, for the interval of the campaign's damage
// (README "Precision of the design-life damage"): one per 500 s of record (the record-length
// monitor's default block, long against the loads' correlation time), 2 to 20 of them.
// Turning points come at a steady rate in a stationary record, so equal counts are nearly
// equal times.
constexpr double kBatchS = 500.0;
constexpr int kMaxBatches = 20;

int batch_count(double record_s) {
  return std::clamp(static_cast<int>(std::floor(record_s / kBatchS)), 2, kMaxBatches);
}

// The damage of each batch of a case's record for hotspots `hotspots` on one stored channel:
// a second, indexed count of its turning points (post.toml's method and residue), each cycle in
// the batch of its two reversals, or half in each where they lie in two. Not the closing
// point's batch alone, because the residue's cycles (with residual = "repeat": the record's
// largest ranges, 30-60% of the reference probe's damage) join reversals far apart in the
// record. Kept apart from count_channel's pass so that the totals are summed as before.
std::vector<std::vector<double>> batch_damages(const H5Reader& r, const std::string& path,
                                               const PostConfig& cfg, const FatigueSums& sums,
                                               std::span<const std::size_t> hotspots, int batches) {
  const std::size_t n = r.dataset_size(path);
  auto batch_of = [&](std::size_t index) {
    return n ? static_cast<std::size_t>(index * static_cast<std::size_t>(batches) / n) : 0;
  };
  std::vector<std::vector<double>> damage(hotspots.size(),
                                          std::vector<double>(static_cast<std::size_t>(batches)));
  // Per hotspot and batch, buffered cycles and half cycles (kCycleBlock at most each).
  std::vector<std::vector<std::vector<StressCycle>>> buffers(
      hotspots.size(), std::vector<std::vector<StressCycle>>(static_cast<std::size_t>(batches)));
  auto flush = [&](std::size_t j, std::size_t b) {
    damage[j][b] += miner_damage(buffers[j][b], sums.models[hotspots[j]]).damage;
    buffers[j][b].clear();
  };
  auto put = [&](std::size_t j, std::size_t b, const StressCycle& sc) {
    buffers[j][b].push_back(sc);
    if (buffers[j][b].size() == kCycleBlock) flush(j, b);
  };
  const IndexedSink sink = [&](const IndexedCycle& ic) {
    const std::size_t from = batch_of(ic.from_index), to = batch_of(ic.to_index);
    // Most cycles close within one batch: whole there (Miner's damage is linear in the count).
    Cycle cy = ic.cycle;
    if (from != to) cy.count *= 0.5;
    for (std::size_t j = 0; j < hotspots.size(); ++j) {
      const PostHotspot& h = cfg.hotspots[hotspots[j]];
      const StressCycle sc = stress_cycle(cy, h.pa_per_unit, h.offset_pa);
      put(j, from, sc);
      if (from != to) put(j, to, sc);
    }
  };
  count_indexed(r, path, cfg, sink);
  for (std::size_t j = 0; j < hotspots.size(); ++j)
    for (std::size_t b = 0; b < static_cast<std::size_t>(batches); ++b) flush(j, b);
  return damage;
}

// One streaming rainflow pass over a stored channel of a case, shared by its consumers
// (`use`: spectra, hotspots): the case's counts and damage added to the sums with its yearly
// repeats as weight.
void count_channel(const H5Reader& r, const CaseFile& f, const std::string& channel,
                   const std::pair<std::vector<std::size_t>, std::vector<std::size_t>>& use,
                   const PostConfig& cfg, FatigueSums& sums, PostResult& res, CaseFacts& c) {
  const std::string path = turning_points(channel);
  if (!r.exists(path)) throw RunError(f.file + ": " + path + ": missing (the first case has it)");
  for (std::size_t k : use.first) {
    std::fill(sums.case_rm[k].counts.begin(), sums.case_rm[k].counts.end(), 0.0);
    sums.case_rm[k].clamped = 0.0;
    if (cfg.spectra[k].levels) {
      std::fill(sums.case_ft[k].counts.begin(), sums.case_ft[k].counts.end(), 0.0);
      sums.case_ft[k].clamped = 0.0;
    }
    if (res.spectra[k].unit.empty() && r.has_attr(path, kUnitAttr))
      res.spectra[k].unit = r.attr_string(path, kUnitAttr);
  }
  std::vector<CycleMatrixSink> rm_sinks, ft_sinks;
  for (std::size_t k : use.first) {
    rm_sinks.emplace_back(sums.case_rm[k]);
    if (cfg.spectra[k].levels) ft_sinks.emplace_back(sums.case_ft[k]);
  }
  std::vector<DamageResult> case_damage(use.second.size());
  std::vector<double> case_del(use.second.size(), 0.0);
  // Stress cycles are buffered per hotspot (kCycleBlock at most): memory does not grow with
  // the record length.
  std::vector<std::vector<StressCycle>> buffers(use.second.size());
  auto flush = [&](std::size_t j) {
    const DamageResult d = miner_damage(buffers[j], sums.models[use.second[j]]);
    add_scaled(case_damage[j], d, 1.0);
    if (auto& spectrum = sums.consistent[use.second[j]])
      for (const StressCycle& sc : buffers[j]) spectrum->add(sc, c.repeats_per_year);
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
  count_points(r, path, cfg, sink);
  for (std::size_t j = 0; j < use.second.size(); ++j) flush(j);

  const double w_year = c.repeats_per_year;
  for (std::size_t k : use.first) {
    if (auto e = accumulate(res.spectra[k].range_mean_year, sums.case_rm[k], w_year))
      throw RunError(*e);
    if (cfg.spectra[k].levels)
      if (auto e = accumulate(*res.spectra[k].from_to_year, sums.case_ft[k], w_year))
        throw RunError(*e);
  }
  for (std::size_t j = 0; j < use.second.size(); ++j) {
    const std::size_t h = use.second[j];
    add_scaled(res.hotspots[h].year, case_damage[j], w_year);
    sums.del_sum[h] += w_year * case_del[j];
    c.damage_life[h] = w_year * res.design_life_years * case_damage[j].damage;
  }
  if (!use.second.empty()) {
    const auto batches = batch_damages(r, path, cfg, sums, use.second, batch_count(c.record_s));
    for (std::size_t j = 0; j < use.second.size(); ++j) {
      const double w_life = w_year * res.design_life_years;
      sums.life_interval[use.second[j]].add(w_life, batches[j], 0.0);
      c.damage_variance_life[use.second[j]] = weighted_batch_variance(w_life, batches[j]);
    }
  }
}

// Design-life totals and life.
void design_life_totals(const PostConfig& cfg, const FatigueSums& sums, PostResult& res) {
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
    if (const auto& spectrum = sums.consistent[h]) hr.year.damage = spectrum->result().damage;
    add_scaled(hr.life, hr.year, res.design_life_years);
    hr.life_years = fatigue_life(res.design_life_years, hr.life);
    // The consistent rule's damage is not a sum over cases: no interval from the case batches.
    if (!sums.consistent[h]) hr.life_interval = sums.life_interval[h].interval(kIntervalConfidence);
    hr.life_cycles = fatigue_life(res.design_life_cycles, hr.life);
    const auto& del = cfg.hotspots[h].del;
    hr.del = del ? std::pow(res.design_life_years * sums.del_sum[h] / del->reference_cycles,
                            1.0 / del->slope)
                 : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

PostResult run_post(const std::string& dir, const PostConfig& cfg, const PostOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  PostResult res;
  res.dir = dir;
  if (!fs::is_directory(dir)) throw InputError(dir + ": no such campaign output folder");
  const std::vector<CaseFile> files = list_cases(dir, opt, res);
  // A damaged result is never used silently: without --allow-missing nothing is computed.
  if (!res.excluded.empty() && !opt.allow_missing)
    throw RunError(excluded_summary(res) +
                   "\n(rerun `dicamp run --verify` to recompute them, or give --allow-missing)");
  if (files.empty() && !res.excluded.empty())
    throw RunError(excluded_summary(res) + "\n(no result left to use)");
  if (files.empty())
    throw InputError(dir + ": empty campaign: no finished case results (" +
                     std::to_string(res.cases_total) + " cases, " +
                     std::to_string(res.failed.size()) + " failed, " + std::to_string(res.pending) +
                     " pending)");
  check_channels(files.front().file, cfg, res);
  campaign_exposure(dir, files, cfg, res);
  FatigueSums sums = start_sums(cfg, res);
  std::vector<CaseEnvelopeData> env_data;
  for (const CaseFile& f : files) {
    H5Reader r(f.file);
    CaseFacts c = case_facts(r, f, res);
    res.weight_read += c.weight;
    c.damage_life.assign(cfg.hotspots.size(), 0.0);
    c.damage_variance_life.assign(cfg.hotspots.size(), 0.0);
    for (const auto& [channel, use] : sums.consumers)
      count_channel(r, f, channel, use, cfg, sums, res, c);
    env_data.push_back(envelope_data(r, cfg, c, res));
    res.cases.push_back(std::move(c));
  }
  design_life_totals(cfg, sums, res);
  polars_and_envelopes(cfg, env_data, res);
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
  // A folder without a store: the weights are in the files that cannot be read.
  const std::string share =
      std::isnan(w)
          ? std::string("unknown: no store to plan the weights from")
          : core::significant_text(r.weight_total > 0 ? 100.0 * w / r.weight_total : 0.0, 6) + " %";
  std::string s = "post: " + std::to_string(r.excluded.size()) + " of " +
                  std::to_string(r.cases_total) + " results damaged or missing (weight share " +
                  share + "), not used:";
  for (const auto& e : r.excluded) s += "\n  " + e.id + " (" + e.file + "): " + e.reason;
  return s;
}

}  // namespace dicamp::campaign
