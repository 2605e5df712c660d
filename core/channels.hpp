// Named output channels with units, chosen by glob patterns, and running statistics per channel.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dicamp::core {

struct Channel {
  std::string name;  // dotted: "tire.main_left.fz", "aircraft.roll_rel_deg"
  std::string unit;  // "N", "deg", "m", "1"
};

// '*' matches any run of characters (dots included), '?' one character.
bool glob_match(std::string_view pattern, std::string_view text);

class ChannelRegistry {
 public:
  int add(std::string name, std::string unit);
  int size() const { return static_cast<int>(channels_.size()); }
  const Channel& operator[](int i) const { return channels_[static_cast<std::size_t>(i)]; }
  const std::vector<Channel>& all() const { return channels_; }
  int find(std::string_view name) const;  // -1 when absent
  // Comma-separated patterns; empty or "*" selects all. Indices in registry order.
  std::vector<int> select(std::string_view patterns) const;

 private:
  std::vector<Channel> channels_;
};

struct ChannelStats {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double t_min = 0.0, t_max = 0.0;
  double sum = 0.0, sum_sq = 0.0;
  std::int64_t count = 0;

  void add(double t, double v) {
    if (v < min) {
      min = v;
      t_min = t;
    }
    if (v > max) {
      max = v;
      t_max = t;
    }
    sum += v;
    sum_sq += v * v;
    ++count;
  }
  double mean() const { return count ? sum / static_cast<double>(count) : 0.0; }
  double stddev() const {
    if (count < 2) return 0.0;
    const double m = mean();
    return std::sqrt(std::max(0.0, sum_sq / static_cast<double>(count) - m * m));
  }
  double peak() const { return std::max(std::abs(min), std::abs(max)); }  // largest magnitude
};

}  // namespace dicamp::core
