// The listener → processing-thread queue and the replay re-sequencer.
#include "ssrbias/dds/input_queue.hpp"
#include "ssrbias/dds/reorder_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace ssrbias::dds {
namespace {

using Clock = std::chrono::steady_clock;

TEST(InputQueue, DropsAndCountsWhenFullNeverBlocks) {
  InputQueue<int> q(4);
  for (int i = 0; i < 6; ++i) q.TryPush(i);
  EXPECT_EQ(q.dropped(), 2u);
  std::vector<int> batch;
  ASSERT_TRUE(q.PopAll(&batch, Clock::now()));
  EXPECT_EQ(batch, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(q.TryPush(7));
  EXPECT_EQ(q.high_water(), 4u);
}

TEST(InputQueue, PopAllTimesOutAndStopsAfterClose) {
  InputQueue<int> q(8);
  std::vector<int> batch;
  const auto t0 = Clock::now();
  ASSERT_TRUE(q.PopAll(&batch, t0 + std::chrono::milliseconds{30}));
  EXPECT_TRUE(batch.empty());
  EXPECT_GE(Clock::now() - t0, std::chrono::milliseconds{25});
  q.TryPush(1);
  q.Close();
  EXPECT_FALSE(q.TryPush(2)) << "refused after Close";
  ASSERT_TRUE(q.PopAll(&batch, Clock::now() + std::chrono::seconds{1})) << "drains what is left";
  EXPECT_EQ(batch, (std::vector<int>{1}));
  EXPECT_FALSE(q.PopAll(&batch, Clock::now() + std::chrono::seconds{1}));
}

TEST(InputQueue, ProducersAndOneConsumerLoseNothingWithinCapacity) {
  InputQueue<int> q(1 << 16);
  constexpr int kPerProducer = 20000;
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p) {
    producers.emplace_back([&q, p] {
      for (int i = 0; i < kPerProducer; ++i) q.TryPush(p * kPerProducer + i);
    });
  }
  std::vector<int> all, batch;
  while (all.size() < 3u * kPerProducer) {
    q.PopAll(&batch, Clock::now() + std::chrono::milliseconds{50});
    all.insert(all.end(), batch.begin(), batch.end());
  }
  for (auto& t : producers) t.join();
  EXPECT_EQ(q.dropped(), 0u);
  std::sort(all.begin(), all.end());
  std::vector<int> expected(3 * kPerProducer);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(all, expected);
}

TEST(InputQueue, AFloodedLaneDropsOnlyItsOwnItems) {
  // Lane 0 is flooded far beyond its capacity; lane 1 (another radar) keeps
  // every item, and the batch comes back in arrival order across lanes.
  InputQueue<int> q(16, 3);
  std::vector<int> expected;
  for (int i = 0; i < 100; ++i) {
    if (q.TryPush(1000 + i, 0)) expected.push_back(1000 + i);
    if (i % 10 == 0) {
      ASSERT_TRUE(q.TryPush(i, 1)) << "lane 1 must never be full";
      expected.push_back(i);
    }
  }
  EXPECT_EQ(q.dropped(0), 84u);
  EXPECT_EQ(q.dropped(1), 0u);
  EXPECT_EQ(q.dropped(2), 0u);
  EXPECT_EQ(q.dropped(), 84u);
  EXPECT_EQ(q.high_water(), 16u);
  std::vector<int> batch;
  ASSERT_TRUE(q.PopAll(&batch, Clock::now()));
  EXPECT_EQ(batch, expected);
}

TEST(InputQueue, LanesMergeBackIntoArrivalOrderUnderConcurrentProducers) {
  // Three producers on three lanes, each tagging its items with a global
  // order taken under a shared lock at push time: the consumer must see that
  // order exactly (the processing order a single queue gives).
  InputQueue<int> q(1 << 16, 3);
  std::mutex order_lock;
  int next = 0;
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p) {
    producers.emplace_back([&, p] {
      for (int i = 0; i < 20000; ++i) {
        std::lock_guard<std::mutex> lock(order_lock);
        ASSERT_TRUE(q.TryPush(next++, static_cast<std::size_t>(p)));
      }
    });
  }
  std::vector<int> all, batch;
  while (all.size() < 60000u) {
    q.PopAll(&batch, Clock::now() + std::chrono::milliseconds{50});
    all.insert(all.end(), batch.begin(), batch.end());
  }
  for (auto& t : producers) t.join();
  std::vector<int> expected(60000);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(all, expected);
}

TEST(ReorderBuffer, ReleasesInSeqOrderWhateverTheInterleaving) {
  // Two "topics" each in order, interleaved at random: the order of a replay.
  std::mt19937 rng(3);
  std::vector<std::uint64_t> a, b;
  for (std::uint64_t s = 1; s <= 5000; ++s) (rng() % 3 ? a : b).push_back(s);
  ReorderBuffer<std::uint64_t> buf(8192);  // wider than any skew of this interleaving
  std::vector<std::uint64_t> out;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const bool take_a = j == b.size() || (i < a.size() && rng() % 2);
    const std::uint64_t s = take_a ? a[i++] : b[j++];
    ASSERT_EQ(buf.Put(s, s), ReorderBuffer<std::uint64_t>::Insert::kStored) << s;
    std::uint64_t v;
    while (buf.PopReady(&v)) out.push_back(v);
  }
  ASSERT_EQ(out.size(), 5000u);
  for (std::size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k], k + 1);
  EXPECT_TRUE(buf.empty());
}

TEST(ReorderBuffer, LateDuplicateTooFarAheadAndGaps) {
  ReorderBuffer<int> buf(8);
  EXPECT_EQ(buf.capacity(), 8u);
  EXPECT_EQ(buf.Put(3, 30), ReorderBuffer<int>::Insert::kStored);
  EXPECT_EQ(buf.Put(3, 31), ReorderBuffer<int>::Insert::kDuplicate);
  EXPECT_EQ(buf.Put(9, 90), ReorderBuffer<int>::Insert::kTooFarAhead) << "9 - 1 >= 8";
  int v = 0;
  EXPECT_FALSE(buf.PopReady(&v)) << "1 and 2 missing";
  EXPECT_EQ(buf.SkipGap(), 2u);
  ASSERT_TRUE(buf.PopReady(&v));
  EXPECT_EQ(v, 30);
  EXPECT_EQ(buf.next(), 4u);
  EXPECT_EQ(buf.Put(2, 20), ReorderBuffer<int>::Insert::kLate);
  EXPECT_EQ(buf.SkipGap(), 0u) << "empty";
  EXPECT_EQ(buf.Put(11, 110), ReorderBuffer<int>::Insert::kStored);
  buf.Reset(1);
  EXPECT_TRUE(buf.empty());
  EXPECT_EQ(buf.next(), 1u);
  EXPECT_EQ(buf.Put(1, 10), ReorderBuffer<int>::Insert::kStored);
  ASSERT_TRUE(buf.PopReady(&v));
  EXPECT_EQ(v, 10);
}

}  // namespace
}  // namespace ssrbias::dds
