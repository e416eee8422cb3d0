#include "alloc_guard.hpp"

#include <cstdlib>

// glibc's own entry points, so the interposed malloc can forward without dlsym.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
}

namespace {
thread_local bool g_counting = false;
thread_local std::size_t g_count = 0;
inline void note() noexcept {
  if (g_counting) ++g_count;
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
}

namespace loadersim::test {
std::size_t allocation_count() noexcept { return g_count; }
AllocationCounter::AllocationCounter() noexcept : start_(g_count) { g_counting = true; }
AllocationCounter::~AllocationCounter() { g_counting = false; }
std::size_t AllocationCounter::count() const noexcept { return g_count - start_; }
}  // namespace loadersim::test
