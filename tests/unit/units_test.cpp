// Unit conversions (units.hpp).
#include "ssrbias/core/units.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ssrbias {
namespace {

TEST(Units, FlightLevelIsOneHundredFeet) {
  EXPECT_DOUBLE_EQ(FlightLevelToMetres(100.0), 3048.0);
  EXPECT_DOUBLE_EQ(FlightLevelToMetres(350.0), 350.0 * 100.0 * 0.3048);
  EXPECT_DOUBLE_EQ(FlightLevelToMetres(0.0), 0.0);
}

TEST(Units, NoModeCIsNaN) {
  EXPECT_TRUE(std::isnan(FlightLevelToMetres(kNaN)));
  EXPECT_TRUE(std::isnan(FlightLevelToMetres(std::numeric_limits<double>::infinity())));
}

}  // namespace
}  // namespace ssrbias
