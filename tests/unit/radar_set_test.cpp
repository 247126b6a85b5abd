// Radar sets (radar_set.hpp) and their checkpoint form (state_stream.hpp):
// membership beyond 64 radars, the layout of a network of at most 64 radars
// unchanged from checkpoint version 3 (one 64-bit mask), the wider layout's
// round trip, and a radar beyond the network refused on reading.
#include "ssrbias/core/radar_set.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ssrbias {
namespace {

TEST(RadarSet, MembersOnEitherSideOfSixtyFour) {
  RadarSet s;
  EXPECT_EQ(s.Count(), 0);
  for (int r : {0, 5, 63, 64, 99, kMaxRadars - 1}) s.Add(r);
  for (int r = 0; r < kMaxRadars; ++r) {
    const bool in = r == 0 || r == 5 || r == 63 || r == 64 || r == 99 || r == kMaxRadars - 1;
    EXPECT_EQ(s.Has(r), in) << r;
  }
  EXPECT_EQ(s.Count(), 6);
  EXPECT_EQ(s.CountWith(99), 6);
  EXPECT_EQ(s.CountWith(100), 7);
  s.Add(99);  // idempotent
  EXPECT_EQ(s.Count(), 6);
  s.Clear();
  EXPECT_EQ(s, RadarSet{});
}

TEST(RadarSet, UpToSixtyFourRadarsTheStateIsTheVersion3Mask) {
  RadarSet s;
  const std::uint64_t mask = (std::uint64_t{1} << 63) | (std::uint64_t{1} << 40) | 0x5u;
  for (int r = 0; r < 64; ++r)
    if ((mask >> r) & 1u) s.Add(r);
  for (int radars : {1, 4, 64}) {
    std::vector<double> a, b;
    StateOut(&a, radars).PutRadarSet(s);
    StateOut(&b, radars).PutMask(mask);  // what version 3 wrote
    EXPECT_EQ(a, b) << radars;
  }
  std::vector<double> v;
  StateOut(&v, 64).PutMask(mask);
  StateIn in(v, 64);
  EXPECT_EQ(in.GetRadarSet(), s);
  EXPECT_TRUE(in.done());
}

TEST(RadarSet, WideNetworksRoundTripAndRefuseRadarsBeyondTheNetwork) {
  for (int radars : {65, 100, kMaxRadars}) {
    RadarSet s;
    for (int r : {1, 63, 64, radars - 1}) s.Add(r);
    std::vector<double> v;
    StateOut out(&v, radars);
    out.PutRadarSet(s);
    out.Put(7.0);
    EXPECT_EQ(v.size(), 2u * RadarSet::kWords + 1) << radars;
    StateIn in(v, radars);
    EXPECT_EQ(in.GetRadarSet(), s) << radars;
    EXPECT_EQ(in.Get(), 7.0);
    EXPECT_TRUE(in.done()) << radars;
    // Read as a smaller network: radars-1 is not one of its radars (or, at
    // 64, the set is narrower and the stream does not fit).
    StateIn small(v, radars - 1);
    (void)small.GetRadarSet();
    const double x = small.Get();
    EXPECT_FALSE(small.ok() && x == 7.0 && small.done()) << radars;
    if (radars - 1 > 64) EXPECT_FALSE(small.ok()) << radars;
  }
  // A network of 4: a mask naming radar 4 is refused.
  std::vector<double> v;
  StateOut(&v, 4).PutMask(0x10u);
  StateIn in(v, 4);
  (void)in.GetRadarSet();
  EXPECT_FALSE(in.ok());
}

}  // namespace
}  // namespace ssrbias
