// The flat plane projection (projection.hpp, paper eqs 9–11 in the ATC
// azimuth convention): round trip with its inverse, Jacobians against finite
// differences.
#include "ssrbias/core/projection.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias {
namespace {

std::vector<RadarSite> Sites() {
  RadarSite a;
  a.x_m = 1000.0;
  a.y_m = -2000.0;
  RadarSite b;
  b.x_m = 200000.0;
  b.y_m = 50000.0;
  return {a, b};
}

TEST(FlatProjection, AzimuthIsClockwiseFromNorth) {
  const FlatProjection proj(Sites());
  const Vec2 site(1000.0, -2000.0);
  EXPECT_LT((proj.Project(0, 1000.0, 0.0, kNaN).p - (site + Vec2(0.0, 1000.0))).norm(), 1e-9);           // north
  EXPECT_LT((proj.Project(0, 1000.0, 0.5 * kPi, kNaN).p - (site + Vec2(1000.0, 0.0))).norm(), 1e-9);     // east
  EXPECT_LT((proj.Project(0, 1000.0, kPi, kNaN).p - (site + Vec2(0.0, -1000.0))).norm(), 1e-9);          // south
}

TEST(FlatProjection, MeasureInvertsProject) {
  const FlatProjection proj(Sites());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ur(1000.0, 400000.0), ua(0.0, 2.0 * kPi);
  for (int k = 0; k < 200; ++k) {
    const RadarIndex r = k % 2;
    const double R = ur(rng), az = ua(rng);
    const Projected P = proj.Project(r, R, az, kNaN);
    double R2, az2;
    proj.Measure(r, P.p, kNaN, &R2, &az2);
    EXPECT_NEAR(R2, R, 1e-9 * R);
    EXPECT_GE(az2, 0.0);
    EXPECT_LT(az2, 2.0 * kPi);
    EXPECT_NEAR(std::remainder(az2 - az, 2.0 * kPi), 0.0, 1e-12);
  }
}

TEST(FlatProjection, JacobiansMatchFiniteDifferences) {
  const FlatProjection proj(Sites());
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> ur(10000.0, 400000.0), ua(0.0, 2.0 * kPi);
  for (int k = 0; k < 50; ++k) {
    const double R = ur(rng), az = ua(rng);
    const Projected P = proj.Project(1, R, az, kNaN);
    const double hr = 1e-3, ha = 1e-8;
    const Vec2 dR = (proj.Project(1, R + hr, az, kNaN).p - proj.Project(1, R - hr, az, kNaN).p) / (2 * hr);
    const Vec2 dA = (proj.Project(1, R, az + ha, kNaN).p - proj.Project(1, R, az - ha, kNaN).p) / (2 * ha);
    EXPECT_LT((P.dp_drange - dR).norm(), 1e-7);
    EXPECT_LT((P.dp_dazimuth - dA).norm(), 1e-6 * R);
    EXPECT_NEAR(P.dp_drange.norm(), 1.0, 1e-12);
    EXPECT_NEAR(P.dp_dazimuth.norm(), R, 1e-9 * R);
    EXPECT_NEAR(P.dp_drange.dot(P.dp_dazimuth), 0.0, 1e-9 * R);
  }
}

// Flat: the height is ignored (ground range in, ground range out).
TEST(FlatProjection, HeightIsIgnored) {
  const FlatProjection proj(Sites());
  EXPECT_EQ(proj.Project(0, 5e4, 1.0, kNaN).p, proj.Project(0, 5e4, 1.0, 10000.0).p);
}

}  // namespace
}  // namespace ssrbias
