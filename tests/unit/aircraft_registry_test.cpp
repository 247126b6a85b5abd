// Aircraft identities (aircraft_registry.hpp): docs/design.md's track_id > mode_s >
// mode_3a rule, namespaces kept apart by prefix, dense interning.
#include "ssrbias/core/aircraft_registry.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

TEST(AircraftRegistry, InternsDenseStableIndices) {
  AircraftRegistry reg;
  EXPECT_EQ(reg.Intern("track:1"), 0);
  EXPECT_EQ(reg.Intern("mode_s:4CA2F1"), 1);
  EXPECT_EQ(reg.Intern("track:1"), 0);  // known: same index, nothing added
  EXPECT_EQ(reg.size(), 2u);
  EXPECT_EQ(reg.Find("mode_s:4CA2F1"), 1);
  EXPECT_EQ(reg.Find("track:2"), kNoAircraft);
  EXPECT_EQ(reg.size(), 2u);  // Find does not intern
  EXPECT_EQ(reg.Name(0), "track:1");
  EXPECT_EQ(reg.Name(1), "mode_s:4CA2F1");
}

TEST(AircraftRegistry, EmptyIdentityIsNoAircraft) {
  AircraftRegistry reg;
  EXPECT_EQ(reg.Intern(""), kNoAircraft);
  EXPECT_EQ(reg.size(), 0u);
  EXPECT_EQ(reg.Find(""), kNoAircraft);
}

TEST(AircraftIdentity, TrackThenModeSThenMode3A) {
  EXPECT_EQ(AircraftIdentity("1234", "4CA2F1", "7421"), "track:1234");
  EXPECT_EQ(AircraftIdentity("", "4CA2F1", "7421"), "mode_s:4CA2F1");
  EXPECT_EQ(AircraftIdentity("", "", "7421"), "mode_3a:7421");
  EXPECT_EQ(AircraftIdentity("", "", ""), "");
}

TEST(AircraftIdentity, ModeSAddressIsCaseInsensitive) {
  EXPECT_EQ(AircraftIdentity("", "4ca2f1", ""), "mode_s:4CA2F1");
  EXPECT_EQ(AircraftIdentity("", "4cA2F1", ""), AircraftIdentity("", "4CA2F1", ""));
}

// The same digits in two namespaces are two aircraft.
TEST(AircraftIdentity, PrefixesKeepTheNamespacesApart) {
  AircraftRegistry reg;
  const AircraftIndex a = reg.Intern(AircraftIdentity("7421", "", ""));
  const AircraftIndex b = reg.Intern(AircraftIdentity("", "", "7421"));
  const AircraftIndex c = reg.Intern(AircraftIdentity("", "007421", ""));
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(b, c);
  EXPECT_EQ(reg.size(), 3u);
}

}  // namespace
}  // namespace ssrbias
