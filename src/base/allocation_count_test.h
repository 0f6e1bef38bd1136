// A count of the test binary's allocations (a header of the allocation tests only): it replaces
// the global operator new / delete, always forwarding to malloc / free, so that the other tests
// of the binary are unaffected. Include it from exactly one file of a test binary.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace lfgen::testing {
// Allocations through operator new since the binary started.
inline std::atomic<long long> g_allocations{0};
}  // namespace lfgen::testing

void* operator new(std::size_t n) {
  lfgen::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
