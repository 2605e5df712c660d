#include "core/ship_motion.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace dicamp::core {

HarmonicSource::HarmonicSource(std::vector<Harmonic> harmonics, double node_interval)
    : harmonics_(std::move(harmonics)) {
  for (const auto& h : harmonics_) {
    we_.push_back(h.omega_e);
    FillComponent a{};
    for (int c = 0; c < kMotionChannels; ++c) {
      a.re[c] = h.amp[c].real();
      a.im[c] = h.amp[c].imag();
    }
    a.we = {h.omega_e, h.omega_e};
    a.we2 = {h.omega_e * h.omega_e, h.omega_e * h.omega_e};
    fill_.push_back(a);
  }
  if (node_interval > 0.0) {
    h_ = node_interval;
    return;
  }
  // Highest |we| among components that matter for any channel's acceleration (>= 1e-3 of the
  // largest contribution): the tail beyond carries no acceleration worth resolving.
  std::array<double, kMotionChannels> peak{};
  for (const auto& h : harmonics_)
    for (int c = 0; c < kMotionChannels; ++c)
      peak[c] = std::max(peak[c], std::abs(h.amp[c]) * h.omega_e * h.omega_e);
  double we_max = 0.0;
  for (const auto& h : harmonics_)
    for (int c = 0; c < kMotionChannels; ++c)
      if (peak[c] > 0 && std::abs(h.amp[c]) * h.omega_e * h.omega_e >= 1e-3 * peak[c])
        we_max = std::max(we_max, std::abs(h.omega_e));
  // At most 0.3 s: the tail beyond we_max still moves with the table, and at 0.3 s its error
  // stays near 1e-6 of each channel's standard deviation where encounter frequencies fold down
  // (following-quartering seas; Synthesis.TableEvaluatorMatchesDirectSum: 1.3e-6 at 120 deg and
  // 15 kn, 1.1e-5 at 0.5 s).
  h_ = we_max > 0 ? std::min(0.3, 0.5 / we_max) : 0.3;
}

namespace {
// Two doubles per operation (GCC/Clang vector extension): lane-wise IEEE arithmetic, the same
// operations in the same order per lane as scalar code, so every sum is bit for bit the scalar
// one. Loads through memcpy: no alignment assumed.
typedef double Lanes2 __attribute__((vector_size(16)));
Lanes2 load2(const double* p) {
  Lanes2 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
}  // namespace

void HarmonicSource::fill_nodes(std::int64_t first, int count, MotionNode* out) const {
  const std::size_t n = we_.size();
  // Phasors e^{i we t} at the first node, exact; then rotated by e^{i we h} per node. Each is
  // held twice (one per lane), so the loop over the components needs no broadcasts.
  thread_local std::vector<Lanes2> pr, pi, rr, ri;
  pr.resize(n);
  pi.resize(n);
  rr.resize(n);
  ri.resize(n);
  const double t0 = static_cast<double>(first) * h_;
  for (std::size_t i = 0; i < n; ++i) {
    const double c0 = std::cos(we_[i] * t0), s0 = std::sin(we_[i] * t0);
    const double c1 = std::cos(we_[i] * h_), s1 = std::sin(we_[i] * h_);
    pr[i] = Lanes2{c0, c0};
    pi[i] = Lanes2{s0, s0};
    rr[i] = Lanes2{c1, c1};
    ri[i] = Lanes2{s1, s1};
  }
  constexpr int kPairs = kLanes / 2;
  for (int k = 0; k < count; ++k) {
    // Per channel: q = sum Re(a p), qd = -sum we Im(a p), qdd = -sum we^2 Re(a p), summed over
    // the components in order; then each phasor turns on to the next node.
    Lanes2 q[kPairs] = {}, qd[kPairs] = {}, qdd[kPairs] = {};
    for (std::size_t i = 0; i < n; ++i) {
      const FillComponent& a = fill_[i];
      const Lanes2 p_r = pr[i], p_i = pi[i];
      const Lanes2 w = load2(a.we.data()), w2 = load2(a.we2.data());
      for (int c = 0; c < kPairs; ++c) {
        const Lanes2 ar = load2(&a.re[2 * c]), ai = load2(&a.im[2 * c]);
        const Lanes2 xr = ar * p_r - ai * p_i;
        const Lanes2 xi = ar * p_i + ai * p_r;
        q[c] += xr;
        qd[c] -= w * xi;
        qdd[c] -= w2 * xr;
      }
      pr[i] = p_r * rr[i] - p_i * ri[i];
      pi[i] = p_r * ri[i] + p_i * rr[i];
    }
    auto& node = out[k].v;
    for (int c = 0; c < kMotionChannels; ++c)
      node[c] = {q[c / 2][c % 2], qd[c / 2][c % 2], qdd[c / 2][c % 2]};
  }
}

MotionSample HarmonicSource::evaluate_exact(double t) const {
  std::array<std::array<double, 3>, kMotionChannels> acc{};
  for (const auto& h : harmonics_) {
    const std::complex<double> p = std::polar(1.0, h.omega_e * t);
    for (int c = 0; c < kMotionChannels; ++c) {
      const std::complex<double> x = h.amp[c] * p;
      acc[c][0] += x.real();
      acc[c][1] -= h.omega_e * x.imag();
      acc[c][2] -= h.omega_e * h.omega_e * x.real();
    }
  }
  MotionSample s;
  s.wave = acc[0][0];
  s.wave_rate = acc[0][1];
  for (int d = 0; d < 6; ++d) {
    s.q[d] = acc[1 + d][0];
    s.qd[d] = acc[1 + d][1];
    s.qdd[d] = acc[1 + d][2];
  }
  return s;
}

SampledSource::SampledSource(std::vector<double> t, std::array<std::vector<double>, 6> dofs,
                             std::vector<double> wave)
    : t_(std::move(t)) {
  const std::size_t n = t_.size();
  std::vector<double> dts(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) dts[i] = t_[i + 1] - t_[i];
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  h_ = dts[dts.size() / 2];
  t_begin_ = t_.front();
  t_end_ = t_.back();
  if (wave.empty()) wave.assign(n, 0.0);
  s_[0].y = std::move(wave);
  for (int d = 0; d < 6; ++d) s_[1 + d].y = std::move(dofs[d]);
  // Natural cubic spline second derivatives (tridiagonal solve, Thomas algorithm).
  for (auto& sp : s_) {
    sp.m.assign(n, 0.0);
    if (n < 3) continue;
    std::vector<double> c(n, 0.0), d(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = t_[i] - t_[i - 1], h1 = t_[i + 1] - t_[i];
      const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
      const double r = (sp.y[i + 1] - sp.y[i]) / h1 - (sp.y[i] - sp.y[i - 1]) / h0;
      const double den = b - a * c[i - 1];
      c[i] = cc / den;
      d[i] = (r - a * d[i - 1]) / den;
    }
    for (std::size_t i = n - 2; i >= 1; --i) sp.m[i] = d[i] - c[i] * sp.m[i + 1];
  }
}

std::array<double, 3> SampledSource::eval(int channel, double t) const {
  const auto& sp = s_[channel];
  if (t <= t_.front() || t >= t_.back()) {
    const std::size_t i = t <= t_.front() ? 0 : t_.size() - 1;
    return {sp.y[i], 0.0, 0.0};
  }
  const std::size_t i =
      static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin()) - 1;
  const double h = t_[i + 1] - t_[i];
  const double a = (t_[i + 1] - t) / h, b = (t - t_[i]) / h;
  const double y = a * sp.y[i] + b * sp.y[i + 1] +
                   ((a * a * a - a) * sp.m[i] + (b * b * b - b) * sp.m[i + 1]) * h * h / 6.0;
  const double yd = (sp.y[i + 1] - sp.y[i]) / h - (3.0 * a * a - 1.0) / 6.0 * h * sp.m[i] +
                    (3.0 * b * b - 1.0) / 6.0 * h * sp.m[i + 1];
  const double ydd = a * sp.m[i] + b * sp.m[i + 1];
  return {y, yd, ydd};
}

void SampledSource::fill_nodes(std::int64_t first, int count, MotionNode* out) const {
  for (int k = 0; k < count; ++k) {
    const double t = static_cast<double>(first + k) * h_;
    for (int c = 0; c < kMotionChannels; ++c) out[k].v[c] = eval(c, t);
  }
}

MotionEvaluator::MotionEvaluator(std::shared_ptr<const MotionSource> source, int window_nodes)
    : source_(std::move(source)),
      window_(static_cast<std::size_t>(std::max(window_nodes, 16))),
      inv_h_(1.0 / source_->node_interval()) {
  refill(0);
}

void MotionEvaluator::refill(std::int64_t first_node) {
  memo_t_ = std::numeric_limits<double>::quiet_NaN();
  first_ = first_node;
  source_->fill_nodes(first_, static_cast<int>(window_.size()), window_.data());
  ++refills_;
}

namespace {

// Quintic Hermite basis on [0, 1] and its first and second derivatives.
void quintic_basis(double u, double (&b)[6]) {
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
  b[0] = 1 - 10 * u3 + 15 * u4 - 6 * u5, b[1] = u - 6 * u3 + 8 * u4 - 3 * u5;
  b[2] = 0.5 * (u2 - 3 * u3 + 3 * u4 - u5), b[3] = 10 * u3 - 15 * u4 + 6 * u5;
  b[4] = -4 * u3 + 7 * u4 - 3 * u5, b[5] = 0.5 * (u3 - 2 * u4 + u5);
}

void quintic_slopes(double u, double (&d1)[6]) {
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  d1[0] = -30 * u2 + 60 * u3 - 30 * u4, d1[1] = 1 - 18 * u2 + 32 * u3 - 15 * u4;
  d1[2] = 0.5 * (2 * u - 9 * u2 + 12 * u3 - 5 * u4), d1[3] = 30 * u2 - 60 * u3 + 30 * u4;
  d1[4] = -12 * u2 + 28 * u3 - 15 * u4, d1[5] = 0.5 * (3 * u2 - 8 * u3 + 5 * u4);
}

void quintic_curvatures(double u, double (&d2)[6]) {
  const double u2 = u * u, u3 = u2 * u;
  d2[0] = -60 * u + 180 * u2 - 120 * u3, d2[1] = -36 * u + 96 * u2 - 60 * u3;
  d2[2] = 0.5 * (2 - 18 * u + 36 * u2 - 20 * u3), d2[3] = 60 * u - 180 * u2 + 120 * u3;
  d2[4] = -24 * u + 84 * u2 - 60 * u3, d2[5] = 0.5 * (6 * u - 24 * u2 + 20 * u3);
}

// Hermite data of one channel scaled to the unit interval: value, h * slope, h^2 * curvature.
void unit_data(const MotionNode& n0, const MotionNode& n1, int c, double h, double (&p)[6]) {
  const auto& a = n0.v[c];
  const auto& z = n1.v[c];
  p[0] = a[0], p[1] = h * a[1], p[2] = h * h * a[2];
  p[3] = z[0], p[4] = h * z[1], p[5] = h * h * z[2];
}

}  // namespace

MotionEvaluator::Segment MotionEvaluator::segment(double t) {
  const double x = t * inv_h_;
  const double fl = std::floor(x);
  const std::int64_t seg = static_cast<std::int64_t>(fl);
  const std::int64_t last = first_ + static_cast<std::int64_t>(window_.size()) - 2;
  if (seg < first_ || seg > last) {
    // Keep a margin behind t: rejected steps and dense output look back a little.
    refill(seg - static_cast<std::int64_t>(window_.size() / 16));
  }
  return {&window_[static_cast<std::size_t>(seg - first_)],
          &window_[static_cast<std::size_t>(seg - first_ + 1)], x - fl};
}

MotionSample MotionEvaluator::operator()(double t) {
  const Segment g = segment(t);
  const double h = source_->node_interval();
  double b[6], d1[6], d2[6];
  quintic_basis(g.u, b), quintic_slopes(g.u, d1), quintic_curvatures(g.u, d2);
  const double ih = 1.0 / h, ih2 = ih * ih;
  double r[kMotionChannels][3];
  for (int c = 0; c < kMotionChannels; ++c) {
    double p[6];
    unit_data(*g.n0, *g.n1, c, h, p);
    double v = 0, vd = 0, vdd = 0;
    for (int j = 0; j < 6; ++j) {
      v += b[j] * p[j];
      vd += d1[j] * p[j];
      vdd += d2[j] * p[j];
    }
    r[c][0] = v;
    r[c][1] = vd * ih;
    r[c][2] = vdd * ih2;
  }
  MotionSample s;
  s.wave = r[0][0];
  s.wave_rate = r[0][1];
  for (int d = 0; d < 6; ++d) {
    s.q[d] = r[1 + d][0];
    s.qd[d] = r[1 + d][1];
    s.qdd[d] = r[1 + d][2];
  }
  return s;
}

// operator()'s arithmetic for the values and slopes of channels 1-6 only.
MotionSample MotionEvaluator::pose_rate(double t) {
  if (t == memo_t_) return memo_;
  const Segment g = segment(t);
  const double h = source_->node_interval();
  double b[6], d1[6];
  quintic_basis(g.u, b), quintic_slopes(g.u, d1);
  const double ih = 1.0 / h;
  MotionSample s;
  for (int d = 0; d < 6; ++d) {
    double p[6];
    unit_data(*g.n0, *g.n1, 1 + d, h, p);
    double v = 0, vd = 0;
    for (int j = 0; j < 6; ++j) {
      v += b[j] * p[j];
      vd += d1[j] * p[j];
    }
    s.q[d] = v;
    s.qd[d] = vd * ih;
  }
  memo_t_ = t;
  memo_ = s;
  return s;
}

}  // namespace dicamp::core
