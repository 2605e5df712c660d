// A campaign's record length (README "Record length by convergence"): every case runs its
// template's duration_s ("fixed", the default), or ends at the first block boundary where the
// damage rate of every monitored fatigue channel has converged ("converged"): the batch-means
// confidence interval of the rate [LAWKELTON00 9.5.3] narrower than `tolerance` of the mean.
// Described once (core/param.hpp), read from [campaign.record_length] by plan_read.cpp.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/name_table.hpp"
#include "core/param.hpp"

namespace dicamp::campaign {

enum class RecordMode { fixed, converged };
inline constexpr core::NameTable<RecordMode, 2> kRecordModeNames{
    {{"fixed", RecordMode::fixed}, {"converged", RecordMode::converged}}};

// Defaults for a campaign of 10,000 s sea-keeping records (probe_fatigue.toml):
// - block_s 500: a block must be long against the correlation time of the loads (wave
//   groups, roll decay: tens of seconds) for the batch means to be nearly independent
//   [LAWKELTON00 9.5.3]; 500 s holds ~60 wave encounters, and 10,000 s gives 20 blocks.
// - min_s 5000: at least kMinBatches = 10 blocks. Schmeiser's batch-size study [SCHMEISER82]
//   puts the number of batches at 10-30 for an interval that holds its stated coverage, and
//   Law and Kelton warn that sequential procedures stopping on few batches cover the mean less
//   often than stated (9.4.2). With 4 batches (min_s 800 of 200 s blocks) one of a 4-case
//   sample stopped at 800 s with 9% of its 2,000 s rate, and the sample's damage was 85% low
//   (revision 6's seeds; tests/system/test_record_length.cpp); with 10 the same sample is
//   within 14-35% at tolerance 0.6.
// - tolerance 0.1, confidence 0.95: the damage rate known to +-10% at 95%. A looser tolerance
//   stops earlier but low: a record stops when its blocks happen to hold no rare large cycle,
//   which is when its mean is low too (bench_record_length: at 0.5, 48% of the reference
//   campaign's seconds saved and its sample's damage 45-51% low). The reference campaign's
//   cases do not reach 0.1 within their 10,000 s (README "Record length by convergence").
// - sn_slope 5: the largest slope of the hotspots' curves (DNV-RP-C203's m2, EN 1993-1-9's
//   high-cycle slope): the steeper the slope, the more rare large cycles weigh and the slower
//   the rate converges, so a record converged at m = 5 is converged at m = 3 too.
inline constexpr double kMinBatches = 10.0;

struct RecordLength {
  RecordMode mode = RecordMode::fixed;
  double block_s = 500.0;
  double min_s = 5000.0;
  double tolerance = 0.1;
  double confidence = 0.95;
  double sn_slope = 5.0;
  std::string channels;  // globs over the stored fatigue and derived channels; "" all
  bool converged() const { return mode == RecordMode::converged; }
};

template <class V>
void describe(V& v, RecordLength& r) {
  v.choice({"mode",
            "fixed: every case runs duration_s; converged: it ends once its damage rate has "
            "converged (at most duration_s)"},
           r.mode, kRecordModeNames);
  v.number({"block_s", "batch length: the record is judged at multiples of it after the ramp-in",
            core::Rule::range(1.0, 1e5)},
           r.block_s);
  v.number({"min_s", "no case ends before this much record (at least 10 x block_s)",
            core::Rule::range(10.0, 1e6)},
           r.min_s);
  v.number({"tolerance",
            "stop when every monitored channel's confidence half-width / mean damage rate <= it",
            core::Rule::range_above(0.0, 1.0)},
           r.tolerance);
  v.number({"confidence", "confidence level of the batch-means interval (Student t)",
            core::Rule{.min = 0.5, .max = 1.0, .max_exclusive = true}},
           r.confidence);
  v.number({"sn_slope", "S-N slope m of the damage-equivalent rate sum(range^m) per block",
            core::Rule::range(1.0, 20.0)},
           r.sn_slope);
  v.text({"channels",
          "monitored channels (globs over the stored fatigue and derived channels; \"\": all)"},
         r.channels);
}

// A relation between the keys, as "min_s = 500: must be >= 10 x block_s = 5000 (...)", or "".
std::string record_length_problem(const RecordLength& r);

// What a converged record length adds to each case's identity: a converged case's result is
// not the fixed one's, so the two never share an id; "" for fixed (ids as before).
std::string record_length_identity(const RecordLength& r);

// The monitored channels among the stored ones (names in the result sink's order: fatigue
// channels, then derived), as indices into `stored`.
std::vector<std::size_t> monitored_channels(const RecordLength& r,
                                            const std::vector<std::string>& stored);

}  // namespace dicamp::campaign
