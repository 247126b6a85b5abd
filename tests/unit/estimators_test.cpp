// Block estimators LSE (27), MSE (34), EKF (37)–(39) on linear pair samples
// built from the real two-radar geometry.
#include "ssrbias/core/estimators.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

namespace ssrbias {
namespace {

struct Samples {
  std::vector<PairSample> s;
  int n_slots = 0;
};

// n samples over `aircraft` aircraft spread in the coverage; z = Hδ + h b + ε.
Samples MakeSamples(int n, int aircraft, const Vec6& delta, const std::vector<double>& delays,
                    bool noise, bool equal_R, std::mt19937_64& rng) {
  const PipelineOptions o = test::TwoRadarOptions();
  FlatProjection proj(o.network.radars);
  std::uniform_real_distribution<double> ux(-100000.0, 300000.0), uy(-200000.0, 200000.0);
  std::normal_distribution<double> n01;
  std::vector<Vec2> pos(aircraft);
  for (auto& p : pos) p = Vec2(ux(rng), uy(rng));
  Samples out;
  out.n_slots = aircraft;
  for (int k = 0; k < n; ++k) {
    const int a = k % aircraft;
    const Vec2 p = pos[a] + Vec2(ux(rng), uy(rng)) * 0.05;
    PairSample s;
    double R1, A1, R2, A2;
    proj.Measure(0, p, kNaN, &R1, &A1);
    proj.Measure(1, p, kNaN, &R2, &A2);
    const Linearised L1 = Linearise(proj, o.network.radars[0], 0, R1, A1, kNaN, RadarBias{}, 0.0);
    const Linearised L2 = Linearise(proj, o.network.radars[1], 1, R2, A2, kNaN, RadarBias{}, 0.0);
    s.H.leftCols<3>() = -L1.J;
    s.H.rightCols<3>() = L2.J;
    s.h = L2.jb - L1.jb;
    s.R = equal_R ? Mat2(Mat2::Identity() * 2500.0) : Mat2(L1.Rn + L2.Rn);
    s.slot = a;
    s.z = s.H * delta + s.h * delays[a];
    if (noise) {
      const Mat2 Lc = s.R.llt().matrixL();
      s.z += Lc * Vec2(n01(rng), n01(rng));
    }
    out.s.push_back(s);
  }
  return out;
}

Vec6 TrueDelta() {
  Vec6 d;
  d << 100.0, 3.2e-4, 0.04 * kDegToRad, -60.0, -1.6e-4, -0.03 * kDegToRad;
  return d;
}

double RelErr(const Vec6& a, const Vec6& b) {
  double m = 0.0;
  for (int i = 0; i < 6; ++i) m = std::max(m, std::abs(a[i] - b[i]) / std::abs(b[i]));
  return m;
}

TEST(Estimators, NoiselessLinearSamplesAreRecoveredExactly) {
  std::mt19937_64 rng(1);
  EstimationOptions o;
  const std::vector<double> delays(10, 0.0);
  Samples S = MakeSamples(400, 10, TrueDelta(), delays, false, false, rng);
  BlockAccumulator w(BlockAccumulator::Mode::kWeighted), u(BlockAccumulator::Mode::kUnweighted);
  w.EnsureSlots(S.n_slots);
  u.EnsureSlots(S.n_slots);
  for (auto s : S.s) {
    s.slot = -1;  // no nuisance: pure eqs (27), (34)
    w.Add(s);
    u.Add(s);
  }
  const BlockEstimate mse = SolveMse(w, Mat6::Zero(), 0.0, o);
  const BlockEstimate lse = SolveLse(u, 0.0, o);
  ASSERT_TRUE(mse.observable) << mse.reason;
  ASSERT_TRUE(lse.observable) << lse.reason;
  EXPECT_LT(RelErr(mse.delta, TrueDelta()), 1e-8);
  EXPECT_LT(RelErr(lse.delta, TrueDelta()), 1e-8);
}

TEST(Estimators, LseEqualsMseWhenEveryRjIsTheSame) {
  std::mt19937_64 rng(2);
  EstimationOptions o;
  std::vector<double> delays = {0, 0, 50, 0, -20, 0, 0, 10, 0, 0};
  Samples S = MakeSamples(600, 10, TrueDelta(), delays, true, true, rng);
  BlockAccumulator w(BlockAccumulator::Mode::kWeighted), u(BlockAccumulator::Mode::kUnweighted);
  w.EnsureSlots(S.n_slots);
  u.EnsureSlots(S.n_slots);
  for (const auto& s : S.s) {
    w.Add(s);
    u.Add(s);
  }
  const double slot_prior = 1.0 / (30.0 * 30.0);
  const BlockEstimate mse = SolveMse(w, Mat6::Zero(), slot_prior, o);
  const BlockEstimate lse = SolveLse(u, slot_prior, o);
  ASSERT_TRUE(mse.observable && lse.observable);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(lse.delta[i], mse.delta[i], 1e-9 * std::abs(TrueDelta()[i])) << i;
    EXPECT_NEAR(lse.cov(i, i), mse.cov(i, i), 1e-6 * mse.cov(i, i)) << i;
  }
}

TEST(Estimators, EkfEqualsMseWithoutPlantNoise) {
  std::mt19937_64 rng(3);
  EstimationOptions o;
  std::vector<double> delays = {0, 0, 50, 0, 0, 0, 0, 0, 0, 0};
  Samples S = MakeSamples(600, 10, TrueDelta(), delays, true, false, rng);
  const Mat6 prior = PairPriorInformation(o);
  Mat6 P0;
  ASSERT_TRUE(InvertSpd(prior, &P0));
  const double sb2 = 30.0 * 30.0;
  BlockAccumulator w;
  w.EnsureSlots(S.n_slots);
  SequentialEkf ekf;
  ekf.EnsureSlots(S.n_slots);
  ekf.Reset(P0, sb2, Vec6::Zero());
  for (const auto& s : S.s) {
    w.Add(s);
    ekf.Add(s);
  }
  const BlockEstimate mse = SolveMse(w, prior, 1.0 / sb2, o);
  const BlockEstimate e = ekf.Result(o);
  ASSERT_TRUE(mse.observable) << mse.reason;
  ASSERT_TRUE(e.observable) << e.reason;
  for (int i = 0; i < 6; ++i) {
    const double sd = std::sqrt(mse.cov(i, i));
    EXPECT_NEAR(e.delta[i], mse.delta[i], 1e-6 * sd) << i;
    EXPECT_NEAR(std::sqrt(e.cov(i, i)), sd, 1e-6 * sd) << i;
  }
}

TEST(Estimators, EkfPlantNoiseMakesItForget) {
  std::mt19937_64 rng(4);
  EstimationOptions o;
  std::vector<double> delays(10, 0.0);
  Samples S = MakeSamples(300, 10, TrueDelta(), delays, true, false, rng);
  Mat6 P0;
  ASSERT_TRUE(InvertSpd(PairPriorInformation(o), &P0));
  SequentialEkf a, b;
  a.EnsureSlots(10);
  b.EnsureSlots(10);
  a.Reset(P0, 900.0, Vec6::Zero());
  Vec6 q;
  q << 1.0, 1e-12, 1e-12, 1.0, 1e-12, 1e-12;
  b.Reset(P0, 900.0, q);
  for (const auto& s : S.s) {
    a.Add(s);
    b.Add(s);
  }
  const BlockEstimate ra = a.Result(o), rb = b.Result(o);
  for (int i = 0; i < 6; ++i) EXPECT_GT(rb.cov(i, i), ra.cov(i, i)) << i;
}

// Monte Carlo: the reported covariance is the error's (NEES ≈ 6 on average).
class EstimatorNees : public ::testing::TestWithParam<Estimator> {};

TEST_P(EstimatorNees, ReportedCovarianceIsHonest) {
  std::mt19937_64 rng(11);
  EstimationOptions o;
  const int runs = 300;
  const std::vector<double> delays = {0, 0, 50, 0, -20, 0, 0, 10, 0, 0};
  const Mat6 prior = PairPriorInformation(o);
  Mat6 P0;
  ASSERT_TRUE(InvertSpd(prior, &P0));
  double nees = 0.0;
  for (int r = 0; r < runs; ++r) {
    // Delays drawn from their prior in each run, so the prior is the truth.
    std::vector<double> d(10);
    std::normal_distribution<double> nb(0.0, 30.0);
    for (auto& x : d) x = nb(rng);
    Samples S = MakeSamples(300, 10, TrueDelta(), d, true, false, rng);
    BlockEstimate e;
    if (GetParam() == Estimator::kEkf) {
      SequentialEkf ekf;
      ekf.EnsureSlots(10);
      ekf.Reset(P0 * 1e4, 900.0, Vec6::Zero());
      for (const auto& s : S.s) ekf.Add(s);
      e = ekf.Result(o);
    } else {
      BlockAccumulator acc(GetParam() == Estimator::kLse ? BlockAccumulator::Mode::kUnweighted
                                                          : BlockAccumulator::Mode::kWeighted);
      acc.EnsureSlots(10);
      for (const auto& s : S.s) acc.Add(s);
      e = GetParam() == Estimator::kLse ? SolveLse(acc, 1.0 / 900.0, o) : SolveMse(acc, Mat6::Zero(), 1.0 / 900.0, o);
    }
    ASSERT_TRUE(e.observable) << e.reason;
    const Vec6 err = e.delta - TrueDelta();
    nees += err.dot(e.cov.ldlt().solve(err));
  }
  nees /= runs;
  // 95% band of the mean of `runs` χ²(6) values: 6 ± 1.96·√(12/runs).
  const double half = 1.96 * std::sqrt(12.0 / runs);
  EXPECT_GT(nees, 6.0 - half);
  EXPECT_LT(nees, 6.0 + half);
}

INSTANTIATE_TEST_SUITE_P(All, EstimatorNees, ::testing::Values(Estimator::kLse, Estimator::kMse, Estimator::kEkf),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(Estimators, ObservabilityGuardRefusesWeakBlocks) {
  std::mt19937_64 rng(5);
  EstimationOptions o;
  std::vector<double> delays(1, 0.0);
  // Too few pairs.
  {
    Samples S = MakeSamples(5, 1, TrueDelta(), delays, true, false, rng);
    BlockAccumulator w;
    w.EnsureSlots(1);
    for (const auto& s : S.s) w.Add(s);
    const BlockEstimate e = SolveMse(w, Mat6::Zero(), 1.0 / 900.0, o);
    EXPECT_FALSE(e.observable);
    EXPECT_STREQ(e.reason, "too few measurement pairs");
  }
  // One aircraft standing still: many pairs, one geometry → rank-deficient.
  {
    Samples S = MakeSamples(200, 1, TrueDelta(), delays, true, false, rng);
    for (auto& s : S.s) {
      s.H = S.s[0].H;
      s.h = S.s[0].h;
      s.R = S.s[0].R;
    }
    BlockAccumulator w;
    w.EnsureSlots(1);
    for (const auto& s : S.s) w.Add(s);
    const BlockEstimate e = SolveMse(w, Mat6::Zero(), 1.0 / 900.0, o);
    EXPECT_FALSE(e.observable);
    EXPECT_STREQ(e.reason, "ill-conditioned information (geometry or single aircraft)");
  }
}

}  // namespace
}  // namespace ssrbias
