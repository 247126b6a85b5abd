// Fixed-transponder algebra (fixed_transponder.hpp).
#include "ssrbias/core/fixed_transponder.hpp"

#include "ssrbias/core/projection.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

namespace ssrbias {
namespace {

TEST(FixedTransponderRule, ConstraintConditionsOnZeroGain) {
  Vec3 x(110.0, 2e-4, 1e-3);
  Mat3 P;
  P << 2.5e9, -5e3, 0.0, -5e3, 1e-2, 0.0, 0.0, 0.0, 1e-8;  // ΔR and K anticorrelated: ΔR + ρK known
  ConstrainRangeGain(1e-4, &x, &P);
  EXPECT_NEAR(x[kRangeGain], 2e-4 * 1e-8 / (1e-2 + 1e-8), 1e-12);
  EXPECT_LT(P(1, 1), 1e-8);
  EXPECT_NEAR(P(2, 2), 1e-8, 1e-20);
  EXPECT_LT(ScaledConditionNumber3(Mat3::Identity()), 1.0 + 1e-12);
  Mat3 singular = Mat3::Zero();
  singular(0, 0) = 1.0;
  EXPECT_FALSE(ScaledConditionNumber3(singular) < 1e300);
}

// Scaling-invariant: the condition number of the correlation structure.
TEST(FixedTransponderRule, ScaledConditionNumberKnownAnswers) {
  const double rho = 0.6;
  Mat3 C;
  C << 1.0, rho, 0.0, rho, 1.0, 0.0, 0.0, 0.0, 1.0;
  EXPECT_NEAR(ScaledConditionNumber3(C), (1.0 + rho) / (1.0 - rho), 1e-12);
  const Vec3 d(1e3, 1e-4, 1e-7);  // m, –, rad: units must not matter
  const Mat3 S = d.asDiagonal() * C * d.asDiagonal();
  EXPECT_NEAR(ScaledConditionNumber3(S), (1.0 + rho) / (1.0 - rho), 1e-9);
  EXPECT_NEAR(ScaledConditionNumber3(Vec3(1e6, 1.0, 1e-10).asDiagonal()), 1.0, 1e-12);
  Mat3 neg = Mat3::Identity();
  neg(2, 2) = -1.0;
  EXPECT_EQ(ScaledConditionNumber3(neg), std::numeric_limits<double>::infinity());
  Mat3 indefinite = C;
  indefinite(0, 1) = indefinite(1, 0) = 1.5;  // |ρ| > 1
  EXPECT_EQ(ScaledConditionNumber3(indefinite), std::numeric_limits<double>::infinity());
}

// Uncorrelated: only K moves, shrunk by σ_K²/(P_KK + σ_K²).
TEST(FixedTransponderRule, ConstrainRangeGainKnownAnswer) {
  Vec3 x(50.0, 1e-3, 2e-3);
  Mat3 P = Vec3(25.0, 1e-6, 1e-8).asDiagonal();
  const double sk = 1e-3;
  ConstrainRangeGain(sk, &x, &P);
  EXPECT_EQ(x[0], 50.0);
  EXPECT_EQ(x[2], 2e-3);
  EXPECT_NEAR(x[1], 1e-3 * 1e-6 / (1e-6 + 1e-6), 1e-15);
  EXPECT_NEAR(P(1, 1), 1e-6 * 1e-6 / (1e-6 + 1e-6), 1e-18);
  EXPECT_EQ(P(0, 0), 25.0);
  EXPECT_EQ(P(2, 2), 1e-8);
}

// Independent estimates: information adds.
TEST(FixedTransponderRule, FuseIndependentKnownAnswers) {
  const Vec3 xa(10.0, 1e-4, 1e-3), xb(20.0, 3e-4, 3e-3);
  const Mat3 Pa = Vec3(4.0, 1e-8, 1e-8).asDiagonal().toDenseMatrix();
  const Mat3 Pb = Vec3(12.0, 1e-8, 3e-8).asDiagonal().toDenseMatrix();
  Vec3 x;
  Mat3 P;
  ASSERT_TRUE(FuseIndependent(xa, Pa, xb, Pb, &x, &P));
  EXPECT_NEAR(x[0], (10.0 / 4.0 + 20.0 / 12.0) / (1.0 / 4.0 + 1.0 / 12.0), 1e-12);
  EXPECT_NEAR(P(0, 0), 3.0, 1e-12);
  EXPECT_NEAR(x[1], 2e-4, 1e-16);
  EXPECT_NEAR(P(1, 1), 0.5e-8, 1e-20);
  EXPECT_NEAR(x[2], (1e-3 / 1e-8 + 3e-3 / 3e-8) / (1.0 / 1e-8 + 1.0 / 3e-8), 1e-15);
  // Correlated terms: the general information form.
  Mat3 Pc;
  Pc << 9.0, 1e-4, 0.0, 1e-4, 4e-9, 0.0, 0.0, 0.0, 1e-8;
  ASSERT_TRUE(FuseIndependent(xa, Pc, xb, Pb, &x, &P));
  const Mat3 C = (Pc.inverse() + Pb.inverse()).inverse();
  const Vec3 xd = C * (Pc.inverse() * xa + Pb.inverse() * xb);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(x[k], xd[k], 1e-7 * std::sqrt(C(k, k))) << k;
    EXPECT_NEAR(P(k, k), C(k, k), 1e-7 * C(k, k)) << k;
  }
  // One diffuse direction (K unknown in a): b decides K exactly.
  Mat3 Pd = Pa;
  Pd(1, 1) = 1e2;
  ASSERT_TRUE(FuseIndependent(xa, Pd, xb, Pb, &x, &P));
  EXPECT_NEAR(x[1], xb[1], 1e-12);
  EXPECT_NEAR(P(1, 1), Pb(1, 1), 1e-5 * Pb(1, 1));
  EXPECT_FALSE(FuseIndependent(xa, -Pa, xb, -Pb, &x, &P));
}

// z = g − p_surveyed; R = eq. (31) + σ_pos²·I; one radar, its delay slot.
TEST(FixedTransponderRule, SampleOfOnePlot) {
  std::vector<RadarSite> sites(2);
  sites[1].x_m = 100000.0;
  const FlatProjection proj(sites);
  FixedTransponderSite ft;
  ft.x_m = 130000.0;
  ft.y_m = 40000.0;
  ft.sigma_position_m = 3.0;
  const RadarBias bias{20.0, 0.0, 0.0};
  double R, az;
  proj.Measure(1, Vec2(ft.x_m, ft.y_m), kNaN, &R, &az);
  const Linearised L = Linearise(proj, sites[1], 1, R + 20.0, az, kNaN, bias, 0.0);  // biased by exactly ΔR
  NetSample s;
  FixedTransponderSample(1, L, ft, 5, &s);
  EXPECT_EQ(s.m, 1);
  EXPECT_EQ(s.radar[0], 1);
  EXPECT_EQ(s.slot, 5);
  EXPECT_LT(s.z.norm(), 1e-6);  // corrected with the right bias: at the surveyed position
  EXPECT_EQ(s.H[0], L.J);
  EXPECT_EQ(s.h, L.jb);
  EXPECT_NEAR(s.R(0, 0), L.Rn(0, 0) + 9.0, 1e-9);
  EXPECT_NEAR(s.R(1, 1), L.Rn(1, 1) + 9.0, 1e-9);
  EXPECT_EQ(s.R(0, 1), L.Rn(0, 1));
}

}  // namespace
}  // namespace ssrbias
