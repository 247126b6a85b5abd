// A first-in first-out queue on one growing buffer: push at the back, pop at
// the front, no allocation once its capacity covers the longest it has been
// (std::deque allocates and frees a block every few elements, so a queue
// that is pushed and popped per plot would allocate on the per-plot path).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace ssrbias {

template <typename T>
class FifoRing {
 public:
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  void clear() {
    head_ = 0;
    size_ = 0;
  }
  void push_back(const T& v) {
    if (size_ == buf_.size()) Grow();
    buf_[(head_ + size_) & (buf_.size() - 1)] = v;
    ++size_;
  }
  /// Precondition: !empty().
  [[nodiscard]] const T& front() const { return buf_[head_]; }
  void pop_front() {
    head_ = (head_ + 1) & (buf_.size() - 1);
    --size_;
  }
  /// The i-th element from the front (i < size()).
  [[nodiscard]] const T& operator[](std::size_t i) const { return buf_[(head_ + i) & (buf_.size() - 1)]; }

 private:
  // Capacity stays a power of two, so an index wraps with a mask.
  void Grow() {
    std::vector<T> next(buf_.empty() ? 16 : 2 * buf_.size());
    for (std::size_t i = 0; i < size_; ++i) next[i] = std::move(buf_[(head_ + i) & (buf_.size() - 1)]);
    buf_ = std::move(next);
    head_ = 0;
  }
  std::vector<T> buf_;
  std::size_t head_ = 0, size_ = 0;
};

}  // namespace ssrbias
