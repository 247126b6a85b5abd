// The joint network filter (network_filter.hpp): mechanics.
#include "ssrbias/core/network_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

// Network filter mechanics: slots marginalised exactly, the prediction grows
// the radars' covariance by Q·dt.
TEST(NetworkFilter, RemovingASlotKeepsTheRadarMarginal) {
  NetworkFilter f(2, Vec3(1e-6, 1e2, 1e2));
  const int s0 = f.AddSlot(1.0 / 900.0), s1 = f.AddSlot(1.0 / 900.0);
  NetworkBlock b(2);
  b.EnsureSlots(2);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 200; ++k) {
    NetSample s;
    s.m = 2;
    s.radar = {0, 1};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) {
        s.H[0](i, j) = n01(rng) * (j == 1 ? 1e5 : (j == 2 ? 1e5 : 1.0));
        s.H[1](i, j) = n01(rng) * (j == 1 ? 1e5 : (j == 2 ? 1e5 : 1.0));
      }
    s.h = Vec2(n01(rng), n01(rng));
    s.z = Vec2(n01(rng), n01(rng)) * 30.0;
    s.R = Mat2::Identity() * 900.0;
    s.slot = k % 2 == 0 ? s0 : s1;
    ASSERT_TRUE(b.Add(s));
  }
  b.Complete();
  f.Update(b, Eigen::VectorXd::Zero(6));
  const Eigen::MatrixXd P = f.P();
  f.RemoveSlot(s0);
  f.Predict(Vec3::Zero(), 60.0);  // no-op
  NetworkBlock empty(2);
  f.Update(empty, f.x());  // refreshes S and P
  EXPECT_LT((f.P() - P).norm(), 1e-9 * P.norm());
  const Eigen::MatrixXd P1 = f.P();
  f.Predict(Vec3(4.0, 1e-12, 1e-10), 60.0);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(f.P()(3 * r, 3 * r), P1(3 * r, 3 * r) + 240.0, 1e-6 * P1(3 * r, 3 * r));
    EXPECT_NEAR(f.P()(3 * r + 2, 3 * r + 2), P1(3 * r + 2, 3 * r + 2) + 6e-9, 1e-3 * 6e-9);
  }
}

// One block from the prior: the joint posterior of a dense computation over
// the six biases and the delay, [H₀ H₁ h] stacked, with the priors added;
// the filter reports its radar marginal and the delay's.
TEST(NetworkFilter, UpdateIsTheJointPosteriorWithTheDelayMarginalised) {
  const Vec3 prior(1e-6, 1e2, 1e2);
  NetworkFilter f(2, prior);
  const int slot = f.AddSlot(1.0 / 900.0, 0.0);
  NetworkBlock b(2);
  b.EnsureSlots(f.slot_capacity());
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(7, 7);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(7);
  for (int k = 0; k < 3; ++k) info(k, k) = info(3 + k, 3 + k) = prior[k];
  info(6, 6) = 1.0 / 900.0;
  for (int k = 0; k < 60; ++k) {
    NetSample s;
    s.m = 2;
    s.radar = {0, 1};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) {
        const double scale = j == 0 ? 1.0 : 1e5;
        s.H[0](i, j) = n01(rng) * scale;
        s.H[1](i, j) = n01(rng) * scale;
      }
    s.h = Vec2(n01(rng), n01(rng));
    s.z = Vec2(n01(rng), n01(rng)) * 30.0;
    s.R << 900.0, 100.0, 100.0, 1600.0;
    s.slot = k % 3 == 0 ? -1 : slot;  // some samples without the delay
    ASSERT_TRUE(b.Add(s));
    Eigen::Matrix<double, 2, 7> A = Eigen::Matrix<double, 2, 7>::Zero();
    A.leftCols<3>() = s.H[0];
    A.middleCols<3>(3) = s.H[1];
    if (s.slot >= 0) A.col(6) = s.h;
    const Mat2 W = s.R.inverse();
    info += A.transpose() * W * A;
    eta += A.transpose() * W * s.z;
  }
  b.Complete();
  f.Update(b, Eigen::VectorXd::Zero(6));
  // Dense solve after diagonal scaling (m, –, rad differ by ten orders).
  const Eigen::VectorXd d = info.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd C = d.asDiagonal() * (d.asDiagonal() * info * d.asDiagonal()).inverse() * d.asDiagonal();
  const Eigen::VectorXd theta = C * eta;
  for (int a = 0; a < 6; ++a) {
    EXPECT_NEAR(f.x()[a], theta[a], 1e-6 * std::sqrt(C(a, a))) << a;
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(f.P()(a, c), C(a, c), 1e-6 * std::sqrt(C(a, a) * C(c, c))) << a << "," << c;
  }
  EXPECT_NEAR(f.slot_bias(slot), theta[6], 1e-6 * std::sqrt(C(6, 6)));
  EXPECT_NEAR(f.slot_variance(slot), C(6, 6), 1e-6 * C(6, 6));
  EXPECT_TRUE(f.initialised());
  EXPECT_EQ(b.count(0), 60);
}

}  // namespace
}  // namespace ssrbias
