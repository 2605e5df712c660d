// A fixed random sample of indices, independent of the standard library's shuffle (the seaway's
// SplitMix64 driving a partial Fisher-Yates), so benchmarks and tests pick the same cases on
// every platform.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/seaway.hpp"

namespace dicamp::test {

inline std::vector<std::size_t> sample_indices(std::size_t n, std::size_t k, std::uint64_t seed) {
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  core::SplitMix64 rng(seed);
  k = std::min(k, n);
  for (std::size_t i = 0; i < k; ++i) std::swap(idx[i], idx[i + rng.next() % (n - i)]);
  idx.resize(k);
  return idx;
}

}  // namespace dicamp::test
