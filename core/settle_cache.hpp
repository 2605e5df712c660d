// Settled starts shared between the cases of one configuration. A probe- or lashing-secured
// case settles on the still deck before its first step (Simulation::initial_state): several
// 2 s integrations with the pretensions re-resolved. What it settles to depends on the aircraft,
// deck, placement, securing, brakes, solver, the air velocity over the deck and the ship's pose
// at t = 0, not on the seaway behind that pose (behind a ramp-in the pose is zero). A campaign
// run owns one cache for the process and hands it to each case's Simulation with the case's
// configuration key; a hit gives the start bit for bit, so results do not depend on which case
// settled first, on the thread count or on a resume.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/dynamics.hpp"
#include "core/lashing.hpp"
#include "core/probe.hpp"

namespace dicamp::core {

// What initial_state() leaves behind before a landing's lift: the state and the resolved
// securing (the probe's anchor, the lashings' rest lengths, the probe's static deck-plane share).
struct SettledStart {
  State x = State::Zero();
  ProbeEngagement probe;
  std::vector<LashingParams> lashings;
  Vec3 probe_inplane_S = Vec3::Zero();
};

// Thread-safe. Keys are compared whole (no hash stands for them); bounded: when full it is
// emptied, which costs settles again and changes no result.
class SettleCache {
 public:
  explicit SettleCache(std::size_t max_entries = 1024) : max_entries_(max_entries) {}
  std::optional<SettledStart> find(const std::string& key);
  void insert(const std::string& key, const SettledStart& start);
  std::int64_t hits() const;
  std::int64_t misses() const;
  std::size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, SettledStart> starts_;
  std::size_t max_entries_;
  std::int64_t hits_ = 0, misses_ = 0;
};

// Appends the exact bits of values to a key (a double by its 8 bytes: -0.0 is not 0.0).
class KeyWriter {
 public:
  explicit KeyWriter(std::string& key) : key_(key) {}
  KeyWriter& add(double v);
  KeyWriter& add(std::int64_t v);
  template <int N>
  KeyWriter& add(const Eigen::Matrix<double, N, 1>& v) {
    for (int i = 0; i < N; ++i) add(v[i]);
    return *this;
  }

 private:
  std::string& key_;
};

}  // namespace dicamp::core
