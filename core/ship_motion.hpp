// Ship-motion evaluation for the solver: millions of queries at non-uniform times per case.
//
// Design: every motion source (harmonic synthesis, sinusoids, a measured record) fills a uniform
// table of nodes holding value, first and second derivative of the 7 channels (wave elevation at
// the reference point and the six DOFs). A query interpolates the two nodes around t with a
// quintic Hermite polynomial, which matches value, slope and curvature at both nodes: C2 across
// segments, exact for quintics, error ~ (we h)^6 / 46080 of a harmonic's amplitude. The evaluator
// keeps only a sliding window of nodes (a few hundred kB, cache resident) and refills it forward
// as time advances: the harmonic source fills nodes by phasor recurrence (one complex multiply per
// component and node instead of a sin/cos), re-anchored exactly at every window start.
// Cost per query is independent of the number of components (README has the measured figures).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/seaway.hpp"
#include "core/types.hpp"

namespace dicamp::core {

struct MotionSample {
  double wave = 0.0;       // wave elevation at the reference point (m, up positive)
  double wave_rate = 0.0;  // its time derivative
  Vec6 q = Vec6::Zero();   // surge, sway, heave (m), roll, pitch, yaw (rad)
  Vec6 qd = Vec6::Zero();
  Vec6 qdd = Vec6::Zero();
};

struct MotionNode {
  std::array<std::array<double, 3>, kMotionChannels> v;  // [channel][value, d/dt, d2/dt2]
};

// Immutable, shared between threads.
class MotionSource {
 public:
  virtual ~MotionSource() = default;
  double node_interval() const { return h_; }
  double t_begin() const { return t_begin_; }  // valid time range of the record
  double t_end() const { return t_end_; }
  // Fills nodes first .. first+count-1; node n lies at t = n * node_interval().
  virtual void fill_nodes(std::int64_t first, int count, MotionNode* out) const = 0;

 protected:
  double h_ = 0.1, t_begin_ = -1e300, t_end_ = 1e300;
};

class HarmonicSource final : public MotionSource {
 public:
  // node_interval 0 = automatic (0.5 / highest significant |we|, at most 0.3 s).
  explicit HarmonicSource(std::vector<Harmonic> harmonics, double node_interval = 0.0);
  void fill_nodes(std::int64_t first, int count, MotionNode* out) const override;
  MotionSample evaluate_exact(double t) const;  // direct sum: the accuracy reference
  const std::vector<Harmonic>& harmonics() const { return harmonics_; }

 private:
  // A component's amplitudes laid out for the fill loop: the channels side by side (padded to
  // an even count), so one pass over the components accumulates every channel at once, two
  // channels per vector operation.
  static constexpr int kLanes = (kMotionChannels + 1) / 2 * 2;
  struct FillComponent {
    alignas(16) std::array<double, kLanes> re, im;
    alignas(16) std::array<double, 2> we, we2;  // we and we^2, once per lane
  };
  std::vector<Harmonic> harmonics_;
  std::vector<double> we_;
  std::vector<FillComponent> fill_;
};

// A measured 6-DOF record as read from its file (campaign/io/motion_io.hpp): times strictly
// increasing, at least two of them, the channels sampled at those times.
struct MeasuredMotion {
  std::vector<double> t;
  std::array<std::vector<double>, 6> dofs;  // SI: m, rad
  std::vector<double> wave;                 // empty when absent
};

// A measured 6-DOF record (times strictly increasing): natural cubic spline per channel (C2),
// tabulated at the record's median sample interval. Queries outside the record hold its ends.
class SampledSource final : public MotionSource {
 public:
  SampledSource(std::vector<double> t, std::array<std::vector<double>, 6> dofs,
                std::vector<double> wave = {});
  void fill_nodes(std::int64_t first, int count, MotionNode* out) const override;

 private:
  struct Spline {
    std::vector<double> y, m;  // values and second derivatives at the knots
  };
  std::vector<double> t_;
  std::array<Spline, kMotionChannels> s_;
  std::array<double, 3> eval(int channel, double t) const;
};

// Per-case workspace (not thread-safe): the node window and the Hermite evaluation.
class MotionEvaluator {
 public:
  explicit MotionEvaluator(std::shared_ptr<const MotionSource> source, int window_nodes = 2048);
  MotionSample operator()(double t);
  // The six DOFs' displacements and velocities alone (q and qd, bit for bit operator()'s; qdd,
  // wave and wave_rate left zero): what the equations of motion read, at under half the cost.
  MotionSample pose_rate(double t);
  const MotionSource& source() const { return *source_; }
  std::int64_t refills() const { return refills_; }

 private:
  // The two nodes around t (the window refilled when t is outside it) and t's place between.
  struct Segment {
    const MotionNode *n0, *n1;
    double u;
  };
  Segment segment(double t);
  void refill(std::int64_t first_node);
  std::shared_ptr<const MotionSource> source_;
  std::vector<MotionNode> window_;
  std::int64_t first_ = 0;
  double inv_h_;
  std::int64_t refills_ = 0;
  // pose_rate's last query and its sample: the integrator asks twice for a step's end (its last
  // stage and the next step's first), an output once more. A refill forgets it (the nodes
  // change).
  double memo_t_ = std::numeric_limits<double>::quiet_NaN();
  MotionSample memo_;
};

}  // namespace dicamp::core
