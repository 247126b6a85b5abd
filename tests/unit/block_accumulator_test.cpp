// The block accumulator (block_accumulator.hpp, paper eqs 27, 31, 34): its
// arrow-structured sums against a direct computation over the samples.
#include "ssrbias/core/block_accumulator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ssrbias {
namespace {

std::vector<PairSample> Samples(std::uint64_t seed, int n, int slots) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01;
  std::vector<PairSample> out;
  for (int k = 0; k < n; ++k) {
    PairSample s;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 6; ++j) s.H(i, j) = n01(rng);
    s.z = Vec2(n01(rng), n01(rng)) * 30.0;
    s.h = Vec2(n01(rng), n01(rng));
    const Mat2 A = Mat2::Random() * 10.0;
    s.R = A * A.transpose() + 100.0 * Mat2::Identity();
    s.slot = k % (slots + 1) == slots ? -1 : k % (slots + 1);  // some samples without a slot
    out.push_back(s);
  }
  return out;
}

TEST(BlockAccumulator, WeightedSumsAreInformationWithInverseNoise) {
  const auto samples = Samples(1, 40, 3);
  BlockAccumulator acc(BlockAccumulator::Mode::kWeighted);
  acc.EnsureSlots(3);
  Mat6 L = Mat6::Zero();
  Vec6 e = Vec6::Zero();
  std::array<Vec6, 3> lrb{Vec6::Zero(), Vec6::Zero(), Vec6::Zero()};
  std::array<double, 3> lbb{}, eb{};
  double half_trace = 0.0;
  for (const auto& s : samples) {
    acc.Add(s);
    const Mat2 W = s.R.inverse();
    L += s.H.transpose() * W * s.H;
    e += s.H.transpose() * W * s.z;
    half_trace += 0.5 * s.R.trace();
    if (s.slot >= 0) {
      lrb[s.slot] += s.H.transpose() * W * s.h;
      lbb[s.slot] += s.h.dot(W * s.h);
      eb[s.slot] += s.h.dot(W * s.z);
    }
  }
  EXPECT_EQ(acc.count(), 40);
  EXPECT_NEAR(acc.sum_half_trace_R(), half_trace, 1e-9 * half_trace);
  EXPECT_LT((acc.info().Lrr - L).norm(), 1e-12 * L.norm());
  EXPECT_LT((acc.info().er - e).norm(), 1e-12 * e.norm() + 1e-12);
  ASSERT_EQ(acc.info().touched.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(acc.info().touched[k], k);  // first-touch order
    EXPECT_LT((acc.info().slots[k].lrb - lrb[k]).norm(), 1e-12 * lrb[k].norm());
    EXPECT_NEAR(acc.info().slots[k].lbb, lbb[k], 1e-12 * lbb[k]);
    EXPECT_NEAR(acc.info().slots[k].eb, eb[k], 1e-9 * std::abs(eb[k]) + 1e-12);
  }
}

// LSE: unweighted sums (W = I) and the sandwich meat Σ Hᵀ R H.
TEST(BlockAccumulator, UnweightedSumsAndMeat) {
  const auto samples = Samples(2, 25, 2);
  BlockAccumulator acc(BlockAccumulator::Mode::kUnweighted);
  acc.EnsureSlots(2);
  Mat6 L = Mat6::Zero(), M = Mat6::Zero();
  Vec6 e = Vec6::Zero();
  double lbb0 = 0.0, mbb0 = 0.0;
  for (const auto& s : samples) {
    acc.Add(s);
    L += s.H.transpose() * s.H;
    M += s.H.transpose() * s.R * s.H;
    e += s.H.transpose() * s.z;
    if (s.slot == 0) {
      lbb0 += s.h.squaredNorm();
      mbb0 += s.h.dot(s.R * s.h);
    }
  }
  EXPECT_LT((acc.info().Lrr - L).norm(), 1e-12 * L.norm());
  EXPECT_LT((acc.info().er - e).norm(), 1e-12 * e.norm());
  EXPECT_LT((acc.meat().Lrr - M).norm(), 1e-12 * M.norm());
  EXPECT_NEAR(acc.info().slots[0].lbb, lbb0, 1e-12 * lbb0);
  EXPECT_NEAR(acc.meat().slots[0].lbb, mbb0, 1e-12 * mbb0);
}

// Weighted and unweighted agree when every R is the identity (docs/design.md: LSE
// differs from MSE unless every R_j is the same).
TEST(BlockAccumulator, WeightedEqualsUnweightedWithIdentityNoise) {
  auto samples = Samples(3, 20, 2);
  for (auto& s : samples) s.R = Mat2::Identity();
  BlockAccumulator w(BlockAccumulator::Mode::kWeighted), u(BlockAccumulator::Mode::kUnweighted);
  w.EnsureSlots(2);
  u.EnsureSlots(2);
  for (const auto& s : samples) {
    w.Add(s);
    u.Add(s);
  }
  EXPECT_LT((w.info().Lrr - u.info().Lrr).norm(), 1e-12 * u.info().Lrr.norm());
  EXPECT_LT((w.info().er - u.info().er).norm(), 1e-12 * u.info().er.norm());
  EXPECT_NEAR(w.info().slots[1].lbb, u.info().slots[1].lbb, 1e-12 * u.info().slots[1].lbb);
}

TEST(BlockAccumulator, ClearForgetsEverything) {
  const auto samples = Samples(4, 10, 2);
  BlockAccumulator acc(BlockAccumulator::Mode::kWeighted);
  acc.EnsureSlots(2);
  for (const auto& s : samples) acc.Add(s);
  acc.Clear();
  EXPECT_EQ(acc.count(), 0);
  EXPECT_EQ(acc.sum_half_trace_R(), 0.0);
  EXPECT_TRUE(acc.info().Lrr.isZero(0.0));
  EXPECT_TRUE(acc.info().er.isZero(0.0));
  EXPECT_TRUE(acc.info().touched.empty());
  for (const auto& sl : acc.info().slots) {
    EXPECT_TRUE(sl.lrb.isZero(0.0));
    EXPECT_EQ(sl.lbb, 0.0);
  }
  // Re-adding one sample gives exactly its own information.
  acc.Add(samples[0]);
  const Mat2 W = samples[0].R.inverse();
  EXPECT_LT((acc.info().Lrr - samples[0].H.transpose() * W * samples[0].H).norm(), 1e-12 * acc.info().Lrr.norm());
}

}  // namespace
}  // namespace ssrbias
