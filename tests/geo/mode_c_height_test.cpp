// Tests of Mode C flight level → ellipsoid height (ISA).
#include "ssrbias/geo/mode_c_height.hpp"

#include <gtest/gtest.h>

namespace ssrbias::geo {
namespace {

TEST(ModeCHeight, PressureAltitudeIsHundredsOfFeet) {
  EXPECT_DOUBLE_EQ(PressureAltitudeFromFlightLevel(350.0), 10668.0);
  EXPECT_DOUBLE_EQ(PressureAltitudeFromFlightLevel(0.0), 0.0);
}

// US Standard Atmosphere 1976 / ICAO: H = r0 z/(r0 + z); e.g. z = 11 019 m
// geometric ↔ H = 11 000 m' geopotential (the tropopause).
TEST(ModeCHeight, GeopotentialToGeometricKnownValues) {
  EXPECT_NEAR(GeometricFromGeopotential(11000.0), 11019.1, 0.1);
  EXPECT_NEAR(GeometricFromGeopotential(20000.0), 20063.1, 0.1);
  EXPECT_NEAR(GeometricFromGeopotential(PressureAltitudeFromFlightLevel(400)) - 12192.0, 23.4, 0.05);
  for (double H = -500; H < 30000; H += 777)
    EXPECT_NEAR(GeopotentialFromGeometric(GeometricFromGeopotential(H)), H, 1e-8);
}

TEST(ModeCHeight, EllipsoidHeightAddsTheGeoidUndulation) {
  const double h = EllipsoidHeightFromFlightLevel(300.0, 50.0);
  EXPECT_NEAR(h, GeometricFromGeopotential(9144.0) + 50.0, 1e-9);
  EXPECT_NEAR(FlightLevelFromEllipsoidHeight(h, 50.0), 300.0, 1e-10);
  EXPECT_NEAR(EllipsoidHeightFromPressureAltitude(9144.0, 50.0), h, 1e-12);
}

}  // namespace
}  // namespace ssrbias::geo
