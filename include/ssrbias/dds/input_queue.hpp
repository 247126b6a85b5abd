// Bounded, lock-protected hand-off from the DDS listener threads to the one
// processing thread (Fast DDS examples: the listener only enqueues).
//
// Push never blocks the DDS thread: when the queue holds `capacity` items the
// item is dropped and counted. The consumer swaps the whole pending batch out
// under the lock, so both vectors keep their capacity and the steady state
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
  explicit InputQueue(std::size_t capacity) : capacity_(capacity) { pending_.reserve(capacity); }

  /// false (and counted) when full or closed.
  bool TryPush(const T& item) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (closed_ || pending_.size() >= capacity_) {
        ++dropped_;
        return false;
      }
      pending_.push_back(item);
      if (pending_.size() > high_water_) high_water_ = pending_.size();
      wake = waiting_;
    }
    if (wake) cv_.notify_one();
    return true;
  }

  /// Moves every pending item to *batch (cleared first, capacity kept),
  /// waiting until there is one, the deadline passes or Close()/Wake().
  /// Returns false once closed and empty.
  bool PopAll(std::vector<T>* batch, std::chrono::steady_clock::time_point deadline) {
    batch->clear();
    std::unique_lock<std::mutex> lock(mutex_);
    if (pending_.empty() && !closed_ && !woken_) {
      waiting_ = true;
      cv_.wait_until(lock, deadline, [&] { return !pending_.empty() || closed_ || woken_; });
      waiting_ = false;
    }
    woken_ = false;
    if (batch->capacity() < capacity_) batch->reserve(capacity_);
    pending_.swap(*batch);
    return !(closed_ && batch->empty());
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

  [[nodiscard]] std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }
  [[nodiscard]] std::size_t high_water() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return high_water_;
  }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> pending_;
  std::uint64_t dropped_ = 0;
  std::size_t high_water_ = 0;
  bool waiting_ = false;
  bool woken_ = false;
  bool closed_ = false;
};

}  // namespace ssrbias::dds
