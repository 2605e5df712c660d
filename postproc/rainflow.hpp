// Turning points and rainflow cycle counting to ASTM E1049-85 (reapproved 2011), section 5.4.4,
// both streaming so that memory does not grow with the record length.
//
// Pipeline: samples -> TurningPointExtractor -> RainflowCounter -> sink(const Cycle&).
// The sink is any callable taking `const Cycle&` (a lambda, a CycleMatrixSink, ...). It is a
// template parameter rather than a std::function so that counting into matrix bins inlines into
// the counting loop: the 1e8 samples/s target leaves a few tens of clock cycles per sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace dicamp::postproc {

// One rainflow cycle or half cycle, in the units of the counted signal.
struct Cycle {
  double range;  // |to - from|
  double mean;   // (from + to) / 2
  double count;  // 1.0 for a closed cycle, 0.5 for a half cycle of the residual
  double from;   // the turning point the (half) cycle starts at
  double to;     // the turning point it reverses at
};

inline Cycle make_cycle(double from, double to, double count) {
  return Cycle{std::abs(to - from), 0.5 * (from + to), count, from, to};
}

// What to do with the residual (the turning points that never close into a full cycle).
enum class ResidualMode {
  // ASTM E1049 5.4.4: every residual range is one half cycle (steps 5 and 6 of the standard).
  half_cycles,
  // The record is one block of a history that repeats indefinitely: the residual is closed as
  // the block would be in steady state (ASTM E1049 5.4.5: start the residual at its largest
  // |value|, count full cycles only). The result is full cycles only, and it equals
  // count(block twice) - count(block once) with half_cycles, counts merged per (from, to).
  repeat,
  // rfcnt's further residue methods [RFCNT] (postproc/rainflow_methods.hpp: count_residue):
  discard,          // the residue is not counted
  full_cycles,      // every residual range is one full cycle
  clormann_seeger,  // HCM's memory rule on the residue [CLORMANN85]; the rest uncounted
  din45667,         // range pairs of the residue's rising and falling ranges [DIN45667]
};

// The cycles a mode other than half_cycles and repeat makes of a residue (its turning points
// in order): count_residue of rainflow_methods.hpp without indices.
std::vector<Cycle> residue_cycles(std::span<const double> residue, ResidualMode mode);

struct RainflowOptions {
  // Hysteresis gate, in signal units (>= 0). A reversal is accepted only when the signal
  // retreats from the running extremum by strictly more than `gate`, so reversals of size
  // <= gate are discarded. With gate = 0 every strict reversal is kept and plateaus collapse to
  // one point. Every counted cycle then has range > gate.
  double gate = 0.0;
  ResidualMode residual = ResidualMode::half_cycles;
};

std::optional<std::string> validate(const RainflowOptions& options);

// Streaming turning-point (peak/valley) extraction with a hysteresis gate.
//
// The first sample is always the first turning point (the start of the history). The direction
// is fixed by the first later sample that departs from it by more than `gate`. From then on the
// extractor tracks the running extremum and emits it when the signal retreats from it by more
// than `gate`. finish() emits the last extremum (the end of the history) and resets the object.
// NaN samples are skipped. Memory is constant: O(1) state plus fixed stack buffers per push.
//
// With gate > 0 the work is done in two stages: first every strict reversal (gate 0), then the
// gate over those points only. The result is the same as gating the samples directly, because
// every running extremum and every retreat beyond the gate is reached at a strict reversal;
// it is cheaper because the gate-0 test needs no state carried from sample to sample.
//
// `out` is called with each turning point (a double) or, if it accepts a
// std::span<const double>, with blocks of at most kBlock consecutive turning points: the fast
// path, which lets the consumer keep its own state in registers across a block.
class TurningPointExtractor {
 public:
  static constexpr std::size_t kBlock = 512;

  // Throws std::invalid_argument for a gate that validate(RainflowOptions) would reject.
  explicit TurningPointExtractor(double gate = 0.0);

  template <class Out>
  void push(double sample, Out&& out) {
    push(std::span<const double>(&sample, 1), out);
  }

  template <class Out>
  void push(std::span<const double> samples, Out&& out);

  template <class Out>
  void finish(Out&& out);

  void reset();
  double gate() const { return gate_; }

 private:
  struct Stage {
    double first = 0.0;      // first accepted input, already emitted
    double extremum = 0.0;   // running max (rising) or min (falling), not yet emitted
    double direction = 0.0;  // +1 rising, -1 falling, 0 until the first departure > gate
    bool started = false;
  };

  // Runs `count` inputs through one stage and writes the turning points it confirms to `out`
  // (at most `count` of them); returns how many.
  static std::size_t run(Stage& stage, double gate, const double* in, std::size_t count,
                         double* out);
  // The per-sample loop without a data-dependent branch.
  static std::size_t scan(Stage& stage, double gate, const double* in, std::size_t count,
                          double* out);
  // Gate 0 shortcut: with no plateau, input i-1 is a turning point exactly when the
  // differences before and after it change sign. Returns false, with the stage untouched, if
  // the block has a zero or NaN difference.
  static bool scan_no_gate(Stage& stage, const double* in, std::size_t count, double* out,
                           std::size_t& n);
  // Both stages over one block; `scratch` holds the gate-0 points. Returns the count in `out`.
  std::size_t process(const double* in, std::size_t count, double* scratch, double* out);
  // The extrema still pending in both stages (at most 2), then a reset.
  std::size_t flush(double* out);

  template <class Out>
  static void deliver(Out& out, const double* points, std::size_t n);

  double gate_;
  Stage raw_;    // gate 0: every strict reversal
  Stage gated_;  // gate_ over raw_'s turning points; unused when gate_ == 0
};

// Streaming three-point rainflow counter of ASTM E1049 5.4.4 over turning points.
//
// The stack holds the points not yet discarded; its ranges strictly decrease from bottom to
// top, so its depth is bounded by the number of distinct nested ranges, not by the record
// length. In repeat mode the points the standard would count as leading half cycles are kept
// (their ranges strictly increase, so they are bounded the same way) for closing at finish().
// Points that do not reverse (equal to or beyond the last point in the same direction) replace
// the top of the stack, so a raw series gives the same cycles as its turning points.
// Input values must not be NaN (the extractor drops them).
class RainflowCounter {
 public:
  explicit RainflowCounter(ResidualMode mode = ResidualMode::half_cycles);

  template <class Sink>
  void push(double point, Sink&& sink);

  template <class Sink>
  void push(std::span<const double> points, Sink&& sink);

  // Emits the residual as the mode says and resets the counter for a new record.
  template <class Sink>
  void finish(Sink&& sink);

  void reset();
  ResidualMode mode() const { return mode_; }
  // The points still on the stack (the converging part of the residual).
  std::span<const double> stack() const { return {stack_.data(), size_}; }

 private:
  // A block closed on itself: no point is a history start, so no half cycles (ASTM 5.4.5).
  struct Periodic {};
  explicit RainflowCounter(Periodic);

  template <class Sink>
  void start_point_rule(Sink& sink);
  void grow();
  // Repeat mode: the full cycles that close when head_ + stack repeats.
  std::vector<Cycle> close_repeating_residual() const;
  // The other modes: head_ + stack as the mode says.
  std::vector<Cycle> close_residual() const;

  ResidualMode mode_;
  bool periodic_ = false;
  std::vector<double> stack_;  // storage; the live part is [0, size_)
  std::size_t size_ = 0;
  std::vector<double> head_;  // modes but half_cycles: leading points discarded by step 5
};

// Extractor and counter chained: samples in, cycles out.
class RainflowStream {
 public:
  // Throws std::invalid_argument for options that validate() rejects.
  explicit RainflowStream(const RainflowOptions& options = {});

  template <class Sink>
  void push(std::span<const double> samples, Sink&& sink) {
    extractor_.push(samples, to_counter(sink));
  }
  template <class Sink>
  void push(double sample, Sink&& sink) {
    extractor_.push(sample, to_counter(sink));
  }
  template <class Sink>
  void finish(Sink&& sink) {
    extractor_.finish(to_counter(sink));
    counter_.finish(sink);
  }

 private:
  // Blocks of turning points straight into the counter (the extractor's fast path).
  template <class Sink>
  auto to_counter(Sink& sink) {
    return [this, &sink](std::span<const double> points) { counter_.push(points, sink); };
  }

  TurningPointExtractor extractor_;
  RainflowCounter counter_;
};

// Batch helpers over a whole record.
std::vector<double> extract_turning_points(std::span<const double> samples, double gate = 0.0);
// `points` may be turning points or a raw series (same result for gate 0).
std::vector<Cycle> count_cycles(std::span<const double> points,
                                ResidualMode mode = ResidualMode::half_cycles);
// Extraction with options.gate, then counting.
std::vector<Cycle> rainflow(std::span<const double> samples, const RainflowOptions& options = {});

// ---- implementation of the templates ---------------------------------------------------------

template <class Out>
void TurningPointExtractor::deliver(Out& out, const double* points, std::size_t n) {
  if constexpr (std::is_invocable_v<Out&, std::span<const double>>) {
    if (n > 0) out(std::span<const double>(points, n));
  } else {
    for (std::size_t k = 0; k < n; ++k) out(points[k]);
  }
}

template <class Out>
void TurningPointExtractor::push(std::span<const double> samples, Out&& out) {
  double scratch[kBlock];
  double points[kBlock];
  for (std::size_t i = 0; i < samples.size(); i += kBlock) {
    const std::size_t count = std::min(kBlock, samples.size() - i);
    deliver(out, points, process(samples.data() + i, count, scratch, points));
  }
}

template <class Out>
void TurningPointExtractor::finish(Out&& out) {
  double points[2];
  deliver(out, points, flush(points));
}

template <class Sink>
void RainflowCounter::start_point_rule(Sink& sink) {
  double* s = stack_.data();
  if (mode_ == ResidualMode::half_cycles) {
    sink(make_cycle(s[0], s[1], 0.5));
  } else if (head_.size() >= 2 && head_[head_.size() - 2] == s[0]) {
    // The kept head would read a, b, a: (b, a) is enclosed by the ranges on both sides, so
    // it is a full cycle of the repeated history whatever comes later, and the four-point
    // method closes it too (so the residue is the four-point residue). Closing it now keeps
    // the head strictly diverging, hence bounded (a constant-amplitude record would
    // otherwise keep every point).
    sink(make_cycle(head_.back(), s[0], 1.0));
    head_.pop_back();
  } else {
    head_.push_back(s[0]);
  }
  s[0] = s[1];
  s[1] = s[2];
}

template <class Sink>
void RainflowCounter::push(std::span<const double> points, Sink&& sink) {
  // Stack size and storage live in locals for the whole span; only the rare paths (growth,
  // the start-point rule) go through the members.
  std::size_t n = size_;
  std::size_t capacity = stack_.size();
  double* s = stack_.data();
  for (const double point : points) {
    if (n >= 2 && (point - s[n - 1]) * (s[n - 1] - s[n - 2]) >= 0.0) {
      s[n - 1] = point;  // not a reversal: the last point moves on
    } else if (n == 1 && point == s[0]) {
      continue;
    } else {
      if (n == capacity) [[unlikely]] {
        grow();
        capacity = stack_.size();
        s = stack_.data();
      }
      s[n++] = point;
    }
    // ASTM E1049 5.4.4 steps 2-5: X is the newest range, Y the one before it.
    while (n >= 3) {
      const double x = std::abs(s[n - 1] - s[n - 2]);
      const double y = std::abs(s[n - 2] - s[n - 3]);
      if (x < y) break;
      if (n == 3 && !periodic_) [[unlikely]] {
        // Y contains the starting point S (the bottom of the stack).
        start_point_rule(sink);
        n = 2;
      } else {
        sink(make_cycle(s[n - 3], s[n - 2], 1.0));
        s[n - 3] = s[n - 1];
        n -= 2;
      }
    }
  }
  size_ = n;
}

template <class Sink>
void RainflowCounter::push(double point, Sink&& sink) {
  push(std::span<const double>(&point, 1), sink);
}

template <class Sink>
void RainflowCounter::finish(Sink&& sink) {
  if (mode_ == ResidualMode::half_cycles) {
    // Step 6: each range not yet counted is one half cycle.
    for (std::size_t i = 0; i + 1 < size_; ++i) sink(make_cycle(stack_[i], stack_[i + 1], 0.5));
  } else if (mode_ == ResidualMode::repeat) {
    for (const Cycle& c : close_repeating_residual()) sink(c);
  } else {
    for (const Cycle& c : close_residual()) sink(c);
  }
  reset();
}

}  // namespace dicamp::postproc
