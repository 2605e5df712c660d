#include "postproc/rainflow_methods.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dicamp::postproc {
namespace {

IndexedCycle make_indexed(const IndexedPoint& from, const IndexedPoint& to, double count) {
  return {make_cycle(from.value, to.value, count), from.index, to.index};
}

void each_range(std::span<const IndexedPoint> r, double count, const IndexedSink& sink) {
  for (std::size_t i = 0; i + 1 < r.size(); ++i) sink(make_indexed(r[i], r[i + 1], count));
}

// ASTM 5.4.5 for a residue that repeats: start at the largest |value| (a global extreme of
// the residue, so it never lies inside a closed range), close the sequence on itself, count
// four-point; what remains is extreme, opposite extreme, extreme: one more full cycle.
void count_repeated(std::span<const IndexedPoint> r, const IndexedSink& sink) {
  if (r.size() < 2) return;
  std::size_t start = 0;
  for (std::size_t i = 1; i < r.size(); ++i)
    if (std::abs(r[i].value) > std::abs(r[start].value)) start = i;
  std::vector<IndexedPoint> s;
  for (std::size_t k = 0; k <= r.size(); ++k) {
    const IndexedPoint& p = r[(start + k) % r.size()];
    // Where the end meets the start, points stop being reversals: the last one moves on.
    if (!s.empty() && p.value == s.back().value) continue;
    if (s.size() >= 2 && (p.value - s.back().value) * (s.back().value - s[s.size() - 2].value) >= 0)
      s.back() = p;
    else
      s.push_back(p);
    while (s.size() >= 4) {
      const std::size_t n = s.size();
      const double lo = std::min(s[n - 4].value, s[n - 1].value);
      const double hi = std::max(s[n - 4].value, s[n - 1].value);
      if (std::min(s[n - 3].value, s[n - 2].value) < lo ||
          std::max(s[n - 3].value, s[n - 2].value) > hi)
        break;
      sink(make_indexed(s[n - 3], s[n - 2], 1.0));
      s[n - 3] = s[n - 1];
      s.resize(n - 2);
    }
  }
  if (s.size() >= 2) sink(make_indexed(s[0], s[1], s.size() == 3 ? 1.0 : 0.5));
  if (s.size() > 3) each_range(std::span(s).subspan(1), 0.5, sink);
}

void count_clormann_seeger(std::span<const IndexedPoint> residue, const IndexedSink& sink) {
  std::vector<IndexedPoint> r(residue.begin(), residue.end());
  for (std::size_t i = 0; i + 3 < r.size();) {
    const double b = r[i + 1].value, c = r[i + 2].value, d = r[i + 3].value;
    if (b * c < 0.0 && std::abs(d) >= std::abs(b) && std::abs(b) >= std::abs(c)) {
      sink(make_indexed(r[i + 1], r[i + 2], 1.0));
      r.erase(r.begin() + static_cast<long>(i) + 1, r.begin() + static_cast<long>(i) + 3);
    } else {
      ++i;
    }
  }
}

void count_din45667(std::span<const IndexedPoint> r, const IndexedSink& sink) {
  std::vector<std::size_t> rising, falling;  // range k: r[k] -> r[k + 1]
  for (std::size_t k = 0; k + 1 < r.size(); ++k)
    (r[k + 1].value > r[k].value ? rising : falling).push_back(k);
  const auto size = [&](std::size_t k) { return std::abs(r[k + 1].value - r[k].value); };
  const auto larger = [&](std::size_t a, std::size_t b) { return size(a) > size(b); };
  std::stable_sort(rising.begin(), rising.end(), larger);  // ties keep time order
  std::stable_sort(falling.begin(), falling.end(), larger);
  for (std::size_t i = 0; i < std::min(rising.size(), falling.size()); ++i) {
    const std::size_t a = rising[i], b = falling[i];
    const std::size_t k = size(a) < size(b) ? a : size(b) < size(a) ? b : std::min(a, b);
    sink(make_indexed(r[k], r[k + 1], 1.0));
  }
}

}  // namespace

void count_residue(std::span<const IndexedPoint> residue, ResidualMode mode,
                   const IndexedSink& sink) {
  switch (mode) {
    case ResidualMode::half_cycles:
      return each_range(residue, 0.5, sink);
    case ResidualMode::full_cycles:
      return each_range(residue, 1.0, sink);
    case ResidualMode::discard:
      return;
    case ResidualMode::repeat:
      return count_repeated(residue, sink);
    case ResidualMode::clormann_seeger:
      return count_clormann_seeger(residue, sink);
    case ResidualMode::din45667:
      return count_din45667(residue, sink);
  }
}

std::vector<Cycle> residue_cycles(std::span<const double> residue, ResidualMode mode) {
  std::vector<IndexedPoint> r;
  for (std::size_t i = 0; i < residue.size(); ++i) r.push_back({residue[i], i});
  std::vector<Cycle> out;
  count_residue(r, mode, [&](const IndexedCycle& c) { out.push_back(c.cycle); });
  return out;
}

// ---- turning points with indices ----------------------------------------------------------

IndexedTurningPoints::IndexedTurningPoints(double gate) : gate_(gate) {
  if (auto error = validate(RainflowOptions{gate, ResidualMode::half_cycles}))
    throw std::invalid_argument(*error);
}

void IndexedTurningPoints::push(std::span<const double> samples, std::size_t first_index,
                                std::vector<IndexedPoint>& out) {
  // TurningPointExtractor's rules, one sample at a time: a reversal is a retreat by more than
  // the gate from the running extremum, which moves only on a strictly further sample (so a
  // plateau's extremum is its first sample).
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double x = samples[i];
    if (std::isnan(x)) continue;
    const std::size_t at = first_index + i;
    if (!started_) {
      started_ = true;
      first_ = x;
      out.push_back({x, at});
    } else if (direction_ == 0.0) {
      if (x - first_ > gate_) direction_ = 1.0, extremum_ = {x, at};
      if (first_ - x > gate_) direction_ = -1.0, extremum_ = {x, at};
    } else {
      const double d = direction_ * (x - extremum_.value);
      if (d > 0.0) {
        extremum_ = {x, at};
      } else if (-d > gate_) {
        out.push_back(extremum_);
        extremum_ = {x, at};
        direction_ = -direction_;
      }
    }
  }
}

void IndexedTurningPoints::finish(std::vector<IndexedPoint>& out) {
  if (direction_ != 0.0) out.push_back(extremum_);
  started_ = false;
  direction_ = 0.0;
}

// ---- counting -------------------------------------------------------------------------------

MethodCounter::MethodCounter(CountingMethod method, ResidualMode mode)
    : method_(method), mode_(mode) {}

void MethodCounter::push(const IndexedPoint& p, const IndexedSink& sink) {
  if (method_ == CountingMethod::astm) return push_astm(p, sink);
  if (method_ == CountingMethod::four_point) return push_four_point(p, sink);
  push_hcm(p, sink);
}

void MethodCounter::push_astm(const IndexedPoint& p, const IndexedSink& sink) {
  std::vector<IndexedPoint>& s = stack_;
  s.push_back(p);
  while (s.size() >= 3) {
    const std::size_t n = s.size();
    const double x = std::abs(s[n - 1].value - s[n - 2].value);
    const double y = std::abs(s[n - 2].value - s[n - 3].value);
    if (x < y) break;
    if (n == 3) {
      // Y holds the start point: a half cycle, or (other modes) the start moves to the head,
      // where a, b, a closes b-a as the four-point method would (RainflowCounter's rule).
      if (mode_ == ResidualMode::half_cycles) {
        sink(make_indexed(s[0], s[1], 0.5));
      } else if (head_.size() >= 2 && head_[head_.size() - 2].value == s[0].value) {
        sink(make_indexed(head_.back(), s[0], 1.0));
        head_.pop_back();
      } else {
        head_.push_back(s[0]);
      }
      s.erase(s.begin());
    } else {
      sink(make_indexed(s[n - 3], s[n - 2], 1.0));
      s[n - 3] = s[n - 1];
      s.resize(n - 2);
    }
  }
}

void MethodCounter::push_four_point(const IndexedPoint& p, const IndexedSink& sink) {
  std::vector<IndexedPoint>& s = stack_;
  s.push_back(p);
  while (s.size() >= 4) {
    const std::size_t n = s.size();
    const double lo = std::min(s[n - 4].value, s[n - 1].value);
    const double hi = std::max(s[n - 4].value, s[n - 1].value);
    const double b = s[n - 3].value, c = s[n - 2].value;
    if (std::min(b, c) < lo || std::max(b, c) > hi) break;
    sink(make_indexed(s[n - 3], s[n - 2], 1.0));
    s[n - 3] = s[n - 1];
    s.resize(n - 2);
  }
}

void MethodCounter::push_hcm(const IndexedPoint& k, const IndexedSink& sink) {
  // Clormann-Seeger's flow (their FORTRAN RAINFLOW, as rfcnt transcribes it): stack_[0,
  // memory_) lies on the first-loading curve; the point after it is a candidate for it.
  std::vector<IndexedPoint>& s = stack_;
  if (s.empty()) {
    s.push_back(k);
    memory_ = 1;
    return;
  }
  while (true) {
    const std::size_t n = s.size();
    if (n >= memory_ + 2) {
      // A closable range I-J: it closes when K reaches back across it (memory rule 1).
      const IndexedPoint &i = s[n - 2], &j = s[n - 1];
      if (std::abs(k.value - j.value) < std::abs(j.value - i.value)) break;
      sink(make_indexed(i, j, 1.0));
      s.resize(n - 2);
    } else if (n == memory_ + 1) {
      const IndexedPoint& j = s[n - 1];
      if ((k.value - j.value) * j.value >= 0.0) {
        // K goes on beyond the candidate, away from zero: the candidate is forgotten (rule 3).
        s.pop_back();
        continue;
      }
      // K beyond the candidate's |value| on the other side: the candidate joins the memory.
      if (std::abs(k.value) > std::abs(j.value)) ++memory_;
      break;
    } else {
      break;
    }
  }
  s.push_back(k);
}

std::vector<IndexedPoint> MethodCounter::residue() const {
  std::vector<IndexedPoint> r(head_);
  r.insert(r.end(), stack_.begin(), stack_.end());
  return r;
}

void MethodCounter::finish(const IndexedSink& sink) {
  count_residue(residue(), mode_, sink);
  stack_.clear();
  head_.clear();
  memory_ = 0;
}

std::vector<IndexedCycle> rainflow_indexed(std::span<const double> samples,
                                           const MethodOptions& options) {
  IndexedTurningPoints tp(options.gate);
  std::vector<IndexedPoint> points;
  tp.push(samples, 0, points);
  tp.finish(points);
  std::vector<IndexedCycle> out;
  const IndexedSink sink = [&](const IndexedCycle& c) { out.push_back(c); };
  MethodCounter counter(options.method, options.residual);
  for (const IndexedPoint& p : points) counter.push(p, sink);
  counter.finish(sink);
  return out;
}

}  // namespace dicamp::postproc
