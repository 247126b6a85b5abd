// Re-sequencing of a replayed stream (see idl/ssrbias_msgs.idl "Sequencing").
//
// ssrbias-replay numbers plots and tracks 1, 2, 3, ... in the order the
// offline replay processes them and publishes them on several topics; each
// topic arrives in order but the topics interleave arbitrarily. The buffer
// releases items strictly in seq order. A seq that never comes (a sample lost
// upstream, a replay started before the daemon) would stall it, so the owner
// calls SkipGap() after a timeout, and an item too far ahead (beyond the
// capacity) forces the same. Storage is a ring of `capacity` slots indexed by
// seq: no allocation after construction.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ssrbias::dds {

template <class T>
class ReorderBuffer {
 public:
  enum class Insert { kStored, kLate, kDuplicate, kTooFarAhead };

  /// `first`: the seq expected first.
  explicit ReorderBuffer(std::size_t capacity, std::uint64_t first = 1)
      : slots_(RoundUp(capacity)), mask_(slots_.size() - 1), next_(first) {}

  /// kLate: seq already released or skipped (dropped by the caller);
  /// kTooFarAhead: seq ≥ next() + capacity (caller SkipGap()s, then retries).
  Insert Put(std::uint64_t seq, const T& item) {
    if (seq < next_) return Insert::kLate;
    if (seq - next_ >= slots_.size()) return Insert::kTooFarAhead;
    Slot& s = slots_[seq & mask_];
    if (s.used) return Insert::kDuplicate;
    s.used = true;
    s.seq = seq;
    s.item = item;
    ++size_;
    return Insert::kStored;
  }

  /// The item with seq == next(), if present (then next() advances).
  bool PopReady(T* out) {
    Slot& s = slots_[next_ & mask_];
    if (!s.used || s.seq != next_) return false;
    *out = s.item;
    s.used = false;
    --size_;
    ++next_;
    return true;
  }

  /// Gives up on the missing seqs before the smallest stored one; returns how
  /// many were skipped (0 when empty or nothing is missing).
  std::uint64_t SkipGap() {
    if (size_ == 0) return 0;
    for (std::uint64_t k = 0; k < slots_.size(); ++k) {
      const Slot& s = slots_[(next_ + k) & mask_];
      if (s.used && s.seq == next_ + k) {
        next_ += k;
        return k;
      }
    }
    return 0;  // unreachable: a stored seq lies within [next_, next_ + capacity)
  }

  /// Drops every stored item and expects `first` next.
  void Reset(std::uint64_t first) {
    for (Slot& s : slots_) s.used = false;
    size_ = 0;
    next_ = first;
  }

  [[nodiscard]] std::uint64_t next() const { return next_; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }

 private:
  struct Slot {
    bool used = false;
    std::uint64_t seq = 0;
    T item{};
  };
  static std::size_t RoundUp(std::size_t n) {
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
  }

  std::vector<Slot> slots_;
  std::size_t mask_;
  std::uint64_t next_;
  std::size_t size_ = 0;
};

}  // namespace ssrbias::dds
