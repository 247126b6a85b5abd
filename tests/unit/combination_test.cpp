// Per-radar combination of pair estimates (combination.hpp, paper §5): mean
// and Bayesian (covariance intersection with equal weights) on known inputs.
#include "ssrbias/core/combination.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace ssrbias {
namespace {

TEST(Combine, NothingToCombine) {
  Vec3 x;
  Mat3 P;
  EXPECT_FALSE(Combine({}, Combination::kMean, &x, &P));
  EXPECT_FALSE(Combine({}, Combination::kBayes, &x, &P));
}

TEST(Combine, OneEstimateIsPassedThrough) {
  const Contribution c{Vec3(1.0, 2e-4, 3e-3), Vec3(4.0, 1e-10, 1e-8).asDiagonal()};
  for (Combination rule : {Combination::kMean, Combination::kBayes}) {
    Vec3 x;
    Mat3 P;
    ASSERT_TRUE(Combine({c}, rule, &x, &P));
    EXPECT_EQ(x, c.x);
    EXPECT_EQ(P, c.P);
  }
}

TEST(Combine, MeanAveragesEstimatesAndCovariances) {
  const std::vector<Contribution> in{{Vec3(10.0, 1e-4, 1e-3), Vec3(4.0, 1e-10, 1e-8).asDiagonal()},
                                     {Vec3(20.0, 3e-4, 3e-3), Vec3(16.0, 3e-10, 3e-8).asDiagonal()}};
  Vec3 x;
  Mat3 P;
  ASSERT_TRUE(Combine(in, Combination::kMean, &x, &P));
  EXPECT_NEAR(x[0], 15.0, 1e-12);
  EXPECT_NEAR(x[1], 2e-4, 1e-16);
  EXPECT_NEAR(x[2], 2e-3, 1e-15);
  EXPECT_NEAR(P(0, 0), 10.0, 1e-12);  // no √n gain claimed
  EXPECT_NEAR(P(1, 1), 2e-10, 1e-22);
  EXPECT_NEAR(P(2, 2), 2e-8, 1e-20);
}

// Information-weighted mean; P = n·(Σ Pᵢ⁻¹)⁻¹.
TEST(Combine, BayesIsInformationWeightedWithCovarianceIntersection) {
  Mat3 Pa, Pb;
  Pa << 4.0, 1e-4, 0.0, 1e-4, 1e-8, 0.0, 0.0, 0.0, 1e-8;
  Pb << 16.0, -2e-4, 1e-5, -2e-4, 4e-8, 0.0, 1e-5, 0.0, 4e-8;
  const Vec3 xa(10.0, 1e-4, 1e-3), xb(20.0, 3e-4, 3e-3);
  Vec3 x;
  Mat3 P;
  ASSERT_TRUE(Combine({{xa, Pa}, {xb, Pb}}, Combination::kBayes, &x, &P));
  const Mat3 I = Pa.inverse() + Pb.inverse();
  const Mat3 C = I.inverse();
  const Vec3 xd = C * (Pa.inverse() * xa + Pb.inverse() * xb);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(x[k], xd[k], 1e-9 * std::sqrt(C(k, k))) << k;
    for (int m = 0; m < 3; ++m) EXPECT_NEAR(P(k, m), 2.0 * C(k, m), 1e-9 * std::sqrt(C(k, k) * C(m, m)));
  }
  // Scalar check of the first term when uncorrelated: (10/4 + 20/16)/(1/4 + 1/16) = 12.
  Vec3 xs;
  Mat3 Ps;
  ASSERT_TRUE(Combine({{xa, Vec3(4.0, 1e-8, 1e-8).asDiagonal()}, {xb, Vec3(16.0, 1e-8, 1e-8).asDiagonal()}},
                      Combination::kBayes, &xs, &Ps));
  EXPECT_NEAR(xs[0], 12.0, 1e-9);
  EXPECT_NEAR(Ps(0, 0), 2.0 * 3.2, 1e-9);
}

// n equal estimates: bayes claims no gain either (CI is consistent whatever
// the correlation).
TEST(Combine, BayesOfIdenticalEstimatesKeepsTheirCovariance) {
  const Contribution c{Vec3(5.0, 1e-4, 2e-3), Vec3(9.0, 1e-10, 1e-8).asDiagonal()};
  Vec3 x;
  Mat3 P;
  ASSERT_TRUE(Combine({c, c, c}, Combination::kBayes, &x, &P));
  EXPECT_LT((x - c.x).cwiseAbs().maxCoeff(), 1e-9);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(P(k, k), c.P(k, k), 1e-9 * c.P(k, k));
}

}  // namespace
}  // namespace ssrbias
