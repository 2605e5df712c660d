// Turning points and rainflow counting (postproc/rainflow.hpp).
//
// Reference values:
// - ASTM E1049-85 (reapproved 2011), 5.4.4 and Fig. 6 / Table 4: the history
//   -2, 1, -3, 5, -1, 3, -4, 4, -2 counts to range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5.
//   The individual (half) cycles below were traced by hand through steps 1-6 of 5.4.4; the same
//   list (ranges with means) is the documented output of public implementations of 5.4.4
//   (e.g. the qats rainflow module's docstring).
// - ASTM E1049-85 5.4.5 (repeating histories): start at the largest |value|, full cycles only.
// - Random histories are checked against two slow counters written here: the 5.4.4 text
//   implemented literally with std::vector::erase, and the four-point method, which counts the
//   same cycles per (from, to) pair (McInnes & Meehan 2008, Int. J. Fatigue 30).
// Tolerance: every comparison is exact. Both sides compute ranges and means from the same
// doubles with the same operations, so any difference is a counting difference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "postproc/rainflow.hpp"

namespace pp = dicamp::postproc;

namespace {

// Deterministic xorshift64* so that the histories are identical on every platform.
class Xorshift {
 public:
  explicit Xorshift(std::uint64_t seed) : s_(seed * 0x9E3779B97F4A7C15ull + 1) {}
  std::uint64_t next() {
    s_ ^= s_ >> 12;
    s_ ^= s_ << 25;
    s_ ^= s_ >> 27;
    return s_ * 0x2545F4914F6CDD1Dull;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  int integer(int lo, int hi) { return lo + static_cast<int>(next() % (hi - lo + 1)); }

 private:
  std::uint64_t s_;
};

enum class Kind { white, walk, integers };

// Integer-valued histories create ties (equal ranges, repeated levels, plateaus), which is
// where counting rules differ; white noise and random walks are the common cases.
std::vector<double> history(Kind kind, std::uint64_t seed, std::size_t n) {
  Xorshift rng(seed);
  std::vector<double> x(n);
  double level = 0.0;
  for (auto& v : x) {
    if (kind == Kind::white) v = rng.uniform() * 2.0 - 1.0;
    if (kind == Kind::walk) v = (level += rng.uniform() - 0.5);
    if (kind == Kind::integers) v = rng.integer(-3, 3);
  }
  return x;
}

// Peaks and valleys: equal neighbours merge, points between their neighbours go.
std::vector<double> reference_turning_points(const std::vector<double>& x) {
  std::vector<double> tp;
  for (double v : x) {
    if (!tp.empty() && v == tp.back()) continue;
    if (tp.size() >= 2 && (tp.back() - tp[tp.size() - 2]) * (v - tp.back()) > 0) {
      tp.back() = v;
      continue;
    }
    tp.push_back(v);
  }
  return tp;
}

// The documented gate semantics, one sample at a time: first sample, then the running
// extremum, confirmed when the signal retreats from it by more than the gate.
std::vector<double> reference_gated(const std::vector<double>& x, double gate) {
  std::vector<double> tp;
  double extremum = 0.0;
  int direction = 0;
  for (double v : x) {
    if (std::isnan(v)) continue;
    if (tp.empty()) {
      tp.push_back(v);
    } else if (direction == 0) {
      if (std::abs(v - tp[0]) > gate) {
        direction = v > tp[0] ? 1 : -1;
        extremum = v;
      }
    } else if (direction * (v - extremum) > 0) {
      extremum = v;
    } else if (direction * (extremum - v) > gate) {
      tp.push_back(extremum);
      direction = -direction;
      extremum = v;
    }
  }
  if (direction != 0) tp.push_back(extremum);
  return tp;
}

// ASTM E1049 5.4.4 as written: h holds the peaks and valleys not yet discarded, the first
// `read` of them have been read, s is the index of the starting point S.
std::vector<pp::Cycle> reference_astm(std::vector<double> h) {
  std::vector<pp::Cycle> out;
  std::size_t read = 0, s = 0;
  while (read < h.size()) {
    ++read;              // step 1
    while (read >= 3) {  // step 2
      const double x = std::abs(h[read - 1] - h[read - 2]);
      const double y = std::abs(h[read - 2] - h[read - 3]);
      if (x < y) break;     // step 3
      if (read - 3 == s) {  // step 5: Y contains S
        out.push_back(pp::make_cycle(h[read - 3], h[read - 2], 0.5));
        h.erase(h.begin() + static_cast<long>(read - 3));
        read -= 1;  // S is now the second point of Y, at the same index
      } else {      // step 4
        out.push_back(pp::make_cycle(h[read - 3], h[read - 2], 1.0));
        h.erase(h.begin() + static_cast<long>(read - 3), h.begin() + static_cast<long>(read - 1));
        read -= 2;
      }
    }
  }
  for (std::size_t i = s; i + 1 < h.size(); ++i)  // step 6
    out.push_back(pp::make_cycle(h[i], h[i + 1], 0.5));
  return out;
}

// Four-point method: an inner range no larger than both neighbours is a full cycle; what is
// left at the end is counted as half cycles.
std::vector<pp::Cycle> reference_four_point(const std::vector<double>& tp) {
  std::vector<double> st;
  std::vector<pp::Cycle> out;
  for (double p : tp) {
    st.push_back(p);
    while (st.size() >= 4) {
      const std::size_t n = st.size();
      const double inner = std::abs(st[n - 3] - st[n - 2]);
      if (inner > std::abs(st[n - 4] - st[n - 3]) || inner > std::abs(st[n - 2] - st[n - 1])) break;
      out.push_back(pp::make_cycle(st[n - 3], st[n - 2], 1.0));
      st.erase(st.end() - 3, st.end() - 1);
    }
  }
  for (std::size_t i = 0; i + 1 < st.size(); ++i)
    out.push_back(pp::make_cycle(st[i], st[i + 1], 0.5));
  return out;
}

// ASTM E1049 5.4.5 for a repeating block: rotate to the largest |value|, close, full cycles.
std::vector<pp::Cycle> reference_repeating(const std::vector<double>& block) {
  std::size_t start = 0;
  for (std::size_t i = 0; i < block.size(); ++i)
    if (std::abs(block[i]) > std::abs(block[start])) start = i;
  std::vector<double> rotated(block.begin() + static_cast<long>(start), block.end());
  rotated.insert(rotated.end(), block.begin(), block.begin() + static_cast<long>(start));
  rotated.push_back(block[start]);
  std::vector<double> st;
  std::vector<pp::Cycle> out;
  for (double p : reference_turning_points(rotated)) {
    st.push_back(p);
    while (st.size() >= 3) {
      const std::size_t n = st.size();
      if (std::abs(st[n - 1] - st[n - 2]) < std::abs(st[n - 2] - st[n - 3])) break;
      out.push_back(pp::make_cycle(st[n - 3], st[n - 2], 1.0));
      st.erase(st.end() - 3, st.end() - 1);
    }
  }
  return out;
}

// Counts summed per unordered (low, high) pair: a full cycle equals two half cycles.
using Merged = std::map<std::pair<double, double>, double>;
Merged merged(const std::vector<pp::Cycle>& cycles, double sign = 1.0, Merged m = {}) {
  for (const auto& c : cycles) {
    auto& v = m[{std::min(c.from, c.to), std::max(c.from, c.to)}];
    v += sign * c.count;
    if (v == 0.0) m.erase({std::min(c.from, c.to), std::max(c.from, c.to)});
  }
  return m;
}

void expect_same(const std::vector<pp::Cycle>& a, const std::vector<pp::Cycle>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].from, b[i].from) << "cycle " << i;
    EXPECT_EQ(a[i].to, b[i].to) << "cycle " << i;
    EXPECT_EQ(a[i].count, b[i].count) << "cycle " << i;
  }
}

const std::vector<double> kAstm{-2, 1, -3, 5, -1, 3, -4, 4, -2};

}  // namespace

TEST(Rainflow, AstmE1049Figure6CyclesInOrder) {
  const auto cycles = pp::count_cycles(kAstm);
  // (from, to, count, range, mean) in the order steps 1-6 produce them.
  struct Row {
    double from, to, count, range, mean;
  };
  const std::vector<Row> expected{
      {-2, 1, 0.5, 3, -0.5}, {1, -3, 0.5, 4, -1.0}, {-1, 3, 1.0, 4, 1.0}, {-3, 5, 0.5, 8, 1.0},
      {5, -4, 0.5, 9, 0.5},  {-4, 4, 0.5, 8, 0.0},  {4, -2, 0.5, 6, 1.0}};
  ASSERT_EQ(cycles.size(), expected.size());
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    EXPECT_EQ(cycles[i].from, expected[i].from) << i;
    EXPECT_EQ(cycles[i].to, expected[i].to) << i;
    EXPECT_EQ(cycles[i].count, expected[i].count) << i;
    EXPECT_EQ(cycles[i].range, expected[i].range) << i;
    EXPECT_EQ(cycles[i].mean, expected[i].mean) << i;
  }
}

TEST(Rainflow, AstmE1049Table4CountsPerRange) {
  std::map<double, double> per_range;
  for (const auto& c : pp::rainflow(kAstm)) per_range[c.range] += c.count;
  const std::map<double, double> table4{{3, 0.5}, {4, 1.5}, {6, 0.5}, {8, 1.0}, {9, 0.5}};
  EXPECT_EQ(per_range, table4);
}

TEST(Rainflow, AstmExampleFromSampledSignal) {
  // The same history sampled at unit steps with a plateau: only the turning points matter.
  std::vector<double> sampled;
  for (std::size_t i = 0; i + 1 < kAstm.size(); ++i) {
    const double step = kAstm[i + 1] > kAstm[i] ? 1.0 : -1.0;
    for (double v = kAstm[i]; v != kAstm[i + 1]; v += step) sampled.push_back(v);
    if (i == 3) sampled.push_back(kAstm[i + 1]);  // plateau at the peak 5
  }
  sampled.push_back(kAstm.back());
  EXPECT_EQ(pp::extract_turning_points(sampled), kAstm);
  expect_same(pp::rainflow(sampled), pp::count_cycles(kAstm));
}

TEST(Rainflow, RandomHistoriesMatchTheLiteralStandardAndFourPoint) {
  for (Kind kind : {Kind::white, Kind::walk, Kind::integers}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      for (std::size_t n : {10u, 11u, 57u, 1000u, 10000u}) {
        SCOPED_TRACE(::testing::Message()
                     << "kind " << static_cast<int>(kind) << " seed " << seed << " n " << n);
        const auto x = history(kind, seed, n);
        const auto tp = reference_turning_points(x);
        EXPECT_EQ(pp::extract_turning_points(x), tp);
        const auto cycles = pp::rainflow(x);
        expect_same(cycles, reference_astm(tp));
        EXPECT_EQ(merged(cycles), merged(reference_four_point(tp)));
      }
    }
  }
}

TEST(Rainflow, StoredTurningPointsCountLikeTheRawSeries) {
  for (Kind kind : {Kind::white, Kind::walk, Kind::integers}) {
    const auto x = history(kind, 42, 5000);
    const auto tp = pp::extract_turning_points(x);
    for (auto mode : {pp::ResidualMode::half_cycles, pp::ResidualMode::repeat}) {
      const auto from_tp = pp::count_cycles(tp, mode);
      expect_same(pp::count_cycles(x, mode), from_tp);
      expect_same(pp::rainflow(x, {0.0, mode}), from_tp);
    }
  }
}

TEST(Rainflow, StreamingInArbitraryChunksEqualsBatch) {
  Xorshift chunks(7);
  for (Kind kind : {Kind::white, Kind::walk, Kind::integers}) {
    for (double gate : {0.0, 0.3}) {
      for (auto mode : {pp::ResidualMode::half_cycles, pp::ResidualMode::repeat}) {
        const auto x = history(kind, 3, 10000);
        const pp::RainflowOptions options{gate, mode};
        std::vector<pp::Cycle> streamed;
        auto sink = [&](const pp::Cycle& c) { streamed.push_back(c); };
        pp::RainflowStream stream(options);
        std::size_t i = 0;
        while (i < x.size()) {
          // Chunks from 1 to 1500 samples, some pushed one sample at a time, so chunk edges
          // fall everywhere relative to the extractor's internal 512-sample blocks.
          const std::size_t len = std::min<std::size_t>(x.size() - i, 1 + chunks.next() % 1500);
          if (len % 3 == 0) {
            for (std::size_t k = 0; k < len; ++k) stream.push(x[i + k], sink);
          } else {
            stream.push(std::span<const double>(x).subspan(i, len), sink);
          }
          i += len;
        }
        stream.finish(sink);
        expect_same(streamed, pp::rainflow(x, options));
      }
    }
  }
}

TEST(Rainflow, StackRangesStrictlyDecreaseSoDepthIsBounded) {
  const auto x = history(Kind::white, 11, 100000);
  pp::RainflowCounter counter;
  std::size_t deepest = 0;
  auto ignore = [](const pp::Cycle&) {};
  for (double v : pp::extract_turning_points(x)) {
    counter.push(v, ignore);
    const auto st = counter.stack();
    deepest = std::max(deepest, st.size());
    for (std::size_t i = 2; i < st.size(); ++i)
      ASSERT_LT(std::abs(st[i] - st[i - 1]), std::abs(st[i - 1] - st[i - 2]));
  }
  // 1e5 samples of bounded noise: the nesting depth stays tiny compared with the record.
  EXPECT_LT(deepest, 64u);
}

TEST(TurningPoints, GateDropsReversalsUpToTheGateInclusive) {
  // Reversals of exactly 0.5 (2 -> 1.5) and 0.5 + 1e-9 (3 -> 2.5 - 1e-9) around gate 0.5.
  const std::vector<double> x{0, 2, 1.5, 3, 2.5 - 1e-9, 4, 0};
  EXPECT_EQ(pp::extract_turning_points(x, 0.5), (std::vector<double>{0, 3, 2.5 - 1e-9, 4, 0}));
  EXPECT_EQ(pp::extract_turning_points(x, 0.0),
            (std::vector<double>{0, 2, 1.5, 3, 2.5 - 1e-9, 4, 0}));
}

TEST(TurningPoints, FirstSampleStartsTheHistoryAndDirectionWaitsForTheGate) {
  // Samples within the gate of the first one do not fix the direction.
  EXPECT_EQ(pp::extract_turning_points(std::vector<double>{1, 0.8, 1.2, 3, 2}, 0.5),
            (std::vector<double>{1, 3, 2}));
  EXPECT_EQ(pp::extract_turning_points(std::vector<double>{1, 1.2, 0.9}, 0.5),
            (std::vector<double>{1}));
  EXPECT_EQ(pp::extract_turning_points(std::vector<double>{}, 0.0), (std::vector<double>{}));
  EXPECT_EQ(pp::extract_turning_points(std::vector<double>{4, 4, 4}, 0.0),
            (std::vector<double>{4}));
}

TEST(TurningPoints, PlateausCollapseAndNanIsSkipped) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pp::extract_turning_points(std::vector<double>{nan, 0, 1, 1, 1, nan, 0, 0, 2}),
            (std::vector<double>{0, 1, 0, 2}));
}

TEST(TurningPoints, NanInsideLongBlocksIsSkippedOnBothPaths) {
  // Long enough for the block loops (gate 0 shortcut and gated scan), NaN at block edges too.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto clean = history(Kind::white, 9, 3000);
  std::vector<double> dirty;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (i % 511 == 0 || i % 97 == 5) dirty.push_back(nan);
    dirty.push_back(clean[i]);
  }
  for (double gate : {0.0, 0.2}) {
    EXPECT_EQ(pp::extract_turning_points(dirty, gate), pp::extract_turning_points(clean, gate));
  }
}

TEST(TurningPoints, GatedExtractionMatchesTheOneStageReference) {
  // The extractor gates the gate-0 turning points instead of the samples; the result must be
  // the same as the literal per-sample definition.
  for (Kind kind : {Kind::white, Kind::walk, Kind::integers}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      for (double gate : {0.0, 0.05, 0.3, 1.0, 2.5}) {
        const auto x = history(kind, seed, 4000);
        EXPECT_EQ(pp::extract_turning_points(x, gate), reference_gated(x, gate))
            << "kind " << static_cast<int>(kind) << " seed " << seed << " gate " << gate;
      }
    }
  }
}

TEST(TurningPoints, EveryCountedRangeExceedsTheGate) {
  for (double gate : {0.1, 0.5, 1.0}) {
    const auto x = history(Kind::walk, 5, 20000);
    const auto tp = pp::extract_turning_points(x, gate);
    for (std::size_t i = 1; i < tp.size(); ++i) ASSERT_GT(std::abs(tp[i] - tp[i - 1]), gate);
    for (const auto& c : pp::rainflow(x, {gate, pp::ResidualMode::half_cycles}))
      ASSERT_GT(c.range, gate);
  }
}

TEST(Rainflow, RepeatModeGivesFullCyclesOnlyAndTheSteadyStateBlockCount) {
  for (Kind kind : {Kind::white, Kind::walk, Kind::integers}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      for (std::size_t n : {2u, 10u, 33u, 500u, 3000u}) {
        SCOPED_TRACE(::testing::Message()
                     << "kind " << static_cast<int>(kind) << " seed " << seed << " n " << n);
        const auto block = history(kind, seed, n);
        const auto closed = pp::count_cycles(block, pp::ResidualMode::repeat);
        for (const auto& c : closed) ASSERT_EQ(c.count, 1.0);

        // Identity: with half cycles, counting the block twice minus counting it once leaves
        // exactly one steady-state block, which is what repeat mode reports.
        std::vector<double> twice(block);
        twice.insert(twice.end(), block.begin(), block.end());
        const auto once_half = pp::count_cycles(block);
        const auto twice_half = pp::count_cycles(twice);
        EXPECT_EQ(merged(closed), merged(once_half, -1.0, merged(twice_half)));

        EXPECT_EQ(merged(closed), merged(reference_repeating(block)));
        // Two blocks closed on themselves are two steady-state blocks.
        EXPECT_EQ(merged(pp::count_cycles(twice, pp::ResidualMode::repeat)),
                  merged(closed, 1.0, merged(closed)));
      }
    }
  }
}

TEST(Rainflow, RepeatModeOnTheAstmExample) {
  // By 5.4.5 the repeated block starts at 5: 5 -1 3 -4 4 -2 1 -3 5 (the -2 where the block
  // meets itself is one valley). Hand count: (-1,3) closes at -4, (-2,1) at -3, (4,-3) and
  // then (5,-4) at the final 5: four full cycles, ranges 4, 3, 7, 9.
  const auto closed = pp::count_cycles(kAstm, pp::ResidualMode::repeat);
  EXPECT_EQ(merged(closed), (Merged{{{-1, 3}, 1}, {{-2, 1}, 1}, {{-3, 4}, 1}, {{-4, 5}, 1}}));
  EXPECT_EQ(merged(closed), merged(reference_repeating(kAstm)));
}

TEST(Rainflow, ConstantAmplitudeCountsOneCyclePerPeriodInBothModes) {
  std::vector<double> x;
  for (int i = 0; i < 1000; ++i) {
    x.push_back(-1.0);
    x.push_back(1.0);
  }
  // ASTM 5.4.4 counts a constant-amplitude record starting at an extreme as half cycles:
  // 1999 ranges of 2, each one half cycle.
  double half_total = 0;
  for (const auto& c : pp::count_cycles(x)) {
    EXPECT_EQ(c.range, 2.0);
    half_total += c.count;
  }
  EXPECT_EQ(half_total, 999.5);
  // Repeated, the 1000 periods are 1000 full cycles.
  const auto closed = pp::count_cycles(x, pp::ResidualMode::repeat);
  EXPECT_EQ(merged(closed), (Merged{{{-1.0, 1.0}, 1000.0}}));
}

TEST(Rainflow, ValidateRejectsNegativeOrNonFiniteGate) {
  EXPECT_FALSE(pp::validate(pp::RainflowOptions{}).has_value());
  EXPECT_EQ(pp::validate(pp::RainflowOptions{-1.0}).value_or(""),
            "rainflow.gate = -1: must be finite and >= 0");
  EXPECT_TRUE(pp::validate(pp::RainflowOptions{std::numeric_limits<double>::quiet_NaN()}));
  EXPECT_THROW(pp::TurningPointExtractor(-0.5), std::invalid_argument);
}
