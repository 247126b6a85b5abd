// Overload shedding (overload_shedder.hpp): threshold, hysteresis, episodes.
#include "ssrbias/dds/overload_shedder.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace ssrbias::dds {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

TEST(OverloadShedder, ShedsAboveTheBacklogUntilItFallsBelowHalfOfIt) {
  LogRateLimiter limiter;
  OverloadShedder s(0.25, &limiter);  // 250 ms
  const auto t0 = Clock::now();
  EXPECT_FALSE(s.ShouldShed(milliseconds{250}, 0, t0));  // at the threshold: not yet
  EXPECT_FALSE(s.shedding());
  EXPECT_TRUE(s.ShouldShed(milliseconds{251}, 0, t0));   // the plot that starts it is shed
  EXPECT_EQ(s.episodes(), 1);
  // Between half and the threshold: still shedding (no flapping).
  EXPECT_TRUE(s.ShouldShed(milliseconds{200}, 1, t0 + milliseconds{10}));
  EXPECT_TRUE(s.ShouldShed(milliseconds{125}, 2, t0 + milliseconds{20}));
  // Below half: over; that plot is not shed.
  EXPECT_FALSE(s.ShouldShed(milliseconds{124}, 3, t0 + milliseconds{1500}));
  EXPECT_FALSE(s.shedding());
  EXPECT_EQ(s.last_episode_shed(), 3);
  EXPECT_EQ(s.last_episode_duration(), milliseconds{1500});
  // Below the threshold again: no new episode.
  EXPECT_FALSE(s.ShouldShed(milliseconds{200}, 3, t0 + milliseconds{1600}));
  EXPECT_EQ(s.episodes(), 1);
}

TEST(OverloadShedder, EachEpisodeCountsItsOwnPlots) {
  LogRateLimiter limiter;
  OverloadShedder s(0.1, &limiter);
  const auto t0 = Clock::now();
  EXPECT_TRUE(s.ShouldShed(milliseconds{150}, 10, t0));
  EXPECT_FALSE(s.ShouldShed(milliseconds{0}, 15, t0 + milliseconds{100}));
  EXPECT_EQ(s.last_episode_shed(), 5);
  EXPECT_TRUE(s.ShouldShed(milliseconds{101}, 20, t0 + milliseconds{200}));
  EXPECT_EQ(s.episodes(), 2);
  EXPECT_FALSE(s.ShouldShed(milliseconds{49}, 27, t0 + milliseconds{700}));
  EXPECT_EQ(s.last_episode_shed(), 7);
  EXPECT_EQ(s.last_episode_duration(), milliseconds{500});
}

}  // namespace
}  // namespace ssrbias::dds
