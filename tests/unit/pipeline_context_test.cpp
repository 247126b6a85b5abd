// What every stage reads (pipeline_context.hpp): priors derived from the
// options, the χ² gate, the extrapolation variance.
#include "ssrbias/core/pipeline_context.hpp"

#include "ssrbias/core/projection.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ssrbias {
namespace {

struct Context : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
};

// d² = νᵀ S⁻¹ ν ≤ gate_chi2, computed directly.
TEST_F(Context, WithinGateIsTheChiSquareTest) {
  const PipelineContext ctx(options, &proj);
  std::mt19937_64 rng(41);
  std::normal_distribution<double> n01;
  int inside = 0, outside = 0;
  for (int k = 0; k < 500; ++k) {
    const Mat2 A = Mat2::Random() * 50.0;
    const Mat2 S = A * A.transpose() + 10.0 * Mat2::Identity();
    const Vec2 nu = Vec2(n01(rng), n01(rng)) * 150.0;
    const double d2 = nu.dot(S.inverse() * nu);
    if (std::abs(d2 - options.estimation.gate_chi2) < 1e-6) continue;
    const bool expect = d2 <= options.estimation.gate_chi2;
    EXPECT_EQ(ctx.WithinGate(nu, S), expect) << d2;
    (expect ? inside : outside)++;
  }
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 20);
  EXPECT_FALSE(ctx.WithinGate(Vec2::Zero(), Mat2::Zero()));        // not positive definite
  Mat2 indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_FALSE(ctx.WithinGate(Vec2::Zero(), indefinite));
  EXPECT_FALSE(ctx.WithinGate(Vec2(1.0, 0.0), Mat2::Identity() * kNaN));
}

// A negative-definite S has det > 0 and would pass a det-only test (νᵀS⁻¹ν ≤ 0):
// it must be refused.
TEST_F(Context, WithinGateRefusesANegativeDefiniteCovariance) {
  const PipelineContext ctx(options, &proj);
  EXPECT_FALSE(ctx.WithinGate(Vec2(1e6, 0.0), -Mat2::Identity()));
}

TEST_F(Context, GateFollowsTheConfiguredThreshold) {
  options.estimation.gate_chi2 = 4.0;
  const PipelineContext ctx(options, &proj);
  const Mat2 S = Mat2::Identity() * 100.0;
  EXPECT_TRUE(ctx.WithinGate(Vec2(19.9, 0.0), S));
  EXPECT_FALSE(ctx.WithinGate(Vec2(20.1, 0.0), S));
}

// var_v·dt² + (σ_a·dt²/2)².
TEST_F(Context, ExtrapolationVarianceFormula) {
  options.estimation.manoeuvre_sigma_mps2 = 0.5;
  const PipelineContext ctx(options, &proj);
  EXPECT_NEAR(ctx.ExtrapolationVariance(4.0, 3.0), 4.0 * 9.0 + std::pow(0.5 * 0.5 * 9.0, 2), 1e-12);
  EXPECT_NEAR(ctx.ExtrapolationVariance(4.0, -3.0), ctx.ExtrapolationVariance(4.0, 3.0), 1e-12);
  EXPECT_EQ(ctx.ExtrapolationVariance(4.0, 0.0), 0.0);
  options.estimation.manoeuvre_sigma_mps2 = 0.0;
  const PipelineContext still(options, &proj);
  EXPECT_NEAR(still.ExtrapolationVariance(2.0, 5.0), 50.0, 1e-12);
}

TEST_F(Context, PriorsFromTheOptions) {
  options.estimation.process_noise_range_bias_m = 0.2;
  options.estimation.process_noise_azimuth_deg = 1e-3;
  const PipelineContext ctx(options, &proj);
  const auto& e = options.estimation;
  EXPECT_EQ(ctx.n_radars, 2);
  EXPECT_NEAR(ctx.gate_prior_cov(0, 0), e.prior_sigma_range_bias_m * e.prior_sigma_range_bias_m, 1e-6);
  EXPECT_NEAR(ctx.gate_prior_cov(1, 1), e.prior_sigma_range_gain * e.prior_sigma_range_gain, 1e-18);
  const double st = e.prior_sigma_azimuth_deg * kDegToRad;
  EXPECT_NEAR(ctx.gate_prior_cov(5, 5), st * st, 1e-15);
  // The filters start diffuse: far weaker than the configured prior.
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ctx.prior_info(k, k), 1e-6 * ctx.gate_prior_info(k, k), 1e-9 * ctx.gate_prior_info(k, k));
  EXPECT_NEAR(ctx.slot_prior_info, 1.0 / (30.0 * 30.0), 1e-15);
  EXPECT_NEAR(ctx.PriorDelayVariance(), 900.0, 1e-12);
  EXPECT_NEAR(ctx.q_per_s[0], 0.04, 1e-15);
  EXPECT_NEAR(ctx.q_per_s[5], std::pow(1e-3 * kDegToRad, 2), 1e-20);
}

TEST_F(Context, WithinPriorNeedsEverySigmaBelowThePrior) {
  const PipelineContext ctx(options, &proj);
  const Mat3 prior = ctx.gate_prior_cov.topLeftCorner<3, 3>();
  EXPECT_TRUE(ctx.WithinPrior(0.5 * prior));
  Mat3 P = 0.5 * prior;
  P(1, 1) = prior(1, 1);  // K not observed
  EXPECT_FALSE(ctx.WithinPrior(P));
}

}  // namespace
}  // namespace ssrbias
