// The intake stage (plot_intake.hpp): every Reject reason, and what Check
// and Accept do to the clocks.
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

TEST_F(Intake, AGoodPlotIsAccepted) {
  EXPECT_EQ(intake.Check(Good()), Reject::kNone);
  EXPECT_EQ(intake.data_time(), -std::numeric_limits<double>::infinity());
  intake.Accept(Good(0, 100.0));
  EXPECT_EQ(intake.data_time(), 100.0);
}

TEST_F(Intake, UnknownRadar) {
  Plot p = Good();
  p.radar = -1;
  EXPECT_EQ(intake.Check(p), Reject::kUnknownRadar);
  p.radar = 2;  // two radars configured
  EXPECT_EQ(intake.Check(p), Reject::kUnknownRadar);
}

TEST_F(Intake, NotFiniteInAnyField) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    Plot p = Good();
    p.time_s = b;
    EXPECT_EQ(intake.Check(p), Reject::kNotFinite);
    p = Good();
    p.range_m = b;
    EXPECT_EQ(intake.Check(p), Reject::kNotFinite);
    p = Good();
    p.azimuth_rad = b;
    EXPECT_EQ(intake.Check(p), Reject::kNotFinite);
  }
  Plot p = Good();
  p.flight_level = kNaN;  // no Mode C is not an error
  EXPECT_EQ(intake.Check(p), Reject::kNone);
}

TEST_F(Intake, NegativeRange) {
  Plot p = Good();
  p.range_m = -1.0;
  EXPECT_EQ(intake.Check(p), Reject::kNegativeRange);
  p.range_m = 0.0;
  EXPECT_EQ(intake.Check(p), Reject::kNone);
}

TEST_F(Intake, AzimuthOutsideZeroToTwoPi) {
  Plot p = Good();
  p.azimuth_rad = -1e-9;
  EXPECT_EQ(intake.Check(p), Reject::kAzimuthOutOfRange);
  p.azimuth_rad = 2.0 * kPi;
  EXPECT_EQ(intake.Check(p), Reject::kAzimuthOutOfRange);
  p.azimuth_rad = 0.0;
  EXPECT_EQ(intake.Check(p), Reject::kNone);
}

// Beyond twice the instrumented range (a garbled record, not a long plot).
TEST_F(Intake, BeyondMaxRange) {
  Plot p = Good();
  p.range_m = 2.0 * options.network.radars[0].max_range_m * 1.0001;
  EXPECT_EQ(intake.Check(p), Reject::kBeyondMaxRange);
  p.range_m = 1.5 * options.network.radars[0].max_range_m;
  EXPECT_EQ(intake.Check(p), Reject::kNone);
}

// Per radar: another radar's earlier plot is fine, and Check alone moves nothing.
TEST_F(Intake, TimeBackwardsPerRadar) {
  EXPECT_EQ(intake.Check(Good(0, 200.0)), Reject::kNone);
  EXPECT_EQ(intake.Check(Good(0, 100.0)), Reject::kNone);  // nothing accepted yet
  intake.Accept(Good(0, 200.0));
  EXPECT_EQ(intake.Check(Good(0, 199.0)), Reject::kTimeBackwards);
  EXPECT_EQ(intake.Check(Good(0, 200.0)), Reject::kNone);  // same time is not backwards
  EXPECT_EQ(intake.Check(Good(1, 150.0)), Reject::kNone);
  intake.Accept(Good(1, 150.0));
  EXPECT_EQ(intake.data_time(), 200.0);  // the latest accepted time
}

}  // namespace
}  // namespace ssrbias
