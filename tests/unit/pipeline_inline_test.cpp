// The in-line guarantee through the whole pipeline (docs/design.md "Data flow"):
// every plot leaves once with a status; wild clocks, duplicates, impossible
// Mode C and late tracks cannot corrupt the estimate. Each case is a fault
// a real site has, measured against the same data without the fault.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_clock.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>

namespace ssrbias {
namespace {

struct Outcome {
  std::vector<BlockReport> blocks;
  std::vector<CorrectedPlot> out;  ///< one per input plot, in order
  std::vector<Reject> reasons;
  Counters counters;
  std::vector<RadarEstimate> final;
};

Outcome Feed(const std::vector<Plot>& plots, const std::vector<TrackState>& tracks, const PipelineOptions& o,
         std::shared_ptr<const PlaneProjection> projection = nullptr) {
  Pipeline p(o, std::move(projection));
  Outcome r;
  std::size_t ti = 0;
  for (const Plot& pl : plots) {
    const TimeS horizon = p.TrackHorizon(pl);
    while (ti < tracks.size() && tracks[ti].time_s <= horizon) p.OnTrack(tracks[ti++]);
    CorrectedPlot c;
    r.reasons.push_back(p.Process(pl, &c));
    r.out.push_back(c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  for (int k = 0; k < static_cast<int>(o.network.radars.size()); ++k) r.final.push_back(p.radar_estimate(k));
  return r;
}

std::vector<Plot> Without(const std::vector<Plot>& plots, const std::vector<std::size_t>& drop) {
  std::vector<Plot> out;
  for (std::size_t i = 0; i < plots.size(); ++i)
    if (std::find(drop.begin(), drop.end(), i) == drop.end()) out.push_back(plots[i]);
  return out;
}

void ExpectSameEstimates(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k)
    for (std::size_t r = 0; r < a.blocks[k].radars.size(); ++r) {
      EXPECT_EQ(a.blocks[k].radars[r].bias.vec(), b.blocks[k].radars[r].bias.vec()) << "block " << k << " radar " << r;
      EXPECT_EQ(a.blocks[k].radars[r].covariance, b.blocks[k].radars[r].covariance) << "block " << k;
    }
}

// Measured before: one plot stamped t = 1e5 in a ten-minute file lost 1,349
// of 2,998 plots and fired 1,666 empty blocks. Now it is forwarded corrected,
// kept out of estimation, and the estimates are bit-equal to the file
// without it.
TEST(InLine, OneWildTimeStampChangesNothing) {
  const test::TestScenario sc = test::PaperLike(true, 7);
  const std::size_t k = sc.plots.size() / 2;
  std::vector<Plot> dirty = sc.plots;
  dirty[k].time_s = 1e5;
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  const Outcome clean = Feed(Without(sc.plots, {k}), sc.tracks, sc.options);
  ASSERT_EQ(d.out.size(), dirty.size());
  EXPECT_EQ(d.out[k].status, PlotStatus::kClockOutlier);
  EXPECT_TRUE(IsCorrected(d.out[k].status));
  EXPECT_EQ(d.counters.rejected[static_cast<int>(Reject::kClockOutlier)], 1);
  for (std::size_t i = 0; i < d.out.size(); ++i)
    if (i != k) EXPECT_EQ(d.out[i].status, PlotStatus::kCorrected) << i;
  ExpectSameEstimates(d, clean);
}

// Six wild stamps, both radars, far future and far past (the −5.6e20 one made
// an out-of-range float → integer cast and an endless block loop).
TEST(InLine, WildStampsOnBothRadarsAndTheFarPast) {
  const test::TestScenario sc = test::PaperLike(true, 8);
  std::vector<Plot> dirty = sc.plots;
  const std::vector<std::size_t> at = {100, 700, 1300, 1900, 2400, 2800};
  const double stamps[] = {1e5, -5.6e20, 1e300, -3600.0, 7.2e4, 1e12};
  for (std::size_t i = 0; i < at.size(); ++i) dirty[at[i]].time_s = stamps[i];
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  const Outcome clean = Feed(Without(sc.plots, at), sc.tracks, sc.options);
  EXPECT_EQ(d.out.size(), dirty.size());
  EXPECT_EQ(d.counters.rejected[static_cast<int>(Reject::kClockOutlier)], 6);
  for (std::size_t i : at) EXPECT_EQ(d.out[i].status, PlotStatus::kClockOutlier) << i;
  ExpectSameEstimates(d, clean);
}

// A far-past first plot would start the clock at −5.6e20: it is refused
// before anything reads its time.
TEST(InLine, FarPastFirstPlot) {
  const test::TestScenario sc = test::PaperLike(true, 9);
  std::vector<Plot> dirty = sc.plots;
  dirty[0].time_s = -5.6e20;
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  const Outcome clean = Feed(Without(sc.plots, {0}), sc.tracks, sc.options);
  EXPECT_EQ(d.out[0].status, PlotStatus::kClockOutlier);
  ExpectSameEstimates(d, clean);
}

// A wrong first plot that is within the representable range starts the
// clock there; the radars' consistent plots move the network back within a
// few plots, with no empty blocks fired. (A file's track feed merged by time
// has then been read up to that first stamp — nothing says it is wrong yet —
// so the tracker velocities arrive early: the estimate stays consistent, a
// little less accurate than the clean file's.)
TEST(InLine, WrongFirstPlotIsOutvoted) {
  const test::TestScenario sc = test::PaperLike(true, 10);
  std::vector<Plot> dirty = sc.plots;
  dirty[0].time_s = 1e5;
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  const Outcome clean = Feed(sc.plots, sc.tracks, sc.options);
  EXPECT_EQ(d.out.size(), dirty.size());
  EXPECT_EQ(d.counters.clock_jumps, 1);
  EXPECT_LE(d.counters.rejected[static_cast<int>(Reject::kClockOutlier)], 2 * NetworkClock::kConsensusPlots);
  EXPECT_EQ(d.blocks.size(), clean.blocks.size());
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(d.final[r].status, EstimateStatus::kValid);
    const Vec3 err = d.final[r].bias.vec() - sc.truth[r].vec();
    EXPECT_LT(err.dot(d.final[r].covariance.ldlt().solve(err)), 16.3) << "radar " << r;  // χ²(3) 0.999
  }
}

// One radar's clock jumps by an hour for a minute and comes back: its plots
// of that minute are outliers (forwarded corrected), the other radar never
// stops, and the jumped radar is valid again by itself.
TEST(InLine, OneRadarClockJumpRecoversByItself) {
  const test::TestScenario sc = test::PaperLike(true, 11);
  std::vector<Plot> dirty = sc.plots;
  std::vector<std::size_t> jumped;
  for (std::size_t i = 0; i < dirty.size(); ++i)
    if (dirty[i].radar == 1 && dirty[i].time_s >= 200.0 && dirty[i].time_s < 260.0) {
      dirty[i].time_s += 3600.0;
      jumped.push_back(i);
    }
  ASSERT_GT(jumped.size(), 100u);
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  EXPECT_EQ(d.counters.clock_jumps, 0);
  EXPECT_EQ(d.counters.rejected[static_cast<int>(Reject::kClockOutlier)], static_cast<std::int64_t>(jumped.size()));
  for (std::size_t i : jumped) EXPECT_EQ(d.out[i].status, PlotStatus::kClockOutlier);
  const Outcome clean = Feed(Without(sc.plots, jumped), sc.tracks, sc.options);
  ExpectSameEstimates(d, clean);
  EXPECT_EQ(d.final[1].status, EstimateStatus::kValid);
}

// The whole network goes silent and comes back two hours later (a recording
// paused): the network follows to the new epoch once both radars are there,
// closes the block in progress, and fires no empty blocks for the gap.
TEST(InLine, WholeNetworkGapIsANewEpoch) {
  const test::TestScenario sc = test::PaperLike(true, 12);
  std::vector<Plot> dirty = sc.plots;
  for (Plot& p : dirty)
    if (p.time_s >= 300.0) p.time_s += 7200.0;
  std::vector<TrackState> tracks = sc.tracks;
  for (TrackState& t : tracks)
    if (t.time_s >= 300.0) t.time_s += 7200.0;
  const Outcome d = Feed(dirty, tracks, sc.options);
  const Outcome clean = Feed(sc.plots, sc.tracks, sc.options);
  EXPECT_EQ(d.counters.clock_jumps, 1);
  // The first radar there waits for the second's kConsensusPlots plots.
  EXPECT_LE(d.counters.rejected[static_cast<int>(Reject::kClockOutlier)], 4 * NetworkClock::kConsensusPlots);
  EXPECT_LE(d.blocks.size(), clean.blocks.size() + 1);  // the block cut at the gap
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(d.final[r].status, EstimateStatus::kValid);
    const Vec3 err = d.final[r].bias.vec() - sc.truth[r].vec();
    EXPECT_LT(err.dot(d.final[r].covariance.ldlt().solve(err)), 16.3) << "radar " << r;  // χ²(3) 0.999
  }
}

// Every plot delivered twice (A/B redundant feeds): the second copy is
// forwarded as a duplicate and the estimates are bit-equal to one copy.
// Measured before: σ_Δθ 0.75× — the duplicates were counted as information.
TEST(InLine, DuplicatesEnterEstimationOnce) {
  const test::TestScenario sc = test::PaperLike(true, 13);
  std::vector<Plot> twice;
  for (const Plot& p : sc.plots) {
    twice.push_back(p);
    twice.push_back(p);
  }
  const Outcome d = Feed(twice, sc.tracks, sc.options);
  const Outcome clean = Feed(sc.plots, sc.tracks, sc.options);
  EXPECT_EQ(d.out.size(), twice.size());
  EXPECT_EQ(d.counters.rejected[static_cast<int>(Reject::kDuplicate)], static_cast<std::int64_t>(sc.plots.size()));
  for (std::size_t i = 1; i < d.out.size(); i += 2) EXPECT_EQ(d.out[i].status, PlotStatus::kDuplicate);
  ExpectSameEstimates(d, clean);
}

// Overload: the service sheds estimation for a burst of plots. They leave
// corrected with the corrections of that moment (the same position Process
// gives them), status shed, and the estimates are bit-equal to the data
// without them: shedding changes no stage's state and fires no block.
TEST(InLine, ShedPlotsAreCorrectedAndChangeNoEstimate) {
  const test::TestScenario sc = test::PaperLike(true, 17);
  const std::size_t from = sc.plots.size() / 2, to = from + 200;
  Pipeline p(sc.options, nullptr);
  std::vector<std::size_t> shed;
  std::vector<BlockReport> blocks;
  std::size_t ti = 0;
  for (std::size_t i = 0; i < sc.plots.size(); ++i) {
    const Plot& pl = sc.plots[i];
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= p.TrackHorizon(pl)) p.OnTrack(sc.tracks[ti++]);
    CorrectedPlot c;
    if (i >= from && i < to) {
      ASSERT_EQ(p.Shed(pl, &c), Reject::kNone);
      EXPECT_EQ(c.status, PlotStatus::kShed);
      EXPECT_TRUE(std::isfinite(c.x_m) && std::isfinite(c.y_m));
      shed.push_back(i);
    } else {
      (void)p.Process(pl, &c);
    }
    for (auto& b : p.TakeReports()) blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) blocks.push_back(std::move(b));
  EXPECT_EQ(p.counters().plots_shed, 200);
  EXPECT_EQ(p.counters().plots_in, static_cast<std::int64_t>(sc.plots.size()));
  Outcome d;
  d.blocks = std::move(blocks);
  const Outcome clean = Feed(Without(sc.plots, shed), sc.tracks, sc.options);
  ExpectSameEstimates(d, clean);
  // An uncorrectable plot shed leaves as measured with its own reason.
  Plot bad = sc.plots[0];
  bad.range_m = std::nan("");
  CorrectedPlot c;
  EXPECT_EQ(p.Shed(bad, &c), Reject::kNotFinite);
  EXPECT_EQ(c.status, PlotStatus::kNotFinite);
}

// A plot a little earlier than its radar's previous one (queues reorder) is
// used; one beyond the late tolerance is time_backwards, forwarded corrected.
TEST(InLine, LateToleranceAndTimeBackwards) {
  const test::TestScenario sc = test::PaperLike(false, 14);
  Pipeline p(sc.options);
  CorrectedPlot c;
  Plot a = sc.plots[10];
  ASSERT_EQ(p.Process(a, &c), Reject::kNone);
  Plot late = a;
  late.time_s -= 0.5;
  late.range_m += 1000.0;
  EXPECT_EQ(p.Process(late, &c), Reject::kNone);
  EXPECT_EQ(c.status, PlotStatus::kCorrected);
  Plot back = a;
  back.time_s -= 5.0;
  back.range_m += 2000.0;
  EXPECT_EQ(p.Process(back, &c), Reject::kTimeBackwards);
  EXPECT_EQ(c.status, PlotStatus::kTimeBackwards);
  EXPECT_DOUBLE_EQ(c.range_corrected_m, back.range_m);  // no estimate yet: the correction is zero
}

// Values that cannot be corrected leave as measured, with the reason.
TEST(InLine, UncorrectablePlotsLeaveAsMeasured) {
  const test::TestScenario sc = test::PaperLike(false, 15);
  Pipeline p(sc.options);
  CorrectedPlot c;
  Plot nan_range = sc.plots[0];
  nan_range.range_m = kNaN;
  EXPECT_EQ(p.Process(nan_range, &c), Reject::kNotFinite);
  EXPECT_EQ(c.status, PlotStatus::kNotFinite);
  EXPECT_FALSE(IsCorrected(c.status));
  EXPECT_TRUE(std::isnan(c.x_m));
  Plot unknown = sc.plots[1];
  unknown.radar = 7;
  EXPECT_EQ(p.Process(unknown, &c), Reject::kUnknownRadar);
  EXPECT_EQ(c.status, PlotStatus::kUnknownRadar);
  EXPECT_EQ(c.range_corrected_m, unknown.range_m);
  Plot north = sc.plots[2];
  north.azimuth_rad = 7.0;
  EXPECT_EQ(p.Process(north, &c), Reject::kAzimuthOutOfRange);
  EXPECT_EQ(c.status, PlotStatus::kAzimuthOutOfRange);
  EXPECT_EQ(c.azimuth_corrected_rad, 7.0);
}

// A tracker state older than the aircraft's last one must not overwrite it.
TEST(InLine, TrackGoingBackInTimeIsRefused) {
  const test::TestScenario sc = test::PaperLike(false, 16);
  Pipeline p(sc.options);
  TrackState t = sc.tracks[5];
  ASSERT_TRUE(p.OnTrack(t));
  TrackState older = t;
  older.time_s -= 10.0;
  older.vx_mps = -t.vx_mps;
  EXPECT_FALSE(p.OnTrack(older));
  EXPECT_EQ(p.counters().tracks_rejected, 1);
}

// A flat earth with slant range: the ground range is √(ρ² − Δh²), so a Mode C
// above the slant range has no point (unreachable) — as the WGS-84 projection
// reports for a gross Mode C error.
class SlantFlatProjection final : public PlaneProjection {
 public:
  explicit SlantFlatProjection(const std::vector<RadarSite>& radars) : flat_(radars) {}
  Projected Project(RadarIndex radar, double range_m, double azimuth_rad, double height_m) const override {
    const double h = std::isfinite(height_m) ? height_m : kDefaultHeight;
    const bool reachable = h < range_m;
    const double ground = reachable ? std::sqrt(range_m * range_m - h * h) : 0.0;
    Projected P = flat_.Project(radar, ground, azimuth_rad, kNaN);
    P.dp_drange *= reachable && ground > 0.0 ? range_m / ground : 0.0;
    P.reachable = reachable;
    return P;
  }
  void Measure(RadarIndex radar, const Vec2& p, double height_m, double* range_m, double* azimuth_rad) const override {
    flat_.Measure(radar, p, kNaN, range_m, azimuth_rad);
    const double h = std::isfinite(height_m) ? height_m : kDefaultHeight;
    *range_m = std::hypot(*range_m, h);
  }
  static constexpr double kDefaultHeight = 9000.0;

 private:
  FlatProjection flat_;
};

// Measured before (wgs84): FL 99999 put the corrected plot 225 km from the
// aircraft, still flagged mode_c. Now an impossible Mode C — outside
// −15…1500 FL, or above the slant range — is not used: the plot is placed
// with the fallback height and flagged mode_c_implausible.
TEST(InLine, ImpossibleModeCFallsBack) {
  const test::TestScenario sc = test::PaperLike(false, 17);
  auto proj = std::make_shared<SlantFlatProjection>(sc.options.network.radars);
  Pipeline p(sc.options, proj);
  CorrectedPlot c;
  Plot a = sc.plots[0];
  a.range_m = 150000.0;
  a.flight_level = 300.0;  // 9144 m: reachable
  ASSERT_EQ(p.Process(a, &c), Reject::kNone);
  EXPECT_EQ(c.status, PlotStatus::kCorrected);
  EXPECT_EQ(c.height_source, HeightSource::kModeC);
  const Vec2 good(c.x_m, c.y_m);
  for (double fl : {99999.0, -9999.0, 1600.0}) {  // outside −15…1500
    Plot b = a;
    b.time_s += 4.0 + fl * 1e-6;
    b.flight_level = fl;
    ASSERT_EQ(p.Process(b, &c), Reject::kNone) << fl;
    EXPECT_EQ(c.status, PlotStatus::kModeCImplausible) << fl;
    EXPECT_EQ(c.height_source, HeightSource::kLastModeC) << fl;  // the aircraft's last good Mode C
    EXPECT_LT((Vec2(c.x_m, c.y_m) - good).norm(), 1.0) << fl;
  }
  Plot close = a;  // 5 km slant range at FL 300: no point has it
  close.time_s += 8.0;
  close.range_m = 5000.0;
  close.aircraft = kNoAircraft;
  ASSERT_EQ(p.Process(close, &c), Reject::kNone);
  EXPECT_EQ(c.status, PlotStatus::kModeCImplausible);
  EXPECT_EQ(c.height_source, HeightSource::kDefault);
  EXPECT_EQ(p.counters().mode_c_implausible, 4);
}

// The identity check (identity_check.hpp) in the pipeline: plots carrying
// another aircraft's track number with their own Mode S address (a tracker
// swap) leave corrected with status identity_conflict, and the estimates are
// bit-equal to the same file without them; on the clean file the check
// refuses nothing and changes nothing.
TEST(InLine, TrackerSwapIsKeptOutOfEstimation) {
  const test::TestScenario sc = test::PaperLike(true, 7);
  std::vector<Plot> clean = sc.plots;
  for (Plot& p : clean) {
    p.identity_kind = IdentityKind::kTrack;
    p.mode_s = 0x400000u + static_cast<std::uint32_t>(p.aircraft);
    p.mode_3a = static_cast<std::uint16_t>(01000 + p.aircraft);
  }
  std::vector<Plot> dirty = clean;
  std::vector<std::size_t> swapped;
  for (std::size_t i = clean.size() / 4; i < clean.size(); i += 97) {
    dirty[i].aircraft = (dirty[i].aircraft + 1) % static_cast<AircraftIndex>(sc.aircraft.size());
    swapped.push_back(i);
  }
  const Outcome d = Feed(dirty, sc.tracks, sc.options);
  const Outcome without = Feed(Without(clean, swapped), sc.tracks, sc.options);
  for (std::size_t i : swapped) {
    EXPECT_EQ(d.out[i].status, PlotStatus::kIdentityConflict) << i;
    EXPECT_TRUE(IsCorrected(d.out[i].status));
  }
  EXPECT_EQ(d.counters.plots_identity_conflict, static_cast<std::int64_t>(swapped.size()));
  EXPECT_EQ(d.counters.identity_swap, static_cast<std::int64_t>(swapped.size()));
  ExpectSameEstimates(d, without);

  const Outcome on = Feed(clean, sc.tracks, sc.options);
  PipelineOptions off_options = sc.options;
  off_options.estimation.identity_check = false;
  const Outcome off = Feed(clean, sc.tracks, off_options);
  EXPECT_EQ(on.counters.plots_identity_conflict, 0);
  for (const CorrectedPlot& c : on.out) EXPECT_NE(c.status, PlotStatus::kIdentityConflict);
  ExpectSameEstimates(on, off);
  // With the check off they reach the plot screen as plots of the other
  // aircraft (here kilometres away: kinematic outliers) with status corrected.
  PipelineOptions unchecked = sc.options;
  unchecked.estimation.identity_check = false;
  const Outcome u = Feed(dirty, sc.tracks, unchecked);
  EXPECT_EQ(u.counters.plots_identity_conflict, 0);
  for (std::size_t i : swapped) EXPECT_EQ(u.out[i].status, PlotStatus::kCorrected) << i;
  EXPECT_GE(u.counters.plots_kinematic_outlier - d.counters.plots_kinematic_outlier,
            static_cast<std::int64_t>(0.9 * static_cast<double>(swapped.size())));
}

// Where only the identity check sees it: two aircraft flying 600 m apart
// (a tracker swaps their track numbers where tracks cross or run close).
// The swapped plots land inside the kinematic gate of the other aircraft,
// so without the check they enter estimation as its plots; with it they
// are refused and the estimates are bit-equal to the file without them.
TEST(InLine, SwapBetweenCloseAircraftOnlyTheIdentityCheckSees) {
  test::TestScenario sc = test::PaperLike(true, 7);
  const std::size_t n = sc.aircraft.size();
  test::TestAircraft twin = sc.aircraft[0];
  twin.p0 += Vec2(600.0, 0.0);
  twin.delay_m = sc.aircraft[0].delay_m + 40.0;
  sc.aircraft.push_back(twin);
  test::Generate(&sc, true, 11);
  std::vector<Plot> clean = sc.plots;
  for (Plot& p : clean) {
    p.identity_kind = IdentityKind::kTrack;
    p.mode_s = 0x400000u + static_cast<std::uint32_t>(p.aircraft);
  }
  std::vector<Plot> dirty = clean;
  std::vector<std::size_t> swapped;
  int k = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    if (clean[i].aircraft != static_cast<AircraftIndex>(n) || clean[i].time_s < 120.0 || ++k % 5 != 0) continue;
    dirty[i].aircraft = 0;  // the twin's plot under aircraft 0's track number, its own address
    swapped.push_back(i);
  }
  ASSERT_GT(swapped.size(), 20u);
  const Outcome on = Feed(dirty, sc.tracks, sc.options);
  const Outcome without = Feed(Without(clean, swapped), sc.tracks, sc.options);
  EXPECT_EQ(on.counters.identity_swap, static_cast<std::int64_t>(swapped.size()));
  ExpectSameEstimates(on, without);
  PipelineOptions off = sc.options;
  off.estimation.identity_check = false;
  const Outcome u = Feed(dirty, sc.tracks, off);
  std::int64_t used = 0;
  for (std::size_t i : swapped) used += u.out[i].status == PlotStatus::kCorrected ? 1 : 0;
  // The kinematic screen passes most of them (it refuses a few, and those as
  // the other aircraft's outliers); the rest enter estimation.
  EXPECT_LE(u.counters.plots_kinematic_outlier, static_cast<std::int64_t>(swapped.size() / 4));
  EXPECT_GE(used, static_cast<std::int64_t>(3 * swapped.size() / 4));
  std::printf("%zu swapped plots between aircraft 600 m apart: the identity check refuses %lld; without it the "
              "kinematic screen refuses %lld\n",
              swapped.size(), static_cast<long long>(on.counters.identity_swap),
              static_cast<long long>(u.counters.plots_kinematic_outlier));
  EXPECT_NE(u.final[0].bias.vec(), without.final[0].bias.vec());
}

}  // namespace
}  // namespace ssrbias
