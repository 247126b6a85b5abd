// ssrbias-replay --dds: what the recorder collects of the daemon's outputs
// (replay_outputs.hpp reads it): corrected plots by seq, estimates by
// block, the daemon's status; and the final status's counters.
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/mapping.hpp"

#include "ssrbias_msgs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace ssrbias::dds::replay {

using Clock = std::chrono::steady_clock;

inline std::chrono::milliseconds Ms(double seconds) {
  return std::chrono::milliseconds{static_cast<std::int64_t>(seconds * 1000.0)};
}

/// What the recorder's listeners collect. One mutex, taken once per sample
/// (a corrected batch is stored under one lock); the publisher only reads the
/// processed seq.
class Recording {
 public:
  struct Corrected {
    bool has = false;
    CorrectedPlot out;  ///< all but `plot`, which the second pass takes from the input
  };
  struct Block {
    TimeS time_s = kNaN;
    std::vector<std::optional<RadarEstimate>> radars;
  };

  Recording(std::uint32_t stream, std::size_t radars) : stream_(stream), radars_(radars) {}

  void OnCorrected(const msg::CorrectedPlot& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    Store(c);
    cv_.notify_all();
  }

  void OnCorrectedBatch(const msg::CorrectedPlotBatch& b) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const msg::CorrectedPlot& c : b.plots()) Store(c);
    cv_.notify_all();
  }

  void OnBias(std::size_t radar, const msg::BiasEstimate& b) {
    std::int64_t block = 0;
    TimeS time_s = 0.0;
    RadarEstimate e = FromMsg(b, &block, &time_s);
    std::lock_guard<std::mutex> lock(mutex_);
    Block& entry = blocks_[block];
    entry.time_s = time_s;
    entry.radars.resize(radars_);
    if (!entry.radars[radar]) ++estimates_;
    entry.radars[radar] = e;
    cv_.notify_all();
  }

  void OnStatus(const msg::ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = s;
    if (s.stream() == stream_) {
      // Nothing of this stream processed yet: the daemon's block count is
      // the one the stream starts from.
      if (!base_blocks_ && s.last_seq() == 0 && !s.end_of_stream()) base_blocks_ = s.blocks();
      processed_ = std::max<std::uint64_t>(processed_, s.last_seq());
      if (s.end_of_stream()) end_ = s;
    }
    cv_.notify_all();
  }

  /// Waits (≤ timeout) until pred() holds under the lock.
  template <class Pred>
  bool WaitFor(std::chrono::milliseconds timeout, const std::atomic<bool>* stop, Pred pred) {
    const auto deadline = Clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!pred()) {
      if (stop != nullptr && stop->load()) return false;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds{50}));
    }
    return true;
  }

  std::mutex& mutex() { return mutex_; }
  // The accessors below are for use under mutex() or once the listeners are gone.
  [[nodiscard]] std::uint64_t processed() const { return processed_; }
  [[nodiscard]] const std::optional<msg::ServiceStatus>& latest() const { return latest_; }
  [[nodiscard]] const std::optional<msg::ServiceStatus>& end() const { return end_; }
  /// The daemon's block count when this stream started (its status before
  /// the stream's first sample), if that status was seen.
  [[nodiscard]] const std::optional<std::int64_t>& base_blocks() const { return base_blocks_; }
  [[nodiscard]] std::int64_t received() const { return received_; }
  [[nodiscard]] std::int64_t duplicates() const { return duplicates_; }
  [[nodiscard]] const std::vector<Corrected>& corrected() const { return corrected_; }
  [[nodiscard]] const std::map<std::int64_t, Block>& blocks() const { return blocks_; }
  /// Blocks in [first, end) with every radar present.
  [[nodiscard]] std::int64_t CompleteBlocks(std::int64_t first, std::int64_t end) const {
    std::int64_t n = 0;
    for (auto it = blocks_.lower_bound(first); it != blocks_.end() && it->first < end; ++it) {
      if (std::all_of(it->second.radars.begin(), it->second.radars.end(),
                      [](const auto& r) { return r.has_value(); })) {
        ++n;
      }
    }
    return n;
  }

 private:
  // Under mutex_.
  void Store(const msg::CorrectedPlot& c) {
    if (c.input().stream() != stream_) return;  // another replay's, or a live plot
    const std::uint64_t seq = c.input().seq();
    if (seq >= corrected_.size()) corrected_.resize(std::max<std::size_t>(seq + 1, corrected_.size() * 2));
    Corrected& slot = corrected_[seq];
    if (slot.has) {
      ++duplicates_;
      return;
    }
    slot.has = true;
    CorrectedPlot& o = slot.out;
    o.range_corrected_m = c.range_corrected_m();
    o.azimuth_corrected_rad = c.azimuth_corrected_deg() * kDegToRad;
    o.transponder_bias_m = c.transponder_bias_m();
    o.x_m = c.x_m();
    o.y_m = c.y_m();
    o.time_corrected_s = c.time_corrected_s();
    o.height_source = c.height_source() <= static_cast<std::uint8_t>(HeightSource::kDefault)
                          ? static_cast<HeightSource>(c.height_source())
                          : HeightSource::kDefault;
    // An unknown status code (a newer sender) reads as "forwarded as measured" (as dds::FromMsg).
    o.status = c.status() < static_cast<std::uint8_t>(PlotStatus::kCount) ? static_cast<PlotStatus>(c.status())
                                                                          : PlotStatus::kNotFinite;
    ++received_;
  }

  std::uint32_t stream_;
  std::size_t radars_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Corrected> corrected_;
  std::int64_t received_ = 0;
  std::int64_t duplicates_ = 0;
  std::int64_t estimates_ = 0;
  std::map<std::int64_t, Block> blocks_;
  std::optional<msg::ServiceStatus> latest_;
  std::optional<msg::ServiceStatus> end_;
  std::optional<std::int64_t> base_blocks_;
  std::uint64_t processed_ = 0;
};

}  // namespace ssrbias::dds::replay
