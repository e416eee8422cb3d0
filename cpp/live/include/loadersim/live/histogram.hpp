// A histogram of durations for the live loop's figures (wake-up lateness, cue latency): one thread adds without
// waiting or allocating, any other thread reads percentiles meanwhile. Storage is allocated at construction.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

namespace loadersim {

class Histogram {
 public:
  /// `bins` bins of `bin_us` µs each; a value past the last bin is counted in it, and the maximum is kept exactly.
  Histogram(int bins, double bin_us);
  Histogram(const Histogram&) = delete;
  Histogram& operator=(const Histogram&) = delete;

  /// One value, s (negative counts as 0; NaN in the last bin, not in the maximum). Wait-free; one thread only.
  void add(double seconds) noexcept;
  /// The q-quantile (0 < q ≤ 1), µs: the upper edge of the bin where the count reaches q·n, never above the
  /// maximum; a quantile that falls in the last bin is the maximum itself (the bins do not bound it). 0 when empty.
  double percentile_us(double q) const noexcept;
  double max_us() const noexcept { return 1e6 * max_s_.load(std::memory_order_relaxed); }
  std::uint64_t count() const noexcept { return count_.load(std::memory_order_acquire); }

 private:
  int n_;
  double bin_us_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> bins_;
  std::atomic<std::uint64_t> count_{0};
  std::atomic<double> max_s_{0.0};
};

}  // namespace loadersim
