// Rainflow counting by method and residue mode, with sample indices
// (postproc/rainflow_methods.hpp; the fast ASTM counter's new residue modes in rainflow.hpp).
//
// Hand examples (each traced by hand below):
// - ASTM E1049 [ASTME1049] Fig. 6: -2, 1, -3, 5, -1, 3, -4, 4, -2: full (-1, 3); half cycles of
//   ranges 3, 4, 8, 9, 8, 6 (test_rainflow.cpp traces 5.4.4 step by step). The four-point
//   method closes the same (-1, 3) and leaves the residue -2, 1, -3, 5, -4, 4, -2, whose
//   ranges are those half cycles: "4-point equals ASTM" (the residue counted as half cycles).
// - HCM [CLORMANN85] on 0, 5, -3, 5.5, -2: 5.5 reaches back across 5 -> -3 (|5.5 + 3| >= 8),
//   and 5 is only a candidate for the first-loading memory, so (5, -3) closes; the four-point
//   method does not close it (-3 lies below the start 0) and leaves all five points; the
//   Clormann-Seeger residue rule closes it there (B C < 0, |5.5| >= |5| >= |-3|).
// - DIN 45667 range pairs on rfcnt's example [RFCNT] (test RFC_res_DIN45667, its values made
//   exact in binary): 4.5, 6, 4, 7, 3, 9, 5, 8, 6.5 has ranges +1.5 -2 +3 -4 +6 -4 +3 -1.5;
//   ranked rising 6 3 3 1.5 and falling 4 4 2 1.5; pairs count 4, 3, 2, 1.5.
// - repeat on the ASTM residue: rotated to 5: 5 -4 4 -2 1 -3 5 closes (-2, 1), (4, -3), then
//   (5, -4): full ranges 3, 7, 9.
// Slow references (written here, literal): ASTM 5.4.4 with vector erase; four-point by global
// search for any closable quadruple until none is left (the closed set does not depend on the
// order for distinct values); HCM by the FORTRAN flow with its 1-based IZ/IR counters; the
// residue modes by plain loops (DIN 45667 by repeated selection of the largest unused ranges).
// Tolerance: exact (same doubles, same operations).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "postproc/rainflow.hpp"
#include "postproc/rainflow_methods.hpp"

namespace pp = dicamp::postproc;
using pp::CountingMethod;
using pp::ResidualMode;

namespace {

using Key = std::tuple<double, double, double>;  // from, to, count

std::vector<Key> keys(const std::vector<pp::IndexedCycle>& cycles) {
  std::vector<Key> k;
  for (const auto& c : cycles) k.emplace_back(c.cycle.from, c.cycle.to, c.cycle.count);
  std::sort(k.begin(), k.end());
  return k;
}

std::vector<Key> keys(const std::vector<pp::Cycle>& cycles) {
  std::vector<Key> k;
  for (const auto& c : cycles) k.emplace_back(c.from, c.to, c.count);
  std::sort(k.begin(), k.end());
  return k;
}

// Ranges with counts, sorted: for comparisons where from/to order may differ.
std::vector<std::pair<double, double>> ranges(const std::vector<Key>& k) {
  std::vector<std::pair<double, double>> r;
  for (const auto& [f, t, n] : k) r.emplace_back(std::abs(t - f), n);
  std::sort(r.begin(), r.end());
  return r;
}

std::vector<pp::IndexedPoint> indexed(const std::vector<double>& v) {
  std::vector<pp::IndexedPoint> p;
  for (std::size_t i = 0; i < v.size(); ++i) p.push_back({v[i], i});
  return p;
}

std::vector<Key> count(const std::vector<double>& points, CountingMethod m, ResidualMode r) {
  std::vector<pp::IndexedCycle> out;
  pp::MethodCounter c(m, r);
  const pp::IndexedSink sink = [&](const pp::IndexedCycle& x) { out.push_back(x); };
  for (const auto& p : indexed(points)) c.push(p, sink);
  c.finish(sink);
  return keys(out);
}

const std::vector<double> kAstm{-2, 1, -3, 5, -1, 3, -4, 4, -2};
const std::vector<double> kHcm{0, 5, -3, 5.5, -2};

std::vector<Key> halves_of(const std::vector<double>& r) {
  std::vector<Key> k;
  for (std::size_t i = 0; i + 1 < r.size(); ++i) k.emplace_back(r[i], r[i + 1], 0.5);
  return k;
}

std::vector<Key> sorted(std::vector<Key> k) {
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

TEST(RainflowMethods, EveryMethodOnTheAstmExample) {
  std::vector<Key> expected = halves_of({-2, 1, -3, 5, -4, 4, -2});
  expected.emplace_back(-1, 3, 1.0);
  // ASTM's half cycles come from the start-point rule and step 6, four-point and HCM's from
  // the residue: the same (from, to) pairs.
  for (auto m : {CountingMethod::astm, CountingMethod::four_point, CountingMethod::hcm})
    EXPECT_EQ(count(kAstm, m, ResidualMode::half_cycles), sorted(expected)) << int(m);
}

TEST(RainflowMethods, HcmClosesAcrossTheCandidateWhereFourPointDoesNot) {
  EXPECT_EQ(count(kHcm, CountingMethod::hcm, ResidualMode::half_cycles),
            sorted({{5, -3, 1.0}, {0, 5.5, 0.5}, {5.5, -2, 0.5}}));
  EXPECT_EQ(count(kHcm, CountingMethod::four_point, ResidualMode::half_cycles),
            sorted(halves_of(kHcm)));
  // The Clormann-Seeger residue rule gives the four-point residue HCM's cycle (the rest of
  // the residue uncounted).
  EXPECT_EQ(count(kHcm, CountingMethod::four_point, ResidualMode::clormann_seeger),
            sorted({{5, -3, 1.0}}));
}

TEST(RainflowMethods, EveryResidueModeOnAHandExample) {
  const auto fp = [](ResidualMode r) { return count(kAstm, CountingMethod::four_point, r); };
  const std::vector<Key> closed{{-1, 3, 1.0}};
  EXPECT_EQ(fp(ResidualMode::discard), closed);
  std::vector<Key> full = closed;
  for (auto [f, t, n] : halves_of({-2, 1, -3, 5, -4, 4, -2})) full.emplace_back(f, t, 1.0);
  EXPECT_EQ(fp(ResidualMode::full_cycles), sorted(full));
  EXPECT_EQ(fp(ResidualMode::repeat),
            sorted({{-1, 3, 1.0}, {-2, 1, 1.0}, {4, -3, 1.0}, {5, -4, 1.0}}));
  // No quadruple of this residue passes the Clormann-Seeger test (|D| >= |B| >= |C| fails).
  EXPECT_EQ(fp(ResidualMode::clormann_seeger), closed);
  // DIN 45667 on the residue: rising 8 (-3, 5), 8 (-4, 4), 3; falling 9, 6, 4: pairs count
  // 8 (-3, 5: the earlier of the two 8s is ranked first), 6 (4, -2), 3 (-2, 1).
  EXPECT_EQ(fp(ResidualMode::din45667),
            sorted({{-1, 3, 1.0}, {-3, 5, 1.0}, {4, -2, 1.0}, {-2, 1, 1.0}}));
  const std::vector<double> din{4.5, 6, 4, 7, 3, 9, 5, 8, 6.5};
  EXPECT_EQ(count(din, CountingMethod::four_point, ResidualMode::din45667),
            sorted({{7, 3, 1.0}, {4, 7, 1.0}, {6, 4, 1.0}, {4.5, 6, 1.0}}));
  // The same residue through the ASTM method (head + stack): the same cycles per mode.
  for (auto r : {ResidualMode::discard, ResidualMode::full_cycles, ResidualMode::repeat,
                 ResidualMode::clormann_seeger, ResidualMode::din45667})
    EXPECT_EQ(count(kAstm, CountingMethod::astm, r), fp(r)) << int(r);
}

// ---- slow references --------------------------------------------------------------------------

namespace {

std::uint64_t g_state;
double uniform() {
  g_state ^= g_state >> 12, g_state ^= g_state << 25, g_state ^= g_state >> 27;
  return static_cast<double>((g_state * 0x2545F4914F6CDD1Dull) >> 11) * 0x1.0p-53;
}

// Alternating turning points with distinct values (white noise, reversals only).
std::vector<double> random_points(std::uint64_t seed, std::size_t n, double offset) {
  g_state = seed * 0x9E3779B97F4A7C15ull + 7;
  std::vector<double> x{uniform() * 2 - 1 + offset};
  while (x.size() < n) {
    const double v = uniform() * 2 - 1 + offset;
    if (x.size() >= 2 && (v - x.back()) * (x.back() - x[x.size() - 2]) >= 0) continue;
    if (v == x.back()) continue;
    x.push_back(v);
  }
  return x;
}

std::vector<Key> ref_astm(std::vector<double> s) {
  // 5.4.4, literally: read the next point; X the newest range, Y the one before; X < Y: read
  // on; Y holding S: half cycle, discard S; else count Y, discard its two points.
  std::vector<Key> out;
  std::vector<double> stack;
  for (double p : s) {
    stack.push_back(p);
    while (stack.size() >= 3) {
      const std::size_t n = stack.size();
      if (std::abs(stack[n - 1] - stack[n - 2]) < std::abs(stack[n - 2] - stack[n - 3])) break;
      if (n == 3) {
        out.emplace_back(stack[0], stack[1], 0.5);
        stack.erase(stack.begin());
      } else {
        out.emplace_back(stack[n - 3], stack[n - 2], 1.0);
        stack.erase(stack.begin() + static_cast<long>(n) - 3,
                    stack.begin() + static_cast<long>(n) - 1);
      }
    }
  }
  for (std::size_t i = 0; i + 1 < stack.size(); ++i) out.emplace_back(stack[i], stack[i + 1], 0.5);
  return sorted(out);
}

// Returns the closed cycles; `residue` gets what is left.
std::vector<Key> ref_four_point(std::vector<double> s, std::vector<double>& residue) {
  std::vector<Key> out;
  for (bool found = true; found;) {
    found = false;
    for (std::size_t i = 0; i + 3 < s.size() && !found; ++i) {
      const double lo = std::min(s[i], s[i + 3]), hi = std::max(s[i], s[i + 3]);
      if (std::min(s[i + 1], s[i + 2]) >= lo && std::max(s[i + 1], s[i + 2]) <= hi) {
        out.emplace_back(s[i + 1], s[i + 2], 1.0);
        s.erase(s.begin() + static_cast<long>(i) + 1, s.begin() + static_cast<long>(i) + 3);
        found = true;
      }
    }
  }
  residue = s;
  return out;
}

std::vector<Key> ref_hcm(const std::vector<double>& points, std::vector<double>& residue) {
  // RAINFLOW (Clormann & Seeger), 1-based: st(1..iz) the stack, st(1..ir-1) the memory.
  std::vector<double> st(points.size() + 2);
  std::vector<Key> out;
  int iz = 0, ir = 1;
  for (double k : points) {
    if (iz == 0) {
      st[1] = k, iz = 1, ir = 2;
      continue;
    }
  again:
    if (iz > ir) {
      if (std::abs(k - st[iz]) >= std::abs(st[iz] - st[iz - 1])) {
        out.emplace_back(st[iz - 1], st[iz], 1.0);
        iz -= 2;
        goto again;
      }
    } else if (iz == ir) {
      if ((k - st[iz]) * st[iz] >= 0) {
        --iz;
        goto again;
      }
      if (std::abs(k) > std::abs(st[iz])) ++ir;
    }
    st[++iz] = k;
  }
  residue.assign(st.begin() + 1, st.begin() + 1 + iz);
  return out;
}

// The residue modes written again, plainly (repeat: the fast ASTM counter's own 5.4.5 closure
// is its independent check, FourPointEqualsAstmWithHalfCyclesAndRepeat).
std::vector<Key> ref_residue(std::vector<double> r, ResidualMode mode) {
  std::vector<Key> out;
  const double n = mode == ResidualMode::full_cycles ? 1.0 : 0.5;
  if (mode == ResidualMode::half_cycles || mode == ResidualMode::full_cycles)
    for (std::size_t i = 0; i + 1 < r.size(); ++i) out.emplace_back(r[i], r[i + 1], n);
  if (mode == ResidualMode::clormann_seeger) {
    std::size_t i = 0;
    while (i + 3 < r.size()) {
      const double b = r[i + 1], c = r[i + 2], d = r[i + 3];
      if (b * c < 0 && std::abs(d) >= std::abs(b) && std::abs(b) >= std::abs(c)) {
        out.emplace_back(b, c, 1.0);
        r.erase(r.begin() + static_cast<long>(i) + 1, r.begin() + static_cast<long>(i) + 3);
      } else {
        ++i;
      }
    }
  }
  if (mode == ResidualMode::din45667) {
    // Repeatedly the largest unused rising and falling ranges (the earliest among equals).
    std::vector<bool> used(r.size(), false);
    const auto largest = [&](bool rising) {
      long best = -1;
      for (std::size_t k = 0; k + 1 < r.size(); ++k)
        if (!used[k] && (r[k + 1] > r[k]) == rising &&
            (best < 0 || std::abs(r[k + 1] - r[k]) > std::abs(r[best + 1] - r[best])))
          best = static_cast<long>(k);
      return best;
    };
    for (long up = largest(true), down = largest(false); up >= 0 && down >= 0;
         up = largest(true), down = largest(false)) {
      used[up] = used[down] = true;
      const double su = r[up + 1] - r[up], sd = r[down] - r[down + 1];
      const long k = su < sd ? up : sd < su ? down : std::min(up, down);
      out.emplace_back(r[k], r[k + 1], 1.0);
    }
  }
  return out;
}

std::vector<Key> with_residue(std::vector<Key> closed, const std::vector<double>& r,
                              ResidualMode mode) {
  if (mode == ResidualMode::repeat) {
    for (const auto& c : pp::residue_cycles(r, mode)) closed.emplace_back(c.from, c.to, c.count);
  } else {
    for (const auto& k : ref_residue(r, mode)) closed.push_back(k);
  }
  return sorted(closed);
}

}  // namespace

TEST(RainflowMethods, EveryMethodAndResidueModeAgainstTheSlowReferences) {
  const ResidualMode modes[] = {ResidualMode::half_cycles,     ResidualMode::full_cycles,
                                ResidualMode::discard,         ResidualMode::repeat,
                                ResidualMode::clormann_seeger, ResidualMode::din45667};
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    // Offsets move the zero HCM measures its memory from.
    const auto x = random_points(seed, 2 + seed % 60, seed % 3 == 0 ? 0.0 : 0.4);
    EXPECT_EQ(count(x, CountingMethod::astm, ResidualMode::half_cycles), ref_astm(x)) << seed;
    std::vector<double> r4, rh;
    const auto closed4 = ref_four_point(x, r4);
    const auto closedh = ref_hcm(x, rh);
    for (auto mode : modes) {
      EXPECT_EQ(count(x, CountingMethod::four_point, mode), with_residue(closed4, r4, mode))
          << seed;
      EXPECT_EQ(count(x, CountingMethod::hcm, mode), with_residue(closedh, rh, mode)) << seed;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 1800);
}

TEST(RainflowMethods, FourPointEqualsAstmWithHalfCyclesAndRepeat) {
  // The standard's 5.4.4 half cycles are the four-point residue's ranges, and for a repeated
  // history (5.4.5) both close everything into the same full cycles.
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const auto x = random_points(seed, 2 + seed % 80, 0.0);
    for (auto mode : {ResidualMode::half_cycles, ResidualMode::repeat})
      EXPECT_EQ(ranges(count(x, CountingMethod::four_point, mode)),
                ranges(keys(pp::count_cycles(x, mode))))
          << seed;
  }
}

TEST(RainflowMethods, FastAstmCounterGivesTheSameCyclesInEveryResidueMode) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const auto x = random_points(seed, 2 + seed % 70, 0.0);
    for (auto mode : {ResidualMode::half_cycles, ResidualMode::discard, ResidualMode::full_cycles,
                      ResidualMode::clormann_seeger, ResidualMode::din45667})
      EXPECT_EQ(keys(pp::count_cycles(x, mode)), count(x, CountingMethod::astm, mode)) << seed;
  }
}

TEST(RainflowMethods, IndicesPointAtTheReversals) {
  // Samples with plateaus, NaNs and small wiggles; with and without a gate.
  g_state = 99;
  std::vector<double> x;
  for (int i = 0; i < 5000; ++i) {
    const double v = std::round((uniform() * 2 - 1) * 8) / 2;
    x.push_back(v);
    if (i % 7 == 0) x.push_back(v);  // plateau
    if (i % 97 == 0) x.push_back(std::nan(""));
  }
  for (double gate : {0.0, 0.75, 2.0}) {
    pp::IndexedTurningPoints tp(gate);
    std::vector<pp::IndexedPoint> points;
    tp.push(std::span(x).first(2000), 0, points);
    tp.push(std::span(x).subspan(2000), 2000, points);
    tp.finish(points);
    const auto values = pp::extract_turning_points(x, gate);
    ASSERT_EQ(points.size(), values.size()) << gate;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(points[i].value, values[i]);
      EXPECT_EQ(x[points[i].index], values[i]);
      if (i == 0) continue;
      EXPECT_GT(points[i].index, points[i - 1].index);
      // A plateau's extremum is its first sample.
      EXPECT_NE(x[points[i].index - 1], values[i]);
    }
    for (auto m : {CountingMethod::astm, CountingMethod::four_point, CountingMethod::hcm}) {
      const auto cycles = pp::rainflow_indexed(x, {gate, m, ResidualMode::half_cycles});
      for (const auto& c : cycles) {
        EXPECT_EQ(x[c.from_index], c.cycle.from);
        EXPECT_EQ(x[c.to_index], c.cycle.to);
      }
      if (m == CountingMethod::astm) {
        EXPECT_EQ(keys(cycles), keys(pp::rainflow(x, {gate, ResidualMode::half_cycles})));
      }
    }
  }
}
