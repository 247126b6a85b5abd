// Plot groups of the network filter (plot_group.hpp): closed-form information.
#include "ssrbias/core/plot_group.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;

// A plot group's information, flushed in two parts (as when a block fires
// in the middle of the group), equals the dense generalised least squares of
// the whole group with its unknown position eliminated (the closed form of
// network_cramer_rao.hpp): each plot is counted once, whatever the number of
// radars and wherever the block boundary falls.
TEST(PlotGroup, FlushedInPartsCarriesTheGroupInformation) {
  const test::TestScenario sc = FourRadar(false, 6);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(30000.0, -20000.0), v(150.0, -90.0);
  const double times[4] = {0.0, 1.3, 2.1, 3.7};
  const double q_per_s2 = 4.0;  // extrapolation variance per s²
  std::array<Linearised, 4> L;
  Eigen::VectorXd y(8);
  for (int k = 0; k < 4; ++k) {
    double R, A;
    proj.Measure(k, p + v * times[k], kNaN, &R, &A);
    L[k] = Linearise(proj, sc.options.network.radars[k], k, R + 7.0 * k, A, kNaN, RadarBias{}, 0.0);
    y.segment<2>(2 * k) = L[k].g - v * times[k];
  }
  NetworkBlock block(4);
  block.EnsureSlots(1);
  PlotGroup g;
  for (int k = 0; k < 4; ++k) {
    g.Add(k, L[k], -v * times[k], q_per_s2 * times[k] * times[k]);
    if (k == 1) g.Flush(0, 0, &block);  // a block fires after the second plot
  }
  g.Flush(2, 0, &block);
  block.Complete();
  EXPECT_EQ(block.count(0), 3);
  EXPECT_EQ(block.count(3), 1);
  // Dense: y = E x₀ + A θ + n, θ = (12 biases, delay), GLS with x₀ eliminated.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 13), C = Eigen::MatrixXd::Zero(8, 8), E(8, 2);
  for (int k = 0; k < 4; ++k) {
    A.block<2, 3>(2 * k, 3 * k) = L[k].J;
    A.block<2, 1>(2 * k, 12) = L[k].jb;
    C.block<2, 2>(2 * k, 2 * k) = L[k].Rn + q_per_s2 * times[k] * times[k] * Mat2::Identity();
    E.block<2, 2>(2 * k, 0) = Mat2::Identity();
  }
  const Eigen::MatrixXd Ci = C.inverse();
  const Eigen::MatrixXd G = Ci - Ci * E * (E.transpose() * Ci * E).inverse() * E.transpose() * Ci;
  const Eigen::MatrixXd F = A.transpose() * G * A;
  const Eigen::VectorXd e = A.transpose() * G * y;
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b) {
      const double scale = std::sqrt(F(a, a) * F(b, b));
      EXPECT_NEAR(block.Lrr(a, b), F(a, b), 1e-9 * scale) << a << "," << b;
    }
    EXPECT_NEAR(block.er[a], e[a], 1e-8 * std::sqrt(F(a, a) * (y.transpose() * G * y)(0, 0)));
    const double sb = std::sqrt(F(a, a) * F(12, 12));
    EXPECT_NEAR(block.slots[0].lrb.v[block.slots[0].lrb.Find(a / 3)][a % 3], F(a, 12), 1e-9 * sb);
  }
  EXPECT_NEAR(block.slots[0].lbb, F(12, 12), 1e-9 * F(12, 12));
}

// MoveDerivativesTo: the group's members moved in place carry the
// information of a group built from each member's linearisation moved to the
// same point (Rn ↦ T Rn Tᵀ, the extrapolation noise added after). A second
// move goes on from where the first left the derivatives: two first-order
// moves make the one move to second order in the steps ((|x − g|/R)²). The point matters: the information differs from
// the unmoved group's.
TEST(PlotGroup, MovedDerivativesAreThoseOfTheMovedLinearisations) {
  const test::TestScenario sc = FourRadar(false, 6);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(30000.0, -20000.0), v(150.0, -90.0);
  const double times[3] = {0.0, 1.3, 2.1};
  std::array<Linearised, 3> L;
  for (int k = 0; k < 3; ++k) {
    double R, A;
    proj.Measure(k, p + v * times[k], kNaN, &R, &A);
    // Off by 40 m and 0.05° (a noisy plot), so that the fused point is elsewhere.
    L[k] = Linearise(proj, sc.options.network.radars[k], k, R + 40.0 * (k - 1), A + 0.05 * kDegToRad * (1 - k), kNaN,
                     RadarBias{}, 0.0);
  }
  const auto info = [](const PlotGroup& g) {
    NetworkBlock block(4);
    block.EnsureSlots(1);
    g.Flush(0, 0, &block);
    block.Complete();
    return block;
  };
  PlotGroup moved, twice, plain;
  for (int k = 0; k < 3; ++k)
    for (PlotGroup* g : {&moved, &twice, &plain}) g->Add(k, L[k], -v * times[k], 4.0 * times[k] * times[k]);
  const Vec2 x = moved.Position();
  const Vec2 x2 = x + Vec2(25.0, -60.0);
  moved.MoveDerivativesTo(x2);
  twice.MoveDerivativesTo(x);
  twice.MoveDerivativesTo(x2);
  PlotGroup direct;
  for (int k = 0; k < 3; ++k) {
    Linearised m = L[k];
    MoveLinearisation(x2 + v * times[k], &m);  // the point at the member's own time
    direct.Add(k, m, -v * times[k], 4.0 * times[k] * times[k]);
  }
  const NetworkBlock a = info(moved), b = info(direct), c = info(plain), t = info(twice);
  const double scale = b.Lrr.norm();
  EXPECT_LE((a.Lrr - b.Lrr).norm(), 1e-9 * scale);
  EXPECT_LE((a.er - b.er).norm(), 1e-9 * b.er.norm());
  EXPECT_NEAR(a.slots[0].lbb, b.slots[0].lbb, 1e-9 * b.slots[0].lbb);
  EXPECT_LE((moved.Position() - direct.Position()).norm(), 1e-6);
  const double moved_by = (c.Lrr - b.Lrr).norm();
  EXPECT_GT(moved_by, 1e-4 * scale) << "the point must matter";
  EXPECT_LE((t.Lrr - b.Lrr).norm(), 0.05 * moved_by);
}

// A new plot against the group: z = y − x̂ with x̂ = (Σ W_k)⁻¹ Σ W_k y_k,
// h = j − U Σ W_k j_k, R = R_new + q·I + U; the gate's χ² against a direct
// computation of S = R + J P Jᵀ + U (Σ W_k J_k P_k J_kᵀ W_k) U + h hᵀ σ_b².
TEST(PlotGroup, PredictionAndGateAgainstADirectComputation) {
  const test::TestScenario sc = FourRadar(false, 9);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(20000.0, 35000.0), v(-120.0, 160.0);
  const double times[3] = {0.0, 1.1, 2.9};
  const double q_per_s2 = 4.0;
  const RadarBias off{15.0, 1e-5, 2e-4};  // the plots are biased, the correction is zero
  std::array<Linearised, 3> L;
  PlotGroup g;
  Mat3 P;
  P << 25.0, 0.0, 1e-4, 0.0, 1e-10, 0.0, 1e-4, 0.0, 1e-8;
  const Vec3 d(3.0, 1e-6, 2e-5);
  for (int k = 0; k < 3; ++k) {
    double R, A;
    proj.Measure(k, p + v * times[k], kNaN, &R, &A);
    double Rm, Am;
    ApplyBias(R, A, off, 0.0, &Rm, &Am);
    L[k] = Linearise(proj, sc.options.network.radars[k], k, Rm, Am, kNaN, RadarBias{}, 0.0);
    if (k < 2) g.Add(k, L[k], -v * times[k], q_per_s2 * times[k] * times[k], P, d);
  }
  EXPECT_EQ(g.size(), 2);
  EXPECT_TRUE(g.Has(1));
  EXPECT_FALSE(g.Has(2));
  const double q2 = q_per_s2 * times[2] * times[2];
  const GroupPrediction pr = g.Predict(L[2], -v * times[2], q2);
  Mat2 Wsum = Mat2::Zero(), M = Mat2::Zero();
  Vec2 Wy = Vec2::Zero(), Wj = Vec2::Zero(), Wjd = Vec2::Zero();
  for (int k = 0; k < 2; ++k) {
    const Mat2 W = (L[k].Rn + q_per_s2 * times[k] * times[k] * Mat2::Identity()).inverse();
    Wsum += W;
    Wy += W * (L[k].g - v * times[k]);
    Wj += W * L[k].jb;
    M += W * L[k].J * P * L[k].J.transpose() * W;
    Wjd += W * L[k].J * d;
  }
  const Mat2 U = Wsum.inverse();
  const Vec2 z = L[2].g - v * times[2] - U * Wy;
  EXPECT_LT((pr.z - z).norm(), 1e-6);
  EXPECT_GT(z.norm(), 1.0);  // the biases show
  EXPECT_LT((pr.h - (L[2].jb - U * Wj)).norm(), 1e-12);
  const Mat2 R = L[2].Rn + q2 * Mat2::Identity() + U;
  EXPECT_LT((pr.R - R).norm(), 1e-9 * R.norm());
  // The gate statistic.
  const double sb2 = 400.0;
  const Vec2 nu = z - L[2].J * d + U * Wjd;
  const Mat2 S = R + L[2].J * P * L[2].J.transpose() + U * M * U + pr.h * pr.h.transpose() * sb2;
  const double d2 = nu.dot(S.inverse() * nu);
  EXPECT_NEAR(g.Gate(pr, L[2].J, P, d, sb2), d2, 1e-9 * d2);
  // The new radar exactly known (P = 0, d = 0): only the members' terms remain.
  const Vec2 nu0 = z + U * Wjd;
  const double d20 = nu0.dot((R + U * M * U).inverse() * nu0);
  EXPECT_NEAR(g.Gate(pr, L[2].J, Mat3::Zero(), Vec3::Zero(), 0.0), d20, 1e-9 * d20);
  // Not positive definite (indefinite): +inf.
  GroupPrediction bad = pr;
  bad.R << 1.0, 1e9, 1e9, 1.0;
  EXPECT_EQ(g.Gate(bad, L[2].J, Mat3::Zero(), Vec3::Zero(), 0.0), std::numeric_limits<double>::infinity());
}

// The header promises +inf when the covariance is not positive definite; a
// negative-definite S has det > 0 and must not slip through.
TEST(PlotGroup, GateOfANegativeDefiniteCovarianceIsInfinite) {
  const test::TestScenario sc = FourRadar(false, 10);
  FlatProjection proj(sc.options.network.radars);
  double R, A;
  proj.Measure(0, Vec2(10000.0, 5000.0), kNaN, &R, &A);
  const Linearised L0 = Linearise(proj, sc.options.network.radars[0], 0, R, A, kNaN, RadarBias{}, 0.0);
  PlotGroup g;
  g.Add(0, L0, Vec2::Zero(), 0.0);
  GroupPrediction bad = g.Predict(L0, Vec2::Zero(), 0.0);
  bad.R = -Mat2::Identity() * 1e12;
  EXPECT_EQ(g.Gate(bad, L0.J, Mat3::Zero(), Vec3::Zero(), 0.0), std::numeric_limits<double>::infinity());
}

// One plot says nothing; a flush of what is already counted adds nothing.
TEST(PlotGroup, NothingFromOnePlotOrARepeatedFlush) {
  const test::TestScenario sc = FourRadar(false, 10);
  FlatProjection proj(sc.options.network.radars);
  double R, A;
  proj.Measure(0, Vec2(10000.0, 5000.0), kNaN, &R, &A);
  const Linearised L0 = Linearise(proj, sc.options.network.radars[0], 0, R, A, kNaN, RadarBias{}, 0.0);
  proj.Measure(1, Vec2(10000.0, 5000.0), kNaN, &R, &A);
  const Linearised L1 = Linearise(proj, sc.options.network.radars[1], 1, R, A, kNaN, RadarBias{}, 0.0);
  NetworkBlock block(4);
  block.EnsureSlots(1);
  PlotGroup g;
  g.Add(0, L0, Vec2::Zero(), 0.0);
  g.Flush(0, 0, &block);
  block.Complete();
  EXPECT_EQ(block.count(0), 0);
  EXPECT_TRUE(block.Lrr.isZero(0.0));
  g.Add(1, L1, Vec2::Zero(), 0.0);
  NetworkBlock again(4);
  again.EnsureSlots(1);
  g.Flush(2, 0, &again);  // both already counted
  again.Complete();
  EXPECT_TRUE(again.Lrr.isZero(0.0));
}

}  // namespace
}  // namespace ssrbias
