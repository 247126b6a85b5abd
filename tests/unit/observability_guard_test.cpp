// The observability guard of a network block (observability_guard.hpp), on
// blocks built sample by sample: a spread geometry passes, too few samples
// or an unobservable geometry is refused, the single-transponder rule lets
// ΔR/K-inseparable fixed-transponder data through, and a delay nobody pins
// down takes the range offset with it.
#include "ssrbias/core/observability_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias {
namespace {

// The sensitivity of a plot's plane position to (ΔR, K, Δθ) at range R and
// azimuth a (measurement_model.hpp, up to sign), and to the delay: ΔR's.
Mat23 Sensitivity(double R, double a) {
  const Vec2 u(std::sin(a), std::cos(a)), t(std::cos(a), -std::sin(a));
  Mat23 H;
  H.col(0) = u;
  H.col(1) = R * u;
  H.col(2) = R * t;
  return H;
}

NetSample Sample(RadarIndex r, double R, double a, int slot = -1) {
  NetSample s;
  s.m = 1;
  s.radar[0] = r;
  s.H[0] = Sensitivity(R, a);
  s.h = s.H[0].col(0);
  s.R = Mat2::Identity() * 900.0;  // 30 m per axis
  s.slot = slot;
  return s;
}

struct Judged {
  std::vector<char> updated;
  int refused = 0;
};

Judged Judge(const EstimationOptions& e, NetworkBlock& b, const std::vector<double>& sp, std::vector<int> ft) {
  b.Complete();
  Judged j;
  j.updated.assign(b.radars(), 0);
  j.refused = ObservabilityGuard(e).Judge(b, sp, ft, &j.updated);
  return j;
}

TEST(ObservabilityGuard, SpreadGeometryPassesAndEmptyRadarsAreNotJudged) {
  EstimationOptions e;
  NetworkBlock b(3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uR(20e3, 200e3), ua(0.0, 2.0 * kPi);
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(b.Add(Sample(k % 2, uR(rng), ua(rng))));
  const Judged j = Judge(e, b, {}, {0, 0, 0});
  EXPECT_EQ(j.updated, (std::vector<char>{1, 1, 0}));  // radar 2: no data, neither passed nor refused
  EXPECT_EQ(j.refused, 0);
}

TEST(ObservabilityGuard, TooFewSamplesAreRefused) {
  EstimationOptions e;
  NetworkBlock b(1);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> uR(20e3, 200e3), ua(0.0, 2.0 * kPi);
  for (int k = 0; k < e.min_pairs_per_block - 1; ++k) ASSERT_TRUE(b.Add(Sample(0, uR(rng), ua(rng))));
  EXPECT_EQ(Judge(e, b, {}, {0}).refused, 1);
  ASSERT_TRUE(b.Add(Sample(0, uR(rng), ua(rng))));
  EXPECT_EQ(Judge(e, b, {}, {0}).refused, 0);
}

// Every sample at one range and azimuth (one fixed transponder, no
// traffic): ΔR and K are one direction, the information is singular.
TEST(ObservabilityGuard, UnobservableGeometryIsRefusedUnlessTheRangeGainRuleApplies) {
  EstimationOptions e;
  NetworkBlock b(1);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(b.Add(Sample(0, 100e3, 0.7)));
  const Judged traffic = Judge(e, b, {}, {0});
  EXPECT_EQ(traffic.updated[0], 0);
  EXPECT_EQ(traffic.refused, 1);
  // The same block from fixed-transponder plots: K constrained, it passes.
  const Judged ft = Judge(e, b, {}, {20});
  EXPECT_EQ(ft.updated[0], 1);
  EXPECT_EQ(ft.refused, 0);
  // The rule alone: the K prior makes this information well conditioned.
  const Mat3 D = ObservabilityGuard::ReducedInformation(b, {})[0];
  ObservabilityGuard guard(e);
  EXPECT_TRUE(guard.ObservableWithRangeGainPrior(D));
  EXPECT_FALSE(guard.Observable(D, 20, false));
  EXPECT_TRUE(guard.Observable(D, 20, true));
  EXPECT_FALSE(guard.Observable(D, 5, true));  // the count comes first
}

// One aircraft's plots of one radar on one delay slot: the delay and ΔR
// move the plots alike. Without a prior on the delay the block cannot tell
// them apart (refused); a tight prior on it leaves ΔR observable.
TEST(ObservabilityGuard, ADelayWithoutPriorTakesTheRangeOffsetWithIt) {
  EstimationOptions e;
  NetworkBlock b(1);
  b.EnsureSlots(1);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> uR(20e3, 200e3), ua(0.0, 2.0 * kPi);
  for (int k = 0; k < 30; ++k) ASSERT_TRUE(b.Add(Sample(0, uR(rng), ua(rng), 0)));
  EXPECT_EQ(Judge(e, b, {0.0}, {0}).refused, 1);
  EXPECT_EQ(Judge(e, b, {1e6}, {0}).refused, 0);
  // Eliminating the delay takes information away, never adds it.
  const Mat3 with_prior = ObservabilityGuard::ReducedInformation(b, {1e6})[0];
  const Mat3 raw = b.Lrr.block<3, 3>(0, 0);
  EXPECT_LT(with_prior(0, 0), raw(0, 0));
  EXPECT_GT(with_prior(0, 0), 0.0);
}

}  // namespace
}  // namespace ssrbias
