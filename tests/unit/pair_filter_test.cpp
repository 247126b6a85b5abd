// Scheme-4 pair filter: information-form time filtering with delay states.
#include "ssrbias/core/pair_filter.hpp"

#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace ssrbias {
namespace {

std::vector<PairSample> Samples(int n, const Vec6& delta, const std::vector<double>& delays, std::mt19937_64& rng) {
  const PipelineOptions o = test::TwoRadarOptions();
  FlatProjection proj(o.network.radars);
  std::uniform_real_distribution<double> ux(-100000.0, 300000.0), uy(-200000.0, 200000.0);
  std::normal_distribution<double> n01;
  std::vector<PairSample> out;
  for (int k = 0; k < n; ++k) {
    const int a = k % static_cast<int>(delays.size());
    const Vec2 p(ux(rng), uy(rng));
    double R1, A1, R2, A2;
    proj.Measure(0, p, kNaN, &R1, &A1);
    proj.Measure(1, p, kNaN, &R2, &A2);
    const Linearised L1 = Linearise(proj, o.network.radars[0], 0, R1, A1, kNaN, RadarBias{}, 0.0);
    const Linearised L2 = Linearise(proj, o.network.radars[1], 1, R2, A2, kNaN, RadarBias{}, 0.0);
    PairSample s;
    s.H.leftCols<3>() = -L1.J;
    s.H.rightCols<3>() = L2.J;
    s.h = L2.jb - L1.jb;
    s.R = L1.Rn + L2.Rn;
    s.slot = a;
    const Mat2 Lc = s.R.llt().matrixL();
    s.z = s.H * delta + s.h * delays[a] + Lc * Vec2(n01(rng), n01(rng));
    out.push_back(s);
  }
  return out;
}

Vec6 Delta() {
  Vec6 d;
  d << 100.0, 3.2e-4, 0.04 * kDegToRad, -60.0, -1.6e-4, -0.03 * kDegToRad;
  return d;
}

TEST(PairFilter, TwoBlocksEqualOneBatch) {
  std::mt19937_64 rng(7);
  EstimationOptions o;
  const std::vector<double> delays = {0, 50, 0, -10, 0};
  const auto all = Samples(400, Delta(), delays, rng);
  const Mat6 prior = PairPriorInformation(o);
  const double sp = 1.0 / 900.0;

  PairFilter f(0, 1, prior, sp), g(0, 1, prior, sp);
  for (std::size_t a = 0; a < delays.size(); ++a) {
    f.AddSlot(static_cast<AircraftIndex>(a));
    g.AddSlot(static_cast<AircraftIndex>(a));
  }
  BlockAccumulator b1, b2, ball;
  for (auto* b : {&b1, &b2, &ball}) b->EnsureSlots(delays.size());
  const std::size_t half = all.size() / 2;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (k < half) b1.Add(all[k]);
    ball.Add(all[k]);
  }
  // Radar biases linearised at 0; the delays at the filter's current values,
  // as the pipeline does (z = H δ + h (b − b̂)).
  f.UpdateArrow(b1.info(), Vec6::Zero());
  for (std::size_t k = half; k < all.size(); ++k) {
    PairSample s = all[k];
    s.z -= s.h * f.slot_bias(s.slot);
    b2.Add(s);
  }
  f.UpdateArrow(b2.info(), Vec6::Zero());
  g.UpdateArrow(ball.info(), Vec6::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(f.x()[i], g.x()[i], 1e-9 * std::abs(Delta()[i])) << i;
    EXPECT_NEAR(f.P()(i, i), g.P()(i, i), 1e-9 * g.P()(i, i)) << i;
  }
  for (int s = 0; s < 5; ++s) EXPECT_NEAR(f.slot_bias(s), g.slot_bias(s), 1e-7);
  // The batch is the MSE block estimate with the same prior.
  const BlockEstimate e = SolveMse(ball, prior, sp, o);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g.x()[i], e.delta[i], 1e-9 * std::abs(Delta()[i]));
}

TEST(PairFilter, MarginalisingAnAircraftKeepsTheEstimate) {
  std::mt19937_64 rng(8);
  EstimationOptions o;
  const std::vector<double> delays = {0, 50, 0};
  const auto s = Samples(300, Delta(), delays, rng);
  PairFilter f(0, 1, PairPriorInformation(o), 1.0 / 900.0);
  for (int a = 0; a < 3; ++a) f.AddSlot(a);
  BlockAccumulator b;
  b.EnsureSlots(3);
  for (const auto& x : s) b.Add(x);
  f.UpdateArrow(b.info(), Vec6::Zero());
  const Vec6 x = f.x();
  const Mat6 P = f.P();
  f.RemoveSlot(1);
  f.Predict(Vec6::Zero(), 60.0);  // refreshes nothing, P stays
  f.UpdatePseudo(Mat6::Zero(), Vec6::Zero(), f.x());  // a no-op update recomputes S from Λ
  EXPECT_LT((f.x() - x).norm(), 1e-9 * x.norm());
  EXPECT_LT((f.P() - P).norm(), 1e-9 * P.norm());
  // The freed slot is reused with a fresh prior.
  EXPECT_EQ(f.AddSlot(9), 1);
  EXPECT_DOUBLE_EQ(f.slot_bias(1), 0.0);
  EXPECT_NEAR(f.slot_variance(1), 900.0, 1e-9);
}

TEST(PairFilter, ProcessNoiseGrowsTheMarginalCovarianceByQdt) {
  std::mt19937_64 rng(9);
  EstimationOptions o;
  const std::vector<double> delays = {0, 0, 0};
  PairFilter f(0, 1, PairPriorInformation(o), 1.0 / 900.0);
  for (int a = 0; a < 3; ++a) f.AddSlot(a);
  BlockAccumulator b;
  b.EnsureSlots(3);
  for (const auto& x : Samples(300, Delta(), delays, rng)) b.Add(x);
  f.UpdateArrow(b.info(), Vec6::Zero());
  const Mat6 P = f.P();
  Vec6 q;
  q << 0.5, 1e-12, 1e-11, 0.25, 2e-12, 3e-11;
  f.Predict(q, 60.0);
  Mat6 expected = P;
  expected.diagonal() += q * 60.0;
  EXPECT_LT((f.P() - expected).norm(), 1e-8 * expected.norm());
}

}  // namespace
}  // namespace ssrbias
