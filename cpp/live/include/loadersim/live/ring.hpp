// A lock-free single-producer single-consumer ring: how the real-time loop talks to the threads around it (the
// UDP receiver feeds it cues, it feeds the log writer rows). The storage is allocated once, at construction (not
// real-time); push and pop are wait-free, noexcept and allocate nothing. A push into a full ring fails and the
// ring counts it: nothing is dropped silently.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace loadersim {

template <class T>
class SpscRing {
 public:
  /// `capacity` items (rounded up to a power of two, at least 2).
  explicit SpscRing(std::size_t capacity) {
    std::size_t c = 2;
    while (c < capacity) c <<= 1;
    buf_.resize(c);
    mask_ = c - 1;
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer side. False when full: the item is dropped and counted in dropped().
  bool push(const T& item) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) > mask_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    buf_[head & mask_] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  /// Consumer side. False when empty.
  bool pop(T& item) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    item = buf_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  std::size_t capacity() const noexcept { return mask_ + 1; }
  /// Items refused because the ring was full.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  /// Items pushed and not yet popped (a snapshot).
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }

 private:
  std::vector<T> buf_;
  std::size_t mask_ = 1;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace loadersim
