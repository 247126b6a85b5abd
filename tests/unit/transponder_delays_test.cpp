// The transponder stage (transponder_delays.hpp): which delay the correction
// path applies — 0 until known, and 0 while σ ≥ apply_below_sigma_m.
#include "ssrbias/core/transponder_delays.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

const auto kNoRadarUncertainty = [](int) { return Mat6::Zero().eval(); };

TEST(TransponderDelays, NothingAppliedUntilKnown) {
  TransponderDelays d(TransponderOptions{});
  d.Ensure(3);
  EXPECT_EQ(d.size(), 3u);
  EXPECT_FALSE(d.known(1));
  EXPECT_EQ(d.Applied(1, kNoRadarUncertainty), 0.0);
}

TEST(TransponderDelays, KnownAfterARestartOrAPairUpdate) {
  TransponderDelays d(TransponderOptions{});
  d.Ensure(2);
  d.Restart(0, 45.0, 100.0);
  EXPECT_TRUE(d.known(0));
  EXPECT_EQ(d.Applied(0, kNoRadarUncertainty), 45.0);  // default: applied whatever its σ
  PairSample s;
  s.H.setZero();
  s.h = Vec2(1.0, 0.0);
  s.R = Mat2::Identity() * 100.0;
  s.z = Vec2(30.0, 0.0);
  d.filter().Update(1, 0, s, 0.0);
  EXPECT_TRUE(d.known(1));
  EXPECT_EQ(d.Applied(1, kNoRadarUncertainty), d.filter().bias(1));
  EXPECT_GT(d.Applied(1, kNoRadarUncertainty), 0.0);
}

TEST(TransponderDelays, AppliedOnlyBelowTheConfiguredSigma) {
  TransponderOptions o;
  o.apply_below_sigma_m = 4.0;
  TransponderDelays d(o);
  d.Ensure(1);
  d.Restart(0, 45.0, 25.0);  // σ = 5 m
  EXPECT_EQ(d.Applied(0, kNoRadarUncertainty), 0.0);
  d.Restart(0, 45.0, 9.0);  // σ = 3 m
  EXPECT_EQ(d.Applied(0, kNoRadarUncertainty), 45.0);
}

// The σ that decides includes the radar-bias uncertainty the delay inherits.
TEST(TransponderDelays, TheConsiderPartOfSigmaCounts) {
  TransponderOptions o;
  o.apply_below_sigma_m = 4.0;
  TransponderDelays d(o);
  d.Ensure(1);
  PairSample s;
  s.H.setZero();
  s.H(0, 0) = -1.0;  // ΔR of radar i enters the pair like the delay
  s.h = Vec2(1.0, 0.0);
  s.R = Mat2::Identity();
  s.z = Vec2(30.0, 0.0);
  for (int k = 0; k < 100; ++k) d.filter().Update(0, 0, s, 0.0);  // σ_EKF = 0.1 m
  EXPECT_NE(d.Applied(0, kNoRadarUncertainty), 0.0);
  Mat6 C = Mat6::Zero();
  C(0, 0) = 100.0;  // σ_ΔR = 10 m
  EXPECT_EQ(d.Applied(0, [&](int) { return C; }), 0.0);
}

}  // namespace
}  // namespace ssrbias
