// The schemes 1–3 time filter of one radar (radar_filter.hpp): prediction
// grows P by q·dt, an update is the information fusion of prior and block.
#include "ssrbias/core/radar_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace ssrbias {
namespace {

Mat3 SomeCovariance() {
  Mat3 P;
  P << 25.0, 1e-4, 1e-5, 1e-4, 1e-9, 0.0, 1e-5, 0.0, 1e-8;
  return P;
}

TEST(RadarFilter, StartsDiffuseAndUninitialised) {
  const RadarFilter f(Vec3(1e-6, 1e4, 1e2));
  EXPECT_FALSE(f.initialised());
  EXPECT_EQ(f.x(), Vec3::Zero());
  EXPECT_NEAR(f.P()(0, 0), 1e6, 1e-6);
  EXPECT_NEAR(f.P()(1, 1), 1e-4, 1e-16);
  EXPECT_NEAR(f.P()(2, 2), 1e-2, 1e-14);
}

TEST(RadarFilter, PredictGrowsTheCovarianceByQdt) {
  RadarFilter f;
  f.Resume(Vec3(10.0, 1e-4, 1e-3), SomeCovariance());
  const Mat3 P0 = f.P();
  const Vec3 q(0.04, 1e-14, 1e-12);
  f.Predict(q, 60.0);
  const Mat3 dP = f.P() - P0;
  EXPECT_NEAR(dP(0, 0), 2.4, 1e-9);
  EXPECT_NEAR(dP(1, 1), 6e-13, 1e-20);
  EXPECT_NEAR(dP(2, 2), 6e-11, 1e-18);
  EXPECT_EQ(dP(0, 1), 0.0);  // random walk per term: off-diagonals unchanged
  EXPECT_EQ(f.x(), Vec3(10.0, 1e-4, 1e-3));  // the mean does not move
  const Mat3 P1 = f.P();
  f.Predict(q, 0.0);  // no time, no growth
  f.Predict(Vec3::Zero(), 60.0);
  EXPECT_EQ(f.P(), P1);
}

// x = (Y₀ + C⁻¹)⁻¹ (Y₀ x₀ + C⁻¹ m), P = (Y₀ + C⁻¹)⁻¹.
TEST(RadarFilter, UpdateIsInformationFusion) {
  RadarFilter f;
  const Vec3 x0(10.0, 1e-4, 1e-3);
  const Mat3 P0 = SomeCovariance();
  f.Resume(x0, P0);
  const Vec3 m(14.0, 3e-4, 5e-4);
  Mat3 C;
  C << 16.0, -1e-4, 0.0, -1e-4, 4e-9, 0.0, 0.0, 0.0, 4e-8;
  ASSERT_TRUE(f.Update(m, C));
  const Mat3 Y = P0.inverse() + C.inverse();
  const Mat3 P = Y.inverse();
  const Vec3 x = P * (P0.inverse() * x0 + C.inverse() * m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.x()[k], x[k], 1e-7 * std::sqrt(P(k, k))) << k;
    EXPECT_NEAR(f.P()(k, k), P(k, k), 1e-7 * P(k, k)) << k;
  }
  EXPECT_EQ(f.P(), f.P().transpose());
  EXPECT_TRUE(f.initialised());
}

// From the diffuse start the first block is taken as it is.
TEST(RadarFilter, FirstUpdateFromDiffuseTakesTheBlock) {
  RadarFilter f;
  const Vec3 m(14.0, 3e-4, 5e-4);
  const Mat3 C = SomeCovariance();
  ASSERT_TRUE(f.Update(m, C));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(f.x()[k], m[k], 1e-6 * std::sqrt(C(k, k)));
    EXPECT_NEAR(f.P()(k, k), C(k, k), 1e-6 * C(k, k));
  }
  EXPECT_EQ(f.updates(), 1);
}

TEST(RadarFilter, UpdateRefusesANonPositiveCovariance) {
  RadarFilter f;
  f.Resume(Vec3(1.0, 0.0, 0.0), SomeCovariance());
  const Vec3 x = f.x();
  const Mat3 P = f.P();
  Mat3 bad = Mat3::Identity();
  bad(1, 1) = -1.0;
  EXPECT_FALSE(f.Update(Vec3(100.0, 0.0, 0.0), bad));
  EXPECT_EQ(f.x(), x);
  EXPECT_EQ(f.P(), P);
}

}  // namespace
}  // namespace ssrbias
