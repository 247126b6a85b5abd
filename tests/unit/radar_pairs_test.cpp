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

// A known geometry: R1–R2 100 km apart, R3 150 km east of R2, R4 far away
// (no common coverage with anyone).
PipelineOptions Line() {
  PipelineOptions o;
  const double x[4] = {0.0, 100000.0, 250000.0, 3.0e6};
  const double scan[4] = {4.0, 5.0, 12.0, 4.0};
  for (int r = 0; r < 4; ++r) {
    RadarSite s;
    s.id = std::string("R") += std::to_string(r + 1);
    s.x_m = x[r];
    s.scan_period_s = scan[r];
    o.network.radars.push_back(s);
  }
  return o;
}

TEST(RadarPairs, AllOverlappingPairs) {
  const PipelineOptions o = Line();
  const RadarPairs pairs(o);
  ASSERT_EQ(pairs.size(), 3);
  EXPECT_EQ(pairs[0].i, 0);
  EXPECT_EQ(pairs[0].j, 1);
  EXPECT_EQ(pairs[1].i, 0);
  EXPECT_EQ(pairs[1].j, 2);
  EXPECT_EQ(pairs[2].i, 1);
  EXPECT_EQ(pairs[2].j, 2);
  for (const RadarPair& p : pairs.all()) {
    EXPECT_TRUE(p.for_i);
    EXPECT_TRUE(p.for_j);
  }
  EXPECT_EQ(pairs.Index(0, 2), 1);
  EXPECT_EQ(pairs.Index(2, 0), 1);  // either order
  EXPECT_EQ(pairs.Index(0, 3), -1);  // no overlap: not formed
  EXPECT_EQ(pairs.Index(2, 3), -1);
}

// Greedy, closest unpaired first: R1–R2; R3 is left with nobody (R4 too far).
TEST(RadarPairs, DisjointPairs) {
  PipelineOptions o = Line();
  o.estimation.pairs = PairSelection::kDisjoint;
  const RadarPairs pairs(o);
  ASSERT_EQ(pairs.size(), 1);
  EXPECT_EQ(pairs.Index(0, 1), 0);
  EXPECT_EQ(pairs.Index(1, 2), -1);
}

// Each radar with its nearest neighbour; the pair estimates the first one.
TEST(RadarPairs, AdjacentPairs) {
  PipelineOptions o = Line();
  o.estimation.pairs = PairSelection::kAdjacent;
  const RadarPairs pairs(o);
  ASSERT_EQ(pairs.size(), 2);
  const RadarPair& a = pairs[pairs.Index(0, 1)];  // R1→R2 and R2→R1: both estimated
  EXPECT_TRUE(a.for_i);
  EXPECT_TRUE(a.for_j);
  const RadarPair& b = pairs[pairs.Index(1, 2)];  // R3→R2 only: estimates R3
  EXPECT_EQ(b.i, 1);
  EXPECT_EQ(b.j, 2);
  EXPECT_FALSE(b.for_i);
  EXPECT_TRUE(b.for_j);
  EXPECT_EQ(pairs.Index(0, 2), -1);
}

// One scan of each radar: the longer scan period, unless configured.
TEST(RadarPairs, GapRule) {
  PipelineOptions o = Line();
  const RadarPairs pairs(o);
  EXPECT_EQ(pairs[pairs.Index(0, 1)].max_gap_s, 5.0);
  EXPECT_EQ(pairs[pairs.Index(1, 2)].max_gap_s, 12.0);
  EXPECT_EQ(PairMaxGapS(o.estimation, o.network.radars[0], o.network.radars[3]), 4.0);
  o.estimation.pair_max_gap_s = 2.5;
  EXPECT_EQ(PairMaxGapS(o.estimation, o.network.radars[1], o.network.radars[2]), 2.5);
  const RadarPairs configured(o);
  for (const RadarPair& p : configured.all()) EXPECT_EQ(p.max_gap_s, 2.5);
}

// Coverage is max_range_m: two radars overlap when closer than the sum.
TEST(RadarPairs, OverlapFollowsTheRadarsMaxRange) {
  PipelineOptions o = Line();
  for (auto& r : o.network.radars) r.max_range_m = 60000.0;  // R1–R2 overlap (100 < 120 km), R2–R3 not (150 km)
  const RadarPairs pairs(o);
  ASSERT_EQ(pairs.size(), 1);
  EXPECT_EQ(pairs.Index(0, 1), 0);
}

}  // namespace
}  // namespace ssrbias
