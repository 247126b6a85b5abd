// The network clock's rules (network_clock.hpp).
#include "ssrbias/core/network_clock.hpp"

#include "test_scenario.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

using V = NetworkClock::Verdict;

// One, two or three radars on a line 100 km apart.
PipelineOptions Radars(int n) {
  PipelineOptions o = test::TwoRadarOptions();
  if (n == 1) o.network.radars.pop_back();
  if (n == 3) {
    o.network.radars.push_back(o.network.radars[0]);
    o.network.radars.back().id = "R3";
    o.network.radars.back().x_m = 100000.0;
  }
  return o;
}

TEST(NetworkClock, WindowAndLateTolerance) {
  const PipelineOptions o = Radars(2);
  const PipelineContext ctx(o, nullptr);
  NetworkClock c(ctx);
  EXPECT_EQ(c.Judge(0, 100.0), V::kOnTime);
  EXPECT_EQ(c.Judge(1, 100.0 + o.estimation.clock_window_s), V::kOnTime);
  EXPECT_EQ(c.Judge(0, 100.0 + 3 * o.estimation.clock_window_s), V::kOutlier);
  EXPECT_EQ(c.now(), 100.0 + o.estimation.clock_window_s);
  EXPECT_EQ(c.Judge(1, 100.0 + o.estimation.clock_window_s - 0.5 * o.estimation.late_tolerance_s), V::kOnTime);
  EXPECT_EQ(c.Judge(1, 100.0 + o.estimation.clock_window_s - 2.0 * o.estimation.late_tolerance_s), V::kBackwards);
  EXPECT_EQ(c.Judge(0, NetworkClock::kMaxTimeS * 2), V::kOutlier);
  EXPECT_EQ(c.Judge(0, std::nan("")), V::kOutlier);
}

// A new epoch needs a strict majority of the active radars (movers counted).
TEST(NetworkClock, MajorityMovesTheNetwork) {
  const PipelineOptions o = Radars(3);
  const PipelineContext ctx(o, nullptr);
  NetworkClock c(ctx);
  for (int r = 0; r < 3; ++r) ASSERT_EQ(c.Judge(r, 10.0 + r), V::kOnTime);
  // Radar 0 alone moves to +1 h: never followed.
  for (int k = 0; k < 10; ++k) EXPECT_EQ(c.Judge(0, 3600.0 + 4 * k), V::kOutlier);
  // Radar 1 joins it: 2 of 3 → the network follows at radar 1's third plot.
  EXPECT_EQ(c.Judge(1, 3601.0), V::kOutlier);
  EXPECT_EQ(c.Judge(1, 3605.0), V::kOutlier);
  EXPECT_EQ(c.Judge(1, 3609.0), V::kJump);
  EXPECT_EQ(c.jumps(), 1);
  EXPECT_EQ(c.Judge(0, 3640.0), V::kOnTime);
  // Radar 2 left in the old epoch is now the outlier.
  EXPECT_EQ(c.Judge(2, 20.0), V::kOutlier);
}

// Scattered wild stamps never form an epoch: each breaks the previous one's run.
TEST(NetworkClock, ScatteredStampsNeverMoveIt) {
  const PipelineOptions o = Radars(1);
  const PipelineContext ctx(o, nullptr);
  NetworkClock c(ctx);
  double t = 0.0;
  for (int k = 0; k < 200; ++k) {
    t += 4.0;
    ASSERT_EQ(c.Judge(0, t), V::kOnTime);
    if (k % 10 == 5) {
      EXPECT_EQ(c.Judge(0, k % 20 == 5 ? 1e6 + k * 1e4 : -1e6 - k * 1e4), V::kOutlier);
    }
  }
  EXPECT_EQ(c.jumps(), 0);
}

}  // namespace
}  // namespace ssrbias
