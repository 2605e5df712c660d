#include "campaign/run/record_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dicamp::campaign::run_detail {

RecordMonitor::RecordMonitor(const RecordLength& r, const std::vector<std::string>& stored,
                             double rate_hz)
    : settings_(r),
      rate_hz_(rate_hz),
      // Whole samples: a block ends on a sample, the same one whatever the case's t values.
      block_samples_(std::max<std::int64_t>(1, std::llround(r.block_s * rate_hz))),
      min_samples_(std::llround(r.min_s * rate_hz)),
      slot_(stored.size(), -1) {
  for (const std::size_t k : monitored_channels(r, stored)) {
    slot_[k] = static_cast<int>(channels_.size());
    names_.push_back(stored[k]);
    channels_.emplace_back(r.sn_slope);
  }
  verdict_.worst_relative_half_width = std::numeric_limits<double>::infinity();
}

void RecordMonitor::on_point(std::size_t k, double point) {
  if (const int s = slot_[k]; s >= 0) channels_[static_cast<std::size_t>(s)].push(point);
}

bool RecordMonitor::on_sample(std::int64_t index) {
  last_index_ = index;
  if (ended_ || index == 0 || index % block_samples_ != 0) return false;
  for (auto& c : channels_) c.end_block();
  if (index >= min_samples_) judge();
  return ended_;
}

// Every monitored channel's interval at this boundary; the record ends when the widest is
// within the tolerance. A channel without a single cycle in any block (a probe never loaded)
// has nothing to estimate and does not hold the record (relative_half_width 0). A case that has
// none of the monitored channels (another case of the campaign has them) runs to max_s.
void RecordMonitor::judge() {
  if (channels_.empty()) return;
  double worst = 0.0;
  std::string worst_name;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto ci = postproc::batch_means(channels_[i].blocks(), settings_.confidence);
    const double rel = ci.relative_half_width();
    if (worst_name.empty() || rel > worst) {
      worst = rel;
      worst_name = names_[i];
    }
  }
  verdict_.blocks = static_cast<int>(channels_[0].blocks().size());
  verdict_.worst_relative_half_width = worst;
  verdict_.worst_channel = worst_name;
  verdict_.judged_at_s.push_back(static_cast<double>(last_index_) / rate_hz_);
  verdict_.worst_history.push_back(worst);
  if (worst <= settings_.tolerance) ended_ = verdict_.converged = true;
}

}  // namespace dicamp::campaign::run_detail
