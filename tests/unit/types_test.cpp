// Core value types (types.hpp): the bias vector layout and the names every
// counter and status is reported under.
#include "ssrbias/core/types.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace ssrbias {
namespace {

TEST(Types, RadarBiasVectorLayoutRoundTrips) {
  const RadarBias b{12.5, 3e-4, 0.01};
  const Vec3 v = b.vec();
  EXPECT_EQ(v[kRangeBias], 12.5);
  EXPECT_EQ(v[kRangeGain], 3e-4);
  EXPECT_EQ(v[kAzimuthBias], 0.01);
  const RadarBias c = RadarBias::FromVec(v);
  EXPECT_EQ(c.range_bias_m, b.range_bias_m);
  EXPECT_EQ(c.range_gain, b.range_gain);
  EXPECT_EQ(c.azimuth_bias_rad, b.azimuth_bias_rad);
}

// Every reason has its own name (counters, corrected-plot status column).
TEST(Types, EveryRejectReasonHasItsOwnName) {
  std::set<std::string> names;
  for (int r = 0; r < static_cast<int>(Reject::kCount); ++r) {
    const std::string s = ToString(static_cast<Reject>(r));
    EXPECT_NE(s, "unknown") << r;
    names.insert(s);
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(Reject::kCount));
  EXPECT_STREQ(ToString(Reject::kNone), "accepted");
  EXPECT_STREQ(ToString(Reject::kTimeBackwards), "time_backwards");
}

TEST(Types, StatusAndHeightSourceNames) {
  EXPECT_STREQ(ToString(EstimateStatus::kNoEstimate), "no_estimate");
  EXPECT_STREQ(ToString(EstimateStatus::kValid), "valid");
  EXPECT_STREQ(ToString(EstimateStatus::kUnobservable), "unobservable");
  EXPECT_STREQ(ToString(EstimateStatus::kStale), "stale");
  EXPECT_STREQ(ToString(HeightSource::kModeC), "mode_c");
  EXPECT_STREQ(ToString(HeightSource::kLastModeC), "last_mode_c");
  EXPECT_STREQ(ToString(HeightSource::kDefault), "default");
  RadarEstimate e;
  EXPECT_FALSE(e.observable());
  e.status = EstimateStatus::kStale;
  EXPECT_TRUE(e.observable());
}

}  // namespace
}  // namespace ssrbias
