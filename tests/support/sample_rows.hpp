// A ChannelSink that keeps every output sample (all channels) for tests to inspect.
#pragma once

#include <span>
#include <vector>

#include "core/simulation.hpp"

namespace dicamp::test {

class SampleRows : public core::ChannelSink {
 public:
  void on_sample(double t, std::span<const double> v) override {
    times.push_back(t);
    rows.emplace_back(v.begin(), v.end());
  }
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
};

}  // namespace dicamp::test
