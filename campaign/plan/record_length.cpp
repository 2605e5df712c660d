#include "campaign/plan/record_length.hpp"

#include "core/channels.hpp"
#include "core/number_text.hpp"

namespace dicamp::campaign {

std::string record_length_problem(const RecordLength& r) {
  if (r.min_s < kMinBatches * r.block_s)
    return "min_s = " + core::number_text(r.min_s) +
           ": must be >= " + core::number_text(kMinBatches) +
           " x block_s = " + core::number_text(kMinBatches * r.block_s) +
           " (batch means need ~10 batches for the interval to hold)";
  return "";
}

std::string record_length_identity(const RecordLength& r) {
  if (!r.converged()) return "";
  return "record_length=converged block_s=" + core::number_text(r.block_s) +
         " min_s=" + core::number_text(r.min_s) + " tolerance=" + core::number_text(r.tolerance) +
         " confidence=" + core::number_text(r.confidence) +
         " sn_slope=" + core::number_text(r.sn_slope) + " channels=" + r.channels + "\n";
}

std::vector<std::size_t> monitored_channels(const RecordLength& r,
                                            const std::vector<std::string>& stored) {
  core::ChannelRegistry reg;
  for (const auto& n : stored) reg.add(n, "1");
  std::vector<std::size_t> out;
  for (const int i : reg.select(r.channels)) out.push_back(static_cast<std::size_t>(i));
  return out;
}

}  // namespace dicamp::campaign
