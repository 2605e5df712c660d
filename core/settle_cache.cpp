#include "core/settle_cache.hpp"

#include <bit>

namespace dicamp::core {

std::optional<SettledStart> SettleCache::find(const std::string& key) {
  const std::lock_guard lock(mutex_);
  const auto it = starts_.find(key);
  if (it == starts_.end()) {
    ++misses_;
    return std::nullopt;
  }
  ++hits_;
  return it->second;
}

void SettleCache::insert(const std::string& key, const SettledStart& start) {
  const std::lock_guard lock(mutex_);
  if (starts_.size() >= max_entries_) starts_.clear();
  starts_.insert_or_assign(key, start);
}

std::int64_t SettleCache::hits() const {
  const std::lock_guard lock(mutex_);
  return hits_;
}

std::int64_t SettleCache::misses() const {
  const std::lock_guard lock(mutex_);
  return misses_;
}

std::size_t SettleCache::size() const {
  const std::lock_guard lock(mutex_);
  return starts_.size();
}

KeyWriter& KeyWriter::add(double v) { return add(std::bit_cast<std::int64_t>(v)); }

KeyWriter& KeyWriter::add(std::int64_t v) {
  const auto u = static_cast<std::uint64_t>(v);
  for (int b = 0; b < 8; ++b) key_.push_back(static_cast<char>((u >> (8 * b)) & 0xff));
  return *this;
}

}  // namespace dicamp::core
