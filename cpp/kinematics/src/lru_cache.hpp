// A small thread-safe cache of values by a byte-string key, the least recently used dropped first: what
// Mechanism::configure (validated models) and DynamicsMap::configure (tables) keep between calls. Not real-time:
// it locks and allocates; configure() only. Private to cpp/kinematics.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace loadersim::detail {

template <typename Value>
class LruCache {
 public:
  explicit LruCache(std::size_t capacity) : capacity_(capacity) {}

  /// Copies the value kept for `key` into *out and returns true, or returns false.
  bool find(const std::string& key, Value* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = entries_.find(key);
    if (it == entries_.end()) return false;
    it->second.used = ++clock_;
    *out = it->second.value;
    return true;
  }

  /// Keeps `value` for `key`, dropping the least recently used entries beyond the capacity.
  void insert(const std::string& key, const Value& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    while (entries_.size() >= capacity_)
      entries_.erase(std::min_element(entries_.begin(), entries_.end(),
                                      [](const auto& a, const auto& b) { return a.second.used < b.second.used; }));
    entries_.insert_or_assign(key, Entry{value, ++clock_});
  }

 private:
  struct Entry {
    Value value;
    std::uint64_t used = 0;
  };
  std::size_t capacity_;
  std::mutex mutex_;
  std::uint64_t clock_ = 0;
  std::map<std::string, Entry> entries_;
};

/// The bytes of a trivially copyable value, as a cache key.
template <typename T>
std::string key_bytes(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace loadersim::detail
