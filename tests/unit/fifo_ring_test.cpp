#include "ssrbias/core/fifo_ring.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <random>

namespace ssrbias {
namespace {

// Random pushes and pops (growth while wrapped included) give the same
// sequence as std::deque.
TEST(FifoRing, BehavesAsADequeUsedAsAQueue) {
  std::mt19937_64 g(7);
  FifoRing<int> ring;
  std::deque<int> ref;
  int next = 0;
  for (int step = 0; step < 20000; ++step) {
    // Phases that fill (grow while the head is not at 0) and drain.
    const bool fill = (step / 1000) % 2 == 0;
    if (ref.empty() || std::uniform_real_distribution<double>(0, 1)(g) < (fill ? 0.7 : 0.3)) {
      ring.push_back(next);
      ref.push_back(next++);
    } else {
      ASSERT_EQ(ring.front(), ref.front());
      ring.pop_front();
      ref.pop_front();
    }
    ASSERT_EQ(ring.size(), ref.size());
    ASSERT_EQ(ring.empty(), ref.empty());
    if (!ref.empty()) {
      ASSERT_EQ(ring[ref.size() - 1], ref.back());
    }
  }
  for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(ring[i], ref[i]);
  ring.clear();
  EXPECT_TRUE(ring.empty());
  ring.push_back(42);
  EXPECT_EQ(ring.front(), 42);
}

}  // namespace
}  // namespace ssrbias
