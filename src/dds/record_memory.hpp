// The bridge's memory of its input CAT048 records (bridge.cpp): a corrected
// plot coming back from the daemon finds the bytes of its input record by the
// plot's values as they travelled.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <deque>
#include <mutex>
#include <span>
#include <unordered_map>
#include <vector>

namespace ssrbias::dds {

/// What a corrected plot is looked up by: its input as it travelled.
struct PlotKey {
  int radar = -1;
  std::uint64_t time = 0, range = 0, azimuth = 0;  // the doubles' bits
  friend bool operator==(const PlotKey&, const PlotKey&) = default;
};
struct PlotKeyHash {
  std::size_t operator()(const PlotKey& k) const {
    std::uint64_t h = static_cast<std::uint64_t>(k.radar) * 0x9E3779B97F4A7C15ULL;
    for (std::uint64_t v : {k.time, k.range, k.azimuth}) h = (h ^ v) * 0xBF58476D1CE4E5B9ULL + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};
inline PlotKey KeyOf(int radar, double time_s, double range_m, double azimuth_deg) {
  return {radar, std::bit_cast<std::uint64_t>(time_s), std::bit_cast<std::uint64_t>(range_m),
          std::bit_cast<std::uint64_t>(azimuth_deg)};
}

/// The last N input CAT048 records by PlotKey (receive thread writes, sender reads).
class RecordMemory {
 public:
  explicit RecordMemory(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}
  void Put(const PlotKey& key, std::span<const std::uint8_t> bytes) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (order_.size() >= capacity_) {
      map_.erase(order_.front());
      order_.pop_front();
    }
    map_[key].assign(bytes.begin(), bytes.end());
    order_.push_back(key);
  }
  /// Copies the record into *out; false when forgotten.
  bool Get(const PlotKey& key, std::vector<std::uint8_t>* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = map_.find(key);
    if (it == map_.end()) return false;
    *out = it->second;
    return true;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::unordered_map<PlotKey, std::vector<std::uint8_t>, PlotKeyHash> map_;
  std::deque<PlotKey> order_;
};

}  // namespace ssrbias::dds
