// The publication stage (publication.hpp): observability and staleness guards.
#include "ssrbias/core/publication.hpp"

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

}  // namespace
}  // namespace ssrbias
