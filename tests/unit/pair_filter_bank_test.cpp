// The pair filter bank (pair_filter_bank.hpp): schemes 1–3 and scheme 4 with
// coupling pair.
#include "ssrbias/core/pair_filter_bank.hpp"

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


// Paper §6: "the first method is totally equivalent to the second one". The
// pairs of a radar are all linearised at that radar's correction, so
// combining totals (lin + δ) or differential corrections δ is the same
// algebra; with drift (process noise) and both combination rules.
class SchemeOneAndTwo : public ::testing::TestWithParam<Combination> {};

TEST_P(SchemeOneAndTwo, GiveTheSameEstimates) {
  const test::TestScenario sc = FourRadar(true, 11);
  PipelineOptions o = sc.options;
  o.estimation.combination = GetParam();
  o.estimation.process_noise_range_bias_m = 0.2;
  o.estimation.process_noise_azimuth_deg = 1e-4;
  PipelineOptions o1 = o, o2 = o;
  o1.estimation.scheme = 1;
  o2.estimation.scheme = 2;
  const ScenarioRun a = RunScenario(sc, o1), b = RunScenario(sc, o2);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  ASSERT_GE(a.blocks.size(), 9u);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    for (int r = 0; r < 4; ++r) {
      const RadarEstimate &x = a.blocks[k].radars[r], &y = b.blocks[k].radars[r];
      ASSERT_EQ(x.status, y.status);
      if (y.status == EstimateStatus::kNoEstimate) continue;
      for (int t = 0; t < 3; ++t) {
        const double scale = std::abs(y.bias.vec()[t]) + std::sqrt(y.covariance(t, t));
        worst = std::max(worst, std::abs(x.bias.vec()[t] - y.bias.vec()[t]) / scale);
        worst = std::max(worst, std::abs(x.covariance(t, t) - y.covariance(t, t)) / y.covariance(t, t));
      }
    }
  }
  std::printf("scheme 1 vs 2 (%s): largest relative difference %.2e\n", ToString(GetParam()), worst);
  EXPECT_LT(worst, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Rules, SchemeOneAndTwo, ::testing::Values(Combination::kBayes, Combination::kMean),
                         [](const auto& i) { return std::string(ToString(i.param)); });

}  // namespace
}  // namespace ssrbias
