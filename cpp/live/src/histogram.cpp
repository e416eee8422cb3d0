#include "loadersim/live/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace loadersim {

Histogram::Histogram(int bins, double bin_us)
    : n_(std::max(bins, 2)), bin_us_(bin_us > 0 ? bin_us : 1.0), bins_(new std::atomic<std::uint64_t>[static_cast<std::size_t>(n_)]) {
  for (int i = 0; i < n_; ++i) bins_[static_cast<std::size_t>(i)].store(0, std::memory_order_relaxed);
}

void Histogram::add(double seconds) noexcept {
  const double v = std::isnan(seconds) ? 0.0 : std::max(seconds, 0.0);
  const double bin = std::isnan(seconds) ? static_cast<double>(n_ - 1) : v * 1e6 / bin_us_;
  std::atomic<std::uint64_t>& b = bins_[static_cast<std::size_t>(std::min(bin, static_cast<double>(n_ - 1)))];
  b.store(b.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);  // one writer: no read-modify-write
  if (v > max_s_.load(std::memory_order_relaxed)) max_s_.store(v, std::memory_order_relaxed);
  // released after the bin: a reader that sees the count sees the bins it counts
  count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

double Histogram::percentile_us(double q) const noexcept {
  const std::uint64_t total = count();  // acquire: the bins behind it are visible
  if (total == 0) return 0;
  const double max = max_us();
  const auto want = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total))));
  std::uint64_t seen = 0;
  for (int i = 0; i < n_ - 1; ++i)
    if ((seen += bins_[static_cast<std::size_t>(i)].load(std::memory_order_relaxed)) >= want)
      return std::min((i + 1) * bin_us_, max);
  return max;  // in the last bin, which holds everything past the others
}

}  // namespace loadersim
