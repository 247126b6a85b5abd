// The replay-stream state machine of ssrbiasd (stream_sequencer.hpp), without
// DDS: items are their own seq numbers, the sink records what it was told.
#include "ssrbias/dds/stream_sequencer.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace ssrbias::dds {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

struct Item {
  std::uint32_t stream = 0;
  std::uint64_t seq = 0;
};

// Records each call as "start A", "A:3", "finish A" (A: the stream in hex).
class Recorder final : public StreamSequencer<Item>::Sink {
 public:
  void OnStreamStart(std::uint32_t s) override { events.push_back("start " + Hex(s)); }
  void Process(const Item& i) override {
    events.push_back(Hex(i.stream) + ":" + std::to_string(i.seq));
    ASSERT_TRUE(seq_->in_stream());
  }
  void OnStreamFinish(std::uint32_t s) override {
    // During the finish the stream is still current (the block wait of the
    // service depends on it) and not yet finished.
    EXPECT_TRUE(seq_->in_stream());
    EXPECT_FALSE(seq_->Finished(s));
    events.push_back("finish " + Hex(s));
  }
  static std::string Hex(std::uint32_t s) { return fmt::format("{:x}", s); }

  StreamSequencer<Item>* seq_ = nullptr;
  std::vector<std::string> events;
};

class StreamSequencerTest : public ::testing::Test {
 protected:
  StreamSequencerTest() : seq_(Options(), &sink_, &limiter_) { sink_.seq_ = &seq_; }
  static StreamSequencer<Item>::Options Options() {
    StreamSequencer<Item>::Options o;
    o.capacity = 8;
    o.reorder_timeout = seconds{2};
    o.idle_timeout = seconds{30};
    return o;
  }
  void Put(std::uint32_t s, std::uint64_t q, Clock::duration at = {}) { seq_.Sample(s, q, Item{s, q}, t0_ + at); }
  using Events = std::vector<std::string>;

  Recorder sink_;
  LogRateLimiter limiter_{10.0, 1000};
  StreamSequencer<Item> seq_;
  Clock::time_point t0_ = Clock::now();
};

TEST_F(StreamSequencerTest, ProcessesInSeqOrderAndFinishesAtTheAnnouncedEnd) {
  Put(0xa, 3);
  Put(0xa, 1);
  EXPECT_EQ(seq_.buffered(), 1u);
  Put(0xa, 2);
  EXPECT_EQ(seq_.next_seq(), 4u);
  seq_.End(0xa, 4, t0_);
  EXPECT_TRUE(seq_.end_pending());
  EXPECT_EQ(seq_.streams_finished(), 0);
  Put(0xa, 4);
  seq_.Pump(t0_);
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:2", "a:3", "a:4", "finish a"}));
  EXPECT_TRUE(seq_.Finished(0xa));
  EXPECT_FALSE(seq_.in_stream());
  EXPECT_FALSE(seq_.replaying());
  EXPECT_EQ(seq_.streams_finished(), 1);
  EXPECT_EQ(seq_.gaps(), 0);
  EXPECT_EQ(seq_.late(), 0);
  EXPECT_EQ(seq_.end_last_seq(), 4u);
}

TEST_F(StreamSequencerTest, StragglersAndRepeatedEndsOfAFinishedStreamAreIgnored) {
  Put(0xa, 1);
  seq_.End(0xa, 1, t0_);
  ASSERT_TRUE(seq_.Finished(0xa));
  Put(0xa, 2);  // straggler past the announced end
  seq_.End(0xa, 1, t0_);  // repeated END
  seq_.Pump(t0_ + seconds{10});
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "finish a"}));
  EXPECT_EQ(seq_.late(), 1);
  EXPECT_EQ(seq_.streams_finished(), 1);
}

TEST_F(StreamSequencerTest, AMissingSeqIsGivenUpAfterTheTimeoutWithoutProgress) {
  Put(0xa, 1);
  Put(0xa, 3);
  seq_.Pump(t0_);                       // the progress to seq 2 is seen at t0
  seq_.Pump(t0_ + milliseconds{1999});  // not yet
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1"}));
  seq_.Pump(t0_ + milliseconds{2001});
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:3"}));
  EXPECT_EQ(seq_.gaps(), 1);
  EXPECT_EQ(seq_.stream_gaps(), 1);
  Put(0xa, 2, seconds{3});  // after its turn
  EXPECT_EQ(seq_.late(), 1);
  EXPECT_EQ(sink_.events.size(), 3u);
}

TEST_F(StreamSequencerTest, AnAnnouncedTailThatNeverComesIsGivenUpThenTheStreamFinishes) {
  Put(0xa, 1);
  Put(0xa, 2);
  seq_.End(0xa, 5, t0_ + seconds{1});
  EXPECT_TRUE(seq_.in_stream());
  seq_.Pump(t0_ + seconds{2});  // 1 s after the END: still waiting
  EXPECT_TRUE(seq_.in_stream());
  seq_.Pump(t0_ + seconds{4});
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:2", "finish a"}));
  EXPECT_EQ(seq_.stream_gaps(), 3);
  EXPECT_EQ(seq_.gaps(), 3);
  EXPECT_EQ(seq_.next_seq(), 6u);
}

TEST_F(StreamSequencerTest, AnEmptyStreamStartsAndFinishesOnItsEnd) {
  seq_.End(0xb, 0, t0_);
  EXPECT_EQ(sink_.events, (Events{"start b", "finish b"}));
  EXPECT_TRUE(seq_.Finished(0xb));
}

TEST_F(StreamSequencerTest, ASampleBeyondTheWindowGivesUpTheOldestGap) {
  Put(0xa, 1);
  Put(0xa, 3);      // 2 missing
  Put(0xa, 11);     // 11 - 2 >= 8: give up 2, process 3; 11 - 4 < 8: stored
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:3"}));
  EXPECT_EQ(seq_.gaps(), 1);
  for (std::uint64_t q = 4; q <= 10; ++q) Put(0xa, q);
  EXPECT_EQ(sink_.events.size(), 3u + 8u);
  EXPECT_EQ(sink_.events.back(), "a:11");
  Put(0xa, 40);     // window empty: jump to 40, 12..39 given up
  EXPECT_EQ(sink_.events.back(), "a:40");
  EXPECT_EQ(seq_.gaps(), 1 + 28);
  EXPECT_EQ(seq_.stream_gaps(), 1 + 28);
}

TEST_F(StreamSequencerTest, DuplicatesAreDroppedAndCountedLate) {
  Put(0xa, 1);
  Put(0xa, 3);
  Put(0xa, 3);  // duplicate while buffered
  Put(0xa, 1);  // duplicate after its turn
  EXPECT_EQ(seq_.late(), 2);
  Put(0xa, 2);
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:2", "a:3"}));
}

TEST_F(StreamSequencerTest, ANewStreamAbandonsTheUnfinishedOneAfterProcessingWhatItBuffered) {
  Put(0xa, 1);
  Put(0xa, 3);
  Put(0xa, 5);
  Put(0xb, 1, seconds{1});
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:3", "a:5", "start b", "b:1"}));
  EXPECT_EQ(seq_.stream(), 0xbu);
  EXPECT_TRUE(seq_.Finished(0xa));
  EXPECT_EQ(seq_.streams_finished(), 0);  // abandoned, not finished
  EXPECT_EQ(seq_.gaps(), 2);              // the old stream's gaps count in the total...
  EXPECT_EQ(seq_.stream_gaps(), 0);       // ...not in the new stream's
  Put(0xa, 2);                            // straggler of the abandoned stream
  EXPECT_EQ(seq_.late(), 1);
  EXPECT_EQ(sink_.events.size(), 6u);
}

TEST_F(StreamSequencerTest, AQuietStreamGoesIdleAndItsNextSampleResumesIt) {
  Put(0xa, 1);
  EXPECT_TRUE(seq_.replaying());
  seq_.Pump(t0_ + seconds{29});
  EXPECT_FALSE(seq_.idle());
  seq_.Pump(t0_ + seconds{31});
  EXPECT_TRUE(seq_.idle());
  EXPECT_TRUE(seq_.in_stream());
  EXPECT_FALSE(seq_.replaying());
  Put(0xa, 2, seconds{40});
  EXPECT_FALSE(seq_.idle());
  EXPECT_TRUE(seq_.replaying());
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "a:2"}));
}

TEST_F(StreamSequencerTest, AStreamWaitingForItsEndDoesNotGoIdle) {
  Put(0xa, 1);
  seq_.End(0xa, 2, t0_);
  // The missing seq 2 is given up after 2 s, long before the idle timeout:
  // the stream finishes instead.
  seq_.Pump(t0_ + seconds{31});
  EXPECT_FALSE(seq_.idle());
  EXPECT_EQ(sink_.events, (Events{"start a", "a:1", "finish a"}));
}

TEST_F(StreamSequencerTest, OnlyTheLastSixteenFinishedStreamsAreRemembered) {
  for (std::uint32_t s = 1; s <= 17; ++s) seq_.End(s, 0, t0_);
  EXPECT_EQ(seq_.streams_finished(), 17);
  EXPECT_FALSE(seq_.Finished(1));
  EXPECT_TRUE(seq_.Finished(2));
  EXPECT_TRUE(seq_.Finished(17));
}

}  // namespace
}  // namespace ssrbias::dds
