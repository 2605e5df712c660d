// run_planned_case: one case from the plan in memory to its result file in place.
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string_view>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "campaign/run/campaign_run.hpp"
#include "campaign/run/progress.hpp"
#include "campaign/run/result_writer.hpp"
#include "campaign/run/shared_settle.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using run_detail::Clock;
using run_detail::ResultSink;
using run_detail::seconds_since;
using run_detail::thread_cpu_seconds;

// The dispatch benchmark (tests/bench/bench_dispatch.cpp) measures rank 0 alone: with
// DICAMP_NULL_CASES=1 nothing is computed and every case is recorded *failed* ("not
// computed"), so such a folder can never pass for results (a done row always has its file).
bool null_cases() {
  static const bool on = [] {
    const char* v = std::getenv("DICAMP_NULL_CASES");
    return v != nullptr && std::string_view(v) == "1";
  }();
  return on;
}

// The sink of the plan's fatigue, time-series and derived channels, resolved against this
// case's channels; RunError for a derived channel's term the case does not have.
ResultSink make_sink(const CampaignPlan& plan, const core::ChannelRegistry& reg,
                     const CaseSpec& spec, const std::atomic<bool>* stop) {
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
  ResultSink sink(
      plan.fatigue_channels.empty() ? std::vector<int>{} : reg.select(plan.fatigue_channels),
      plan.timeseries_channels.empty() ? std::vector<int>{} : reg.select(plan.timeseries_channels),
      std::move(derived), spec.sim.ramp_s, plan.fatigue_gate, stop);
  if (plan.record_length.converged()) {
    std::vector<std::string> names;
    for (const int i : sink.fatigue_) names.push_back(reg[i].name);
    for (const auto& d : sink.derived_) names.push_back(d.def->name);
    sink.monitor(plan.record_length, names, spec.sim.output_rate_hz);
  }
  return sink;
}

// The result file's temporary beside its final place: OutputError when it cannot be made.
void open_result(const std::string& final_path, std::optional<AtomicFile>& file,
                 std::optional<H5Writer>& h5) {
  try {
    std::error_code ec;
    fs::create_directories(fs::path(final_path).parent_path(), ec);
    if (ec)
      throw OutputError(fs::path(final_path).parent_path().string() +
                        ": cannot create the folder: " + ec.message());
    file.emplace(final_path);
    h5.emplace(file->temp_path());
  } catch (const std::exception& e) {
    throw OutputError(e.what());
  }
}

// Writes the result of a run case into place. Only the steps that reach the operating system
// (creating the temporary, writing the image, fsync and rename) are the disk's fault and stop
// the run (OutputError); an error while the result is built in memory fails this case alone,
// with its cause, and the campaign goes on (false, `out` says why).
bool write_result_file(const CampaignPlan& plan, const PlannedCase& c, const std::string& out_dir,
                       const CaseSpec& spec, core::Simulation& sim,
                       const core::SimulationSummary& s, ResultSink& sink, Clock::time_point t0,
                       CaseOutcome& out) {
  out.result_file = run_detail::result_rel(c.id);
  const std::string final_path = (fs::path(out_dir) / out.result_file).string();
  std::optional<AtomicFile> file;
  std::optional<H5Writer> h5;
  open_result(final_path, file, h5);
  try {
    run_detail::write_result(*h5, plan, c, spec, sim, s, sink, seconds_since(t0));
  } catch (const std::exception& e) {
    out.ok = false;
    out.termination = "error";
    out.error = "cannot build the result file: " + std::string(e.what());
    out.result_file.clear();
    out.wall_s = seconds_since(t0);
    return false;  // h5 and then file go: the temporary is removed
  }
  try {
    h5->close();
    file->commit(AtomicFile::DirectorySync::skip);  // the store's resume check covers the rename
    out.checksum = h5->written_checksum();  // of the bytes written, from memory: no read back
  } catch (const std::exception& e) {
    throw OutputError(e.what());  // the disk's fault, not the case's
  }
  return true;
}

// The run with its samples going to the sink, and the sink's last block closed.
core::SimulationSummary run_into(core::Simulation& sim, ResultSink& sink) {
  core::SimulationSummary s = sim.run(&sink);
  sink.finish();
  return s;
}

// Runs the case and writes its result; false when it ended early (`out` says how).
bool run_and_write(const CampaignPlan& plan, const PlannedCase& c, const std::string& out_dir,
                   const std::atomic<bool>* stop, Clock::time_point t0, CaseOutcome& out) {
  CaseSpec spec;
  PreparedCase pc;
  try {
    spec = read_planned_case(plan, c);  // from memory: no file between the plan and the solver
    pc = prepare_case(spec);
  } catch (const InputError& e) {
    out.termination = "input_error";
    out.error = e.what();
    out.wall_s = seconds_since(t0);
    return false;
  }
  core::Simulation& sim = *pc.simulation;
  share_settle(spec, sim);  // one settle per configuration in this process
  ResultSink sink = make_sink(plan, sim.channels(), spec, stop);
  const core::SimulationSummary s = run_into(sim, sink);
  out.termination = std::string(core::termination_name(s.integration.termination));
  out.ok = s.integration.termination == core::Termination::completed;
  if (!out.ok) out.error = s.integration.reason;
  return write_result_file(plan, c, out_dir, spec, sim, s, sink, t0, out);
}

}  // namespace

CaseOutcome run_planned_case(const CampaignPlan& plan, const PlannedCase& c,
                             const std::string& out_dir, const std::atomic<bool>* stop) {
  const auto t0 = Clock::now();
  CaseOutcome out;
  if (null_cases()) {
    out.termination = "not_computed";
    out.error = "DICAMP_NULL_CASES=1 (dispatch benchmark): not computed";
    return out;
  }
  try {
    if (!run_and_write(plan, c, out_dir, stop, t0, out)) return out;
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

CaseCpu case_cpu_seconds(const CampaignPlan& plan, const PlannedCase& c, double duration_s) {
  const double cpu0 = thread_cpu_seconds();
  CaseSpec spec = read_planned_case(plan, c);
  spec.sim.duration_s = std::min(spec.sim.duration_s, duration_s);
  PreparedCase pc = prepare_case(spec);
  ResultSink sink = make_sink(plan, pc.simulation->channels(), spec, nullptr);
  const core::SimulationSummary s = run_into(*pc.simulation, sink);
  return {thread_cpu_seconds() - cpu0, s.simulated_s};
}

}  // namespace dicamp::campaign
