// The publication stage (publication.hpp): observability and staleness guards.
#include "ssrbias/core/publication.hpp"

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/projection.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;
using test::RunScenario;
using test::ScenarioRun;

// A radar that goes silent keeps its estimate, its σ grows (process noise)
// and its status says so; when it comes back it is valid again.
TEST(Outage, StaleWithGrowingSigmaThenValidAgain) {
  test::TestScenario sc = FourRadar(true, 8);
  sc.duration_s = 1200.0;
  test::Generate(&sc, true, 8);
  std::vector<Plot> plots;
  for (const auto& p : sc.plots)
    if (!(p.radar == 2 && p.time_s >= 350.0 && p.time_s < 780.0)) plots.push_back(p);
  sc.plots = plots;
  for (Coupling c : {Coupling::kNetwork, Coupling::kPair}) {
    PipelineOptions o = sc.options;
    o.estimation.coupling = c;
    o.estimation.process_noise_range_bias_m = 0.3;
    o.estimation.process_noise_azimuth_deg = 1.5e-4;
    o.estimation.stale_after_blocks = 3;
    const ScenarioRun r = RunScenario(sc, o);
    ASSERT_EQ(r.blocks.size(), 20u);
    const RadarEstimate& before = r.blocks[5].radars[2];  // block closing at 360 s
    EXPECT_EQ(before.status, EstimateStatus::kValid);
    EXPECT_EQ(r.blocks[6].radars[2].status, EstimateStatus::kUnobservable);
    EXPECT_EQ(r.blocks[8].radars[2].status, EstimateStatus::kStale);
    for (int k = 7; k <= 12; ++k) {
      const RadarEstimate &e = r.blocks[k].radars[2], &p = r.blocks[k - 1].radars[2];
      if (k >= 8) {
        EXPECT_EQ(e.status, EstimateStatus::kStale) << k;
      }
      EXPECT_EQ(e.bias.vec(), r.blocks[k].radars[2].bias.vec());
      EXPECT_GT(e.covariance(0, 0), p.covariance(0, 0)) << k;  // σ_ΔR grows
      EXPECT_GT(e.covariance(2, 2), p.covariance(2, 2)) << k;  // σ_Δθ grows
    }
    const RadarEstimate& back = r.blocks[14].radars[2];
    EXPECT_EQ(back.status, EstimateStatus::kValid);
    EXPECT_LT(back.covariance(2, 2), 0.5 * r.blocks[12].radars[2].covariance(2, 2));
    const RadarEstimate& last = r.blocks.back().radars[2];
    const Vec3 err = last.bias.vec() - sc.truth[2].vec();
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(last.covariance(k, k))) << k;
  }
}

// The stage alone: candidates in, table and statuses out.
struct PublicationTest : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
  PipelineContext ctx{options, &proj};
  Publication pub{ctx};
  BlockTally tally{2};
  std::vector<RadarReport> reports = std::vector<RadarReport>(2);
  std::vector<Candidate> none = std::vector<Candidate>(2);

  // A well-observed estimate: σ 5 m, 2e-5, 0.003°.
  static Candidate Good(const Vec3& x) {
    Candidate c;
    c.have = true;
    c.x = x;
    c.P = Vec3(25.0, 4e-10, std::pow(0.003 * kDegToRad, 2)).asDiagonal();
    c.info = c.P.inverse();
    return c;
  }
  void Publish(const std::vector<Candidate>& cand, std::vector<char> updated, bool finishing = false,
               std::int64_t ft_plots = 0) {
    pub.Publish(cand, none, updated, tally, [&](int) { return ft_plots; }, finishing, &reports);
  }
};

TEST_F(PublicationTest, FirstPublicationOnlyInAnUpdatedBlock) {
  const Vec3 x(50.0, 1e-4, 1e-3);
  Publish({Good(x), Candidate{}}, {0, 0});
  EXPECT_FALSE(pub.table().estimated[0]);
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kNoEstimate);
  EXPECT_EQ(pub.table().bias[0].vec(), Vec3::Zero());  // corrections stay zero
  Publish({Good(x), Candidate{}}, {1, 0});
  EXPECT_TRUE(pub.table().estimated[0]);
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kValid);
  EXPECT_EQ(pub.table().bias[0].vec(), x);  // the next block's correction
  EXPECT_EQ(pub.table().estimate[0].covariance, Good(x).P);
  EXPECT_EQ(pub.table().estimate[1].status, EstimateStatus::kNoEstimate);
}

TEST_F(PublicationTest, ObservabilityGuardRefusesWeakOrIllConditionedEstimates) {
  Candidate weak = Good(Vec3(50.0, 1e-4, 1e-3));
  weak.P(1, 1) = 2.0 * ctx.gate_prior_cov(1, 1);  // K no better than its prior
  weak.info = weak.P.inverse();
  Publish({weak, Candidate{}}, {1, 0});
  EXPECT_FALSE(pub.table().estimated[0]);
  Candidate ill = Good(Vec3(50.0, 1e-4, 1e-3));  // σ fine, but the data see ΔR + ρK only
  const Vec3 u(1.0, 2e5, 0.0);
  ill.info = u * u.transpose() / 25.0;
  ill.info.diagonal() += Vec3(1e-12, 1e-2, 1e8);
  Publish({ill, Candidate{}}, {1, 0});
  EXPECT_FALSE(pub.table().estimated[0]);
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kNoEstimate);
}

TEST_F(PublicationTest, StaleAfterStaleAfterBlocksKeepingTheEstimate) {
  options.estimation.stale_after_blocks = 3;
  const Vec3 x(50.0, 1e-4, 1e-3);
  Publish({Good(x), Candidate{}}, {1, 0});
  for (int k = 1; k <= 4; ++k) {
    Publish(none, {0, 0});
    const RadarEstimate& e = pub.table().estimate[0];
    EXPECT_EQ(e.blocks_without_data, k);
    EXPECT_EQ(e.status, k >= 3 ? EstimateStatus::kStale : EstimateStatus::kUnobservable) << k;
    EXPECT_EQ(e.bias.vec(), x);
    EXPECT_EQ(pub.table().bias[0].vec(), x);  // corrections kept through the outage
  }
  Publish({Good(x), Candidate{}}, {1, 0});
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kValid);
  EXPECT_EQ(pub.table().estimate[0].blocks_without_data, 0);
}

TEST_F(PublicationTest, FinishingKeepsAValidRadarValid) {
  const Vec3 x(50.0, 1e-4, 1e-3);
  Publish({Good(x), Candidate{}}, {1, 0});
  Publish(none, {0, 0}, /*finishing=*/true);
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kValid);
  EXPECT_EQ(pub.table().estimate[0].blocks_without_data, 0);
  Publish(none, {0, 0}, /*finishing=*/false);
  EXPECT_EQ(pub.table().estimate[0].status, EstimateStatus::kUnobservable);
}

// One fixed transponder: only ΔR + ρK observed. Published with K = 0 ± σ_K
// when the radar has seen enough fixed-transponder plots, refused otherwise.
TEST_F(PublicationTest, SingleFixedTransponderConstrainsTheRangeGain) {
  // ΔR + ρK = 80 m seen with σ 5 m; K from a weak prior (σ 0.05), arbitrary split.
  const double rho = 50000.0, sr = 5.0, st = 0.003 * kDegToRad, sk0 = 0.05;
  const Vec3 u(1.0, rho, 0.0);
  Candidate c;
  c.have = true;
  c.info = u * u.transpose() / (sr * sr);
  c.info(2, 2) = 1.0 / (st * st);
  c.info(1, 1) += 1e-6;
  c.P << sr * sr + rho * rho * sk0 * sk0, -rho * sk0 * sk0, 0.0, -rho * sk0 * sk0, sk0 * sk0, 0.0, 0.0, 0.0, st * st;
  const double seen = 80.0;
  c.x = Vec3(seen - rho * 0.01, 0.01, 1e-3);
  Publish({c, Candidate{}}, {1, 0}, false, /*ft_plots=*/0);
  EXPECT_FALSE(pub.table().estimated[0]);
  Publish({c, Candidate{}}, {1, 0}, false, /*ft_plots=*/options.estimation.min_pairs_per_block);
  ASSERT_TRUE(pub.table().estimated[0]);
  EXPECT_TRUE(reports[0].range_gain_constrained);
  const RadarEstimate& e = pub.table().estimate[0];
  const double sk = options.estimation.fixed_transponder_range_gain_sigma;
  EXPECT_LT(std::abs(e.bias.range_gain), 0.1 * sk);
  EXPECT_LE(e.covariance(1, 1), sk * sk * 1.0001);
  EXPECT_NEAR(e.bias.range_bias_m + rho * e.bias.range_gain, seen, 0.5);
  EXPECT_GT(std::sqrt(e.covariance(0, 0)), 0.9 * rho * sk);  // K's uncertainty lands in ΔR's σ
}

// A distributed fixed-transponder estimate is fused with the traffic's
// (independent information adds).
TEST_F(PublicationTest, DistributedFixedTransponderEstimateIsFused) {
  const Candidate a = Good(Vec3(40.0, 1e-4, 1e-3)), b = Good(Vec3(60.0, 1e-4, 1e-3));
  std::vector<Candidate> ft(2);
  ft[0] = b;
  pub.Publish({a, Candidate{}}, ft, {1, 0}, tally, [](int) { return std::int64_t{0}; }, false, &reports);
  ASSERT_TRUE(pub.table().estimated[0]);
  EXPECT_NEAR(pub.table().bias[0].range_bias_m, 50.0, 1e-9);
  EXPECT_NEAR(pub.table().estimate[0].covariance(0, 0), 12.5, 1e-9);
}

}  // namespace
}  // namespace ssrbias
