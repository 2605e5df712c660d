// Rainflow counting by method, with the sample index of every cycle's reversals: ASTM E1049
// 5.4.4 three-point counting [ASTME1049], the four-point method (DIN 45667 / FVA guideline, as
// in rfcnt [RFCNT]) and the hysteresis counting method HCM of Clormann and Seeger
// [CLORMANN85]; each with any ResidualMode. The general path: rainflow.hpp's RainflowCounter
// is the fast one (ASTM, no indices) and gives the same cycles.
//
// Input: turning points with their sample indices (IndexedTurningPoints extracts them from
// samples with the gate of rainflow.hpp, plateaus at their first sample).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "postproc/rainflow.hpp"

namespace dicamp::postproc {

enum class CountingMethod {
  astm,        // 5.4.4: a range Y closes when the next one X >= Y; Y holding the start: half cycle
  four_point,  // B-C closes when min(A,D) <= B, C <= max(A,D)
  // Clormann-Seeger HCM: three-point closing plus the material memory of the first loading
  // from zero (residue points grow in |value|): the signal is a stress or strain about its
  // unloaded zero.
  hcm,
};

struct IndexedPoint {
  double value;
  std::size_t index;  // sample index in the record
};

struct IndexedCycle {
  Cycle cycle;
  std::size_t from_index, to_index;  // samples of cycle.from and cycle.to
};

using IndexedSink = std::function<void(const IndexedCycle&)>;

// The turning points of TurningPointExtractor, with their sample indices (a plain per-sample
// state machine: the same points, about 3x slower than the extractor's fast path).
class IndexedTurningPoints {
 public:
  explicit IndexedTurningPoints(double gate = 0.0);
  // `first_index` is the sample index of samples[0].
  void push(std::span<const double> samples, std::size_t first_index,
            std::vector<IndexedPoint>& out);
  void finish(std::vector<IndexedPoint>& out);

 private:
  double gate_;
  bool started_ = false;
  double first_ = 0.0, direction_ = 0.0;
  IndexedPoint extremum_{0.0, 0};
};

// Streaming counter over turning points (alternating reversals). Memory: the residue, bounded
// by the number of distinct nested ranges as for RainflowCounter.
class MethodCounter {
 public:
  MethodCounter(CountingMethod method, ResidualMode mode);
  void push(const IndexedPoint& p, const IndexedSink& sink);
  // The residue as `mode` says, then a reset.
  void finish(const IndexedSink& sink);
  // The points not closed so far (for ASTM with half_cycles: the stack only).
  std::vector<IndexedPoint> residue() const;

 private:
  void push_astm(const IndexedPoint& p, const IndexedSink& sink);
  void push_four_point(const IndexedPoint& p, const IndexedSink& sink);
  void push_hcm(const IndexedPoint& p, const IndexedSink& sink);

  CountingMethod method_;
  ResidualMode mode_;
  std::vector<IndexedPoint> stack_;
  std::vector<IndexedPoint> head_;  // ASTM, modes other than half_cycles: the start-point rule's
  std::size_t memory_ = 0;          // HCM: stack_[0, memory_) is the first-loading memory
};

// What each residue mode makes of a residue (a sequence of turning points):
//   half_cycles      every range a half cycle (ASTM 5.4.4 step 6)
//   full_cycles      every range a full cycle
//   discard          nothing
//   repeat           the residue closed on itself (ASTM 5.4.5: started at its largest |value|,
//                    four-point counted, the last range a full cycle): full cycles only
//   clormann_seeger  four consecutive points A B C D with B C < 0 and |D| >= |B| >= |C| close
//                    B-C as a full cycle (the HCM memory rule applied to the residue); the rest
//                    is left uncounted, as rfcnt does
//   din45667         range pairs: rising and falling ranges each ranked by size, the k-th of each
//                    paired and the smaller (on a tie the earlier) counted as a full cycle
void count_residue(std::span<const IndexedPoint> residue, ResidualMode mode,
                   const IndexedSink& sink);

struct MethodOptions {
  double gate = 0.0;
  CountingMethod method = CountingMethod::astm;
  ResidualMode residual = ResidualMode::half_cycles;
};

// Samples in, indexed cycles out (batch helper over IndexedTurningPoints and MethodCounter).
std::vector<IndexedCycle> rainflow_indexed(std::span<const double> samples,
                                           const MethodOptions& options = {});

}  // namespace dicamp::postproc
