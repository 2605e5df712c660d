// The result of one case: the sink that collects turning points and time series while the case
// runs, and the writer of its HDF5 result file (campaign/io/result_schema.hpp, README "HDF5
// layout") with its content digest.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "campaign/run/record_monitor.hpp"
#include "core/simulation.hpp"
#include "postproc/rainflow.hpp"

namespace dicamp::campaign {

struct CampaignPlan;
struct PlannedCase;
struct CaseSpec;
struct DerivedChannel;
class H5Writer;
class H5Reader;

namespace run_detail {

class ResultSink : public core::ChannelSink {
 public:
  // A derived channel resolved against the registry: value = offset + sum factor * v[index].
  struct Derived {
    const DerivedChannel* def;
    std::vector<std::pair<std::size_t, double>> terms;
  };

  ResultSink(std::vector<int> fatigue, std::vector<int> series, std::vector<Derived> derived,
             double ramp_s, double gate, const std::atomic<bool>* stop);
  // Throws CaseCancelled when *stop becomes true.
  void on_sample(double t, std::span<const double> v) override;
  // With a record monitor: true once the record has converged; the samples the integration's
  // last step still gives are not part of the record (ignored).
  bool stop_requested() const override { return record_ended_; }
  void finish();
  // A converged record length (campaign.record_length): `names` the stored channels in this
  // sink's order (fatigue, then derived).
  void monitor(const RecordLength& r, const std::vector<std::string>& names, double rate_hz);

  std::vector<int> fatigue_, series_;
  std::vector<Derived> derived_;
  double ramp_s_;
  const std::atomic<bool>* stop_;
  std::vector<postproc::TurningPointExtractor> extractors_;
  std::vector<std::vector<double>> tp_;
  std::vector<double> times_;
  std::vector<std::vector<double>> series_values_;
  std::int64_t samples_ = 0, fatigue_samples_ = 0;
  std::optional<RecordMonitor> monitor_;
  bool record_ended_ = false;
};

// Fills the result file in memory (HDF5's core driver: nothing reaches the disk before
// close()), so an error here is the case's (a name HDF5 refuses, a value it cannot store),
// never the disk's.
void write_result(H5Writer& file, const CampaignPlan& plan, const PlannedCase& c,
                  const CaseSpec& spec, core::Simulation& sim, const core::SimulationSummary& s,
                  ResultSink& sink, double wall_s);

// The content digest of a result file, recomputed from what it holds; throws on any unreadable
// part. digest_text is how the root attribute `content_digest` spells it.
std::uint64_t content_digest(const H5Reader& r);
std::string digest_text(std::uint64_t d);

// The result file of a case, relative to the output folder (result_schema::result_file_rel),
// and its path.
std::string result_rel(const std::string& id);
std::string result_path(const std::string& out, const std::string& id);

}  // namespace run_detail
}  // namespace dicamp::campaign
