#include "postproc/rainflow.hpp"

#include <stdexcept>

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
  first_ = 0.0;
  extremum_ = 0.0;
  direction_ = 0.0;
  started_ = false;
}

RainflowCounter::RainflowCounter(ResidualMode mode) : mode_(mode), stack_(kInitialStack) {}

RainflowCounter::RainflowCounter(Periodic)
    : mode_(ResidualMode::repeat), periodic_(true), stack_(kInitialStack) {}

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
