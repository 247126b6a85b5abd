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

// The bank alone, driven through BankEnvironment: on noiseless pairs the
// first block's candidate is the truth (Gauss–Newton cold start), for every
// scheme and estimator.
struct BankVariant {
  const char* name;
  int scheme;
  Estimator estimator;
};

class PairBank : public ::testing::TestWithParam<BankVariant> {};

TEST_P(PairBank, FirstBlockCandidateRecoversTheInjectedBiases) {
  const test::TestScenario sc = test::PaperLike(false, 61);
  PipelineOptions o = sc.options;
  o.estimation.scheme = GetParam().scheme;
  o.estimation.estimator = GetParam().estimator;
  o.estimation.coupling = Coupling::kPair;
  test::BankHarness h(o);
  PairFilterBank bank(h.env);
  h.Feed(bank, sc, sc.plots, 0.0, 60.0);
  EXPECT_GT(h.counters.pairs, 50);
  EXPECT_EQ(h.counters.pairs_gated, 0);
  EXPECT_EQ(h.tally.pairs, h.counters.pairs);
  EXPECT_EQ(h.tally.radar_samples[0], h.tally.pairs);  // two radars: every pair is both radars'
  const auto f = h.Fire(bank, 60.0);
  ASSERT_EQ(f.report.pair_reports.size(), 1u);
  EXPECT_TRUE(f.report.pair_reports[0].observable);
  EXPECT_EQ(f.report.pair_reports[0].pairs, h.counters.pairs);
  for (int r = 0; r < 2; ++r) {
    EXPECT_TRUE(f.updated[r]) << r;
    ASSERT_TRUE(f.cand[r].have) << r;
    EXPECT_LT(RelErr(RadarBias::FromVec(f.cand[r].x), sc.truth[r]), 1e-6) << "radar " << r;
    for (int k = 0; k < 3; ++k) EXPECT_GT(f.cand[r].P(k, k), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(All, PairBank,
                         ::testing::Values(BankVariant{"s1_mse", 1, Estimator::kMse},
                                           BankVariant{"s2_mse", 2, Estimator::kMse},
                                           BankVariant{"s3_mse", 3, Estimator::kMse},
                                           BankVariant{"s4_lse", 4, Estimator::kLse},
                                           BankVariant{"s4_mse", 4, Estimator::kMse},
                                           BankVariant{"s4_ekf", 4, Estimator::kEkf}),
                         [](const auto& i) { return std::string(i.param.name); });

// A garbled plot (50 km off) fails the χ² gate: counted, kept out of the
// block, and the estimate is as without it.
TEST(PairBank, GatedPairsAreCountedAndKeptOut) {
  const test::TestScenario sc = test::PaperLike(false, 62);
  std::vector<Plot> plots = sc.plots;
  std::size_t bad = 0;
  while (!(plots[bad].radar == 0 && plots[bad].time_s > 30.0)) ++bad;
  plots[bad].range_m += 50000.0;
  test::BankHarness h(sc.options);
  PairFilterBank bank(h.env);
  h.Feed(bank, sc, plots, 0.0, 60.0);
  EXPECT_GE(h.counters.pairs_gated, 1);
  const auto f = h.Fire(bank, 60.0);
  for (int r = 0; r < 2; ++r) {
    ASSERT_TRUE(f.cand[r].have);
    EXPECT_LT(RelErr(RadarBias::FromVec(f.cand[r].x), sc.truth[r]), 1e-6) << "radar " << r;
  }
}

// Too few measurement pairs: the block is refused by the pair's guard.
TEST(PairBank, TooFewPairsAreNotObservable) {
  const test::TestScenario sc = test::PaperLike(false, 63);
  PipelineOptions o = sc.options;
  o.estimation.min_pairs_per_block = 100000;
  test::BankHarness h(o);
  PairFilterBank bank(h.env);
  h.Feed(bank, sc, sc.plots, 0.0, 60.0);
  const auto f = h.Fire(bank, 60.0);
  EXPECT_FALSE(f.report.pair_reports[0].observable);
  EXPECT_FALSE(f.updated[0]);
  EXPECT_FALSE(f.cand[0].have);
  EXPECT_EQ(h.counters.blocks_unobservable, 1);
}

}  // namespace
}  // namespace ssrbias
