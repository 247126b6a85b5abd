// ADS-B inside the pipeline (adsb_stage.hpp): every report counted accepted
// or refused (and all refused with the stage off); the reference member a
// plot group gets — none, refused while the address is on probation or
// judged bad (each counted), used once judged good, at the report's exact
// position; plots that wait for a later report; the members' counters; and
// the checkpoint, which continues exactly, and its refusals.
#include "ssrbias/core/adsb_stage.hpp"

#include "ssrbias/core/state_stream.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ssrbias {
namespace {

std::uint32_t AddressOf(AircraftIndex a) { return static_cast<std::uint32_t>(0x500000 + a); }

struct Stage : ::testing::Test {
  test::TestScenario sc = test::PaperLike(false, 11);
  FlatProjection proj{sc.options.network.radars};

  Vec2 Truth(AircraftIndex a, double t) const {
    const test::TestAircraft& ac = sc.aircraft[static_cast<std::size_t>(a)];
    return ac.p0 + ac.v * t;
  }
  AdsbReport Report(AircraftIndex a, double t, int nacp = 10) const {
    AdsbReport r;
    r.time_s = t;
    r.address = AddressOf(a);
    r.p = Truth(a, t);
    r.nacp = nacp;
    return r;
  }
  // Every aircraft's reports every second (aircraft `bad` 1 km off), merged
  // with its plots as a live feed: a plot arrives with the report before it.
  void Feed(AdsbStage* s, double t_end, AircraftIndex bad = kNoAircraft, double t_begin = -1.0) {
    std::size_t i = 0;
    while (i < sc.plots.size() && sc.plots[i].time_s < t_begin) ++i;
    for (double t = std::floor(t_begin); t <= t_end; t += 1.0) {
      for (std::size_t a = 0; a < sc.aircraft.size(); ++a) {
        AdsbReport r = Report(static_cast<AircraftIndex>(a), t);
        if (static_cast<AircraftIndex>(a) == bad) r.p += Vec2(700.0, -700.0);
        ASSERT_EQ(s->OnReport(r), AdsbTracks::Add::kAccepted);
      }
      for (; i < sc.plots.size() && sc.plots[i].time_s < t + 1.0 && sc.plots[i].time_s <= t_end; ++i) {
        Plot p = sc.plots[i];
        p.mode_s = AddressOf(p.aircraft);
        s->OnPlot(p, kNaN);
      }
    }
  }
};

TEST_F(Stage, EveryReportIsCountedAcceptedOrRefused) {
  AdsbStage s(sc.options, proj);
  ASSERT_TRUE(s.enabled());
  EXPECT_FALSE(s.any());
  EXPECT_EQ(s.OnReport(Report(0, 10.0)), AdsbTracks::Add::kAccepted);
  EXPECT_EQ(s.OnReport(Report(0, 10.0)), AdsbTracks::Add::kOutOfOrder);
  EXPECT_EQ(s.OnReport(Report(1, 10.0, 5)), AdsbTracks::Add::kPoorQuality);
  EXPECT_EQ(s.OnReport(Report(1, 10.0, -1)), AdsbTracks::Add::kNoQuality);
  AdsbReport nan = Report(2, 10.0);
  nan.time_s = kNaN;
  EXPECT_EQ(s.OnReport(nan), AdsbTracks::Add::kNotFinite);
  EXPECT_EQ(s.counters().reports, 1);
  EXPECT_EQ(s.counters().reports_refused, 4);
  EXPECT_TRUE(s.any());
  // The stage off: every report refused, counted.
  PipelineOptions off = sc.options;
  off.adsb.enabled = false;
  AdsbStage o(off, proj);
  EXPECT_FALSE(o.enabled());
  EXPECT_FALSE(o.enabled_in_filter());
  EXPECT_EQ(o.OnReport(Report(0, 10.0)), AdsbTracks::Add::kOff);
  EXPECT_EQ(o.counters().reports, 0);
  EXPECT_EQ(o.counters().reports_refused, 1);
}

TEST_F(Stage, AnAddressIsOnProbationUntilJudgedGoodThenItsPositionIsUsed) {
  AdsbStage s(sc.options, proj);
  ASSERT_TRUE(s.enabled_in_filter());
  Feed(&s, 300.0);
  Vec2 p;
  double var = 0.0;
  EXPECT_EQ(s.ReferenceAt(0, 295.5, &p, &var), AdsbStage::Match::kRefused);
  EXPECT_EQ(s.counters().probation, 1);
  s.Judge();
  EXPECT_EQ(s.reference().stats().aircraft_excluded, 0);
  ASSERT_EQ(s.ReferenceAt(0, 295.5, &p, &var), AdsbStage::Match::kUse);
  EXPECT_NEAR((p - Truth(0, 295.5)).norm(), 0.0, 1e-6);  // linear motion: interpolation exact
  EXPECT_EQ(var, NacpSigmaM(10) * NacpSigmaM(10));
  EXPECT_EQ(s.counters().probation, 1);
  EXPECT_EQ(s.counters().excluded, 0);
  // The judge's own estimate of the radars (noiseless: the truth).
  for (int r = 0; r < 2; ++r) {
    ASSERT_TRUE(s.reference().estimates()[r].observable);
    EXPECT_NEAR(s.reference().estimates()[r].bias.range_bias_m, sc.truth[r].range_bias_m, 1e-6);
  }
}

// The velocity of an aircraft's reports, by its index once a plot has named
// its address (what a reference member's time column takes).
TEST_F(Stage, TheVelocityOfAnAircraftsReports) {
  AdsbStage s(sc.options, proj);
  Feed(&s, 300.0);
  Vec2 v;
  ASSERT_TRUE(s.VelocityAt(0, 295.5, &v));
  EXPECT_NEAR((v - sc.aircraft[0].v).norm(), 0.0, 1e-6);  // linear motion: exact
  EXPECT_FALSE(s.VelocityAt(kNoAircraft, 295.5, &v));
  EXPECT_FALSE(s.VelocityAt(static_cast<AircraftIndex>(sc.aircraft.size() + 5), 295.5, &v));  // no address known
  EXPECT_FALSE(s.VelocityAt(0, 400.0, &v));  // no report near
}

TEST_F(Stage, BadAvionicsAreRefusedCountedAndTheOthersUsed) {
  AdsbStage s(sc.options, proj);
  Feed(&s, 300.0, /*bad=*/4);
  s.Judge();
  EXPECT_EQ(s.counters().aircraft_excluded, 1);
  EXPECT_EQ(s.reference().excluded(), std::vector<std::uint32_t>{AddressOf(4)});
  Vec2 p;
  double var = 0.0;
  EXPECT_EQ(s.ReferenceAt(4, 295.2, &p, &var), AdsbStage::Match::kRefused);
  EXPECT_EQ(s.ReferenceAt(4, 296.2, &p, &var), AdsbStage::Match::kRefused);
  EXPECT_EQ(s.counters().excluded, 2);
  EXPECT_EQ(s.counters().probation, 0);
  EXPECT_EQ(s.ReferenceAt(3, 295.2, &p, &var), AdsbStage::Match::kUse);
}

TEST_F(Stage, NoMemberWithoutAnAddressAReportOrTheFilter) {
  AdsbStage s(sc.options, proj);
  Feed(&s, 300.0);
  s.Judge();
  Vec2 p;
  double var = 0.0;
  EXPECT_EQ(s.ReferenceAt(kNoAircraft, 295.0, &p, &var), AdsbStage::Match::kNone);
  EXPECT_EQ(s.ReferenceAt(1000, 295.0, &p, &var), AdsbStage::Match::kNone);  // never seen
  EXPECT_EQ(s.ReferenceAt(0, 400.0, &p, &var), AdsbStage::Match::kNone);   // after the last report
  // Plots without an aircraft or an address give the stage nothing.
  AdsbStage fresh(sc.options, proj);
  for (double t : {10.0, 11.0}) ASSERT_EQ(fresh.OnReport(Report(0, t)), AdsbTracks::Add::kAccepted);
  Plot p0 = sc.plots.front();
  p0.time_s = 10.5;
  p0.mode_s = 0;
  fresh.OnPlot(p0, kNaN);
  Plot p1 = p0;
  p1.mode_s = AddressOf(0);
  p1.aircraft = kNoAircraft;
  fresh.OnPlot(p1, kNaN);
  fresh.DrainAll();
  EXPECT_EQ(fresh.reference().stats().plots_matched + fresh.reference().stats().plots_unmatched, 0);
  EXPECT_EQ(fresh.ReferenceAt(p0.aircraft, 10.5, &p, &var), AdsbStage::Match::kNone);
  // ADS-B beside the filter only: never a member.
  PipelineOptions beside = sc.options;
  beside.adsb.in_filter = false;
  AdsbStage b(beside, proj);
  EXPECT_TRUE(b.enabled());
  EXPECT_FALSE(b.enabled_in_filter());
  Feed(&b, 300.0);
  b.Judge();
  EXPECT_EQ(b.ReferenceAt(0, 295.0, &p, &var), AdsbStage::Match::kNone);
  EXPECT_GT(b.reference().stats().plots_matched, 0);  // the judge still runs
}

TEST_F(Stage, APlotAheadOfItsReportsWaitsForThem) {
  AdsbStage s(sc.options, proj);
  const double gap = sc.options.adsb.max_gap_s;
  for (double t : {98.0, 99.0}) ASSERT_EQ(s.OnReport(Report(0, t)), AdsbTracks::Add::kAccepted);
  Plot p = sc.plots.front();
  p.aircraft = 0;
  p.mode_s = AddressOf(0);
  p.time_s = 100.0;
  s.OnPlot(p, kNaN);  // newer than every report: held
  EXPECT_EQ(s.reference().stats().plots_matched + s.reference().stats().plots_unmatched, 0);
  for (double t : {100.5, 101.5, 102.5, 103.5, 104.5}) ASSERT_EQ(s.OnReport(Report(0, t)), AdsbTracks::Add::kAccepted);
  Plot later = p;
  later.time_s = 100.0 + gap + 2.0;  // the stream is max_gap_s past the held plot: it is matched; this one waits
  s.OnPlot(later, kNaN);
  EXPECT_EQ(s.reference().stats().plots_matched, 1);
  // At the end of data what still waits is matched with what there is (here: nothing after it).
  s.DrainAll();
  EXPECT_EQ(s.reference().stats().plots_matched, 1);
  EXPECT_EQ(s.reference().stats().plots_unmatched, 1);
}

TEST_F(Stage, MembersAreCountedJoinedOrGated) {
  AdsbStage s(sc.options, proj);
  s.CountMember(false);
  s.CountMember(false);
  s.CountMember(true);
  EXPECT_EQ(s.counters().members, 2);
  EXPECT_EQ(s.counters().members_gated, 1);
}

TEST_F(Stage, ACheckpointContinuesExactlyAndADamagedOneIsRefused) {
  AdsbStage a(sc.options, proj);
  Feed(&a, 200.0, /*bad=*/2);
  a.Judge();
  // A plot of aircraft 1 held for a later report, across the checkpoint.
  Plot held;
  held.radar = 0;
  held.aircraft = 1;
  held.mode_s = AddressOf(1);
  held.time_s = 200.6;
  double range = 0.0, azimuth = 0.0;
  proj.Measure(0, Truth(1, held.time_s), kNaN, &range, &azimuth);
  ApplyBias(range, azimuth, sc.truth[0], sc.aircraft[1].delay_m, &held.range_m, &held.azimuth_rad);
  a.OnPlot(held, kNaN);
  a.CountMember(true);
  std::vector<double> v;
  StateOut out(&v);
  a.Save(&out);
  AdsbStage b(sc.options, proj);
  StateIn in(v);
  ASSERT_TRUE(b.Load(&in));
  EXPECT_TRUE(in.done());
  Feed(&a, 400.0, 2, 201.0);
  Feed(&b, 400.0, 2, 201.0);
  a.Judge();
  b.Judge();
  a.DrainAll();
  b.DrainAll();
  const AdsbCounters &ca = a.counters(), &cb = b.counters();
  EXPECT_EQ(cb.reports, ca.reports);
  EXPECT_EQ(cb.members_gated, 1);
  EXPECT_EQ(cb.aircraft_excluded, 1);
  EXPECT_EQ(b.reference().stats().plots_matched, a.reference().stats().plots_matched);
  EXPECT_EQ(b.reference().excluded(), a.reference().excluded());
  // (To rounding: the judge sums its aircraft in its hash map's order, which
  // a restored map need not share.)
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(b.reference().estimates()[r].bias.vec()[k], a.reference().estimates()[r].bias.vec()[k],
                  1e-9 * std::abs(a.reference().estimates()[r].bias.vec()[k]))
          << r << " " << k;
  for (AircraftIndex ac = 0; ac < 4; ++ac) {
    Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();
    double va = 0.0, vb = 0.0;
    EXPECT_EQ(b.ReferenceAt(ac, 395.3, &pb, &vb), a.ReferenceAt(ac, 395.3, &pa, &va)) << ac;
    EXPECT_EQ(pb, pa);
  }
  // Refused: the held plot without an address, or at a time that is not a
  // number; a cut stream. The held plot is the last 8 numbers.
  std::vector<double> bad = v;
  bad[bad.size() - 2] = 0.0;  // its address
  StateIn in_addr(bad);
  EXPECT_FALSE(AdsbStage(sc.options, proj).Load(&in_addr));
  bad = v;
  bad[bad.size() - 8] = kNaN;  // its time
  StateIn in_time(bad);
  EXPECT_FALSE(AdsbStage(sc.options, proj).Load(&in_time));
  std::vector<double> cut(v.begin(), v.end() - 1);
  StateIn in_cut(cut);
  EXPECT_FALSE(AdsbStage(sc.options, proj).Load(&in_cut));
}

}  // namespace
}  // namespace ssrbias
