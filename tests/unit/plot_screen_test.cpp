// The plot screen (plot_screen.hpp): every refusal it makes — a kinematic
// outlier against its aircraft's predicted position (NaN included), the
// second plot of a radar in one scan — with the switch that turns each off;
// the restart of the kinematic state after refusals in a row; its
// checkpoint; and, through the pipeline, that each refusal bumps exactly its
// own counter while the plot is still corrected and forwarded.
#include "ssrbias/core/plot_screen.hpp"

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace ssrbias {
namespace {

struct Screen : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
  PipelineContext ctx{options, &proj};
  AircraftTable table{ctx};
  PlotScreen screen{ctx, table};
  const Vec2 p0{90000.0, 60000.0}, vel{150.0, -80.0};

  Vec2 Truth(double t) const { return p0 + vel * t; }
  // An exact plot of radar r of the aircraft at time t.
  Plot PlotAt(RadarIndex r, double t) const {
    Plot pl;
    pl.time_s = t;
    pl.radar = r;
    pl.aircraft = 0;
    proj.Measure(r, Truth(t), kNaN, &pl.range_m, &pl.azimuth_rad);
    return pl;
  }
  // The aircraft's own kinematics from exact plots of both radars every 2 s
  // up to t_end, each judged and used (as the pipeline does).
  void Track(double t_end) {
    table.Ensure(0);
    screen.Ensure(1);
    for (double t = 0.0; t <= t_end; t += 2.0) {
      const Plot pl = PlotAt(static_cast<RadarIndex>(static_cast<int>(t / 2.0) % 2), t);
      ASSERT_EQ(screen.Judge(0, pl, Truth(t)), PlotScreen::Verdict::kUse) << t;
      table.UpdateOwnVelocity(0, pl, RadarBias{});
    }
  }
  bool Predicts(double t) const {
    Vec2 p;
    Mat2 P;
    return table.PredictPosition(0, t, &p, &P);
  }
};

TEST_F(Screen, APlotWhereItsAircraftIsPredictedIsUsed) {
  Track(40.0);
  ASSERT_TRUE(Predicts(42.0));
  // 200 m off: within the floor (300 m) of the check.
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 42.0), Truth(42.0) + Vec2(200.0, 0.0)), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, APlotKilometresFromItsPredictionIsAKinematicOutlier) {
  Track(40.0);
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 42.0), Truth(42.0) + Vec2(5000.0, 0.0)),
            PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_TRUE(Predicts(42.0));  // one refusal does not forget the state
  // A position that is not a number is refused too.
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 44.0), Vec2(kNaN, 0.0)), PlotScreen::Verdict::kKinematicOutlier);
}

TEST_F(Screen, ThreeRefusalsInARowRestartTheKinematicState) {
  Track(40.0);
  const Vec2 off(8000.0, -3000.0);
  // Two refusals, a good plot (the count starts again), two more: kept.
  for (double t : {42.0, 44.0})
    EXPECT_EQ(screen.Judge(0, PlotAt(0, t), Truth(t) + off), PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 46.0), Truth(46.0)), PlotScreen::Verdict::kUse);
  for (double t : {48.0, 50.0})
    EXPECT_EQ(screen.Judge(0, PlotAt(t == 48.0 ? 0 : 1, t), Truth(t) + off), PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_TRUE(Predicts(52.0));
  // The third in a row: the state, not the plots, is wrong — forgotten.
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 52.0), Truth(52.0) + off), PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_FALSE(Predicts(52.0));
  // With no state the next plot is used, wherever it is.
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 54.0), Truth(54.0) + off), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, NoPredictionOrTheCheckOffRefusesNothingKinematically) {
  table.Ensure(0);
  screen.Ensure(1);
  EXPECT_FALSE(Predicts(10.0));
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 10.0), Vec2(-1e6, 1e6)), PlotScreen::Verdict::kUse);
  options.estimation.plot_check_chi2 = 0.0;  // ctx reads the options: the check off
  Track(40.0);
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 42.0), Truth(42.0) + Vec2(50000.0, 0.0)), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, ASecondPlotOfARadarWithinHalfAScanIsRefused) {
  table.Ensure(0);
  screen.Ensure(1);
  const double half = 0.5 * options.network.radars[0].scan_period_s;
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.0), Truth(100.0)), PlotScreen::Verdict::kUse);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.0 + 0.9 * half), Truth(100.0)), PlotScreen::Verdict::kSameScan);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.0 - 0.9 * half), Truth(100.0)), PlotScreen::Verdict::kSameScan);
  // Another radar's plot at the same time is its own scan's.
  EXPECT_EQ(screen.Judge(0, PlotAt(1, 100.0), Truth(100.0)), PlotScreen::Verdict::kUse);
  // Half a scan after the plot used (not after the refused one): used.
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.0 + half), Truth(100.0)), PlotScreen::Verdict::kUse);
  // Another aircraft's plot is judged on its own.
  screen.Ensure(2);
  table.Ensure(1);
  Plot other = PlotAt(0, 100.0 + half);
  other.aircraft = 1;
  EXPECT_EQ(screen.Judge(1, other, Truth(100.0)), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, AKinematicOutlierIsNotTheScansPlot) {
  Track(40.0);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 42.0), Truth(42.0) + Vec2(9000.0, 0.0)),
            PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 42.5), Truth(42.5)), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, OnePlotPerScanOffLetsSplitPlotsThrough) {
  options.estimation.one_plot_per_scan = false;
  table.Ensure(0);
  screen.Ensure(1);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.0), Truth(100.0)), PlotScreen::Verdict::kUse);
  EXPECT_EQ(screen.Judge(0, PlotAt(0, 100.1), Truth(100.1)), PlotScreen::Verdict::kUse);
}

TEST_F(Screen, ACheckpointCarriesTheScanTimesAndTheRefusalsInARow) {
  Track(40.0);
  const Vec2 off(8000.0, -3000.0);
  for (double t : {42.0, 44.0})
    ASSERT_EQ(screen.Judge(0, PlotAt(0, t), Truth(t) + off), PlotScreen::Verdict::kKinematicOutlier);
  std::vector<double> v;
  StateOut out(&v);
  screen.Save(&out);
  PlotScreen back(ctx, table);
  StateIn in(v);
  ASSERT_TRUE(back.Load(&in));
  EXPECT_TRUE(in.done());
  // Two refusals were saved: one more restarts the state.
  EXPECT_EQ(back.Judge(0, PlotAt(1, 45.0), Truth(45.0) + off), PlotScreen::Verdict::kKinematicOutlier);
  EXPECT_FALSE(Predicts(45.0));
  // The last plot used of radar 0 was at 40 s (refused ones do not count): a
  // plot of its at 41.5 s is in that scan, one of radar 1 (last used at 38 s)
  // is not.
  EXPECT_EQ(back.Judge(0, PlotAt(0, 41.5), Truth(41.5)), PlotScreen::Verdict::kSameScan);
  EXPECT_EQ(back.Judge(0, PlotAt(1, 41.5), Truth(41.5)), PlotScreen::Verdict::kUse);
  // A damaged section is refused: a refusal count no screen keeps, a cut stream.
  std::vector<double> bad = v;
  bad[1] = 99.0;  // aircraft 0's refusals in a row
  StateIn in_bad(bad);
  EXPECT_FALSE(back.Load(&in_bad));
  std::vector<double> cut(v.begin(), v.end() - 1);
  StateIn in_cut(cut);
  EXPECT_FALSE(back.Load(&in_cut));
}

// Through the pipeline: a clean noiseless run, then the same run with a plot
// 20 km off its aircraft's track and a split plot (the same radar 0.3 s after
// a plot, 30 m further): each is counted once, under its own counter, and is
// still corrected and forwarded.
TEST(ScreenInPipeline, EachRefusalIsCountedOnceAndThePlotStillGoesOut) {
  test::TestScenario sc = test::PaperLike(false, 3);
  for (RadarBias& b : sc.truth) b = RadarBias{};
  test::Generate(&sc, false, 3);
  auto run = [&](const std::vector<Plot>& plots, std::vector<CorrectedPlot>* outs) {
    Pipeline p(sc.options);
    for (const Plot& pl : plots) {
      CorrectedPlot c;
      EXPECT_EQ(p.Process(pl, &c), Reject::kNone);
      outs->push_back(c);
    }
    return p.counters();
  };
  std::vector<CorrectedPlot> clean_out;
  const Counters clean = run(sc.plots, &clean_out);
  EXPECT_EQ(clean.plots_kinematic_outlier, 0);
  EXPECT_EQ(clean.plots_same_scan, 0);
  // Aircraft 0's plots after two minutes (its state is settled).
  std::vector<Plot> plots = sc.plots;
  const auto first = std::find_if(plots.begin(), plots.end(), [](const Plot& p) { return p.aircraft == 0 && p.time_s > 120.0; });
  ASSERT_NE(first, plots.end());
  const auto second = std::find_if(first + 1, plots.end(), [&](const Plot& p) { return p.aircraft == 0 && p.time_s > first->time_s + 20.0; });
  ASSERT_NE(second, plots.end());
  Plot split = *first;
  split.time_s += 0.3;
  split.range_m += 30.0;
  Plot far = *second;
  far.time_s += 1.0;
  far.range_m += 20000.0;
  plots.push_back(split);
  plots.push_back(far);
  std::stable_sort(plots.begin(), plots.end(), [](const Plot& a, const Plot& b) { return a.time_s < b.time_s; });
  std::vector<CorrectedPlot> outs;
  const Counters got = run(plots, &outs);
  EXPECT_EQ(got.plots_kinematic_outlier, 1);
  EXPECT_EQ(got.plots_same_scan, 1);
  EXPECT_EQ(got.plots_accepted, clean.plots_accepted + 2);
  ASSERT_EQ(outs.size(), plots.size());
  for (const Plot& injected : {split, far}) {
    const auto it = std::find_if(outs.begin(), outs.end(), [&](const CorrectedPlot& c) {
      return c.plot.time_s == injected.time_s && c.plot.range_m == injected.range_m;
    });
    ASSERT_NE(it, outs.end());
    EXPECT_EQ(it->status, PlotStatus::kCorrected);
    EXPECT_TRUE(std::isfinite(it->x_m) && std::isfinite(it->y_m));
  }
}

}  // namespace
}  // namespace ssrbias
