// The delay line of an ASTERIX recording with CAT021, shared by io/offline.cpp's
// --asterix run and ssrbias-replay --dds --asterix (which publishes in the order
// the offline run processes).
#pragma once

#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ssrbias::io {

// --asterix with CAT021: the reports go to Pipeline::OnAdsb as they come, but
// the recording interleaves them with the plots in arrival order, while the
// pipeline wants a plot's bracketing reports in its store when the plot is
// processed (the --adsb run reads its file max_gap_s ahead of the plots). So
// from the first CAT021 report on, plots, tracks and forwarded records wait
// in this FIFO until the stream has passed their time by adsb.max_gap_s, and
// leave in their order: the processing order of plots and tracks is the
// recording's, and each plot sees the reports up to its time + max_gap_s, as
// with --adsb (exactly so in a time-ordered recording). Slots are reused: no
// allocation per record in steady state.
class AsterixDelay {
 public:
  struct Held {
    AsterixFeed::Kind kind = AsterixFeed::Kind::kEnd;
    double time_s = 0.0;
    TrackState track;
    std::uint64_t track_line = 0;  ///< the track's record number (for messages)
    PlotRecord plot;  // text views point into `text`
    bool use_for_estimation = true;
    std::array<std::string, kPlotColumnCount> text;
    std::vector<std::uint8_t> bytes;
  };
  explicit AsterixDelay(double lag_s) : lag_s_(lag_s) {}
  [[nodiscard]] bool on() const { return on_; }
  void TurnOn() { on_ = true; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// A slot at the back for the caller to fill.
  Held* Push(double time_s) {
    if (size_ == ring_.size()) Grow();
    Held* h = &ring_[(head_ + size_) % ring_.size()];
    ++size_;
    h->time_s = time_s;
    return h;
  }
  /// The front item when the stream at `now_s` has passed it by the lag (any
  /// item with `all`); nullptr otherwise. Valid until the next Push/Pop.
  Held* Ready(double now_s, bool all) {
    if (size_ == 0) return nullptr;
    Held* h = &ring_[head_];
    return all || h->time_s + lag_s_ < now_s ? h : nullptr;
  }
  void Pop() {
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }

 private:
  void Grow() {
    std::vector<Held> bigger(std::max<std::size_t>(64, 2 * ring_.size()));
    for (std::size_t i = 0; i < size_; ++i) {
      bigger[i] = std::move(ring_[(head_ + i) % ring_.size()]);
      // A moved short string keeps its characters in the new object: the
      // plot's views must follow them.
      for (std::size_t c = 0; c < bigger[i].text.size(); ++c) bigger[i].plot.text[c] = bigger[i].text[c];
    }
    ring_ = std::move(bigger);
    head_ = 0;
  }
  double lag_s_;
  bool on_ = false;
  std::vector<Held> ring_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace ssrbias::io
