// The per-aircraft transponder-delay EKF (transponder_filter.hpp, paper §7
// eqs 40–45): known answers on synthetic pairs, and the consider variance.
#include "ssrbias/core/transponder_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ssrbias {
namespace {

PairSample RandomPair(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  PairSample s;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 6; ++j) s.H(i, j) = n01(rng);
  s.h = Vec2(n01(rng), n01(rng));
  s.R << 900.0 + 100.0 * std::abs(n01(rng)), 50.0, 50.0, 900.0;
  return s;
}

// With the radar biases exact (δr = 0), z = h·b + n: the filter recovers b
// within 3σ, σ² = 1/(1/σ_p² + Σ hᵀR⁻¹h).
TEST(TransponderFilter, RecoversAKnownDelayWithinThreeSigma) {
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n01;
  const double b_true = 47.0;
  TransponderFilter f(30.0);
  f.EnsureAircraft(1);
  double info = 1.0 / 900.0;
  for (int k = 0; k < 400; ++k) {
    PairSample s = RandomPair(rng);
    const Eigen::LLT<Mat2> llt(s.R);
    s.z = s.h * b_true + llt.matrixL() * Vec2(n01(rng), n01(rng));
    f.Update(0, 0, s, 0.0);
    info += s.h.dot(s.R.inverse() * s.h);
  }
  EXPECT_EQ(f.updates(0), 400);
  const double var = f.variance(0, [](int) { return Mat6::Zero().eval(); });
  EXPECT_NEAR(var, 1.0 / info, 1e-9 / info);
  EXPECT_LT(std::abs(f.bias(0) - b_true), 3.0 * std::sqrt(var));
  EXPECT_LT(std::sqrt(var), 5.0);  // and it learnt something
}

// Noiseless, linear: the EKF is exactly the information-form posterior
// b̂ = Σ hᵀWz / (1/σ_p² + Σ hᵀWh), whatever the linearisation delay b_lin.
TEST(TransponderFilter, NoiselessPosteriorIsTheInformationFormAnswer) {
  std::mt19937_64 rng(22);
  TransponderFilter f(30.0);
  f.EnsureAircraft(2);
  double num = 0.0, den = 1.0 / 900.0;
  for (int k = 0; k < 20; ++k) {
    PairSample s = RandomPair(rng);
    const double b_lin = 5.0 * k;  // z linearised at b_lin: z = h·(b − b_lin)
    s.z = s.h * (60.0 - b_lin);
    f.Update(1, 0, s, b_lin);
    const Vec2 Wh = s.R.inverse() * s.h;
    num += Wh.dot(s.h * 60.0);
    den += s.h.dot(Wh);
  }
  EXPECT_NEAR(f.bias(1), num / den, 1e-9 * std::abs(num / den));
  EXPECT_EQ(f.updates(0), 0);  // the other aircraft is untouched
}

// σ_b² = 1/I + gᵀ P_pair g, g = (Σ Hᵀ W h)/I, one g per radar pair.
TEST(TransponderFilter, VarianceCarriesTheRadarBiasCovarianceAsConsiderParameters) {
  std::mt19937_64 rng(23);
  TransponderFilter f(30.0);
  f.EnsureAircraft(1);
  double I = 1.0 / 900.0;
  Vec6 sens0 = Vec6::Zero(), sens1 = Vec6::Zero();
  for (int k = 0; k < 30; ++k) {
    PairSample s = RandomPair(rng);
    s.z = Vec2::Zero();
    const int pair = k % 2;
    f.Update(0, pair, s, 0.0);
    const Vec2 Wh = s.R.inverse() * s.h;
    I += s.h.dot(Wh);
    (pair == 0 ? sens0 : sens1) += s.H.transpose() * Wh;
  }
  Mat6 C0 = Mat6::Zero(), C1 = Mat6::Zero();
  C0.diagonal() << 25.0, 1e-10, 1e-8, 36.0, 1e-10, 1e-8;
  C1.diagonal() << 100.0, 4e-10, 4e-8, 9.0, 1e-10, 1e-8;
  const auto cov = [&](int pair) { return pair == 0 ? C0 : C1; };
  const Vec6 g0 = sens0 / I, g1 = sens1 / I;
  const double expected = 1.0 / I + g0.dot(C0 * g0) + g1.dot(C1 * g1);
  EXPECT_NEAR(f.variance(0, cov), expected, 1e-9 * expected);
  EXPECT_GT(f.variance(0, cov), 1.0 / I);
  EXPECT_EQ(f.state(0).n_pairs, 2);
}

TEST(TransponderFilter, RestartAndForget) {
  std::mt19937_64 rng(24);
  TransponderFilter f(30.0);
  f.EnsureAircraft(1);
  f.CountPlot(0);
  f.CountPlot(0);
  PairSample s = RandomPair(rng);
  s.z = s.h * 10.0;
  f.Update(0, 3, s, 0.0);
  f.Restart(0, 42.0, 16.0);
  EXPECT_EQ(f.bias(0), 42.0);
  // The joint posterior already holds the radar-bias part: no consider term.
  EXPECT_NEAR(f.variance(0, [](int) { return (Mat6::Identity() * 1e6).eval(); }), 16.0, 1e-12);
  f.Forget(0);
  EXPECT_EQ(f.bias(0), 0.0);
  EXPECT_EQ(f.updates(0), 0);
  EXPECT_EQ(f.plots(0), 2);  // the plot count survives
}

}  // namespace
}  // namespace ssrbias
