// The aircraft table (aircraft_table.hpp): Mode C fallback with its source
// flag, tracker velocity (with acceleration) preferred while recent, the own
// kinematics otherwise (imm, and the constant-velocity filter of earlier
// versions), the hand-over from an ageing track, the manoeuvre verdict,
// prediction, checkpoint; retirement.
#include "ssrbias/core/aircraft_table.hpp"

#include "ssrbias/core/projection.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/LU>

#include <cstdlib>
#include <random>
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
    if (n == 1) {
      EXPECT_FALSE(table.Velocity(0, t, &est, &var));  // needs three plots
    }
  }
  ASSERT_TRUE(table.Velocity(0, 400.0, &est, &var));
  EXPECT_LT((est - v).norm(), 0.5);
  EXPECT_LT(var, 200.0);  // σ_v ≲ 14 m/s (the imm's mixture: its manoeuvre modes included)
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
  ASSERT_TRUE(table.Velocity(0, 105.0, &est, &var));  // fresh (≤ 5 s): the track's alone
  EXPECT_EQ(est, Vec2(150.0, -100.0));
  ASSERT_TRUE(table.Velocity(0, 110.0, &est, &var));  // ageing: 80% track, 20% own
  EXPECT_LT((est - (0.8 * Vec2(150.0, -100.0) + 0.2 * v)).norm(), 0.3);
  // The own filter keeps its estimate and serves again once the track is old.
  ASSERT_TRUE(table.Velocity(0, 140.0, &est, &var));
  EXPECT_LT((est - v).norm(), 1.0);
}


// ---- own kinematics: imm

// A departure accelerating at 1.5 m/s² on a straight line, noisy plots of both
// radars alternately every 2 s: the imm's mean velocity over the next 4 s
// has no lag and an honest variance (NEES ≈ 1 per axis); the constant-
// velocity filter of earlier versions lags by metres per second.
TEST_F(Table, ImmFollowsAnAcceleratingDepartureWithoutLag) {
  // Terminal geometry: two radars 30 km apart, the aircraft 15–40 km away.
  PipelineOptions o = options;
  o.network.radars[1].x_m = 30000.0;
  FlatProjection tproj{o.network.radars};
  PipelineContext tctx{o, &tproj};
  PipelineOptions cv_options = o;
  cv_options.estimation.own_kinematics = OwnKinematics::kCv;
  PipelineContext cv_ctx{cv_options, &tproj};
  const Vec2 p0(10000.0, 15000.0), u(0.6, 0.8);
  const double v0 = 80.0, acc = 1.5;
  auto pos = [&](double t) { return Vec2(p0 + (v0 * t + 0.5 * acc * t * t) * u); };
  std::normal_distribution<double> n01(0.0, 1.0);
  double nees = 0.0, lag_imm = 0.0, lag_cv = 0.0;
  int n = 0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(15 + seed);
    AircraftTable imm{tctx}, cv{cv_ctx};
    imm.Ensure(0);
    cv.Ensure(0);
    int k = 0;
    for (double t = 0.0; t < 90.0; t += 2.0, ++k) {
      const RadarIndex r = k % 2;
      Plot pl = PlotAt(r, t, pos(t));
      tproj.Measure(r, pos(t), kNaN, &pl.range_m, &pl.azimuth_rad);
      const RadarSite& site = o.network.radars[r];
      const double nz = seed == 0 ? 0.0 : 1.0;  // the first run noiseless
      pl.range_m += nz * site.sigma_range_m * n01(rng);
      pl.azimuth_rad += nz * site.sigma_azimuth_rad * n01(rng);
      if (t >= 30.0) {
        // Pair of this plot with one 4 s later: mean velocity over [t, t+4].
        const Vec2 truth = (pos(t + 4.0) - pos(t)) / 4.0;
        Vec2 v, vc;
        double var = 0.0, var_c = 0.0;
        ASSERT_TRUE(imm.Velocity(0, t + 2.0, &v, &var));
        ASSERT_TRUE(cv.Velocity(0, t + 2.0, &vc, &var_c));
        if (seed == 0) {
          EXPECT_LT((v - truth).norm(), 0.5) << t;  // noiseless: no lag
        } else {
          nees += (v - truth).squaredNorm() / (2.0 * var);
          lag_imm += (v - truth).dot(u);
          lag_cv += (vc - truth).dot(u);
          ++n;
        }
      }
      imm.UpdateOwnVelocity(0, pl, RadarBias{});
      cv.UpdateOwnVelocity(0, pl, RadarBias{});
    }
  }
  nees /= n;
  lag_imm /= n;
  lag_cv /= n;
  std::printf("accelerating 1.5 m/s2: mean along-track velocity error imm %+.2f m/s, cv %+.2f m/s; imm NEES/axis %.2f\n",
              lag_imm, lag_cv, nees);
  EXPECT_LT(std::abs(lag_imm), 1.5);
  EXPECT_LT(lag_cv, -5.0);  // the cv filter lags
  EXPECT_LT(nees, 2.0);     // the variance covers the error
  EXPECT_GT(nees, 0.1);
}

// A straight line, then a standard-rate turn: the onset is flagged (no pair
// trusted around it for a while), the straight part before it is trusted.
TEST_F(Table, ImmFlagsTheOnsetOfATurn) {
  table.Ensure(0);
  std::mt19937_64 rng(16);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double V = 150.0, w = 3.0 * kDegToRad;
  const Vec2 p0(60000.0, 20000.0);
  auto pos = [&](double t) {
    if (t <= 120.0) return Vec2(p0 + V * t * Vec2(1.0, 0.0));  // east
    const double s = t - 120.0;  // then right (south), centre south of the aircraft
    const Vec2 c = p0 + Vec2(V * 120.0, -V / w);
    return Vec2(c + (V / w) * Vec2(std::sin(w * s), std::cos(w * s)));
  };
  int trusted_straight = 0, straight = 0, flagged_turn = 0;
  int k = 0;
  for (double t = 0.0; t < 180.0; t += 2.0, ++k) {
    const RadarIndex r = k % 2;
    Plot pl = PlotAt(r, t, pos(t));
    const RadarSite& site = options.network.radars[r];
    pl.range_m += site.sigma_range_m * n01(rng);
    pl.azimuth_rad += site.sigma_azimuth_rad * n01(rng);
    if (t >= 40.0 && t < 120.0) {
      ++straight;
      trusted_straight += table.Judge(0, t, t + 4.0) == AircraftTable::Verdict::kTrusted;
    }
    if (t >= 120.0 && t < 150.0) flagged_turn += table.Judge(0, t, t + 4.0) != AircraftTable::Verdict::kTrusted;
    table.UpdateOwnVelocity(0, pl, RadarBias{});
  }
  EXPECT_GE(trusted_straight, straight * 8 / 10);
  EXPECT_GE(flagged_turn, 3);
}

// Prediction (for a per-plot innovation check): a noiseless straight line is
// predicted to within a metre, with a covariance that covers it.
TEST_F(Table, PredictOnAStraightLine) {
  table.Ensure(0);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  Vec2 pos;
  Mat2 cov;
  EXPECT_FALSE(table.Predict(0, 0.0, &pos, &cov));  // nothing yet
  for (double t = 0.0; t < 200.0; t += 2.0) table.UpdateOwnVelocity(0, PlotAt(int(t / 2) % 2, t, p0 + v * t), {});
  ASSERT_TRUE(table.Predict(0, 202.0, &pos, &cov));
  const Vec2 e = pos - (p0 + v * 202.0);
  EXPECT_LT(e.norm(), 1.0);
  EXPECT_GT(cov.determinant(), 0.0);
  EXPECT_LT(e.dot(cov.inverse() * e), 13.8);  // χ²(2) 0.999
  EXPECT_FALSE(table.Predict(3, 202.0, &pos, &cov));  // not an aircraft of the table
}

// When the tracks stop, the own estimate takes over without a jump: the
// track says +3 m/s east of the truth, the own model the truth; from 5 s to
// 30 s after the last track state the velocity passes linearly between them.
TEST_F(Table, OwnEstimateTakesOverFromAnAgeingTrackWithoutAJump) {
  table.Ensure(0);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  int k = 0;
  for (double t = 0.0; t <= 200.0; t += 1.0, ++k) {
    if (k % 2 == 0) table.UpdateOwnVelocity(0, PlotAt(k / 2 % 2, t, p0 + v * t), {});
    if (t <= 100.0) {
      ASSERT_TRUE(table.OnTrack(Track(t, 0, v.x() + 3.0, v.y())));
    }
  }
  Vec2 prev, est;
  double var = 0.0, max_step = 0.0;
  ASSERT_TRUE(table.Velocity(0, 100.0, &prev, &var));
  EXPECT_EQ(prev, Vec2(v.x() + 3.0, v.y()));
  for (double t = 100.25; t <= 140.0; t += 0.25) {
    ASSERT_TRUE(table.Velocity(0, t, &est, &var));
    max_step = std::max(max_step, (est - prev).norm());
    prev = est;
  }
  EXPECT_LT(max_step, 0.1);  // 3 m/s over 25 s in steps of 0.25 s: 0.03 m/s
  EXPECT_LT((est - v).norm(), 0.3);  // the own estimate
  ASSERT_TRUE(table.Velocity(0, 117.5, &est, &var));
  EXPECT_NEAR(est.x() - v.x(), 1.5, 0.3);  // half-way
}

// Checkpoint: the imm state round-trips exactly; an older checkpoint (no
// kinematics section) seeds the imm from its cv state; garbage is refused.
TEST_F(Table, KinematicsCheckpointRoundTripAndOlderCheckpoints) {
  table.Ensure(1);
  const Vec2 p0(80000.0, 30000.0), v(180.0, -120.0);
  for (double t = 0.0; t < 100.0; t += 2.0) table.UpdateOwnVelocity(0, PlotAt(int(t / 2) % 2, t, p0 + v * t), {});
  std::vector<double> a, b;
  StateOut oa(&a), ob(&b);
  table.Save(&oa);
  table.SaveKinematics(&ob);
  AircraftTable copy{ctx};
  StateIn ia(a), ib(b);
  ASSERT_TRUE(copy.Load(&ia));
  ASSERT_TRUE(copy.LoadKinematics(&ib));
  EXPECT_TRUE(ia.done() && ib.done());
  Vec2 x, y;
  double vx = 0, vy = 0;
  ASSERT_TRUE(table.Velocity(0, 101.0, &x, &vx));
  ASSERT_TRUE(copy.Velocity(0, 101.0, &y, &vy));
  EXPECT_EQ(x, y);
  EXPECT_EQ(vx, vy);
  // Garbage: a mode probability outside [0, 1], an unknown format.
  std::vector<double> bad = b;
  bad[2 + 2] = 1.5;  // format, n, then aircraft 0: n, t, μ0
  StateIn ibad(bad);
  EXPECT_FALSE(copy.LoadKinematics(&ibad));
  bad = b;
  bad[0] = 2;
  StateIn iformat(bad);
  EXPECT_FALSE(copy.LoadKinematics(&iformat));
  // An older checkpoint: the cv filter's state seeds the imm.
  PipelineOptions cv_options = options;
  cv_options.estimation.own_kinematics = OwnKinematics::kCv;
  PipelineContext cv_ctx{cv_options, &proj};
  AircraftTable old{cv_ctx};
  old.Ensure(0);
  for (double t = 0.0; t < 100.0; t += 2.0) old.UpdateOwnVelocity(0, PlotAt(int(t / 2) % 2, t, p0 + v * t), {});
  std::vector<double> c;
  StateOut oc(&c);
  old.Save(&oc);
  AircraftTable resumed{ctx};
  StateIn ic(c);
  ASSERT_TRUE(resumed.Load(&ic));
  resumed.SeedKinematicsFromCv();
  ASSERT_TRUE(resumed.Velocity(0, 101.0, &y, &vy));
  EXPECT_LT((y - v).norm(), 1.0);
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
