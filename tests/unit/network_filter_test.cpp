// The joint network filter (network_filter.hpp): mechanics.
#include "ssrbias/core/network_filter.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;
using test::RelErr;
using test::RunScenario;
using test::ScenarioRun;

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

}  // namespace
}  // namespace ssrbias
