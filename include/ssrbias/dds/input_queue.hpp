// Bounded, lock-protected hand-off from the DDS listener threads to the one
// processing thread (Fast DDS examples: the listener only enqueues).
//
// The queue has lanes — ssrbiasd gives each radar's plot topic its own, and
// one to tracks and control — each with its own capacity: a flood on one
// radar fills and drops only its own lane, never another radar's.
// Push never blocks the DDS thread: when a lane holds `capacity` items the
// item is dropped and counted against that lane. PopAll hands the consumer
// every pending item of every lane merged back into arrival order (a
// ticket taken under the lock), so the processing order is exactly the one
// a single queue would give. The consumer swaps the pending vectors out
// under the lock, so all vectors keep their capacity and the steady state
// allocates nothing. The consumer is woken only when it is waiting.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

namespace ssrbias::dds {

template <class T>
class InputQueue {
 public:
  /// `lanes` lanes of `capacity` items each.
  explicit InputQueue(std::size_t capacity, std::size_t lanes = 1)
      : capacity_(capacity), lanes_(lanes == 0 ? 1 : lanes), taken_(lanes_.size()) {
    for (Lane& l : lanes_) l.pending.reserve(capacity);
    for (auto& t : taken_) t.reserve(capacity);
  }

  /// false (and counted against the lane) when that lane is full or the queue closed.
  bool TryPush(const T& item, std::size_t lane = 0) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Lane& l = lanes_[lane < lanes_.size() ? lane : 0];
      if (closed_ || l.pending.size() >= capacity_) {
        ++l.dropped;
        return false;
      }
      l.pending.push_back({ticket_++, item});
      if (l.pending.size() > l.high_water) l.high_water = l.pending.size();
      ++size_;
      wake = waiting_;
    }
    if (wake) cv_.notify_one();
    return true;
  }

  /// n items at once under one lock (a batch sample): make(i) builds the
  /// i-th. What does not fit in the lane is dropped and counted. Returns the
  /// number pushed.
  template <class Make>
  std::size_t PushEach(std::size_t n, std::size_t lane, Make make) {
    std::size_t pushed = 0;
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Lane& l = lanes_[lane < lanes_.size() ? lane : 0];
      for (std::size_t i = 0; i < n; ++i) {
        if (closed_ || l.pending.size() >= capacity_) {
          l.dropped += n - i;
          break;
        }
        l.pending.push_back({ticket_++, make(i)});
        ++pushed;
      }
      if (l.pending.size() > l.high_water) l.high_water = l.pending.size();
      size_ += pushed;
      wake = waiting_ && pushed > 0;
    }
    if (wake) cv_.notify_one();
    return pushed;
  }

  /// Moves every pending item of every lane to *batch (cleared first,
  /// capacity kept) in arrival order, waiting until there is one, the
  /// deadline passes or Close()/Wake(). Returns false once closed and empty.
  bool PopAll(std::vector<T>* batch, std::chrono::steady_clock::time_point deadline) {
    batch->clear();
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (size_ == 0 && !closed_ && !woken_) {
        waiting_ = true;
        cv_.wait_until(lock, deadline, [&] { return size_ != 0 || closed_ || woken_; });
        waiting_ = false;
      }
      woken_ = false;
      for (std::size_t i = 0; i < lanes_.size(); ++i) {
        taken_[i].clear();
        lanes_[i].pending.swap(taken_[i]);
      }
      size_ = 0;
      if (closed_) closed_seen_ = true;
    }
    Merge(batch);
    return !(closed_seen_ && batch->empty());
  }

  /// Wakes the consumer (e.g. to stop, or a control event) without an item.
  void Wake() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      woken_ = true;
    }
    cv_.notify_one();
  }

  /// After Close, TryPush refuses (counted as dropped) and PopAll drains then returns false.
  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }

  /// Dropped items, all lanes.
  [[nodiscard]] std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::uint64_t n = 0;
    for (const Lane& l : lanes_) n += l.dropped;
    return n;
  }
  [[nodiscard]] std::uint64_t dropped(std::size_t lane) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return lane < lanes_.size() ? lanes_[lane].dropped : 0;
  }
  /// The most items a lane held at once, over all lanes.
  [[nodiscard]] std::size_t high_water() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t n = 0;
    for (const Lane& l : lanes_) n = l.high_water > n ? l.high_water : n;
    return n;
  }
  /// Capacity of one lane.
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] std::size_t lanes() const { return lanes_.size(); }

 private:
  struct Entry {
    std::uint64_t ticket;
    T item;
  };
  struct Lane {
    std::vector<Entry> pending;
    std::uint64_t dropped = 0;
    std::size_t high_water = 0;
  };

  // Each taken lane is in ticket order; a k-way merge by ticket restores the
  // arrival order. Lanes are few (radars + 1) and most batches come from one
  // or two of them: a linear scan of the heads is cheaper than a heap here.
  void Merge(std::vector<T>* batch) {
    std::size_t total = 0, busy = 0, only = 0;
    for (std::size_t i = 0; i < taken_.size(); ++i) {
      total += taken_[i].size();
      if (!taken_[i].empty()) {
        ++busy;
        only = i;
      }
    }
    if (batch->capacity() < total) batch->reserve(total);
    if (busy <= 1) {
      if (busy == 1) for (const Entry& e : taken_[only]) batch->push_back(e.item);
      return;
    }
    heads_.assign(taken_.size(), 0);
    for (std::size_t n = 0; n < total; ++n) {
      std::size_t best = taken_.size();
      std::uint64_t best_ticket = 0;
      for (std::size_t i = 0; i < taken_.size(); ++i) {
        if (heads_[i] < taken_[i].size() && (best == taken_.size() || taken_[i][heads_[i]].ticket < best_ticket)) {
          best = i;
          best_ticket = taken_[i][heads_[i]].ticket;
        }
      }
      batch->push_back(taken_[best][heads_[best]++].item);
    }
  }

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Lane> lanes_;
  std::vector<std::vector<Entry>> taken_;  // consumer only
  std::vector<std::size_t> heads_;         // consumer only
  std::uint64_t ticket_ = 0;
  std::size_t size_ = 0;
  bool waiting_ = false;
  bool woken_ = false;
  bool closed_ = false;
  bool closed_seen_ = false;  // consumer only: closed when the last batch was taken
};

}  // namespace ssrbias::dds
