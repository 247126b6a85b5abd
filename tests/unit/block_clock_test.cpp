// The block clock (block_clock.hpp): blocks close at multiples of T of data
// time; the first plot starts the clock; a huge jump is capped.
#include "ssrbias/core/block_clock.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

TEST(BlockClock, FirstPlotStartsTheClockAndClosesNothing) {
  BlockClock c(60.0);
  EXPECT_FALSE(c.started());
  const auto first = c.AdvanceTo(1234.5);  // block 20: [1200, 1260)
  EXPECT_EQ(first.count, 0);
  EXPECT_TRUE(c.started());
  EXPECT_EQ(c.current_start(), 1200.0);
  EXPECT_EQ(c.AdvanceTo(1259.999).count, 0);
  EXPECT_EQ(c.AdvanceTo(1250.0).count, 0);  // earlier plot of another radar: nothing
}

TEST(BlockClock, ClosesAtMultiplesOfThePeriod) {
  BlockClock c(60.0);
  (void)c.AdvanceTo(10.0);
  const auto one = c.AdvanceTo(60.0);
  EXPECT_EQ(one.first, 0);
  EXPECT_EQ(one.count, 1);
  EXPECT_EQ(c.CloseTime(one.first), 60.0);
  EXPECT_EQ(c.current_start(), 60.0);
  // A gap of three blocks closes the three, in order.
  const auto three = c.AdvanceTo(250.0);
  EXPECT_EQ(three.first, 1);
  EXPECT_EQ(three.count, 3);
  EXPECT_EQ(c.CloseTime(three.first), 120.0);
  EXPECT_EQ(c.CloseTime(three.first + three.count - 1), 240.0);
  EXPECT_EQ(c.period(), 60.0);
}

// A replay at any speed gives the same blocks: only the time stamps count.
TEST(BlockClock, SameBlocksWhateverThePlotDensity) {
  BlockClock dense(30.0), sparse(30.0);
  std::int64_t nd = 0, ns = 0;
  for (double t = 0.0; t < 300.0; t += 0.5) nd += dense.AdvanceTo(t).count;
  for (double t = 0.0; t < 300.0; t += 7.0) ns += sparse.AdvanceTo(t).count;
  EXPECT_EQ(nd, 9);
  EXPECT_EQ(ns, 9);
  EXPECT_EQ(dense.current_start(), sparse.current_start());
}

TEST(BlockClock, AHugeJumpFiresAtMostTheCapAndRestartsThere) {
  BlockClock c(1.0);
  (void)c.AdvanceTo(0.5);
  const auto jump = c.AdvanceTo(1e9);
  EXPECT_EQ(jump.first, 0);
  EXPECT_EQ(jump.count, 10000);
  EXPECT_EQ(c.current_start(), 1e9);  // counting restarts at the new time
  EXPECT_EQ(c.AdvanceTo(1e9 + 0.5).count, 0);
  EXPECT_EQ(c.AdvanceTo(1e9 + 1.5).count, 1);
}

TEST(BlockClock, StepStartsTheNextBlock) {
  BlockClock c(60.0);
  (void)c.AdvanceTo(30.0);
  c.Step();  // end of data: the partial block was fired
  EXPECT_EQ(c.current_start(), 60.0);
  EXPECT_EQ(c.AdvanceTo(90.0).count, 0);
}

}  // namespace
}  // namespace ssrbias
