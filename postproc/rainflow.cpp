#include "postproc/rainflow.hpp"

#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "postproc/validation.hpp"

namespace dicamp::postproc {
namespace {

// Deep enough for any stationary record seen in practice; the stack grows if needed.
constexpr std::size_t kInitialStack = 64;

}  // namespace

std::optional<std::string> validate(const RainflowOptions& options) {
  if (!(options.gate >= 0.0) || !std::isfinite(options.gate))
    return field_error("rainflow.gate", options.gate, "must be finite and >= 0");
  return std::nullopt;
}

TurningPointExtractor::TurningPointExtractor(double gate) : gate_(gate) {
  if (auto error = validate(RainflowOptions{gate, ResidualMode::half_cycles}))
    throw std::invalid_argument(*error);
}

void TurningPointExtractor::reset() {
  raw_ = Stage{};
  gated_ = Stage{};
}

std::size_t TurningPointExtractor::process(const double* in, std::size_t count, double* scratch,
                                           double* out) {
  if (gate_ == 0.0) return run(raw_, 0.0, in, count, out);
  const std::size_t n = run(raw_, 0.0, in, count, scratch);
  return run(gated_, gate_, scratch, n, out);
}

std::size_t TurningPointExtractor::flush(double* out) {
  // The raw stage's pending extremum is the end of the history; with a gate it still has to
  // pass through the gated stage, whose own pending extremum then ends the output.
  double raw_end[1];
  const std::size_t n_raw = raw_.direction != 0.0 ? (raw_end[0] = raw_.extremum, 1) : 0;
  std::size_t n = 0;
  if (gate_ == 0.0) {
    if (n_raw == 1) out[n++] = raw_end[0];
  } else {
    n = run(gated_, gate_, raw_end, n_raw, out);
    if (gated_.direction != 0.0) out[n++] = gated_.extremum;
  }
  reset();
  return n;
}

std::size_t TurningPointExtractor::run(Stage& stage, double gate, const double* in,
                                       std::size_t count, double* out) {
  std::size_t i = 0, n = 0;
  for (; i < count && stage.direction == 0.0; ++i) {
    const double x = in[i];
    if (std::isnan(x)) continue;
    if (!stage.started) {
      stage.started = true;
      stage.first = x;
      out[n++] = x;
    } else if (x - stage.first > gate) {
      stage.direction = 1.0;
      stage.extremum = x;
    } else if (stage.first - x > gate) {
      stage.direction = -1.0;
      stage.extremum = x;
    }
  }
  if (i == count) return n;
  std::size_t k = 0;
  if (gate != 0.0 || !scan_no_gate(stage, in + i, count - i, out + n, k))
    k = scan(stage, gate, in + i, count - i, out + n);
  return n + k;
}

std::size_t TurningPointExtractor::scan(Stage& stage, double gate, const double* in,
                                        std::size_t count, double* out) {
  // d > 0 extends the running extremum, -d > gate is a confirmed reversal, NaN gives neither.
  // White noise makes two samples in three a turning point, so a branch on "is this a
  // reversal" would mispredict constantly: the candidate is stored unconditionally and the
  // write cursor advances only on a reversal.
  std::size_t n = 0;
#if defined(__SSE2__)
  // Explicit masks, because g++ turns the equivalent ternaries below into branches. Negating
  // the difference is exact, so d is the same number in both versions.
  const __m128d minus_gate = _mm_set_sd(-gate);
  const __m128d zero = _mm_setzero_pd();
  const __m128d sign = _mm_set_sd(-0.0);
  __m128d e = _mm_set_sd(stage.extremum);
  __m128d flip = stage.direction > 0.0 ? zero : sign;  // d = (x - e) ^ flip
  for (std::size_t i = 0; i < count; ++i) {
    const __m128d x = _mm_load_sd(in + i);
    const __m128d d = _mm_xor_pd(_mm_sub_sd(x, e), flip);
    const __m128d reversal = _mm_cmplt_sd(d, minus_gate);
    const __m128d take = _mm_or_pd(reversal, _mm_cmpgt_sd(d, zero));
    _mm_store_sd(out + n, e);
    n += static_cast<std::size_t>(_mm_movemask_pd(reversal) & 1);
    e = _mm_or_pd(_mm_and_pd(take, x), _mm_andnot_pd(take, e));
    flip = _mm_xor_pd(flip, _mm_and_pd(reversal, sign));
  }
  stage.extremum = _mm_cvtsd_f64(e);
  stage.direction = (_mm_movemask_pd(flip) & 1) ? -1.0 : 1.0;
#else
  double direction = stage.direction, extremum = stage.extremum;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = in[i];
    const double d = direction * (x - extremum);
    const bool reversal = -d > gate;
    out[n] = extremum;
    n += reversal;
    extremum = (reversal | (d > 0.0)) ? x : extremum;
    direction = reversal ? -direction : direction;
  }
  stage.extremum = extremum;
  stage.direction = direction;
#endif
  return n;
}

bool TurningPointExtractor::scan_no_gate(Stage& stage, const double* in, std::size_t count,
                                         double* out, std::size_t& n) {
  // With gate 0 the running extremum always equals the last input, and the direction is the
  // sign of the last non-zero difference.
  double previous = stage.extremum;
  bool previous_falling = stage.direction < 0.0;
  bool degenerate = false;
  std::size_t k = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = in[i];
    const double d = x - previous;
    const bool falling = d < 0.0;
    degenerate |= !(falling | (d > 0.0));
    out[k] = previous;
    k += falling ^ previous_falling;
    previous_falling = falling;
    previous = x;
  }
  if (degenerate) return false;
  n = k;
  stage.extremum = previous;
  stage.direction = previous_falling ? -1.0 : 1.0;
  return true;
}

RainflowCounter::RainflowCounter(ResidualMode mode) : mode_(mode), stack_(kInitialStack) {}

RainflowCounter::RainflowCounter(Periodic)
    : mode_(ResidualMode::repeat), periodic_(true), stack_(kInitialStack) {}

void RainflowCounter::grow() { stack_.resize(2 * stack_.size()); }

void RainflowCounter::reset() {
  size_ = 0;
  head_.clear();
}

std::vector<Cycle> RainflowCounter::close_repeating_residual() const {
  // The whole residual: the leading points step 5 discarded, then the stack.
  std::vector<double> residual(head_);
  residual.insert(residual.end(), stack_.begin(), stack_.begin() + static_cast<long>(size_));
  std::vector<Cycle> cycles;
  if (residual.size() < 2) return cycles;

  // ASTM E1049 5.4.5: start the repeating sequence at its largest |value| and end it there
  // again. That point is a global extreme, so it never sits inside a closed range and the
  // sequence closes completely into full cycles. The counter drops the points that stop
  // being reversals where the end of the residual meets its start.
  std::size_t start = 0;
  for (std::size_t i = 1; i < residual.size(); ++i)
    if (std::abs(residual[i]) > std::abs(residual[start])) start = i;
  RainflowCounter periodic{Periodic{}};
  auto collect = [&](const Cycle& c) { cycles.push_back(c); };
  for (std::size_t k = 0; k <= residual.size(); ++k)
    periodic.push(residual[(start + k) % residual.size()], collect);
  return cycles;
}

std::vector<Cycle> RainflowCounter::close_residual() const {
  std::vector<double> residual(head_);
  residual.insert(residual.end(), stack_.begin(), stack_.begin() + static_cast<long>(size_));
  return residue_cycles(residual, mode_);
}

RainflowStream::RainflowStream(const RainflowOptions& options)
    : extractor_(options.gate), counter_(options.residual) {}

std::vector<double> extract_turning_points(std::span<const double> samples, double gate) {
  std::vector<double> points;
  TurningPointExtractor extractor(gate);
  auto append = [&](double tp) { points.push_back(tp); };
  extractor.push(samples, append);
  extractor.finish(append);
  return points;
}

std::vector<Cycle> count_cycles(std::span<const double> points, ResidualMode mode) {
  std::vector<Cycle> cycles;
  RainflowCounter counter(mode);
  auto append = [&](const Cycle& c) { cycles.push_back(c); };
  counter.push(points, append);
  counter.finish(append);
  return cycles;
}

std::vector<Cycle> rainflow(std::span<const double> samples, const RainflowOptions& options) {
  std::vector<Cycle> cycles;
  RainflowStream stream(options);
  auto append = [&](const Cycle& c) { cycles.push_back(c); };
  stream.push(samples, append);
  stream.finish(append);
  return cycles;
}

}  // namespace dicamp::postproc
