// The record-length monitor of one case (campaign.record_length, mode = "converged"): fed the
// turning points of the stored fatigue and derived channels as the case runs, it cuts the
// record after the ramp-in into blocks of block_s and, at each block boundary from min_s on,
// asks of every monitored channel whether its damage rate has converged: the batch-means
// interval [LAWKELTON00 9.5.3] of the blocks' damage-equivalent sums (postproc::BlockDamage)
// no wider than `tolerance` of their mean. The first boundary where all have ends the record.
//
// The decision reads only the case's own samples, counted from the ramp's end: results do not
// depend on threads, order or resume, and the record kept is a prefix of the fixed-length one
// (the integration up to the stop is the same integration).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "campaign/plan/record_length.hpp"
#include "postproc/batch_means.hpp"

namespace dicamp::campaign::run_detail {

struct RecordVerdict {
  int blocks = 0;                          // blocks at the last judged boundary
  double worst_relative_half_width = 0.0;  // there (inf: none judged yet)
  std::string worst_channel;               // the channel it belongs to
  bool converged = false;                  // the record ended on convergence
  // Every judged boundary: its record time (s) and the widest relative half-width there.
  std::vector<double> judged_at_s, worst_history;
};

class RecordMonitor {
 public:
  // `stored`: the sink's channel names (fatigue, then derived); `rate_hz` the output rate.
  RecordMonitor(const RecordLength& r, const std::vector<std::string>& stored, double rate_hz);
  // A turning point of stored channel k (channels not monitored are ignored).
  void on_point(std::size_t k, double point);
  // After the turning points of record sample `index` (0 = the first sample after the ramp-in):
  // true when the record ends with this sample.
  bool on_sample(std::int64_t index);
  bool ended() const { return ended_; }
  // The counted record's length, samples 0 .. the last one taken (s).
  double record_s() const { return static_cast<double>(last_index_) / rate_hz_; }
  const RecordVerdict& verdict() const { return verdict_; }
  const RecordLength& settings() const { return settings_; }

 private:
  void judge();
  RecordLength settings_;
  double rate_hz_;
  std::int64_t block_samples_, min_samples_;
  std::vector<int> slot_;  // per stored channel: index into channels_, -1 not monitored
  std::vector<std::string> names_;
  std::vector<postproc::BlockDamage> channels_;
  std::int64_t last_index_ = 0;
  bool ended_ = false;
  RecordVerdict verdict_;
};

}  // namespace dicamp::campaign::run_detail
