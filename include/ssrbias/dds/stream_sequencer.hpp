// The replay-stream state machine of ssrbiasd (docs/design.md "Command lines";
// idl/ssrbias_msgs.idl "Sequencing"), over ReorderBuffer. No Fast DDS header:
// the item type is a parameter, so the rules are unit-tested without DDS.
//
//  - The first sample of a stream starts it (Sink::OnStreamStart). A stream
//    that starts while another is unfinished abandons the old one: what is
//    buffered of it is processed (its gaps skipped), then it is forgotten.
//  - Samples are handed to Sink::Process strictly in seq order. A seq that
//    never comes is given up after `reorder_timeout` without progress (a
//    gap); a sample beyond the window forces the oldest gap to be given up.
//  - A sample after its turn, or a duplicate, is dropped and counted late.
//  - End(stream, last_seq) announces the end: once every seq up to last_seq
//    has been processed or given up, Sink::OnStreamFinish fires the stream's
//    end (as the offline run at the end of the file) and the stream is
//    finished; its stragglers are dropped and counted late.
//  - No sample and no end for `idle_timeout`: the stream is idle (the
//    service stops its progress statuses); its next sample resumes it.
#pragma once

#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/dds/reorder_buffer.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>

namespace ssrbias::dds {

template <class Item>
class StreamSequencer {
 public:
  using Clock = std::chrono::steady_clock;

  /// What the service does at each step of a stream (processing thread).
  class Sink {
   public:
    virtual ~Sink() = default;
    /// A new stream begins: called after the sequencer reset, before its first sample.
    virtual void OnStreamStart(std::uint32_t stream) = 0;
    /// The next sample of the stream, in seq order.
    virtual void Process(const Item& item) = 0;
    /// Every seq up to the announced last one is processed or given up.
    /// The stream counts as finished only after this returns.
    virtual void OnStreamFinish(std::uint32_t stream) = 0;
  };

  struct Options {
    std::size_t capacity = 16384;                         ///< re-sequencing window, samples
    Clock::duration reorder_timeout = std::chrono::seconds{2};  ///< a missing seq is given up after this
    Clock::duration idle_timeout = std::chrono::seconds{30};
  };

  StreamSequencer(Options o, Sink* sink, LogRateLimiter* limiter)
      : opt_(o), sink_(sink), limiter_(limiter), reorder_(o.capacity) {}

  /// A sample of replayed stream `s` (≠ 0) with sequence number `seq` (≥ 1).
  void Sample(std::uint32_t s, std::uint64_t seq, const Item& item, Clock::time_point now) {
    last_sample_at_ = now;
    idle_ = false;
    if (Finished(s)) {  // straggler of a finished stream (the current one too: a seq past its end)
      late_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (s != stream_) StartStream(s, now);
    auto r = reorder_.Put(seq, item);
    while (r == ReorderBuffer<Item>::Insert::kTooFarAhead) {
      // Beyond the window: give up on the oldest gap (or, empty, jump to seq).
      std::uint64_t skipped = 0;
      if (reorder_.empty()) {
        skipped = seq - reorder_.next();
        reorder_.Reset(seq);
      } else {
        skipped = reorder_.SkipGap();
        Drain();
      }
      CountGap(skipped);
      r = reorder_.Put(seq, item);
    }
    if (r == ReorderBuffer<Item>::Insert::kLate || r == ReorderBuffer<Item>::Insert::kDuplicate) {
      late_.fetch_add(1, std::memory_order_relaxed);
      std::int64_t suppressed = 0;
      if (limiter_->Allow("stream", "seq arrived after its turn", now, &suppressed)) {
        spdlog::warn("stream {:08x}: seq {} arrived after its turn (expected {}), dropped ({} similar suppressed)", s,
                     seq, reorder_.next(), suppressed);
      }
      return;
    }
    Drain();
  }

  /// END_OF_STREAM of stream `s` (≠ 0): its last seq is `last_seq` (0: empty).
  void End(std::uint32_t s, std::uint64_t last_seq, Clock::time_point now) {
    if (Finished(s)) return;  // repeated END
    if (s != stream_) StartStream(s, now);  // empty stream, or all of it lost
    end_pending_ = true;
    end_last_seq_ = last_seq;
    progress_at_ = now;
    spdlog::info("replayed stream {:08x}: end announced at seq {}", stream_, end_last_seq_);
    Pump(now);
  }

  /// Timeouts (gaps, idle) and the end of the stream; called every loop pass.
  void Pump(Clock::time_point now) {
    if (!in_stream()) return;
    if (!idle_ && reorder_.empty() && !end_pending_ && now - last_sample_at_ > opt_.idle_timeout) {
      // Nothing for a while and no END_OF_STREAM: a quiet stretch of the
      // recording, or a replay that went away. The next sample of the stream
      // resumes it, another stream replaces it.
      idle_ = true;
      spdlog::info("replayed stream {:08x}: no sample for {} s (idle)", stream_,
                   std::chrono::duration_cast<std::chrono::seconds>(opt_.idle_timeout).count());
    }
    if (reorder_.next() != progress_seq_) {
      progress_seq_ = reorder_.next();
      progress_at_ = now;
    }
    const bool waiting = !reorder_.empty() || (end_pending_ && reorder_.next() <= end_last_seq_);
    if (waiting && now - progress_at_ > opt_.reorder_timeout) GiveUpGap(now);
    if (end_pending_ && reorder_.next() > end_last_seq_) Finish();
  }

  /// The current stream (0: none yet).
  [[nodiscard]] std::uint32_t stream() const { return stream_; }
  /// A stream is current and not finished.
  [[nodiscard]] bool in_stream() const { return stream_ != 0 && !Finished(stream_); }
  /// In a stream and not idle: the service paces the replay with progress statuses.
  [[nodiscard]] bool replaying() const { return in_stream() && !idle_; }
  [[nodiscard]] bool idle() const { return idle_; }
  [[nodiscard]] bool end_pending() const { return end_pending_; }
  [[nodiscard]] std::uint64_t end_last_seq() const { return end_last_seq_; }
  /// The seq processed next (every smaller one was processed or given up).
  [[nodiscard]] std::uint64_t next_seq() const { return reorder_.next(); }
  [[nodiscard]] std::size_t buffered() const { return reorder_.size(); }
  [[nodiscard]] bool Finished(std::uint32_t s) const {
    return std::find(finished_.begin(), finished_.end(), s) != finished_.end();
  }
  /// Seqs given up in the current stream.
  [[nodiscard]] std::int64_t stream_gaps() const { return stream_gaps_; }
  /// Totals since start (thread-safe).
  [[nodiscard]] std::int64_t gaps() const { return gaps_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t late() const { return late_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t streams_finished() const { return streams_finished_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::size_t kFinishedKept = 16;  // last few, to ignore stragglers

  void StartStream(std::uint32_t s, Clock::time_point now) {
    if (in_stream()) {
      // A new replay while another was unfinished: process what is buffered
      // of the old one (gaps skipped) and forget it.
      while (!reorder_.empty()) {
        gaps_.fetch_add(static_cast<std::int64_t>(reorder_.SkipGap()), std::memory_order_relaxed);
        Drain();
      }
      spdlog::warn("replayed stream {:08x} abandoned unfinished: stream {:08x} started", stream_, s);
      Remember(stream_);
    }
    stream_ = s;
    idle_ = false;
    reorder_.Reset(1);
    end_pending_ = false;
    stream_gaps_ = 0;
    progress_at_ = now;
    progress_seq_ = 1;
    spdlog::info("replayed stream {:08x} started", s);
    sink_->OnStreamStart(s);
  }

  void GiveUpGap(Clock::time_point now) {
    std::uint64_t skipped = 0;
    if (!reorder_.empty()) {
      skipped = reorder_.SkipGap();
    } else {  // end announced, the tail never came
      skipped = end_last_seq_ + 1 - reorder_.next();
      reorder_.Reset(end_last_seq_ + 1);
    }
    CountGap(skipped);
    std::int64_t suppressed = 0;
    if (limiter_->Allow("stream", "samples never arrived", now, &suppressed)) {
      spdlog::warn("stream {:08x}: {} sample(s) from seq {} never arrived within {} s, skipped", stream_, skipped,
                   progress_seq_, std::chrono::duration<double>(opt_.reorder_timeout).count());
    }
    Drain();
    progress_seq_ = reorder_.next();
    progress_at_ = now;
  }

  void Finish() {
    end_pending_ = false;
    sink_->OnStreamFinish(stream_);
    Remember(stream_);
    streams_finished_.fetch_add(1, std::memory_order_relaxed);
  }

  void Drain() {
    while (reorder_.PopReady(&ready_)) sink_->Process(ready_);
  }
  void CountGap(std::uint64_t skipped) {
    gaps_.fetch_add(static_cast<std::int64_t>(skipped), std::memory_order_relaxed);
    stream_gaps_ += static_cast<std::int64_t>(skipped);
  }
  void Remember(std::uint32_t s) {
    finished_.push_back(s);
    if (finished_.size() > kFinishedKept) finished_.pop_front();
  }

  Options opt_;
  Sink* sink_;
  LogRateLimiter* limiter_;
  ReorderBuffer<Item> reorder_;
  Item ready_{};

  std::uint32_t stream_ = 0;
  std::deque<std::uint32_t> finished_;
  bool end_pending_ = false;
  std::uint64_t end_last_seq_ = 0;
  Clock::time_point progress_at_{};  // last time next_seq() moved
  std::uint64_t progress_seq_ = 0;
  Clock::time_point last_sample_at_{};
  bool idle_ = false;
  std::int64_t stream_gaps_ = 0;
  std::atomic<std::int64_t> gaps_{0}, late_{0}, streams_finished_{0};
};

}  // namespace ssrbias::dds
