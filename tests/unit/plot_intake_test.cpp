// The intake stage (plot_intake.hpp): every field Reject reason, duplicates,
// Mode C plausibility. (Times: network_clock_test.cpp.)
#include "ssrbias/core/plot_intake.hpp"

#include "ssrbias/core/projection.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ssrbias {
namespace {

struct Intake : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
  PipelineContext ctx{options, &proj};
  PlotIntake intake{ctx};

  static Plot Good(RadarIndex r = 0, double t = 100.0) {
    Plot p;
    p.time_s = t;
    p.radar = r;
    p.range_m = 100000.0;
    p.azimuth_rad = 1.0;
    return p;
  }
};

TEST_F(Intake, AGoodPlotIsAccepted) { EXPECT_EQ(intake.CheckFields(Good()), Reject::kNone); }

TEST_F(Intake, UnknownRadar) {
  Plot p = Good();
  p.radar = -1;
  EXPECT_EQ(intake.CheckFields(p), Reject::kUnknownRadar);
  p.radar = 2;  // two radars configured
  EXPECT_EQ(intake.CheckFields(p), Reject::kUnknownRadar);
}

TEST_F(Intake, NotFiniteInAnyField) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    Plot p = Good();
    p.time_s = b;
    EXPECT_EQ(intake.CheckFields(p), Reject::kNotFinite);
    p = Good();
    p.range_m = b;
    EXPECT_EQ(intake.CheckFields(p), Reject::kNotFinite);
    p = Good();
    p.azimuth_rad = b;
    EXPECT_EQ(intake.CheckFields(p), Reject::kNotFinite);
  }
  Plot p = Good();
  p.flight_level = kNaN;  // no Mode C is not an error
  EXPECT_EQ(intake.CheckFields(p), Reject::kNone);
}

TEST_F(Intake, NegativeRange) {
  Plot p = Good();
  p.range_m = -1.0;
  EXPECT_EQ(intake.CheckFields(p), Reject::kNegativeRange);
  p.range_m = 0.0;
  EXPECT_EQ(intake.CheckFields(p), Reject::kNone);
}

TEST_F(Intake, AzimuthOutsideZeroToTwoPi) {
  Plot p = Good();
  p.azimuth_rad = -1e-9;
  EXPECT_EQ(intake.CheckFields(p), Reject::kAzimuthOutOfRange);
  p.azimuth_rad = 2.0 * kPi;
  EXPECT_EQ(intake.CheckFields(p), Reject::kAzimuthOutOfRange);
  p.azimuth_rad = 0.0;
  EXPECT_EQ(intake.CheckFields(p), Reject::kNone);
}

// Beyond twice the instrumented range (a garbled record, not a long plot).
TEST_F(Intake, BeyondMaxRange) {
  Plot p = Good();
  p.range_m = 2.0 * options.network.radars[0].max_range_m * 1.0001;
  EXPECT_EQ(intake.CheckFields(p), Reject::kBeyondMaxRange);
  p.range_m = 1.5 * options.network.radars[0].max_range_m;
  EXPECT_EQ(intake.CheckFields(p), Reject::kNone);
}

// A repeat of one of its radar's recent plots (same time, range, azimuth)
// is a duplicate; the same plot of another radar, or a changed value, is not.
TEST_F(Intake, DuplicatesPerRadar) {
  EXPECT_FALSE(intake.IsDuplicate(Good(0, 200.0)));
  EXPECT_TRUE(intake.IsDuplicate(Good(0, 200.0)));
  EXPECT_FALSE(intake.IsDuplicate(Good(1, 200.0)));
  Plot moved = Good(0, 200.0);
  moved.range_m += 1.0;
  EXPECT_FALSE(intake.IsDuplicate(moved));
  // Remembered for the radar's last 16 plots only.
  for (int k = 0; k < 16; ++k) EXPECT_FALSE(intake.IsDuplicate(Good(0, 300.0 + k)));
  EXPECT_FALSE(intake.IsDuplicate(Good(0, 200.0)));
}

TEST_F(Intake, PlausibleFlightLevels) {
  EXPECT_TRUE(PlotIntake::PlausibleFlightLevel(kNaN));  // no Mode C
  EXPECT_TRUE(PlotIntake::PlausibleFlightLevel(-15.0));
  EXPECT_TRUE(PlotIntake::PlausibleFlightLevel(1500.0));
  EXPECT_FALSE(PlotIntake::PlausibleFlightLevel(-15.25));
  EXPECT_FALSE(PlotIntake::PlausibleFlightLevel(99999.0));
}

}  // namespace
}  // namespace ssrbias
