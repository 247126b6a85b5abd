// The network bank's open plot group (network_group.hpp): who may join, what
// joining and starting keep, and what the cold start records.
#include "ssrbias/core/network_group.hpp"

#include "ssrbias/core/projection.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ssrbias {
namespace {

// n radars on a circle of 100 km, scan periods 4 s and 5 s alternating.
PipelineOptions Ring(int n) {
  PipelineOptions o;
  for (int r = 0; r < n; ++r) {
    RadarSite s;
    s.id = "R" + std::to_string(r);
    const double a = 2.0 * kPi * r / n;
    s.x_m = 100e3 * std::sin(a);
    s.y_m = 100e3 * std::cos(a);
    s.scan_period_s = r % 2 == 0 ? 4.0 : 5.0;
    o.network.radars.push_back(s);
  }
  return o;
}

struct Fixture {
  explicit Fixture(int n) : options(Ring(n)), proj(options.network.radars), ctx(options, &proj) {}
  StoredPlot Plot(RadarIndex r, double t) const {
    StoredPlot p;
    p.radar = r;
    p.t = t;
    proj.Measure(r, Vec2(10e3, 20e3), kNaN, &p.range_m, &p.azimuth_rad);
    return p;
  }
  Linearised L(const StoredPlot& p) const { return ctx.LinearisePlot(p, RadarBias{}, 0.0); }
  GroupMember Member(RadarIndex r, double t) const {
    const StoredPlot p = Plot(r, t);
    return GroupMember{p, Vec2(1.0, 2.0), 3.0, 0.5, Vec2(200.0, 0.0)};
  }
  PipelineOptions options;
  FlatProjection proj;
  PipelineContext ctx;
};

TEST(NetworkGroup, JoinRuleOnePlotPerRadarSameSlotWithinTheGap) {
  Fixture f(3);
  NetworkGroup G;
  EXPECT_FALSE(G.CanJoin(1, 7, 10.0, f.ctx));  // no open group
  const StoredPlot first = f.Plot(0, 10.0);
  G.Start(first, 7, f.L(first), Mat3::Identity(), Vec3::Zero(), 3);
  EXPECT_EQ(G.n, 1);
  EXPECT_EQ(G.size(), 1);
  EXPECT_EQ(G.counted, 0);
  EXPECT_EQ(G.epoch, 3u);
  EXPECT_EQ(G.ref_at, NetworkGroup::kNoReference);
  EXPECT_FALSE(G.CanJoin(0, 7, 11.0, f.ctx));  // its radar already in
  EXPECT_FALSE(G.CanJoin(1, 8, 11.0, f.ctx));  // another delay slot
  // The gap of radars 0 and 1: the larger scan period, 5 s (pair_max_gap_s 0).
  EXPECT_TRUE(G.CanJoin(1, 7, 15.0, f.ctx));
  EXPECT_TRUE(G.CanJoin(1, 7, 5.0, f.ctx));
  EXPECT_FALSE(G.CanJoin(1, 7, 15.01, f.ctx));
  f.options.estimation.pair_max_gap_s = 8.0;
  EXPECT_TRUE(G.CanJoin(1, 7, 17.9, f.ctx));
}

TEST(NetworkGroup, JoinKeepsTheMemberAndAFullGroupTakesNoMore) {
  Fixture f(kMaxGroupRadars + 1);
  NetworkGroup G;
  const StoredPlot first = f.Plot(0, 10.0);
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 1);
  for (int r = 1; r < kMaxGroupRadars; ++r) {
    ASSERT_TRUE(G.CanJoin(r, -1, 10.0 + 0.1 * r, f.ctx)) << r;
    const GroupMember m = f.Member(r, 10.0 + 0.1 * r);
    G.Join(m, WeightedNoise(f.L(m.plot), m.w), Vec2::Zero(), Mat3::Identity(), Vec3::Zero(), false);
    EXPECT_EQ(G.n, r + 1);
    EXPECT_EQ(G.fused.size(), r + 1);
    EXPECT_TRUE(G.fused.Has(r));
    EXPECT_EQ(G.m[r].plot.radar, r);
    EXPECT_EQ(G.m[r].w, 0.5);
  }
  EXPECT_FALSE(G.CanJoin(kMaxGroupRadars, -1, 10.5, f.ctx));  // full
  const BootGroup bg = G.Record();
  EXPECT_EQ(bg.members.size(), static_cast<std::size_t>(kMaxGroupRadars));
  EXPECT_EQ(bg.slot, -1);
  EXPECT_EQ(bg.counted, 0);
  EXPECT_EQ(bg.members[3].shift, Vec2(1.0, 2.0));
}

TEST(NetworkGroup, AReferenceCountsAsAMember) {
  Fixture f(3);
  NetworkGroup G;
  const StoredPlot first = f.Plot(0, 10.0);
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 1);
  G.ref_at = 1;
  EXPECT_EQ(G.size(), 2);
  G.ref_at = NetworkGroup::kReferenceRefused;
  EXPECT_EQ(G.size(), 1);
  // A new start forgets the reference.
  G.ref_at = 1;
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 2);
  EXPECT_EQ(G.ref_at, NetworkGroup::kNoReference);
  EXPECT_EQ(G.fused.size(), 1);
}

// time_bias: member 0 takes the first joining plot's velocity, once.
TEST(NetworkGroup, FirstMemberTakesTheFirstJoinsVelocityOnce) {
  Fixture f(3);
  NetworkGroup G;
  const StoredPlot first = f.Plot(0, 10.0);
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 1);
  EXPECT_TRUE(G.TakeFirstVelocity(Vec2(150.0, -20.0)));
  EXPECT_EQ(G.m[0].v, Vec2(150.0, -20.0));
  EXPECT_EQ(G.fused.time_column(0), Vec2(-150.0, 20.0));
  EXPECT_FALSE(G.TakeFirstVelocity(Vec2(1.0, 1.0)));
  EXPECT_EQ(G.m[0].v, Vec2(150.0, -20.0));
}

// time_bias: an ADS-B reference gives member 0 its own velocity, in place
// of the first join's; a later join keeps it.
TEST(NetworkGroup, AReferenceGivesTheFirstMemberItsVelocity) {
  Fixture f(3);
  NetworkGroup G;
  const StoredPlot first = f.Plot(0, 10.0);
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 1);
  ASSERT_TRUE(G.TakeFirstVelocity(Vec2(150.0, -20.0)));
  G.TakeReferenceVelocity(Vec2(148.0, -21.0));
  EXPECT_EQ(G.m[0].v, Vec2(148.0, -21.0));
  EXPECT_EQ(G.fused.time_column(0), Vec2(-148.0, 21.0));
  // A group of one plot: the reference's velocity first, and a join keeps it.
  G.Start(first, -1, f.L(first), Mat3::Identity(), Vec3::Zero(), 2);
  G.TakeReferenceVelocity(Vec2(100.0, 5.0));
  EXPECT_EQ(G.fused.time_column(0), Vec2(-100.0, -5.0));
  EXPECT_FALSE(G.TakeFirstVelocity(Vec2(150.0, -20.0)));
  EXPECT_EQ(G.m[0].v, Vec2(100.0, 5.0));
}

}  // namespace
}  // namespace ssrbias
