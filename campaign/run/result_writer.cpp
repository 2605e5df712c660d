// The result sink and the result file writer of one case (README "HDF5 layout").
#include "campaign/run/result_writer.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/campaign_run.hpp"
#include "campaign/run/case_record.hpp"
#include "core/number_text.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign::run_detail {

using namespace result_schema;

ResultSink::ResultSink(std::vector<int> fatigue, std::vector<int> series,
                       std::vector<Derived> derived, double ramp_s, double gate,
                       const std::atomic<bool>* stop)
    : fatigue_(std::move(fatigue)),
      series_(std::move(series)),
      derived_(std::move(derived)),
      ramp_s_(ramp_s),
      stop_(stop),
      tp_(fatigue_.size() + derived_.size()),
      series_values_(series_.size()) {
  extractors_.reserve(tp_.size());
  for (std::size_t k = 0; k < fatigue_.size(); ++k) extractors_.emplace_back(gate);
  for (const auto& d : derived_) extractors_.emplace_back(d.def->gate);
}

void ResultSink::monitor(const RecordLength& r, const std::vector<std::string>& names,
                         double rate_hz) {
  monitor_.emplace(r, names, rate_hz);
}

void ResultSink::on_sample(double t, std::span<const double> v) {
  if (stop_ && stop_->load(std::memory_order_relaxed)) throw CaseCancelled{};
  if (record_ended_) return;
  ++samples_;
  if (t >= ramp_s_) {
    ++fatigue_samples_;
    RecordMonitor* m = monitor_ ? &*monitor_ : nullptr;
    for (std::size_t k = 0; k < fatigue_.size(); ++k) {
      auto& out = tp_[k];
      extractors_[k].push(v[static_cast<std::size_t>(fatigue_[k])], [&out, m, k](double p) {
        out.push_back(p);
        if (m) m->on_point(k, p);
      });
    }
    for (std::size_t j = 0; j < derived_.size(); ++j) {
      double value = derived_[j].def->offset;
      for (const auto& [i, f] : derived_[j].terms) value += f * v[i];
      const std::size_t k = fatigue_.size() + j;
      auto& out = tp_[k];
      extractors_[k].push(value, [&out, m, k](double p) {
        out.push_back(p);
        if (m) m->on_point(k, p);
      });
    }
    if (m && m->on_sample(fatigue_samples_ - 1)) record_ended_ = true;
  }
  if (!series_.empty()) {
    times_.push_back(t);
    for (std::size_t k = 0; k < series_.size(); ++k)
      series_values_[k].push_back(v[static_cast<std::size_t>(series_[k])]);
  }
}

void ResultSink::finish() {
  for (std::size_t k = 0; k < tp_.size(); ++k) {
    auto& out = tp_[k];
    extractors_[k].finish([&out](double p) { out.push_back(p); });
  }
}

std::string result_rel(const std::string& id) { return result_file_rel(id); }

std::string result_path(const std::string& out, const std::string& id) {
  return (fs::path(out) / result_rel(id)).string();
}

namespace {

// 17 significant digits, not the shortest text: the result files written so far hold these.
std::string format_factor(double v) { return core::significant_text(v, 17); }

std::string host_name() {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  return host;
}

// The content digest of a result file: the sum (mod 2^64, so the order of datasets does not
// matter) over its datasets of FNV-1a 64 of the dataset's path and its values as a reader reads
// them back (numbers as doubles, strings NUL-terminated). Stored as the root attribute
// `content_digest`; a lost store is rebuilt from the files that verify (adopt_result_files),
// since a store-less folder has no recorded file checksum to compare with.
std::uint64_t dataset_digest(const std::string& path, std::span<const double> v) {
  const std::uint64_t h = fnv1a64(path + '\n');
  return fnv1a64(
      std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double)), h);
}
std::uint64_t dataset_digest(const std::string& path, const std::vector<std::string>& v) {
  std::uint64_t h = fnv1a64(path + '\n');
  for (const auto& s : v) h = fnv1a64(std::string_view(s.c_str(), s.size() + 1), h);
  return h;
}

// An H5Writer that keeps the content digest of what it writes.
class DigestWriter {
 public:
  explicit DigestWriter(H5Writer& h5) : h5_(h5) {}
  void write(const std::string& p, std::span<const double> v, std::vector<std::size_t> dims = {},
             const WriteOptions& o = {}) {
    h5_.write(p, v, std::move(dims), o);
    digest_ += dataset_digest(p, v);
  }
  void write(const std::string& p, std::span<const std::int64_t> v,
             std::vector<std::size_t> dims = {}, const WriteOptions& o = {}) {
    h5_.write(p, v, std::move(dims), o);
    const std::vector<double> d(v.begin(), v.end());
    digest_ += dataset_digest(p, d);
  }
  void write_strings(const std::string& p, const std::vector<std::string>& v) {
    h5_.write_strings(p, v);
    digest_ += dataset_digest(p, v);
  }
  template <class T>
  void set_attr(const std::string& object, const std::string& name, T&& value) {
    h5_.set_attr(object, name, std::forward<T>(value));
  }
  template <class T>
  void set_attr(const result_schema::Attr& a, T&& value) {
    h5_.set_attr(a.object, a.name, std::forward<T>(value));
  }
  void create_group(const std::string& p) { h5_.create_group(p); }
  std::uint64_t digest() const { return digest_; }

 private:
  H5Writer& h5_;
  std::uint64_t digest_ = 0;
};

// What every part of the result is written from.
struct ResultContext {
  const CampaignPlan& plan;
  const PlannedCase& c;
  const CaseSpec& spec;
  const core::ChannelRegistry& reg;
  const core::SimulationSummary& s;
  ResultSink& sink;
  const ResultCase& record;
};

void write_identity(DigestWriter& h5, const ResultContext& x) {
  const CampaignPlan& plan = x.plan;
  const PlannedCase& c = x.c;
  h5.set_attr(kFormat, kFormatValue);
  h5.set_attr(kCaseId, c.id);
  h5.set_attr(kCampaign, plan.name);
  h5.set_attr(kWaveSeed, static_cast<std::int64_t>(c.wave_seed));
  h5.set_attr(kWeight, c.weight);
  h5.set_attr(kCyclesPerYear, c.weight * plan.cycles_per_year);
  h5.set_attr(kCyclesDesignLife, c.weight * plan.design_life_cycles);
  h5.set_attr(kExposure, c.exposure_s_per_cycle);
  h5.set_attr(kPhases, c.phases);
  h5.set_attr(kAircraft, x.spec.aircraft->name);
  h5.set_attr(kShip, x.spec.ship.name);
  h5.set_attr(kLevels, x.record.levels_text());

  // Inputs: the resolved case (and aircraft/ship files when a level changed them).
  h5.write_strings(kCaseToml.path, {c.case_text});
  if (c.aircraft_text >= 0)
    h5.write_strings(kAircraftToml.path,
                     {plan.resolved_files[static_cast<std::size_t>(c.aircraft_text)]});
  if (c.ship_text >= 0)
    h5.write_strings(kShipToml.path, {plan.resolved_files[static_cast<std::size_t>(c.ship_text)]});
}

// Summary: one entry per channel, registry order, and how the run ended.
void write_summary(DigestWriter& h5, const ResultContext& x) {
  const std::size_t n = static_cast<std::size_t>(x.reg.size());
  std::vector<std::string> names(n), units(n);
  std::vector<double> mn(n), mx(n), mean(n), sd(n), peak(n), tmin(n), tmax(n);
  std::vector<std::int64_t> count(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& st = x.s.stats[i];
    names[i] = x.reg[static_cast<int>(i)].name;
    units[i] = x.reg[static_cast<int>(i)].unit;
    mn[i] = st.min;
    mx[i] = st.max;
    mean[i] = st.mean();
    sd[i] = st.stddev();
    peak[i] = st.peak();
    tmin[i] = st.t_min;
    tmax[i] = st.t_max;
    count[i] = st.count;
  }
  h5.write_strings(kSummaryChannel.path, names);
  h5.write_strings(kSummaryUnit.path, units);
  h5.write(kSummaryMin.path, mn);
  h5.write(kSummaryMax.path, mx);
  h5.write(kSummaryMean.path, mean);
  h5.write(kSummaryStd.path, sd);
  h5.write(kSummaryPeak.path, peak);
  h5.write(kSummaryTMin.path, tmin);
  h5.write(kSummaryTMax.path, tmax);
  h5.write(kSummaryCount.path, std::span<const std::int64_t>(count));
  const auto& in = x.s.integration;
  h5.write_strings(kTermination.path, {std::string(core::termination_name(in.termination))});
  h5.write_strings(kReason.path, {in.reason});
  h5.write(kTEnd.path, std::vector<double>{in.t_end});
  h5.write(kSteps.path,
           std::vector<std::int64_t>{in.steps_accepted, in.steps_rejected, in.rhs_evaluations});
}

void write_events(DigestWriter& h5, const ResultContext& x) {
  std::vector<std::string> ev_name, ev_detail;
  std::vector<double> ev_t;
  for (const auto& e : x.s.events) {
    ev_name.push_back(e.name);
    ev_t.push_back(e.t);
    ev_detail.push_back(e.detail);
  }
  h5.create_group(kEvents.path);
  h5.set_attr(kEventCount, ev_t.size());
  if (!ev_t.empty()) {
    h5.write_strings(kEventName.path, ev_name);
    h5.write(kEventT.path, ev_t);
    h5.write_strings(kEventDetail.path, ev_detail);
  }
}

void write_limits(DigestWriter& h5, const ResultContext& x) {
  std::vector<std::string> lim_channel;
  std::vector<double> lim_min, lim_max, val_min, val_max;
  std::vector<std::int64_t> exceeded;
  for (const auto& lim : x.plan.limits)
    for (int i : x.reg.select(lim.channels)) {
      const auto& st = x.s.stats[static_cast<std::size_t>(i)];
      lim_channel.push_back(x.reg[i].name);
      lim_min.push_back(lim.min);
      lim_max.push_back(lim.max);
      val_min.push_back(st.min);
      val_max.push_back(st.max);
      exceeded.push_back(st.count > 0 && (st.min < lim.min || st.max > lim.max) ? 1 : 0);
    }
  h5.create_group(kLimits.path);
  h5.set_attr(kLimitCount, lim_channel.size());
  if (!lim_channel.empty()) {
    h5.write_strings(kLimitChannel.path, lim_channel);
    h5.write(kLimitMin.path, lim_min);
    h5.write(kLimitMax.path, lim_max);
    h5.write(kLimitValueMin.path, val_min);
    h5.write(kLimitValueMax.path, val_max);
    h5.write(kLimitExceeded.path, std::span<const std::int64_t>(exceeded));
  }
}

const WriteOptions kCompressed{.compress = true};

void write_turning_points(DigestWriter& h5, const ResultContext& x) {
  const ResultSink& sink = x.sink;
  h5.create_group(kTurningPoints.path);
  h5.set_attr(kTpGate, x.plan.fatigue_gate);
  h5.set_attr(kTpSamples, sink.fatigue_samples_);
  h5.set_attr(kTpFromT, x.spec.sim.ramp_s);
  if (sink.monitor_ && sink.record_ended_)
    h5.set_attr(kTpToT, x.spec.sim.ramp_s + sink.monitor_->record_s());
  for (std::size_t k = 0; k < sink.fatigue_.size(); ++k) {
    const std::string p = turning_points(x.reg[sink.fatigue_[k]].name);
    h5.write(p, sink.tp_[k], {}, sink.tp_[k].size() > 4096 ? kCompressed : WriteOptions{});
    h5.set_attr(p, kUnitAttr, x.reg[sink.fatigue_[k]].unit);
  }
  for (std::size_t j = 0; j < sink.derived_.size(); ++j) {
    const DerivedChannel& d = *sink.derived_[j].def;
    const auto& tp = sink.tp_[sink.fatigue_.size() + j];
    const std::string p = turning_points(d.name);
    h5.write(p, tp, {}, tp.size() > 4096 ? kCompressed : WriteOptions{});
    h5.set_attr(p, kUnitAttr, d.unit);
    std::string formula;
    for (const auto& [ch, f] : d.terms)
      formula += (formula.empty() ? "" : " + ") + format_factor(f) + " * " + ch;
    h5.set_attr(p, kDerivedAttr, formula + " + " + format_factor(d.offset));
    h5.set_attr(p, kGateAttr, d.gate);
  }
}

// The samples of the time series kept: the whole record, or only the windows around the peaks
// (largest magnitude after the ramp-in) of the peak channels; `window` says which peak a
// sample belongs to.
void pick_samples(DigestWriter& h5, const ResultContext& x, std::vector<std::size_t>& keep,
                  std::vector<std::int64_t>& window) {
  const CampaignPlan& plan = x.plan;
  const std::vector<double>& times = x.sink.times_;
  const std::vector<int> peaks =
      plan.peak_window_s > 0 ? x.reg.select(plan.peak_channels) : std::vector<int>{};
  if (peaks.empty()) {
    keep.resize(times.size());
    for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i;
    return;
  }
  h5.create_group(kTimeseries.path);
  h5.set_attr(kPeakWindow, plan.peak_window_s);
  for (std::size_t w = 0; w < peaks.size(); ++w) {
    const auto& st = x.s.stats[static_cast<std::size_t>(peaks[w])];
    const double t_peak = std::abs(st.max) >= std::abs(st.min) ? st.t_max : st.t_min;
    h5.set_attr(kTimeseries.path, timeseries_window_attr(w),
                x.reg[peaks[w]].name + " peak at t = " + format_factor(t_peak) + " s");
    for (std::size_t i = 0; i < times.size(); ++i) {
      // Only samples the peak statistics saw: a window of a peak just after the ramp-in
      // must not show the start transient before it as a larger value.
      if (std::abs(times[i] - t_peak) > 0.5 * plan.peak_window_s) continue;
      if (times[i] < x.s.stats_from_s - 1e-12) continue;
      keep.push_back(i);
      window.push_back(static_cast<std::int64_t>(w));
    }
  }
}

void write_timeseries(DigestWriter& h5, const ResultContext& x) {
  const ResultSink& sink = x.sink;
  if (sink.series_.empty()) return;
  std::vector<std::size_t> keep;
  std::vector<std::int64_t> window;
  pick_samples(h5, x, keep, window);
  auto pick = [&](const std::vector<double>& v) {
    std::vector<double> out(keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i) out[i] = v[keep[i]];
    return out;
  };
  h5.write(kTimeseriesTime.path, pick(sink.times_), {}, kCompressed);
  if (!window.empty()) h5.write(kTimeseriesWindow.path, std::span<const std::int64_t>(window));
  for (std::size_t k = 0; k < sink.series_.size(); ++k) {
    const std::string p = timeseries(x.reg[sink.series_[k]].name);
    h5.write(p, pick(sink.series_values_[k]), {}, kCompressed);
    h5.set_attr(p, kUnitAttr, x.reg[sink.series_[k]].unit);
  }
}

// Facts of this particular run (not part of the result: they differ between runs).
// How a converged record length ended the record (nothing for a fixed one). Straight to the
// file, not through the digest: /record_length is not among the digested groups.
void write_record_length(H5Writer& h5, const ResultContext& x) {
  if (!x.sink.monitor_) return;
  const RecordMonitor& m = *x.sink.monitor_;
  const RecordVerdict& v = m.verdict();
  h5.create_group(kRecordLength.path);
  h5.set_attr(kRlMode.object, kRlMode.name, "converged");
  h5.set_attr(kRlRecordS.object, kRlRecordS.name,
              x.sink.record_ended_ ? m.record_s() : x.s.simulated_s - x.spec.sim.ramp_s);
  h5.set_attr(kRlMaxS.object, kRlMaxS.name, x.spec.sim.duration_s);
  h5.set_attr(kRlConverged.object, kRlConverged.name, static_cast<std::int64_t>(v.converged));
  h5.set_attr(kRlBlocks.object, kRlBlocks.name, static_cast<std::int64_t>(v.blocks));
  h5.set_attr(kRlBlockS.object, kRlBlockS.name, m.settings().block_s);
  h5.set_attr(kRlWorst.object, kRlWorst.name, v.worst_relative_half_width);
  h5.set_attr(kRlWorstChannel.object, kRlWorstChannel.name, v.worst_channel);
  if (!v.judged_at_s.empty()) {
    h5.write(kRlJudgedAt.path, v.judged_at_s);
    h5.write(kRlHistory.path, v.worst_history);
  }
}

void write_run_facts(DigestWriter& h5, const CampaignPlan& plan, double wall_s) {
  h5.create_group(kRun.path);
  h5.set_attr(kWallS, wall_s);
  h5.set_attr(kHost, host_name());
  h5.set_attr(kPid, static_cast<std::int64_t>(getpid()));
  h5.set_attr(kDicampVersion, DICAMP_VERSION);
  h5.set_attr(kGitCommit, DICAMP_GIT_COMMIT);
  h5.set_attr(kModelRevision, static_cast<std::int64_t>(core::kModelRevision));
  h5.set_attr(kCampaignConfigHash, plan.config_hash);
}

}  // namespace

std::string digest_text(std::uint64_t d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64sum:%016llx", static_cast<unsigned long long>(d));
  return buf;
}

std::uint64_t content_digest(const H5Reader& r) {
  std::uint64_t d = 0;
  for (const std::string g : kDigestGroups) {
    if (!r.exists(g)) continue;
    for (const auto& name : r.list(g)) {
      const std::string p = g + "/" + name;
      std::vector<double> v;
      bool numeric = true;
      try {
        v = r.read_doubles(p);
      } catch (const std::exception&) {
        numeric = false;
      }
      d += numeric ? dataset_digest(p, v) : dataset_digest(p, r.read_strings(p));
    }
  }
  return d;
}

void write_result(H5Writer& file, const CampaignPlan& plan, const PlannedCase& c,
                  const CaseSpec& spec, core::Simulation& sim, const core::SimulationSummary& s,
                  ResultSink& sink, double wall_s) {
  DigestWriter h5(file);
  ResultCase record = case_record(plan, c, spec);
  record.true_wind_speed_kn = core::ms2knots(spec.sim.wind.speed_m_s);
  record.true_wind_from_deg = core::rad2deg(spec.sim.wind.from_rad);
  const ResultContext x{plan, c, spec, sim.channels(), s, sink, record};
  write_identity(h5, x);
  write_summary(h5, x);
  write_events(h5, x);
  write_limits(h5, x);
  write_turning_points(h5, x);
  write_timeseries(h5, x);
  write_record_length(file, x);
  write_run_facts(h5, plan, wall_s);
  write_result_case(file, record);  // not through h5: the digest covers the results, not /case
  h5.set_attr(kContentDigest, digest_text(h5.digest()));
}

}  // namespace dicamp::campaign::run_detail
