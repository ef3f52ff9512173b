// Counts heap allocations: include in exactly one source file of a test executable. Every
// replaceable form of the global operator new goes through CountedAlloc; AllocationCount() is the
// number of allocations since the start of the program.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

namespace lipmwalk::testing {
inline long g_allocations = 0;
inline long AllocationCount() { return g_allocations; }
inline void* CountedAlloc(std::size_t size, std::size_t alignment) {
  ++g_allocations;
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else if (posix_memalign(&p, alignment, size) != 0) {
    p = nullptr;
  }
  return p;
}
inline void* ThrowingAlloc(std::size_t size, std::size_t alignment) {
  if (void* p = CountedAlloc(size, alignment)) return p;
  throw std::bad_alloc();
}
}  // namespace lipmwalk::testing

void* operator new(std::size_t size) { return lipmwalk::testing::ThrowingAlloc(size, 0); }
void* operator new[](std::size_t size) { return lipmwalk::testing::ThrowingAlloc(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) {
  return lipmwalk::testing::ThrowingAlloc(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return lipmwalk::testing::ThrowingAlloc(size, static_cast<std::size_t>(a));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return lipmwalk::testing::CountedAlloc(size, 0);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return lipmwalk::testing::CountedAlloc(size, 0);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
