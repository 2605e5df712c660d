#include "campaign/run/campaign_run.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "campaign/io/atomic_file.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/io/folder_lock.hpp"
#include "campaign/config/case_config.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/config/toml_reader.hpp"
#include "core/error.hpp"
#include "postproc/rainflow.hpp"

#ifdef DICAMP_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only (the deprecated C++ bindings need libmpi_cxx)
#include <mpi.h>
#endif

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class ResultSink : public core::ChannelSink {
 public:
  // A derived channel resolved against the registry: value = offset + sum factor * v[index].
  struct Derived {
    const DerivedChannel* def;
    std::vector<std::pair<std::size_t, double>> terms;
  };

  ResultSink(std::vector<int> fatigue, std::vector<int> series, std::vector<Derived> derived,
             double ramp_s, double gate, const std::atomic<bool>* stop)
      : fatigue_(std::move(fatigue)), series_(std::move(series)), derived_(std::move(derived)),
        ramp_s_(ramp_s), stop_(stop), tp_(fatigue_.size() + derived_.size()),
        series_values_(series_.size()) {
    extractors_.reserve(tp_.size());
    for (std::size_t k = 0; k < fatigue_.size(); ++k) extractors_.emplace_back(gate);
    for (const auto& d : derived_) extractors_.emplace_back(d.def->gate);
  }
  void on_sample(double t, std::span<const double> v) override {
    if (stop_ && stop_->load(std::memory_order_relaxed)) throw CaseCancelled{};
    ++samples_;
    if (t >= ramp_s_) {
      ++fatigue_samples_;
      for (std::size_t k = 0; k < fatigue_.size(); ++k) {
        auto& out = tp_[k];
        extractors_[k].push(v[static_cast<std::size_t>(fatigue_[k])], [&out](double p) { out.push_back(p); });
      }
      for (std::size_t j = 0; j < derived_.size(); ++j) {
        double value = derived_[j].def->offset;
        for (const auto& [i, f] : derived_[j].terms) value += f * v[i];
        auto& out = tp_[fatigue_.size() + j];
        extractors_[fatigue_.size() + j].push(value, [&out](double p) { out.push_back(p); });
      }
    }
    if (!series_.empty()) {
      times_.push_back(t);
      for (std::size_t k = 0; k < series_.size(); ++k)
        series_values_[k].push_back(v[static_cast<std::size_t>(series_[k])]);
    }
  }
  void finish() {
    for (std::size_t k = 0; k < tp_.size(); ++k) {
      auto& out = tp_[k];
      extractors_[k].finish([&out](double p) { out.push_back(p); });
    }
  }

  std::vector<int> fatigue_, series_;
  std::vector<Derived> derived_;
  double ramp_s_;
  const std::atomic<bool>* stop_;
  std::vector<postproc::TurningPointExtractor> extractors_;
  std::vector<std::vector<double>> tp_;
  std::vector<double> times_;
  std::vector<std::vector<double>> series_values_;
  std::int64_t samples_ = 0, fatigue_samples_ = 0;
};

std::string format_factor(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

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
  return fnv1a64(std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double)), h);
}
std::uint64_t dataset_digest(const std::string& path, const std::vector<std::string>& v) {
  std::uint64_t h = fnv1a64(path + '\n');
  for (const auto& s : v) h = fnv1a64(std::string_view(s.c_str(), s.size() + 1), h);
  return h;
}
constexpr const char* kDigestGroups[] = {"/inputs", "/summary", "/events", "/limits", "/turning_points", "/timeseries"};

std::string digest_text(std::uint64_t d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64sum:%016llx", static_cast<unsigned long long>(d));
  return buf;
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
  void write(const std::string& p, std::span<const std::int64_t> v, std::vector<std::size_t> dims = {},
             const WriteOptions& o = {}) {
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
  void create_group(const std::string& p) { h5_.create_group(p); }
  std::uint64_t digest() const { return digest_; }

 private:
  H5Writer& h5_;
  std::uint64_t digest_ = 0;
};

// Recomputes the content digest of a result file; throws on any unreadable part.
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

// Fills the result file in memory (HDF5's core driver: nothing reaches the disk before
// close()), so an error here is the case's (a name HDF5 refuses, a value it cannot store),
// never the disk's.
void write_result(H5Writer& file, const CampaignPlan& plan, const PlannedCase& c,
                  const CaseSpec& spec, core::Simulation& sim, const core::SimulationSummary& s,
                  ResultSink& sink, double wall_s) {
  DigestWriter h5(file);
  const auto& reg = sim.channels();
  h5.set_attr("/", "format", "dicamp case result 1");
  h5.set_attr("/", "case_id", c.id);
  h5.set_attr("/", "campaign", plan.name);
  h5.set_attr("/", "wave_seed", static_cast<std::int64_t>(c.wave_seed));
  h5.set_attr("/", "weight", c.weight);
  h5.set_attr("/", "cycles_per_year", c.weight * plan.cycles_per_year);
  h5.set_attr("/", "cycles_design_life", c.weight * plan.design_life_cycles);
  h5.set_attr("/", "exposure_s_per_cycle", c.exposure_s_per_cycle);
  h5.set_attr("/", "phases", c.phases);
  h5.set_attr("/", "aircraft", spec.aircraft->name);
  h5.set_attr("/", "ship", spec.ship.name);
  std::string levels;
  for (std::size_t a = 0; a < c.levels.size(); ++a) levels += (a ? "," : "") + plan.axes[a].name + "=" + c.levels[a];
  h5.set_attr("/", "levels", levels);

  // Inputs: the resolved case (and aircraft/ship files when a level changed them).
  h5.write_strings("/inputs/case_toml", {c.case_text});
  if (c.aircraft_text >= 0) h5.write_strings("/inputs/aircraft_toml", {plan.resolved_files[static_cast<std::size_t>(c.aircraft_text)]});
  if (c.ship_text >= 0) h5.write_strings("/inputs/ship_toml", {plan.resolved_files[static_cast<std::size_t>(c.ship_text)]});

  // Summary: one entry per channel, registry order.
  const std::size_t n = static_cast<std::size_t>(reg.size());
  std::vector<std::string> names(n), units(n);
  std::vector<double> mn(n), mx(n), mean(n), sd(n), peak(n), tmin(n), tmax(n);
  std::vector<std::int64_t> count(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& st = s.stats[i];
    names[i] = reg[static_cast<int>(i)].name;
    units[i] = reg[static_cast<int>(i)].unit;
    mn[i] = st.min;
    mx[i] = st.max;
    mean[i] = st.mean();
    sd[i] = st.stddev();
    peak[i] = st.peak();
    tmin[i] = st.t_min;
    tmax[i] = st.t_max;
    count[i] = st.count;
  }
  h5.write_strings("/summary/channel", names);
  h5.write_strings("/summary/unit", units);
  h5.write("/summary/min", mn);
  h5.write("/summary/max", mx);
  h5.write("/summary/mean", mean);
  h5.write("/summary/std", sd);
  h5.write("/summary/peak", peak);
  h5.write("/summary/t_min", tmin);
  h5.write("/summary/t_max", tmax);
  h5.write("/summary/count", std::span<const std::int64_t>(count));
  const auto& in = s.integration;
  h5.write_strings("/summary/termination", {std::string(core::termination_name(in.termination))});
  h5.write_strings("/summary/reason", {in.reason});
  h5.write("/summary/t_end", std::vector<double>{in.t_end});
  h5.write("/summary/steps", std::vector<std::int64_t>{in.steps_accepted, in.steps_rejected, in.rhs_evaluations});

  std::vector<std::string> ev_name, ev_detail;
  std::vector<double> ev_t;
  for (const auto& e : s.events) {
    ev_name.push_back(e.name);
    ev_t.push_back(e.t);
    ev_detail.push_back(e.detail);
  }
  h5.create_group("/events");
  h5.set_attr("/events", "count", ev_t.size());
  if (!ev_t.empty()) {
    h5.write_strings("/events/name", ev_name);
    h5.write("/events/t", ev_t);
    h5.write_strings("/events/detail", ev_detail);
  }

  std::vector<std::string> lim_channel;
  std::vector<double> lim_min, lim_max, val_min, val_max;
  std::vector<std::int64_t> exceeded;
  for (const auto& lim : plan.limits)
    for (int i : reg.select(lim.channels)) {
      const auto& st = s.stats[static_cast<std::size_t>(i)];
      lim_channel.push_back(reg[i].name);
      lim_min.push_back(lim.min);
      lim_max.push_back(lim.max);
      val_min.push_back(st.min);
      val_max.push_back(st.max);
      exceeded.push_back(st.count > 0 && (st.min < lim.min || st.max > lim.max) ? 1 : 0);
    }
  h5.create_group("/limits");
  h5.set_attr("/limits", "count", lim_channel.size());
  if (!lim_channel.empty()) {
    h5.write_strings("/limits/channel", lim_channel);
    h5.write("/limits/min", lim_min);
    h5.write("/limits/max", lim_max);
    h5.write("/limits/value_min", val_min);
    h5.write("/limits/value_max", val_max);
    h5.write("/limits/exceeded", std::span<const std::int64_t>(exceeded));
  }

  h5.create_group("/turning_points");
  h5.set_attr("/turning_points", "gate", plan.fatigue_gate);
  h5.set_attr("/turning_points", "samples", sink.fatigue_samples_);
  h5.set_attr("/turning_points", "from_t_s", spec.sim.ramp_s);
  WriteOptions compressed{.compress = true};
  for (std::size_t k = 0; k < sink.fatigue_.size(); ++k) {
    const std::string p = "/turning_points/" + reg[sink.fatigue_[k]].name;
    h5.write(p, sink.tp_[k], {}, sink.tp_[k].size() > 4096 ? compressed : WriteOptions{});
    h5.set_attr(p, "unit", reg[sink.fatigue_[k]].unit);
  }
  for (std::size_t j = 0; j < sink.derived_.size(); ++j) {
    const DerivedChannel& d = *sink.derived_[j].def;
    const auto& tp = sink.tp_[sink.fatigue_.size() + j];
    const std::string p = "/turning_points/" + d.name;
    h5.write(p, tp, {}, tp.size() > 4096 ? compressed : WriteOptions{});
    h5.set_attr(p, "unit", d.unit);
    std::string formula;
    for (const auto& [ch, f] : d.terms) formula += (formula.empty() ? "" : " + ") + format_factor(f) + " * " + ch;
    h5.set_attr(p, "derived", formula + " + " + format_factor(d.offset));
    h5.set_attr(p, "gate", d.gate);
  }
  if (!sink.series_.empty()) {
    // Whole record, or only the windows around the peaks (largest magnitude after the ramp-in)
    // of the peak channels; `window` says which peak a sample belongs to.
    std::vector<std::size_t> keep;
    std::vector<std::int64_t> window;
    const std::vector<int> peaks = plan.peak_window_s > 0 ? reg.select(plan.peak_channels) : std::vector<int>{};
    if (peaks.empty()) {
      keep.resize(sink.times_.size());
      for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i;
    } else {
      h5.create_group("/timeseries");
      h5.set_attr("/timeseries", "peak_window_s", plan.peak_window_s);
      for (std::size_t w = 0; w < peaks.size(); ++w) {
        const auto& st = s.stats[static_cast<std::size_t>(peaks[w])];
        const double t_peak = std::abs(st.max) >= std::abs(st.min) ? st.t_max : st.t_min;
        h5.set_attr("/timeseries", "window_" + std::to_string(w),
                    reg[peaks[w]].name + " peak at t = " + format_factor(t_peak) + " s");
        for (std::size_t i = 0; i < sink.times_.size(); ++i) {
          // Only samples the peak statistics saw: a window of a peak just after the ramp-in
          // must not show the start transient before it as a larger value.
          if (std::abs(sink.times_[i] - t_peak) > 0.5 * plan.peak_window_s) continue;
          if (sink.times_[i] < s.stats_from_s - 1e-12) continue;
          keep.push_back(i);
          window.push_back(static_cast<std::int64_t>(w));
        }
      }
    }
    auto pick = [&](const std::vector<double>& v) {
      std::vector<double> out(keep.size());
      for (std::size_t i = 0; i < keep.size(); ++i) out[i] = v[keep[i]];
      return out;
    };
    h5.write("/timeseries/time_s", pick(sink.times_), {}, compressed);
    if (!window.empty()) h5.write("/timeseries/window", std::span<const std::int64_t>(window));
    for (std::size_t k = 0; k < sink.series_.size(); ++k) {
      const std::string p = "/timeseries/" + reg[sink.series_[k]].name;
      h5.write(p, pick(sink.series_values_[k]), {}, compressed);
      h5.set_attr(p, "unit", reg[sink.series_[k]].unit);
    }
  }
  // Facts of this particular run (not part of the result: they differ between runs).
  h5.create_group("/run");
  h5.set_attr("/run", "wall_s", wall_s);
  h5.set_attr("/run", "host", host_name());
  h5.set_attr("/run", "pid", static_cast<std::int64_t>(getpid()));
  h5.set_attr("/run", "dicamp_version", DICAMP_VERSION);
  h5.set_attr("/run", "git_commit", DICAMP_GIT_COMMIT);
  h5.set_attr("/run", "model_revision", static_cast<std::int64_t>(core::kModelRevision));
  h5.set_attr("/run", "campaign_config_hash", plan.config_hash);
  h5.set_attr("/", "content_digest", digest_text(h5.digest()));
}

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void on_stop_signal(int sig) {
  g_stop.store(true);
  g_signal.store(sig);
  ::signal(sig, SIG_DFL);  // a second signal ends the process at once
}

struct SignalGuard {
  struct sigaction old_int{}, old_term{};
  SignalGuard() {
    g_stop.store(false);
    g_signal.store(0);
    struct sigaction sa{};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

// Progress: a live line on a terminal, a log line a minute otherwise.
class Progress {
 public:
  Progress(std::int64_t total, std::int64_t done_before)
      : total_(total), base_(done_before), tty_(isatty(STDERR_FILENO) != 0), t0_(Clock::now()) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Progress() { stop(); }
  void count(bool ok) { (ok ? done_ : failed_).fetch_add(1); }
  void stop() {
    {
      std::lock_guard l(m_);
      if (stopping_) return;
      stopping_ = true;
    }
    cv_.notify_all();
    thread_.join();
    if (tty_) std::fputc('\n', stderr);
  }
  std::int64_t done() const { return done_.load(); }
  std::int64_t failed() const { return failed_.load(); }

 private:
  void print() {
    const double el = seconds_since(t0_);
    const std::int64_t d = done_ + failed_;
    const double rate = el > 0 ? static_cast<double>(d) / el : 0.0;
    const std::int64_t left = total_ - base_ - d;
    char eta[32] = "?";
    if (rate > 0) std::snprintf(eta, sizeof eta, "%.0f s", static_cast<double>(left) / rate);
    std::fprintf(stderr, "%s%lld/%lld done, %lld failed, %.2f cases/s, ETA %s%s", tty_ ? "\r" : "",
                 static_cast<long long>(base_ + done_), static_cast<long long>(total_),
                 static_cast<long long>(failed_.load()), rate, eta, tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void loop() {
    std::unique_lock l(m_);
    const auto period = tty_ ? std::chrono::seconds(1) : std::chrono::seconds(60);
    while (!cv_.wait_for(l, period, [this] { return stopping_; })) print();
    if (tty_) print();
  }
  std::int64_t total_, base_;
  bool tty_;
  Clock::time_point t0_;
  std::atomic<std::int64_t> done_{0}, failed_{0};
  std::mutex m_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread thread_;
};

// Removes temporaries a killed run left behind (result files not yet renamed, and the scratch
// folder that runs before this one kept in the output folder).
void remove_stale(const std::string& out) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(fs::path(out) / "cases", ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->path().filename().string().find(".tmp-") != std::string::npos) fs::remove(it->path(), ec);
  fs::remove_all(fs::path(out) / ".scratch", ec);
}

const PlannedCase* find_case(const CampaignPlan& plan, const std::string& id) {
  auto it = std::lower_bound(plan.cases.begin(), plan.cases.end(), id,
                             [](const PlannedCase& c, const std::string& v) { return c.id < v; });
  return it != plan.cases.end() && it->id == id ? &*it : nullptr;
}

int resolve_jobs(int jobs) {
  if (jobs > 0) return jobs;
  const unsigned hc = std::thread::hardware_concurrency();
  return hc ? static_cast<int>(hc) : 1;
}

// The first campaign-fatal error of a run (output or store cannot be written): raising it
// stops the run like a signal (running cases are abandoned), and the run reports it and exits 1.
class FatalStop {
 public:
  void raise(const std::string& what) {
    {
      std::lock_guard l(m_);
      if (what_.empty()) what_ = what;
    }
    g_stop.store(true);
  }
  std::string what() const {
    std::lock_guard l(m_);
    return what_;
  }

 private:
  mutable std::mutex m_;
  std::string what_;
};

// cases/<first two hex digits>/<id>.h5: 256 folders, so that 100,000 results are ~400 per
// folder, not 100,000 in one (directory operations on parallel file systems slow with size).
std::string result_rel(const std::string& id) { return "cases/" + id.substr(0, 2) + "/" + id + ".h5"; }

std::string result_path(const std::string& out, const std::string& id) {
  return (fs::path(out) / result_rel(id)).string();
}

std::int64_t iso_seconds(const std::string& iso) {
  std::tm tm{};
  if (!strptime(iso.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm)) return -1;
  return static_cast<std::int64_t>(timegm(&tm));
}

// The outcome recorded in a finished result file, if `f` is one written after `since` (ISO).
std::optional<CaseOutcome> outcome_of_result(const std::string& out, const std::string& id,
                                             const std::string& since) {
  const std::string f = result_path(out, id);
  struct stat st {};
  if (::stat(f.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  const std::int64_t t0 = iso_seconds(since);
  if (t0 < 0 || static_cast<std::int64_t>(st.st_mtim.tv_sec) < t0) return std::nullopt;  // older than the attempt
  try {
    const H5Reader h5(f, H5Open::sealed);
    CaseOutcome o;
    o.termination = h5.read_strings("/summary/termination").at(0);
    o.ok = o.termination == core::termination_name(core::Termination::completed);
    if (!o.ok) o.error = h5.read_strings("/summary/reason").at(0);
    o.wall_s = h5.attr_double("/run", "wall_s");
    o.result_file = result_rel(id);
    o.checksum = file_checksum(f);
    return o;
  } catch (const std::exception&) {
    return std::nullopt;  // not a complete result after all: the case runs again
  }
}

// Rows still running belong to an attempt that was killed (or whose end the store could not
// record). A result file that attempt renamed into place is complete (AtomicFile): its outcome
// is recorded now instead of computing the case again. Returns the number adopted; the
// others go back to pending in CampaignStore::recover.
std::int64_t adopt_interrupted(CampaignStore& store, const std::string& out) {
  std::int64_t adopted = 0;
  for (const CaseRow& r : store.cases("running")) {
    const auto o = outcome_of_result(out, r.id, r.updated);
    if (!o) continue;
    store.mark_finished(r.id, o->ok, o->termination, o->error, o->wall_s, o->result_file, o->checksum);
    ++adopted;
  }
  return adopted;
}

// Why the result file of `c` cannot stand for a run of it now, or "" when it can: it must be
// a complete result (HDF5 readable throughout, its content digest verified) of this very case
// (case id, resolved inputs and model revision as planned).
std::string result_file_problem(const H5Reader& h5, const CampaignPlan& plan, const PlannedCase& c) {
  if (!h5.has_attr("/", "case_id") || h5.attr_string("/", "case_id") != c.id) return "written for another case id";
  if (!h5.has_attr("/run", "model_revision") || h5.attr_int("/run", "model_revision") != core::kModelRevision)
    return "written by another model revision";
  if (h5.read_strings("/inputs/case_toml") != std::vector<std::string>{c.case_text}) return "its inputs differ from the plan's";
  auto same_file = [&](const char* p, int idx) {
    if (idx < 0) return !h5.exists(p);
    return h5.exists(p) && h5.read_strings(p) == std::vector<std::string>{plan.resolved_files[static_cast<std::size_t>(idx)]};
  };
  if (!same_file("/inputs/aircraft_toml", c.aircraft_text) || !same_file("/inputs/ship_toml", c.ship_text))
    return "its aircraft or ship inputs differ from the plan's";
  if (!h5.has_attr("/", "content_digest")) return "it carries no content digest (written before dicamp recorded one)";
  if (h5.attr_string("/", "content_digest") != digest_text(content_digest(h5))) return "its content fails its digest (damaged)";
  return {};
}

// A store that lost its rows (campaign.sqlite or its WAL deleted, an older copy restored) has
// pending cases whose result files are still in cases/: each that verifies
// (result_file_problem) is recorded with its outcome instead of being computed again; the
// others are left pending (the run removes and recomputes them). Only rows that never recorded
// a result are considered (a row re-queued by recover, or reset by --retry-failed, keeps its
// result_file and is run again). Returns (adopted, rejected).
std::pair<std::int64_t, std::int64_t> adopt_result_files(CampaignStore& store, const CampaignPlan& plan,
                                                         const std::string& out) {
  std::int64_t adopted = 0, rejected = 0;
  for (const CaseRow& r : store.cases("pending")) {
    if (!r.in_plan || !r.result_file.empty()) continue;
    const PlannedCase* c = find_case(plan, r.id);
    const std::string f = result_path(out, r.id);
    struct stat st {};
    if (!c || ::stat(f.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    std::string why = h5_seal_problem(f);  // before libhdf5 parses a byte of it
    CaseOutcome o;
    if (why.empty()) {
      try {
        const H5Reader h5(f);
        why = result_file_problem(h5, plan, *c);
        if (why.empty()) {
          o.termination = h5.read_strings("/summary/termination").at(0);
          o.ok = o.termination == core::termination_name(core::Termination::completed);
          if (!o.ok) o.error = h5.read_strings("/summary/reason").at(0);
          o.wall_s = h5.attr_double("/run", "wall_s");
        }
      } catch (const std::exception& e) {
        why = std::string("unreadable (") + e.what() + ")";
      }
    }
    if (!why.empty()) {
      ++rejected;
      std::printf("result file %s not adopted: %s; the case runs again\n", result_rel(r.id).c_str(), why.c_str());
      continue;
    }
    o.result_file = result_rel(r.id);
    o.checksum = file_checksum(f);
    store.mark_finished(r.id, o.ok, o.termination, o.error, o.wall_s, o.result_file, o.checksum);
    ++adopted;
  }
  return {adopted, rejected};
}

}  // namespace

CaseOutcome run_planned_case(const CampaignPlan& plan, const PlannedCase& c,
                             const std::string& out_dir, const std::atomic<bool>* stop) {
  const auto t0 = Clock::now();
  CaseOutcome out;
  // The dispatch benchmark (tests/bench/bench_dispatch.cpp) measures rank 0 alone: with
  // DICAMP_NULL_CASES=1 nothing is computed and every case is recorded *failed* ("not
  // computed"), so such a folder can never pass for results (a done row always has its file).
  static const bool null_cases = [] {
    const char* v = std::getenv("DICAMP_NULL_CASES");
    return v != nullptr && std::string_view(v) == "1";
  }();
  if (null_cases) {
    out.termination = "not_computed";
    out.error = "DICAMP_NULL_CASES=1 (dispatch benchmark): not computed";
    return out;
  }
  try {
    CaseSpec spec;
    PreparedCase pc;
    try {
      spec = read_planned_case(plan, c);  // from memory: no file between the plan and the solver
      pc = prepare_case(spec);
    } catch (const InputError& e) {
      out.termination = "input_error";
      out.error = e.what();
      out.wall_s = seconds_since(t0);
      return out;
    }
    core::Simulation& sim = *pc.simulation;
    const auto& reg = sim.channels();
    std::vector<ResultSink::Derived> derived;
    for (const DerivedChannel& d : plan.derived) {
      ResultSink::Derived rd{&d, {}};
      for (const auto& [ch, f] : d.terms) {
        const int i = reg.find(ch);
        if (i < 0) throw RunError(d.where + ".\"" + ch + "\": this case has no channel '" + ch + "'");
        rd.terms.emplace_back(static_cast<std::size_t>(i), f);
      }
      derived.push_back(std::move(rd));
    }
    ResultSink sink(plan.fatigue_channels.empty() ? std::vector<int>{} : reg.select(plan.fatigue_channels),
                    plan.timeseries_channels.empty() ? std::vector<int>{} : reg.select(plan.timeseries_channels),
                    std::move(derived), spec.sim.ramp_s, plan.fatigue_gate, stop);
    const core::SimulationSummary s = sim.run(&sink);
    sink.finish();
    out.termination = std::string(core::termination_name(s.integration.termination));
    out.ok = s.integration.termination == core::Termination::completed;
    if (!out.ok) out.error = s.integration.reason;
    out.result_file = result_rel(c.id);
    const std::string final_path = (fs::path(out_dir) / out.result_file).string();
    // Only the steps that reach the operating system (creating the temporary, writing the
    // image, fsync and rename, reading it back for the checksum) are the disk's fault and stop
    // the run; an error while the result is built in memory fails this case alone, with its
    // cause, and the campaign goes on.
    std::optional<AtomicFile> file;
    std::optional<H5Writer> h5;
    try {
      std::error_code ec;
      fs::create_directories(fs::path(final_path).parent_path(), ec);
      if (ec) throw OutputError(fs::path(final_path).parent_path().string() + ": cannot create the folder: " + ec.message());
      file.emplace(final_path);
      h5.emplace(file->temp_path());
    } catch (const std::exception& e) {
      throw OutputError(e.what());
    }
    try {
      write_result(*h5, plan, c, spec, sim, s, sink, seconds_since(t0));
    } catch (const std::exception& e) {
      out.ok = false;
      out.termination = "error";
      out.error = "cannot build the result file: " + std::string(e.what());
      out.result_file.clear();
      out.wall_s = seconds_since(t0);
      return out;  // h5 and then file go: the temporary is removed
    }
    try {
      h5->close();
      file->commit(AtomicFile::DirectorySync::skip);  // the store's resume check covers the rename
      out.checksum = h5->written_checksum();  // of the bytes written, from memory: no read back
    } catch (const std::exception& e) {
      throw OutputError(e.what());  // the disk's fault, not the case's
    }
  } catch (const CaseCancelled&) {
    throw;
  } catch (const OutputError&) {
    throw;
  } catch (const std::exception& e) {
    out.ok = false;
    out.termination = "error";
    out.error = e.what();
    out.result_file.clear();
  }
  out.wall_s = seconds_since(t0);
  return out;
}

namespace {

// ---- the case threads of one process -------------------------------------------------------

// What a case thread reports to its process's main thread.
struct Report {
  enum Kind { finished, cancelled, output_error, unstarted } kind = finished;
  std::string id;
  CaseOutcome o;     // finished
  std::string what;  // output_error
};

// The ids waiting for this process's case threads, and their reports. Only the main thread
// talks to the store (rank 0) and to MPI (every rank), so the case threads need no lock on
// either, MPI_THREAD_FUNNELED is enough, and rank 0 runs cases like any other rank.
class CaseQueue {
 public:
  void add(const std::vector<std::string>& ids) {
    {
      std::lock_guard l(m_);
      ids_.insert(ids_.end(), ids.begin(), ids.end());
    }
    cv_.notify_all();
  }
  void close() {
    {
      std::lock_guard l(m_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  // A stop: closes, and returns the ids no thread has started (their rows go back to pending).
  std::vector<std::string> close_and_take_waiting() {
    std::vector<std::string> out;
    {
      std::lock_guard l(m_);
      closed_ = true;
      out.assign(ids_.begin(), ids_.end());
      ids_.clear();
    }
    cv_.notify_all();
    return out;
  }
  // The next id, or none once closed and empty, or stopping. The wait wakes every 50 ms: a
  // signal handler sets g_stop but cannot notify.
  std::optional<std::string> take() {
    std::unique_lock l(m_);
    while (ids_.empty() && !closed_ && !g_stop.load()) cv_.wait_for(l, std::chrono::milliseconds(50));
    if (ids_.empty() || g_stop.load()) return std::nullopt;
    std::string id = std::move(ids_.front());
    ids_.pop_front();
    ++busy_;
    return id;
  }
  void post(Report r) {
    std::lock_guard l(m_);
    --busy_;
    reports_.push_back(std::move(r));
  }
  std::vector<Report> drain() {
    std::lock_guard l(m_);
    return std::exchange(reports_, {});
  }
  std::size_t waiting() const {
    std::lock_guard l(m_);
    return ids_.size();
  }
  std::size_t busy() const {
    std::lock_guard l(m_);
    return static_cast<std::size_t>(busy_);
  }
  // How many ids to ask for: none while at least `jobs` wait, else up to 2 x jobs in hand, so
  // that ids come in chunks of at least `jobs` and a thread never waits on a round trip.
  std::size_t wanted(int jobs) const {
    std::lock_guard l(m_);
    const std::size_t j = static_cast<std::size_t>(jobs), have = ids_.size() + static_cast<std::size_t>(busy_);
    return closed_ || ids_.size() >= j || have >= 2 * j ? 0 : 2 * j - have;
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::string> ids_;
  std::vector<Report> reports_;
  int busy_ = 0;
  bool closed_ = false;
};

void run_queued_cases(const CampaignPlan& plan, const std::string& out, CaseQueue& q) {
  while (const std::optional<std::string> id = q.take()) {
    Report r;
    r.id = *id;
    const PlannedCase* c = find_case(plan, *id);
    try {
      if (c) {
        r.o = run_planned_case(plan, *c, out, &g_stop);
      } else {
        r.o.termination = "error";
        r.o.error = "this rank's plan has no such case (campaign file differs between ranks?)";
      }
    } catch (const CaseCancelled&) {
      r.kind = Report::cancelled;
    } catch (const OutputError& e) {
      r.kind = Report::output_error;
      r.what = e.what();
    }
    q.post(std::move(r));
  }
}

// `jobs` TBB threads taking cases from `q` until it is closed and empty (or a stop), started on
// a thread of their own so that the main thread stays free for the store and MPI.
class CaseThreads {
 public:
  CaseThreads(const CampaignPlan& plan, const std::string& out, CaseQueue& q, int jobs)
      : q_(q), thread_([this, &plan, &out, &q, jobs] {
          tbb::task_arena arena(jobs);
          arena.execute([&] {
            tbb::parallel_for(0, jobs, [&](int) { run_queued_cases(plan, out, q); }, tbb::simple_partitioner());
          });
          done_.store(true);
        }) {}
  // Normally the queue is closed and empty by now; on the way out of an exception the ids
  // still waiting are dropped (their rows stay running: the next run resets them), so that the
  // threads end instead of waiting for ids that will not come.
  ~CaseThreads() {
    (void)q_.close_and_take_waiting();
    thread_.join();
  }
  bool done() const { return done_.load(); }

 private:
  CaseQueue& q_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Sleeps after a round with nothing to do: 0.1 ms, doubling to 5 ms, back to 0.1 ms after
// work. OpenMPI's blocking receive busy-polls a core; this poll costs ~nothing when idle.
class Backoff {
 public:
  void idle() {
    std::this_thread::sleep_for(std::chrono::microseconds(us_));
    us_ = std::min(us_ * 2, 5000);
  }
  void worked() { us_ = 100; }

 private:
  int us_ = 100;
};

// ---- rank 0: the store, and the ids handed out ------------------------------------------------

// Hands out the pending ids in plan order and records what comes back, with grouped store
// commits: the rows of one hand-out are marked running in one transaction, and the finished
// cases go in one transaction per tick (at most 50 ms or 256 reports), not one per case.
class Dispatcher {
 public:
  Dispatcher(CampaignStore& store, const std::string& out, const std::vector<std::string>& ids,
             FatalStop& fatal, Progress& progress)
      : store_(store), out_(out), ids_(ids), fatal_(fatal), progress_(progress) {}

  bool exhausted() const { return next_ >= ids_.size(); }

  // Up to n ids: each one's older result file removed first (a result file found beside a
  // running row was then renamed into place by this very attempt, so adopt_interrupted may
  // trust it), then their rows marked running in one transaction.
  std::vector<std::string> hand_out(std::size_t n) {
    std::vector<std::string> out;
    if (g_stop.load()) return out;
    if (next_ == 0 && n > 0) first_out_ = Clock::now();
    while (out.size() < n && next_ < ids_.size()) {
      const std::string& id = ids_[next_];
      const std::string f = result_path(out_, id);
      std::error_code ec;
      fs::remove(f, ec);
      if (ec) {
        fatal_.raise(f + ": cannot remove the previous result: " + ec.message());
        break;
      }
      out.push_back(id);
      ++next_;
    }
    try {
      store_.mark_running_many(out);
    } catch (const std::exception& e) {
      fatal_.raise(e.what());
      out.clear();  // the rows stay pending: nothing was handed out
    }
    return out;
  }

  void record(std::vector<Report>&& reports) {
    if (!reports.empty()) last_in_ = Clock::now();
    for (Report& r : reports) {
      if (r.kind == Report::finished) {
        if (finished_.empty() && back_.empty()) first_ = Clock::now();
        progress_.count(r.o.ok);
        if (!r.o.ok)
          std::fprintf(stderr, "%scase %s failed (%s): %s\n", isatty(STDERR_FILENO) ? "\n" : "", r.id.c_str(),
                       r.o.termination.c_str(), r.o.error.c_str());
        finished_.push_back({r.id, r.o.ok, r.o.termination, r.o.error, r.o.wall_s, r.o.result_file, r.o.checksum});
        continue;
      }
      if (r.kind == Report::output_error) fatal_.raise(r.what);
      if (finished_.empty() && back_.empty()) first_ = Clock::now();
      back_.push_back(r.id);  // abandoned, unstarted or unwritable: pending again
    }
  }

  // A failed commit stops the run; its rows stay running, and the next run adopts the result
  // files (adopt_interrupted) or resets them.
  void commit(bool force) {
    const std::size_t n = finished_.size() + back_.size();
    if (n == 0 || (!force && n < 256 && Clock::now() - first_ < std::chrono::milliseconds(50))) return;
    try {
      store_.finish_many(finished_);
      store_.mark_pending_many(back_);
    } catch (const std::exception& e) {
      fatal_.raise(e.what());
    }
    finished_.clear();
    back_.clear();
  }

  // Cases per second from the first hand-out to the last report: what rank 0 sustained.
  std::string rate_text() const {
    const double s = std::chrono::duration<double>(last_in_ - first_out_).count();
    char buf[160];
    std::snprintf(buf, sizeof buf, "%zu cases handed out, the last reported %.2f s after the first went out (%.0f cases/s)",
                  next_, s, s > 0 ? static_cast<double>(next_) / s : 0.0);
    return buf;
  }

 private:
  CampaignStore& store_;
  const std::string& out_;
  const std::vector<std::string>& ids_;
  FatalStop& fatal_;
  Progress& progress_;
  std::size_t next_ = 0;
  std::vector<FinishedCase> finished_;
  std::vector<std::string> back_;
  Clock::time_point first_{}, first_out_{}, last_in_{};
};

// Other ranks, as rank 0 sees them (MPI below; none in a single process).
class Remotes {
 public:
  virtual ~Remotes() = default;
  // Answers every request that has arrived; true if there was any.
  virtual bool serve(Dispatcher& d) = 0;
  virtual bool all_done() const = 0;
};

// Rank 0's (or the single process's) main loop: its own case threads fed from the dispatcher
// like any other rank's, the other ranks served, commits grouped; until every id is handed
// out and every rank and thread has reported.
void dispatch(Dispatcher& d, const CampaignPlan& plan, const std::string& out, int jobs, Remotes* remotes) {
  CaseQueue local;
  CaseThreads threads(plan, out, local, jobs);
  Backoff backoff;
  bool closed = false, stopped = false;
  while (true) {
    const bool threads_done = threads.done();
    bool worked = remotes && remotes->serve(d);
    if (std::vector<Report> r = local.drain(); !r.empty()) {
      d.record(std::move(r));
      worked = true;
    }
    if (g_stop.load() && !stopped) {  // also after the last hand-out: ids may still wait
      std::vector<Report> back;
      for (std::string& id : local.close_and_take_waiting()) back.push_back({Report::unstarted, std::move(id), {}, {}});
      d.record(std::move(back));
      closed = stopped = true;
    } else if (!closed) {
      if (const std::size_t n = local.wanted(jobs); n > 0) {
        const std::vector<std::string> ids = d.hand_out(n);
        local.add(ids);
        worked = worked || !ids.empty();
      }
      if (d.exhausted()) {
        local.close();
        closed = true;
      }
    }
    d.commit(false);
    if (threads_done && (!remotes || remotes->all_done())) break;
    if (worked)
      backoff.worked();
    else
      backoff.idle();
  }
  d.commit(true);
}

// What a run starts from, the same for one process and for MPI rank 0: the store synced with
// the plan (and the sync reported), stale temporaries removed, interrupted cases reset, and the
// pending cases in plan order.
struct PendingWork {
  std::vector<std::string> ids;
  StoreCounts before;
  std::string reset_note;  // " (n reset from an interrupted run)" or ""
};

PendingWork prepare_pending(CampaignStore& store, const CampaignPlan& plan, const RunOptions& options) {
  const SyncReport sync = store.sync(plan);
  std::printf("campaign %s: %zu cases; %lld new or changed since the last run, %lld already known, "
              "%lld no longer in the campaign%s\n",
              plan.name.c_str(), plan.cases.size(), static_cast<long long>(sync.added),
              static_cast<long long>(sync.kept), static_cast<long long>(sync.retired),
              sync.config_changed ? " (campaign file edited)" : "");
  remove_stale(options.out_dir);
  const std::int64_t adopted = adopt_interrupted(store, options.out_dir);
  const RecoverReport rec = store.recover(options.out_dir, options.retry_failed,
                                          options.verify ? ResumeCheck::checksum : ResumeCheck::stat);
  constexpr std::size_t kListed = 20;
  for (std::size_t i = 0; i < rec.requeued.size() && i < kListed; ++i)
    std::printf("re-queued %s: %s\n", rec.requeued[i].first.c_str(), rec.requeued[i].second.c_str());
  if (rec.requeued.size() > kListed)
    std::printf("re-queued %zu more (dicamp status lists them)\n", rec.requeued.size() - kListed);
  const auto [from_files, not_adopted] = adopt_result_files(store, plan, options.out_dir);
  PendingWork w;
  w.ids = store.pending_in_plan();
  if (options.limit >= 0 && static_cast<std::size_t>(options.limit) < w.ids.size())
    w.ids.resize(static_cast<std::size_t>(options.limit));
  w.before = store.counts();
  std::vector<std::string> notes;
  if (adopted) notes.push_back(std::to_string(adopted) + " finished result" + (adopted == 1 ? "" : "s") + " of an interrupted run adopted");
  if (rec.reset_running) notes.push_back(std::to_string(rec.reset_running) + " reset from an interrupted run");
  if (!rec.requeued.empty()) notes.push_back(std::to_string(rec.requeued.size()) + " re-queued (result file missing or damaged)");
  if (from_files)
    notes.push_back(std::to_string(from_files) + " result file" + (from_files == 1 ? "" : "s") +
                    " not in the store adopted (store rebuilt from cases/)");
  if (not_adopted)
    notes.push_back(std::to_string(not_adopted) + " result file" + (not_adopted == 1 ? "" : "s") +
                    " not adopted (damaged or not of this plan)");
  if (rec.retried_failed) notes.push_back(std::to_string(rec.retried_failed) + " failed to retry");
  for (std::size_t i = 0; i < notes.size(); ++i) w.reset_note += (i ? "; " : " (") + notes[i];
  if (!notes.empty()) w.reset_note += ")";
  return w;
}

void create_output_folder(const std::string& out) {
  const std::string cases = (fs::path(out) / "cases").string();
  std::error_code ec;
  fs::create_directories(cases, ec);
  if (ec) throw OutputError(cases + ": cannot create the output folder: " + ec.message());
}

// The end of a run stopped by an output or store write error: what, and how to go on.
// End of a run, single-process or MPI rank 0: the run record closed with its
// outcome (a store error there becomes the run's fatal error) and the one-line summary printed.
StoreCounts close_run(CampaignStore& store, std::int64_t run, FatalStop& fatal,
                      const Progress& progress, Clock::time_point t0, const std::string& where) {
  StoreCounts after;
  const bool stopped = g_stop.load();
  try {
    after = store.counts();
    store.end_run(run, !fatal.what().empty() ? "output error" : stopped ? "stopped" : after.failed ? "failed cases" : "ok");
  } catch (const std::exception& e) {
    fatal.raise(e.what());
  }
  std::printf("ran %lld cases in %.1f s (%lld failed)%s; store: %lld/%lld done, %lld failed, %lld pending\n",
              static_cast<long long>(progress.done() + progress.failed()), seconds_since(t0),
              static_cast<long long>(progress.failed()), where.c_str(), static_cast<long long>(after.done),
              static_cast<long long>(after.total), static_cast<long long>(after.failed),
              static_cast<long long>(after.pending));
  std::fflush(stdout);
  return after;
}

int report_fatal(const std::string& what, const std::string& out) {
  std::fprintf(stderr,
               "dicamp run: stopped: %s\n"
               "dicamp run: no case was marked failed for it; free space or fix the folder, then run "
               "`dicamp run` on %s again to resume\n",
               what.c_str(), out.c_str());
  return 1;
}

}  // namespace

int run_campaign(const CampaignPlan& plan, const RunOptions& options) {
  const std::string& out = options.out_dir;
  create_output_folder(out);
  const FolderLock lock(out, options.command);  // before anything in the folder is touched
  CampaignStore store(out);
  const PendingWork work = prepare_pending(store, plan, options);
  const std::vector<std::string>& ids = work.ids;
  const StoreCounts& before = work.before;
  const int jobs = resolve_jobs(options.jobs);
  std::printf("store: %lld done, %lld failed, %lld to run now%s; %d threads\n",
              static_cast<long long>(before.done), static_cast<long long>(before.failed),
              static_cast<long long>(ids.size()), work.reset_note.c_str(), jobs);
  std::fflush(stdout);

  SignalGuard signals;
  const std::int64_t run = store.begin_run(1, jobs);
  const auto t0 = Clock::now();
  Progress progress(before.total, before.done + before.failed);
  FatalStop fatal;
  Dispatcher d(store, out, ids, fatal, progress);
  dispatch(d, plan, out, jobs, nullptr);
  progress.stop();
  const bool stopped = g_stop.load();
  const StoreCounts after = close_run(store, run, fatal, progress, t0, "");
  if (const std::string what = fatal.what(); !what.empty()) return report_fatal(what, out);
  if (stopped) {
    std::printf("stopped by signal %d: run `dicamp run` on %s again to resume\n", g_signal.load(), out.c_str());
    return 1;
  }
  return after.failed || after.pending ? 1 : 0;
}

LaunchInfo launch_info() {
  auto tasks = [](const char* var) {
    const char* v = std::getenv(var);
    return v && *v ? std::atoi(v) : 0;
  };
  LaunchInfo l;
  if (const int n = tasks("OMPI_COMM_WORLD_SIZE")) {
    l = {n, "mpirun (OMPI_COMM_WORLD_SIZE=" + std::to_string(n) + ")", true};
  } else if (const int n = tasks("PMI_SIZE")) {
    l = {n, "the PMI launcher (PMI_SIZE=" + std::to_string(n) + ", e.g. MPICH's hydra)", true};
  } else if (const int n = tasks("SLURM_STEP_NUM_TASKS")) {
    // srun: MPI is wired up only through PMIx (--mpi=pmix) or PMI-2 (--mpi=pmi2).
    const bool wired = std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
    l = {n, "srun (SLURM_STEP_NUM_TASKS=" + std::to_string(n) + ")", wired};
  }
  return l;
}

void check_launch(const LaunchInfo& l) {
  if (l.tasks <= 1) return;
  if (!l.mpi_wired)
    throw InputError(l.launcher + " started " + std::to_string(l.tasks) +
                     " tasks without MPI wire-up (no PMIx or PMI in the environment): each task would run the "
                     "whole campaign alone. Use `srun --mpi=pmix` (Debian's OpenMPI speaks PMIx only) or mpirun, "
                     "or one task with --cpus-per-task for the threads");
#ifndef DICAMP_HAVE_MPI
  throw InputError(l.launcher + " started " + std::to_string(l.tasks) +
                   " tasks, but this dicamp is built without MPI: each would run the whole campaign alone");
#endif
}

#ifdef DICAMP_HAVE_MPI

// Launched by mpirun with more than one rank (OpenMPI sets OMPI_COMM_WORLD_SIZE; PMI-based
// launchers such as srun set PMI_SIZE / PMIX_RANK).
bool mpi_launched() { return launch_info().tasks > 1; }

namespace {

constexpr int kTagRequest = 1, kTagReply = 2;

void send_text(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), static_cast<int>(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string recv_text(int source, int tag, int* from) {
  MPI_Status st;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string s(static_cast<std::size_t>(n), '\0');
  MPI_Recv(s.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = st.MPI_SOURCE;
  return s;
}

std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> f;
  std::size_t a = 0;
  while (true) {
    const std::size_t b = s.find('\t', a);
    f.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return f;
}

std::string no_tabs(std::string s) {
  for (char& c : s)
    if (c == '\t') c = ' ';
  return s;
}

// Reports as lines of text (tabs separate the fields; an error text has its tabs replaced):
//   D <id> <ok> <termination> <wall_s> <result_file> <checksum> <error>   finished
//   C <id>  abandoned (a signal)      U <id>  handed out, never started
//   F <id> <what>  its result could not be written (rank 0 stops handing out)
std::string report_line(const Report& r) {
  switch (r.kind) {
    case Report::finished: {
      char wall[32];
      std::snprintf(wall, sizeof wall, "%.17g", r.o.wall_s);
      return "D\t" + r.id + "\t" + (r.o.ok ? "1" : "0") + "\t" + no_tabs(r.o.termination) + "\t" + wall + "\t" +
             r.o.result_file + "\t" + r.o.checksum + "\t" + no_tabs(r.o.error);
    }
    case Report::cancelled: return "C\t" + r.id;
    case Report::unstarted: return "U\t" + r.id;
    case Report::output_error: return "F\t" + r.id + "\t" + no_tabs(r.what);
  }
  return {};
}

Report parse_report(const std::string& line) {
  const auto f = split_tabs(line);
  Report r;
  r.id = f.size() > 1 ? f[1] : "";
  if (f[0] == "D" && f.size() >= 8) {
    r.o.ok = f[2] == "1";
    r.o.termination = f[3];
    r.o.wall_s = std::atof(f[4].c_str());
    r.o.result_file = f[5];
    r.o.checksum = f[6];
    r.o.error = f[7];
  } else if (f[0] == "C") {
    r.kind = Report::cancelled;
  } else if (f[0] == "F" && f.size() >= 3) {
    r.kind = Report::output_error;
    r.what = f[2];
  } else {
    r.kind = Report::unstarted;
  }
  return r;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a < s.size()) {
    const std::size_t b = s.find('\n', a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return out;
}

// The other ranks, from rank 0: each sends "W <n>" (wants up to n ids) or "B" (done) as its
// first line, then its reports; each W gets one reply, "M" (more to come), "E" (no more ids)
// or "S" (stop: no more, and return the waiting ones), followed by the ids. A rank has at most
// one request in flight, so a reply is never missed and rank 0 never waits on a rank.
class MpiRemotes final : public Remotes {
 public:
  explicit MpiRemotes(int size) : alive_(size - 1) {}
  bool serve(Dispatcher& d) override {
    bool any = false;
    int flag = 0;
    MPI_Status st;
    while (MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st) == MPI_SUCCESS && flag) {
      int from = 0;
      const std::vector<std::string> lines = split_lines(recv_text(st.MPI_SOURCE, kTagRequest, &from));
      any = true;
      std::vector<Report> reports;
      for (std::size_t i = 1; i < lines.size(); ++i)
        if (!lines[i].empty()) reports.push_back(parse_report(lines[i]));
      d.record(std::move(reports));
      if (lines.empty() || lines[0] == "B") {
        --alive_;
        continue;
      }
      const std::size_t n = static_cast<std::size_t>(std::max(0L, std::atol(lines[0].c_str() + 1)));
      const std::vector<std::string> ids = n ? d.hand_out(n) : std::vector<std::string>{};
      std::string reply = g_stop.load() ? "S" : d.exhausted() ? "E" : "M";
      for (const auto& id : ids) reply += "\n" + id;
      send_text(reply, from, kTagReply);
    }
    return any;
  }
  bool all_done() const override { return alive_ == 0; }

 private:
  int alive_;
};

// A rank other than 0: its case threads fed with the ids rank 0 hands out, its reports sent
// back in batches (with its next request, or at least every 50 ms).
void serve_cases_for_rank0(const CampaignPlan& plan, const std::string& out, int jobs) {
  CaseQueue q;
  CaseThreads threads(plan, out, q, jobs);
  Backoff backoff;
  std::vector<Report> outbox;
  bool ended = false, in_flight = false, stopped = false;
  auto last_send = Clock::now();
  auto unstarted = [&](std::vector<std::string> ids) {
    for (std::string& id : ids) outbox.push_back({Report::unstarted, std::move(id), {}, {}});
  };
  while (true) {
    const bool threads_done = threads.done();
    bool worked = false;
    for (Report& r : q.drain()) outbox.push_back(std::move(r)), worked = true;
    if (g_stop.load() && !stopped) {  // this rank's own signal, also after rank 0's "E"
      unstarted(q.close_and_take_waiting());
      ended = stopped = true;
    }
    int flag = 0;
    if (in_flight && MPI_Iprobe(0, kTagReply, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE) == MPI_SUCCESS && flag) {
      std::vector<std::string> lines = split_lines(recv_text(0, kTagReply, nullptr));
      in_flight = false;
      worked = true;
      const std::string head = lines.empty() ? "S" : lines[0];
      std::vector<std::string> ids(lines.size() > 1 ? lines.begin() + 1 : lines.end(), lines.end());
      if (head == "S" || ended) {
        unstarted(std::move(ids));
        unstarted(q.close_and_take_waiting());
        ended = true;
      } else {
        q.add(ids);
        if (head == "E") {
          q.close();
          ended = true;
        }
      }
    }
    if (!in_flight) {
      std::string body;
      if (threads_done && ended) {
        for (const Report& r : outbox) body += "\n" + report_line(r);
        send_text("B" + body, 0, kTagRequest);
        break;
      }
      const std::size_t want = ended ? 0 : q.wanted(jobs);
      const bool flush = !outbox.empty() &&
                         (outbox.size() >= 32 || ended || Clock::now() - last_send >= std::chrono::milliseconds(50));
      if (want > 0 || flush) {
        for (const Report& r : outbox) body += "\n" + report_line(r);
        outbox.clear();
        send_text("W" + std::to_string(want) + body, 0, kTagRequest);
        in_flight = true;
        last_send = Clock::now();
        worked = true;
      }
    }
    if (worked)
      backoff.worked();
    else
      backoff.idle();
  }
}

}  // namespace

// Every rank runs cases; rank 0 also owns the store and hands out ids in chunks (MpiRemotes).
// Results go straight from each rank to the shared output folder.
int run_campaign_mpi(const CampaignPlan& plan, const RunOptions& options) {
  const LaunchInfo launch = launch_info();
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Only the main thread calls MPI (the case threads post to a queue): FUNNELED is enough.
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw RunError("MPI provides thread level " + std::to_string(provided) +
                   ", dicamp needs MPI_THREAD_FUNNELED: use an MPI built with thread support");
  }
  // The launcher and MPI must agree on the task count, or each task would be a campaign alone.
  if (size != launch.tasks) {
    MPI_Finalize();
    throw InputError(launch.launcher + " started " + std::to_string(launch.tasks) + " tasks but MPI sees " +
                     std::to_string(size) + ": refusing to run " + std::to_string(launch.tasks) +
                     " copies of the campaign (srun needs --mpi=pmix with Debian's OpenMPI)");
  }
  const std::string& out = options.out_dir;
  const int jobs = resolve_jobs(options.jobs);
  SignalGuard signals;
  int code = 0;
  if (rank == 0) {
    create_output_folder(out);
    const FolderLock lock(out, options.command);  // rank 0 alone: the others never touch the store
    CampaignStore store(out);
    const PendingWork work = prepare_pending(store, plan, options);
    const std::vector<std::string>& ids = work.ids;
    const StoreCounts& before = work.before;
    std::printf("store: %lld done, %lld failed, %lld to run now%s; mpi: %d ranks x %d threads (rank 0 "
                "hands out cases and runs them too)\n",
                static_cast<long long>(before.done), static_cast<long long>(before.failed),
                static_cast<long long>(ids.size()), work.reset_note.c_str(), size, jobs);
    std::fflush(stdout);
    const std::int64_t run = store.begin_run(size, jobs);
    const auto t0 = Clock::now();
    Progress progress(before.total, before.done + before.failed);
    FatalStop fatal;
    Dispatcher d(store, out, ids, fatal, progress);
    MpiRemotes remotes(size);
    timespec cpu0{}, cpu1{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu0);
    dispatch(d, plan, out, jobs, &remotes);
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu1);
    progress.stop();
    // Rank 0's own load: its main thread (store, MPI), apart from the case threads it also runs.
    std::printf("rank 0: %s; its dispatching thread used %.2f s of CPU\n", d.rate_text().c_str(),
                static_cast<double>(cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * static_cast<double>(cpu1.tv_nsec - cpu0.tv_nsec));
    const bool stopped = g_stop.load();
    const StoreCounts after = close_run(store, run, fatal, progress, t0, " on " + std::to_string(size) + " ranks");
    if (const std::string what = fatal.what(); !what.empty())
      code = report_fatal(what, out);
    else if (stopped)
      std::printf("stopped by signal %d: submit the same job again to resume\n", g_signal.load());
    if (code == 0) code = stopped || after.failed || after.pending ? 1 : 0;
  } else {
    serve_cases_for_rank0(plan, out, jobs);
  }
  MPI_Finalize();
  return code;
}

#else

bool mpi_launched() { return launch_info().tasks > 1; }
int run_campaign_mpi(const CampaignPlan& plan, const RunOptions& options) { return run_campaign(plan, options); }

#endif

}  // namespace dicamp::campaign
