// The aircraft table (aircraft_table.hpp): Mode C fallback with its source
// flag, tracker velocity (with acceleration) preferred while recent, the own
// constant-velocity filter otherwise, retirement.
#include "ssrbias/core/aircraft_table.hpp"

#include "ssrbias/core/projection.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ssrbias {
namespace {

struct Table : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
  PipelineContext ctx{options, &proj};
  AircraftTable table{ctx};

  static TrackState Track(double t, AircraftIndex a, double vx, double vy) {
    TrackState s;
    s.time_s = t;
    s.aircraft = a;
    s.vx_mps = vx;
    s.vy_mps = vy;
    return s;
  }
  // An exact plot of radar r of a point p at time t.
  Plot PlotAt(RadarIndex r, double t, const Vec2& p, AircraftIndex a = 0) const {
    Plot pl;
    pl.time_s = t;
    pl.radar = r;
    pl.aircraft = a;
    proj.Measure(r, p, kNaN, &pl.range_m, &pl.azimuth_rad);
    return pl;
  }
};

// Look up the height for a plot, then remember its Mode C when that placed
// it (what the pipeline does for a reachable, plausible Mode C).
double HeightFor(AircraftTable& table, AircraftIndex a, TimeS t, double mode_c, HeightSource* src) {
  const double h = table.Height(a, t, mode_c, src);
  if (*src == HeightSource::kModeC) table.RememberHeight(a, t, mode_c);
  return h;
}

TEST_F(Table, HeightFallsBackToTheLastModeCForSixtySeconds) {
  table.Ensure(0);
  HeightSource src;
  EXPECT_EQ(HeightFor(table, 0, 100.0, 9000.0, &src), 9000.0);
  EXPECT_EQ(src, HeightSource::kModeC);
  EXPECT_EQ(HeightFor(table, 0, 150.0, kNaN, &src), 9000.0);
  EXPECT_EQ(src, HeightSource::kLastModeC);
  EXPECT_EQ(HeightFor(table, 0, 160.0, kNaN, &src), 9000.0);  // 60 s: still used
  EXPECT_EQ(src, HeightSource::kLastModeC);
  EXPECT_TRUE(std::isnan(HeightFor(table, 0, 160.5, kNaN, &src)));  // older: the default
  EXPECT_EQ(src, HeightSource::kDefault);
  // A new Mode C refreshes the fallback.
  EXPECT_EQ(HeightFor(table, 0, 200.0, 9500.0, &src), 9500.0);
  EXPECT_EQ(HeightFor(table, 0, 230.0, kNaN, &src), 9500.0);
  EXPECT_EQ(src, HeightSource::kLastModeC);
}

TEST_F(Table, HeightWithoutAnyModeCOrAircraft) {
  table.Ensure(1);
  HeightSource src;
  EXPECT_TRUE(std::isnan(HeightFor(table, 1, 10.0, kNaN, &src)));
  EXPECT_EQ(src, HeightSource::kDefault);
  EXPECT_EQ(HeightFor(table, kNoAircraft, 10.0, 3000.0, &src), 3000.0);
  EXPECT_EQ(src, HeightSource::kModeC);
  EXPECT_TRUE(std::isnan(HeightFor(table, kNoAircraft, 10.0, kNaN, &src)));
  EXPECT_EQ(src, HeightSource::kDefault);
}

TEST_F(Table, RefusesUnusableTrackStates) {
  EXPECT_FALSE(table.OnTrack(Track(0.0, kNoAircraft, 100.0, 0.0)));
  EXPECT_FALSE(table.OnTrack(Track(kNaN, 0, 100.0, 0.0)));
  EXPECT_FALSE(table.OnTrack(Track(0.0, 0, kNaN, 0.0)));
  EXPECT_FALSE(table.OnTrack(Track(0.0, 0, 1200.0, 1200.0)));  // faster than any aircraft
  EXPECT_TRUE(table.OnTrack(Track(0.0, 3, 200.0, -50.0)));
  EXPECT_GE(table.size(), 4u);  // room made for the aircraft
}

TEST_F(Table, TrackerVelocityWhileRecent) {
  ASSERT_TRUE(table.OnTrack(Track(100.0, 0, 200.0, -50.0)));
  Vec2 v;
  double var;
  ASSERT_TRUE(table.Velocity(0, 120.0, &v, &var));
  EXPECT_EQ(v, Vec2(200.0, -50.0));
  const double s = options.estimation.track_velocity_sigma_mps;
  EXPECT_NEAR(var, s * s, 1e-12);
  EXPECT_TRUE(table.Velocity(0, 130.0, &v, &var));   // 30 s old: still used
  EXPECT_FALSE(table.Velocity(0, 131.0, &v, &var));  // older, and no own estimate
}

// Turns: the acceleration between successive track states advances the
// velocity to the middle of the extrapolation interval.
TEST_F(Table, AccelerationFromSuccessiveTracks) {
  ASSERT_TRUE(table.OnTrack(Track(0.0, 0, 100.0, 0.0)));
  ASSERT_TRUE(table.OnTrack(Track(4.0, 0, 104.0, -2.0)));  // a = (1, −0.5) m/s²
  Vec2 v;
  double var;
  ASSERT_TRUE(table.Velocity(0, 6.0, &v, &var));
  EXPECT_NEAR(v.x(), 106.0, 1e-12);
  EXPECT_NEAR(v.y(), -3.0, 1e-12);
  const double s = options.estimation.track_velocity_sigma_mps;
  EXPECT_NEAR(var, s * s + 2.0 * s * s / 16.0 * 4.0, 1e-12);  // + Var(a)·τ², Var(a) = 2σ²/dt²
  // A long gap between track states: no acceleration from it.
  ASSERT_TRUE(table.OnTrack(Track(30.0, 0, 150.0, 0.0)));
  ASSERT_TRUE(table.Velocity(0, 35.0, &v, &var));
  EXPECT_EQ(v, Vec2(150.0, 0.0));
}

// No track feed: the own constant-velocity filter on the plots of both
// radars converges to the straight line's velocity.
TEST_F(Table, OwnVelocityConvergesOnAStraightLine) {
  table.Ensure(0);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  Vec2 est;
  double var = 0.0;
  int n = 0;
  for (double t = 0.0; t < 400.0; t += 2.0, ++n) {
    const RadarIndex r = n % 2;
    table.UpdateOwnVelocity(0, PlotAt(r, t, p0 + v * t), RadarBias{});
    if (n == 1) EXPECT_FALSE(table.Velocity(0, t, &est, &var));  // needs three plots
  }
  ASSERT_TRUE(table.Velocity(0, 400.0, &est, &var));
  EXPECT_LT((est - v).norm(), 0.5);
  EXPECT_LT(var, 60.0);  // σ_v of a few m/s with 1 m/s² manoeuvre noise
  EXPECT_GT(var, 0.0);
}

// The own filter places the plots with the radar's current correction.
TEST_F(Table, OwnVelocityUsesTheCorrection) {
  table.Ensure(0);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  const RadarBias bias{300.0, 0.0, 0.01};
  for (double t = 0.0; t < 400.0; t += 4.0) {
    Plot pl = PlotAt(0, t, p0 + v * t);
    ApplyBias(pl.range_m, pl.azimuth_rad, bias, 0.0, &pl.range_m, &pl.azimuth_rad);
    table.UpdateOwnVelocity(0, pl, bias);
  }
  Vec2 est;
  double var;
  ASSERT_TRUE(table.Velocity(0, 400.0, &est, &var));
  EXPECT_LT((est - v).norm(), 0.5);
}

TEST_F(Table, TrackerVelocityPreferredOverTheOwnEstimate) {
  table.Ensure(0);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  for (double t = 0.0; t < 100.0; t += 4.0) table.UpdateOwnVelocity(0, PlotAt(0, t, p0 + v * t), RadarBias{});
  ASSERT_TRUE(table.OnTrack(Track(100.0, 0, 150.0, -100.0)));
  Vec2 est;
  double var;
  ASSERT_TRUE(table.Velocity(0, 110.0, &est, &var));
  EXPECT_EQ(est, Vec2(150.0, -100.0));
  // The own filter keeps its estimate and serves again once the track is old.
  ASSERT_TRUE(table.Velocity(0, 140.0, &est, &var));
  EXPECT_LT((est - v).norm(), 1.0);
}

TEST_F(Table, RetiresAircraftNotSeenForTheTimeout) {
  table.Ensure(2);
  table.Seen(0, 100.0);
  table.Seen(2, 650.0);
  std::vector<AircraftIndex> gone;
  table.Retire(700.0, [&](AircraftIndex a) { gone.push_back(a); });
  EXPECT_TRUE(gone.empty());  // 600 s: not yet
  table.Retire(701.0, [&](AircraftIndex a) { gone.push_back(a); });
  ASSERT_EQ(gone.size(), 1u);
  EXPECT_EQ(gone[0], 0);
  EXPECT_FALSE(table.active(0));
  EXPECT_TRUE(table.active(2));
  EXPECT_FALSE(table.active(1));  // never seen
}

}  // namespace
}  // namespace ssrbias
