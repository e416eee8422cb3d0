// Counts heap allocations made while a guard is active (malloc, calloc, realloc, aligned_alloc, memalign,
// posix_memalign, and every operator new, which libstdc++ routes through them; under ASan, the sanitizer's hooks). Used to prove the real-time calls allocate nothing.
#pragma once

#include <cstddef>

namespace loadersim::test {

/// Number of allocations seen since the process started while counting was on.
std::size_t allocation_count() noexcept;

/// RAII: counts allocations on this thread while alive.
class AllocationCounter {
 public:
  AllocationCounter() noexcept;
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations made on this thread since construction.
  std::size_t count() const noexcept;

 private:
  std::size_t start_;
};

}  // namespace loadersim::test
