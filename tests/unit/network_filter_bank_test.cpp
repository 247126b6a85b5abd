// The network bank (network_filter_bank.hpp), driven through BankEnvironment
// as the pipeline drives it: plot groups into one joint filter.
#include "ssrbias/core/network_filter_bank.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

using test::FourRadar;
using test::RelErr;

// Noiseless groups: the first block's candidates are the twelve true biases.
TEST(NetworkBank, FirstBlockCandidateRecoversTheInjectedBiases) {
  const test::TestScenario sc = FourRadar(false, 71, 12, 0.0);
  test::BankHarness h(sc.options);
  NetworkFilterBank bank(h.env);
  h.Feed(bank, sc, sc.plots, 0.0, 60.0);
  EXPECT_GT(h.counters.pairs, 100);
  EXPECT_EQ(h.counters.pairs_gated, 0);
  const auto f = h.Fire(bank, 60.0);
  EXPECT_EQ(f.report.pair_reports.size(), 6u);
  for (int r = 0; r < 4; ++r) {
    EXPECT_TRUE(f.updated[r]) << r;
    ASSERT_TRUE(f.cand[r].have) << r;
    EXPECT_LT(RelErr(RadarBias::FromVec(f.cand[r].x), sc.truth[r]), 1e-5) << "radar " << r;
    EXPECT_GT(h.tally.radar_samples[r], 0);
    for (int k = 0; k < 3; ++k) EXPECT_GT(f.cand[r].P(k, k), 0.0);
  }
}

// Two radars: the groups are the pair builder's measurement pairs, and the
// network bank's candidate is the pair bank's.
TEST(NetworkBank, WithTwoRadarsRecoversThePairOfThePaper) {
  const test::TestScenario sc = test::PaperLike(false, 72);
  test::BankHarness h(sc.options);
  NetworkFilterBank bank(h.env);
  h.Feed(bank, sc, sc.plots, 0.0, 60.0);
  const auto f = h.Fire(bank, 60.0);
  for (int r = 0; r < 2; ++r) {
    ASSERT_TRUE(f.cand[r].have);
    EXPECT_LT(RelErr(RadarBias::FromVec(f.cand[r].x), sc.truth[r]), 1e-6) << "radar " << r;
  }
}

// A garbled plot (50 km off) fails the group's χ² gate and is counted.
TEST(NetworkBank, GatedPlotsAreCountedAndKeptOut) {
  const test::TestScenario sc = FourRadar(false, 73, 12, 0.0);
  std::vector<Plot> plots = sc.plots;
  int garbled = 0;
  for (std::size_t k = 0; k < plots.size() && garbled < 3; ++k)
    if (plots[k].radar == 1 && plots[k].time_s > 20.0 && plots[k].aircraft == garbled) {
      plots[k].range_m += 50000.0;
      ++garbled;
    }
  ASSERT_EQ(garbled, 3);
  test::BankHarness h(sc.options);
  NetworkFilterBank bank(h.env);
  h.Feed(bank, sc, plots, 0.0, 60.0);
  EXPECT_GE(h.counters.pairs_gated, 3);
  const auto f = h.Fire(bank, 60.0);
  for (int r = 0; r < 4; ++r) {
    ASSERT_TRUE(f.cand[r].have);
    EXPECT_LT(RelErr(RadarBias::FromVec(f.cand[r].x), sc.truth[r]), 1e-5) << "radar " << r;
  }
}

}  // namespace
}  // namespace ssrbias
