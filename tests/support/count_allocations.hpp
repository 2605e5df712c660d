// Counts heap allocations by replacing the global allocation functions, so a test can assert that
// a hot loop allocates nothing. Replacement functions must be defined once per program: include
// this header from exactly one translation unit of a test executable.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace dicamp::test {

inline std::atomic<std::int64_t> g_allocation_count{0};

// Allocations made since construction.
class AllocationCounter {
 public:
  AllocationCounter() : start_(g_allocation_count.load()) {}
  std::int64_t count() const { return g_allocation_count.load() - start_; }

 private:
  std::int64_t start_;
};

inline void* counted_alloc(std::size_t size, std::size_t alignment) {
  g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else {
    p = std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
  }
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace dicamp::test

void* operator new(std::size_t size) { return dicamp::test::counted_alloc(size, 0); }
void* operator new[](std::size_t size) { return dicamp::test::counted_alloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t al) {
  return dicamp::test::counted_alloc(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al) {
  return dicamp::test::counted_alloc(size, static_cast<std::size_t>(al));
}
// These replacements pair counted_alloc (malloc / aligned_alloc) with free themselves; GCC's
// -Wmismatched-new-delete sees "operator new ... free" once they are inlined (-O1 builds).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
// The nothrow forms too (std::stable_sort's temporary buffer uses them): without them the
// library's own nothrow new would pair with the free() above, a mismatch AddressSanitizer flags.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return dicamp::test::counted_alloc(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return dicamp::test::counted_alloc(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return dicamp::test::counted_alloc(size, static_cast<std::size_t>(al));
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return dicamp::test::counted_alloc(size, static_cast<std::size_t>(al));
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
