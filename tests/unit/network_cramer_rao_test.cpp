// The network Cramér–Rao bound (network_cramer_rao.hpp).
#include "ssrbias/core/network_cramer_rao.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;

// The estimator's reported covariance and the independently computed network
// bound agree on noiseless data (same groups, no gate at work).
TEST(NetworkCramerRao, MatchesTheFilterCovariance) {
  const test::TestScenario sc = FourRadar(false, 7);
  PipelineOptions o = sc.options;
  o.estimation.manoeuvre_sigma_mps2 = 0.0;
  Pipeline p(o);
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
  }
  p.Finish();
  const CramerRaoResult crb = NetworkCramerRaoBound(o, sc.truth, sc.plots, sc.tracks);
  ASSERT_TRUE(crb.ok());
  for (int r = 0; r < 4; ++r)
    for (int t = 0; t < 3; ++t) {
      const double est = p.radar_estimate(r).covariance(t, t), bound = crb.covariance(3 * r + t, 3 * r + t);
      EXPECT_NEAR(std::sqrt(est / bound), 1.0, 0.02) << "radar " << r << " term " << t;
    }
}

}  // namespace
}  // namespace ssrbias
