// Radar pair selection (paper §5) and the pairing gap rule (radar_pairs.hpp).
#include "ssrbias/core/radar_pairs.hpp"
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

// Paper §5: the three generalisations form N(N−1)/2, N/2 and (N/2..N) pairs.
TEST(PairSelection, AllDisjointAdjacent) {
  const test::TestScenario sc = FourRadar(true, 4);
  auto pairs_with_data = [&](PairSelection sel) {
    PipelineOptions o = sc.options;
    o.estimation.pairs = sel;
    const ScenarioRun r = RunScenario(sc, o);
    int n = 0;
    for (const auto& p : r.blocks.front().pair_reports) n += p.pairs > 0 ? 1 : 0;
    return std::make_pair(static_cast<int>(r.blocks.front().pair_reports.size()), n);
  };
  EXPECT_EQ(pairs_with_data(PairSelection::kAll), std::make_pair(6, 6));
  EXPECT_EQ(pairs_with_data(PairSelection::kDisjoint), std::make_pair(2, 2));
  const auto adj = pairs_with_data(PairSelection::kAdjacent);
  EXPECT_GE(adj.first, 2);
  EXPECT_LE(adj.first, 4);
}

// A pair whose radars share no coverage forms no pair; a pair without enough
// measurement pairs is refused by the observability guard.
TEST(PairSelection, PairsNeedOverlapAndEnoughMeasurementPairs) {
  test::TestScenario sc = FourRadar(true, 5, 4);
  sc.options.network.radars[3].x_m = 2.0e6;  // far away: no common coverage with anyone
  sc.options.estimation.min_pairs_per_block = 100000;
  for (Coupling c : {Coupling::kPair, Coupling::kNetwork}) {
    PipelineOptions o = sc.options;
    o.estimation.coupling = c;
    const ScenarioRun r = RunScenario(sc, o);
    EXPECT_EQ(r.blocks.front().pair_reports.size(), 3u);  // only pairs among R1..R3
    for (const auto& b : r.blocks)
      for (const auto& e : b.radars) EXPECT_EQ(e.status, EstimateStatus::kNoEstimate);
    EXPECT_GT(r.counters.blocks_unobservable, 0);
  }
}

// A plot group's information, flushed in two parts (as when a block fires
// in the middle of the group), equals the dense generalised least squares of
// the whole group with its unknown position eliminated (the closed form of

}  // namespace
}  // namespace ssrbias
