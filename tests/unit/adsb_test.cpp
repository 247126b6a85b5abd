// ADS-B as an absolute reference (adsb.hpp), on the core's own test
// geometry (test_scenario.hpp: the paper's two radars, straight flights):
//  - NACp → σ, and the report store's interpolation, order and quality rules;
//  - the correlated-error weighting: (1+ρ)/(1−ρ), and the information it
//    leaves a sequence of Gauss–Markov errors equals the exact generalised
//    least squares' on a constant, for regular and irregular intervals;
//  - exact recovery of every radar's ΔR, K, Δθ on noiseless data;
//  - a fixed-seed Monte Carlo (radar noise, ADS-B noise of the stated
//    quality, delays drawn from the prior): NEES in its 95 % band and each
//    term's error/σ near 1;
//  - what the reference leaves out (no address, an unknown radar, a field
//    not finite, a position at the radar) and what it counts (no report);
//  - the judge: verdicts, bad avionics excluded with their plots counted and
//    the estimate still exact, aircraft forgotten after the judge window;
//  - checkpoints of the store and the reference, and their refusals.
// The same on the simulator's scenarios: tests/montecarlo/adsb_reference_test.cpp.
#include "ssrbias/core/adsb.hpp"

#include "../common/monte_carlo.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

namespace ssrbias {
namespace {

TEST(Adsb, NacpSigmaIsTheEpuOverTwoPointFourFour) {
  EXPECT_NEAR(NacpSigmaM(9), 30.0 / 2.448, 1e-12);
  EXPECT_NEAR(NacpSigmaM(7), 185.2 / 2.448, 1e-12);
  EXPECT_NEAR(NacpSigmaM(11), 3.0 / 2.448, 1e-12);
  EXPECT_TRUE(std::isnan(NacpSigmaM(0)));
  EXPECT_TRUE(std::isnan(NacpSigmaM(-1)));
  EXPECT_TRUE(std::isnan(NacpSigmaM(12)));
  for (int n = 1; n < 11; ++n) EXPECT_GT(NacpSigmaM(n), NacpSigmaM(n + 1)) << n;
}

TEST(Adsb, CorrelationInflationIsOnePlusRhoOverOneMinusRho) {
  const double tau = 300.0;
  for (const double dt : {0.5, 4.0, 60.0, 300.0, 3000.0}) {
    const double rho = std::exp(-dt / tau);
    EXPECT_NEAR(AdsbCorrelationInflation(dt, tau), (1.0 + rho) / (1.0 - rho), 1e-9 * (1.0 + rho) / (1.0 - rho)) << dt;
  }
  EXPECT_NEAR(AdsbCorrelationInflation(1e-3, 1.0) * 1e-3 / 2.0, 1.0, 1e-6);  // short intervals: 2τ/Δt
  // White errors, a first report (no previous), an interval of many τ: 1.
  EXPECT_EQ(AdsbCorrelationInflation(4.0, 0.0), 1.0);
  EXPECT_EQ(AdsbCorrelationInflation(std::numeric_limits<double>::infinity(), tau), 1.0);
  EXPECT_EQ(AdsbCorrelationInflation(kNaN, tau), 1.0);
  EXPECT_NEAR(AdsbCorrelationInflation(1e300, tau), 1.0, 1e-15);
  EXPECT_NEAR(AdsbCorrelationInflation(100.0 * tau, tau), 1.0, 1e-40 + 1e-15);
  // A report at or before the previous one's time: bounded, finite.
  for (const double dt : {0.0, -5.0}) {
    const double f = AdsbCorrelationInflation(dt, tau);
    EXPECT_TRUE(std::isfinite(f)) << dt;
    EXPECT_NEAR(f, AdsbCorrelationInflation(1e-3, tau), 1e-9 * f) << dt;
  }
  // Monotone: a longer interval, or a shorter τ, leaves a report more of its weight.
  EXPECT_GT(AdsbCorrelationInflation(4.0, tau), AdsbCorrelationInflation(8.0, tau));
  EXPECT_GT(AdsbCorrelationInflation(4.0, tau), AdsbCorrelationInflation(4.0, 60.0));
}

// The information on a constant (a bias) of reports whose errors are a
// Gauss–Markov sequence: 1ᵀΣ⁻¹1 of the exact covariance, σ = 1, against the
// sum of 1/inflation the filter gives them (the first report 1, each next
// one 1/inflation of its interval to the previous).
TEST(Adsb, CorrelationInflationLeavesTheExactInformationOnAConstant) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> gap(0.5, 20.0);
  for (const double tau : {10.0, 60.0, 300.0}) {
    for (const bool regular : {true, false}) {
      constexpr int kN = 150;
      std::vector<double> t(kN);
      for (int i = 1; i < kN; ++i) t[i] = t[i - 1] + (regular ? 4.0 : gap(rng));
      Eigen::MatrixXd S(kN, kN);
      for (int i = 0; i < kN; ++i)
        for (int j = 0; j < kN; ++j) S(i, j) = std::exp(-std::abs(t[i] - t[j]) / tau);
      const Eigen::VectorXd one = Eigen::VectorXd::Ones(kN);
      const double exact = one.dot(S.ldlt().solve(one));
      double filter = 1.0 / AdsbCorrelationInflation(std::numeric_limits<double>::infinity(), tau);
      for (int i = 1; i < kN; ++i) filter += 1.0 / AdsbCorrelationInflation(t[i] - t[i - 1], tau);
      EXPECT_NEAR(filter, exact, 1e-6 * exact) << tau << (regular ? " regular" : " irregular");
      EXPECT_LT(filter, 0.5 * kN) << tau;  // far less than white's kN
    }
  }
}

TEST(Adsb, TracksInterpolateLinearMotionExactlyAndRefuseWhatTheyCannotVouchFor) {
  AdsbOptions o;
  AdsbTracks tracks(o);
  const Vec2 p0(1000.0, -2000.0), v(210.0, -35.0);
  for (int k = 0; k < 40; ++k) {
    AdsbReport r;
    r.time_s = 100.0 + 0.9 * k;
    r.address = 0xABCDEF;
    r.p = p0 + v * (r.time_s - 100.0);
    r.nacp = 9;
    ASSERT_EQ(tracks.Push(r), AdsbTracks::Add::kAccepted);
  }
  Vec2 p;
  double var = 0.0;
  ASSERT_TRUE(tracks.At(0xABCDEF, 130.37, &p, &var));
  EXPECT_NEAR((p - (p0 + v * 30.37)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(var, std::pow(NacpSigmaM(9), 2), 1e-12);
  EXPECT_FALSE(tracks.At(0xABCDEF, 100.0 + 0.9 * 39 + 0.1, &p, &var));  // no extrapolation
  EXPECT_FALSE(tracks.At(0xABCDEF, 101.0, &p, &var));                   // older than the ring
  EXPECT_FALSE(tracks.At(0x123456, 130.0, &p, &var));                   // unknown address
  EXPECT_FALSE(tracks.At(0xABCDEF, kNaN, &p, &var));
  AdsbReport late;
  late.time_s = 120.0;
  late.address = 0xABCDEF;
  late.nacp = 9;
  EXPECT_EQ(tracks.Push(late), AdsbTracks::Add::kOutOfOrder);
  AdsbReport poor = late;
  poor.address = 0x111111;
  poor.nacp = 5;
  EXPECT_EQ(tracks.Push(poor), AdsbTracks::Add::kPoorQuality);
  poor.nacp = -1;
  EXPECT_EQ(tracks.Push(poor), AdsbTracks::Add::kNoQuality);
  poor.nacp = 9;
  poor.p.x() = kNaN;
  EXPECT_EQ(tracks.Push(poor), AdsbTracks::Add::kNotFinite);
  // A gap longer than max_gap_s is not bridged.
  AdsbTracks gappy(o);
  for (double t : {0.0, 1.0, 6.0, 7.0}) {
    AdsbReport r;
    r.time_s = t;
    r.address = 7;
    r.nacp = 9;
    ASSERT_EQ(gappy.Push(r), AdsbTracks::Add::kAccepted);
  }
  EXPECT_TRUE(gappy.At(7, 0.5, &p, &var));
  EXPECT_FALSE(gappy.At(7, 3.0, &p, &var));
  EXPECT_TRUE(gappy.At(7, 6.5, &p, &var));
}

// The velocity from an aircraft's own reports (the time-bias column of an
// ADS-B reference, network_group.hpp): the weighted least-squares slope of
// the reports within kVelocitySpanS — exact for linear motion, noisy
// reports averaged, nothing from fewer than two reports.
TEST(Adsb, TracksGiveTheVelocityOfTheirOwnReports) {
  AdsbOptions o;
  AdsbTracks tracks(o);
  const Vec2 p0(1000.0, -2000.0), v(210.0, -35.0);
  for (int k = 0; k < 12; ++k) {
    AdsbReport r;
    r.time_s = 100.0 + 0.9 * k;
    r.address = 0xABCDEF;
    r.p = p0 + v * (r.time_s - 100.0);
    r.nacp = k % 2 == 0 ? 9 : 8;  // unequal weights: still exact
    ASSERT_EQ(tracks.Push(r), AdsbTracks::Add::kAccepted);
  }
  Vec2 w;
  ASSERT_TRUE(tracks.Velocity(0xABCDEF, 104.3, &w));
  EXPECT_NEAR((w - v).norm(), 0.0, 1e-9);
  ASSERT_TRUE(tracks.Velocity(0xABCDEF, 100.0, &w));  // at the oldest report: the reports after it
  EXPECT_NEAR((w - v).norm(), 0.0, 1e-9);
  EXPECT_FALSE(tracks.Velocity(0xABCDEF, 100.0 + 0.9 * 11 + AdsbTracks::kVelocitySpanS + 0.1, &w));  // none near
  EXPECT_FALSE(tracks.Velocity(0x123456, 104.0, &w));  // unknown address
  EXPECT_FALSE(tracks.Velocity(0xABCDEF, kNaN, &w));
  // One report in the span: no slope.
  AdsbTracks one(o);
  AdsbReport r;
  r.time_s = 10.0;
  r.address = 7;
  r.nacp = 9;
  ASSERT_EQ(one.Push(r), AdsbTracks::Add::kAccepted);
  EXPECT_FALSE(one.Velocity(7, 10.0, &w));
  // Noisy reports (NACp 9, every second): the slope over ±5 s has the σ of a
  // least-squares slope, σ_a/√Στ² = 12.3 m / √110 ≈ 1.2 m/s per axis —
  // against 17 m/s from the two reports bracketing t.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sa = NacpSigmaM(9);
  double se = 0.0;
  constexpr int kRuns = 400;
  for (int run = 0; run < kRuns; ++run) {
    AdsbTracks noisy(o);
    for (int k = 0; k <= 10; ++k) {
      AdsbReport q;
      q.time_s = 50.0 + k;
      q.address = 9;
      q.nacp = 9;
      q.p = p0 + v * q.time_s + sa * Vec2(n01(rng), n01(rng));
      ASSERT_EQ(noisy.Push(q), AdsbTracks::Add::kAccepted);
    }
    ASSERT_TRUE(noisy.Velocity(9, 55.0, &w));
    se += (w - v).squaredNorm() / 2.0;
  }
  const double expected = sa / std::sqrt(110.0);
  EXPECT_NEAR(std::sqrt(se / kRuns), expected, 0.1 * expected);
}

TEST(Adsb, TracksAssumeTheConfiguredQualityAndCheckNicWhenAsked) {
  AdsbOptions o;
  o.assumed_nacp = 8;
  o.min_nic = 7;
  AdsbTracks tracks(o);
  AdsbReport r;
  r.address = 5;
  r.time_s = 1.0;
  EXPECT_EQ(tracks.Push(r), AdsbTracks::Add::kAccepted);  // no NACp: the assumed one
  r.time_s = 2.0;
  r.nic = 6;
  EXPECT_EQ(tracks.Push(r), AdsbTracks::Add::kPoorQuality);
  r.nic = 7;
  EXPECT_EQ(tracks.Push(r), AdsbTracks::Add::kAccepted);
  Vec2 p;
  double var = 0.0;
  ASSERT_TRUE(tracks.At(5, 1.5, &p, &var));
  EXPECT_EQ(var, NacpSigmaM(8) * NacpSigmaM(8));
  EXPECT_EQ(tracks.Newest(5), 2.0);
  EXPECT_EQ(tracks.Newest(6), -std::numeric_limits<double>::infinity());
}

TEST(Adsb, TracksCheckpointRoundTripAndRefusals) {
  AdsbOptions o;
  AdsbTracks tracks(o);
  for (int k = 0; k < 20; ++k)  // more than the ring keeps
    for (std::uint32_t a : {0x100u, 0x200u}) {
      AdsbReport r;
      r.address = a;
      r.time_s = 10.0 + k + (a == 0x200u ? 0.5 : 0.0);
      r.p = Vec2(100.0 * k, -30.0 * k + a);
      r.nacp = a == 0x100u ? 9 : 10;
      ASSERT_EQ(tracks.Push(r), AdsbTracks::Add::kAccepted);
    }
  std::vector<double> v;
  StateOut out(&v);
  tracks.Save(&out);
  AdsbTracks back(o);
  StateIn in(v);
  ASSERT_TRUE(back.Load(&in));
  EXPECT_TRUE(in.done());
  for (std::uint32_t a : {0x100u, 0x200u}) {
    EXPECT_EQ(back.Newest(a), tracks.Newest(a));
    for (double t = 20.0; t < 31.0; t += 0.37) {
      Vec2 p1, p2;
      double v1 = 0.0, v2 = 0.0;
      const bool h1 = tracks.At(a, t, &p1, &v1), h2 = back.At(a, t, &p2, &v2);
      ASSERT_EQ(h1, h2) << t;
      if (h1) {
        EXPECT_EQ(p1, p2);
        EXPECT_EQ(v1, v2);
      }
    }
  }
  // The report after the last restored one is in order; one at its time is not.
  AdsbReport next;
  next.address = 0x100;
  next.nacp = 9;
  next.time_s = tracks.Newest(0x100);
  EXPECT_EQ(back.Push(next), AdsbTracks::Add::kOutOfOrder);
  // Refused: times not increasing, a variance that is not positive, a cut stream.
  const std::size_t first_time = 3;  // [addresses, address, n, time, x, y, nacp, nic, var, ...]
  std::vector<double> bad = v;
  bad[first_time + 6] = bad[first_time];  // the second report at the first one's time
  StateIn in_bad(bad);
  EXPECT_FALSE(AdsbTracks(o).Load(&in_bad));
  bad = v;
  bad[first_time + 5] = 0.0;
  StateIn in_var(bad);
  EXPECT_FALSE(AdsbTracks(o).Load(&in_var));
  std::vector<double> cut(v.begin(), v.end() - 1);
  StateIn in_cut(cut);
  EXPECT_FALSE(AdsbTracks(o).Load(&in_cut));
}

// ---- the reference ---------------------------------------------------------

std::uint32_t AddressOf(AircraftIndex a) { return static_cast<std::uint32_t>(0x400000 + a); }

// Exact reports of every aircraft every `period` s over the run (and a little
// beyond, so that every plot is bracketed), with an offset per address.
std::vector<AdsbReport> ExactReports(const test::TestScenario& sc, double period, int nacp,
                                     const std::map<std::uint32_t, Vec2>& offset = {}) {
  std::vector<AdsbReport> out;
  for (double t = -period; t <= sc.duration_s + period; t += period)
    for (std::size_t a = 0; a < sc.aircraft.size(); ++a) {
      AdsbReport r;
      r.time_s = t;
      r.address = AddressOf(static_cast<AircraftIndex>(a));
      r.p = sc.aircraft[a].p0 + sc.aircraft[a].v * t;
      const auto it = offset.find(r.address);
      if (it != offset.end()) r.p += it->second;
      r.nacp = nacp;
      out.push_back(r);
    }
  return out;
}

// One report at each plot's own time (its aircraft's true position plus an
// error of the stated quality): the reference takes each plot's ADS-B error
// as its own, and so it is.
std::vector<AdsbReport> ReportsAtThePlots(const test::TestScenario& sc, int nacp, std::mt19937_64* rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sigma = NacpSigmaM(nacp);
  std::vector<AdsbReport> out;
  std::vector<double> last(sc.aircraft.size(), -1e300);
  for (const Plot& p : sc.plots) {
    if (!(p.time_s > last[static_cast<std::size_t>(p.aircraft)])) continue;  // two radars at one instant
    last[static_cast<std::size_t>(p.aircraft)] = p.time_s;
    const test::TestAircraft& ac = sc.aircraft[static_cast<std::size_t>(p.aircraft)];
    AdsbReport r;
    r.time_s = p.time_s;
    r.address = AddressOf(p.aircraft);
    r.p = ac.p0 + ac.v * p.time_s;
    r.p.x() += sigma * n01(*rng);
    r.p.y() += sigma * n01(*rng);
    r.nacp = nacp;
    out.push_back(r);
  }
  return out;
}

// The reference beside a plot stream: reports up to max_gap_s after a plot
// are in the store when the plot is matched (a live service holds plots that long).
struct Judge {
  Judge(const test::TestScenario& sc, const AdsbOptions& o)
      : proj(sc.options.network.radars), tracks(o), ref(proj, Sigmas(sc, true), Sigmas(sc, false), o), gap(o.max_gap_s) {}
  static std::vector<double> Sigmas(const test::TestScenario& sc, bool range) {
    std::vector<double> r, a;
    test::RadarSigmas(sc.options.network.radars, &r, &a);
    return range ? r : a;
  }
  void Feed(const std::vector<Plot>& plots, const std::vector<AdsbReport>& reports) {
    for (const Plot& p : plots) {
      for (; next < reports.size() && reports[next].time_s <= p.time_s + gap; ++next) (void)tracks.Push(reports[next]);
      ref.OnPlot(p, AddressOf(p.aircraft), kNaN, tracks);
    }
  }
  FlatProjection proj;
  AdsbTracks tracks;
  AdsbReference ref;
  double gap;
  std::size_t next = 0;
};

void ExpectExact(const std::vector<AdsbRadarEstimate>& est, const std::vector<RadarBias>& truth) {
  ASSERT_EQ(est.size(), truth.size());
  for (std::size_t r = 0; r < est.size(); ++r) {
    ASSERT_TRUE(est[r].observable) << r;
    EXPECT_NEAR(est[r].bias.range_bias_m, truth[r].range_bias_m, 1e-6) << r;
    EXPECT_NEAR(est[r].bias.range_gain, truth[r].range_gain, 1e-11) << r;
    EXPECT_NEAR(est[r].bias.azimuth_bias_rad, truth[r].azimuth_bias_rad, 1e-11) << r;
  }
}

TEST(AdsbReference, NoiselessDataIsRecoveredExactly) {
  const test::TestScenario sc = test::PaperLike(false, 4);
  Judge j(sc, AdsbOptions{});
  j.Feed(sc.plots, ExactReports(sc, 1.0, 10));
  j.ref.Solve();
  EXPECT_EQ(j.ref.stats().plots_matched, static_cast<std::int64_t>(sc.plots.size()));
  EXPECT_EQ(j.ref.stats().plots_unmatched, 0);
  EXPECT_EQ(j.ref.stats().aircraft_excluded, 0);
  ExpectExact(j.ref.estimates(), sc.truth);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(j.ref.estimates()[r].aircraft, static_cast<std::int64_t>(sc.aircraft.size()));
    const Eigen::LLT<Mat3> llt(j.ref.estimates()[r].covariance);
    EXPECT_EQ(llt.info(), Eigen::Success) << r;  // a covariance, positive definite
  }
}

TEST(AdsbReferenceMonteCarlo, ErrorsMatchTheirSigmaAndNeesIsInBand) {
  constexpr int kRuns = 40;
  // One report per plot, at its time: it is that report, interpolated or
  // not (u = 0 or 1), however far the next one is.
  AdsbOptions o;
  o.max_gap_s = 1e6;
  double nees = 0.0, z2[6] = {0};
  int n = 0;
  for (int run = 0; run < kRuns; ++run) {
    std::mt19937_64 rng(8100 + run);
    std::normal_distribution<double> n01(0.0, 1.0);
    // Delays from the prior the reference eliminates them with.
    test::TestScenario sc = test::PaperLike(true, 8200 + run, 0.0, o.transponder_sigma_m);
    sc.aircraft.back().delay_m = o.transponder_sigma_m * n01(rng);
    test::Generate(&sc, true, 8300 + run);
    Judge j(sc, o);
    j.gap = 5.0;  // reports pushed ahead of the plots: what the store's ring holds
    j.Feed(sc.plots, ReportsAtThePlots(sc, 8, &rng));  // NACp 8: σ 38 m, beside σ_R 30 m
    j.ref.Solve();
    ASSERT_EQ(j.ref.stats().plots_unmatched, 0) << run;
    EXPECT_EQ(j.ref.stats().aircraft_excluded, 0) << run;  // no false alarm on good avionics
    for (int r = 0; r < 2; ++r) {
      const AdsbRadarEstimate& e = j.ref.estimates()[r];
      ASSERT_TRUE(e.observable);
      const Vec3 err = e.bias.vec() - sc.truth[r].vec();
      nees += err.dot(e.covariance.ldlt().solve(err));
      ++n;
      for (int k = 0; k < 3; ++k) z2[3 * r + k] += err[k] * err[k] / e.covariance(k, k);
    }
  }
  const auto band = test::NeesBand(n, 3);
  EXPECT_GE(nees / n, band.first);
  EXPECT_LE(nees / n, band.second);
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(std::sqrt(z2[k] / kRuns), 0.65) << k;
    EXPECT_LT(std::sqrt(z2[k] / kRuns), 1.35) << k;
  }
}

TEST(AdsbReference, WhatItCannotUseIsLeftOutAndAPlotWithNoReportIsCounted) {
  const test::TestScenario sc = test::PaperLike(false, 4);
  Judge j(sc, AdsbOptions{});
  const Plot good = sc.plots[sc.plots.size() / 2];
  for (const AdsbReport& r : ExactReports(sc, 1.0, 10))
    if (r.time_s <= good.time_s + 3.0) (void)j.tracks.Push(r);
  std::vector<Plot> bad(6, good);
  bad[1].radar = -1;
  bad[2].radar = 2;  // two radars configured
  bad[3].range_m = kNaN;
  bad[4].azimuth_rad = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < 5; ++k) j.ref.OnPlot(bad[k], AddressOf(good.aircraft), kNaN, j.tracks);
  j.ref.OnPlot(bad[0], 0, kNaN, j.tracks);  // no address
  // An ADS-B position at the radar's own site (range < 1 m): no geometry.
  AdsbTracks at_site(AdsbOptions{});
  for (double t : {good.time_s - 1.0, good.time_s + 1.0}) {
    AdsbReport r;
    r.address = 9;
    r.time_s = t;
    r.p = Vec2(sc.options.network.radars[good.radar].x_m, sc.options.network.radars[good.radar].y_m);
    r.nacp = 10;
    ASSERT_EQ(at_site.Push(r), AdsbTracks::Add::kAccepted);
  }
  j.ref.OnPlot(good, 9, kNaN, at_site);
  EXPECT_EQ(j.ref.stats().plots_matched, 0);
  EXPECT_EQ(j.ref.stats().plots_unmatched, 0);
  // An address with no report bracketing the plot's time: counted.
  j.ref.OnPlot(good, 0x123456, kNaN, j.tracks);
  Plot late = good;
  late.time_s = sc.duration_s + 100.0;
  j.ref.OnPlot(late, AddressOf(good.aircraft), kNaN, j.tracks);
  EXPECT_EQ(j.ref.stats().plots_unmatched, 2);
  j.ref.Solve();
  for (const AdsbRadarEstimate& e : j.ref.estimates()) {
    EXPECT_FALSE(e.observable);
    EXPECT_EQ(e.plots, 0);
  }
  // One good plot is matched.
  j.ref.OnPlot(good, AddressOf(good.aircraft), kNaN, j.tracks);
  EXPECT_EQ(j.ref.stats().plots_matched, 1);
}

TEST(AdsbReference, ARadarWithNoPlotsIsNotObservableAndTheOtherIsExact) {
  const test::TestScenario sc = test::PaperLike(false, 5);
  std::vector<Plot> radar1;
  for (const Plot& p : sc.plots)
    if (p.radar == 1) radar1.push_back(p);
  Judge j(sc, AdsbOptions{});
  j.Feed(radar1, ExactReports(sc, 1.0, 10));
  j.ref.Solve();
  EXPECT_FALSE(j.ref.estimates()[0].observable);
  EXPECT_EQ(j.ref.estimates()[0].plots, 0);
  ExpectExact({j.ref.estimates()[1]}, {sc.truth[1]});
  EXPECT_EQ(j.ref.estimates()[1].plots, static_cast<std::int64_t>(radar1.size()));
}

TEST(AdsbReference, BadAvionicsAreExcludedTheirPlotsCountedAndTheRestStaysExact) {
  const test::TestScenario sc = test::PaperLike(false, 6);
  const std::uint32_t bad = AddressOf(3);
  Judge j(sc, AdsbOptions{});
  j.Feed(sc.plots, ExactReports(sc, 1.0, 9, {{bad, Vec2(700.0, -700.0)}}));
  for (std::size_t a = 0; a < sc.aircraft.size(); ++a)
    EXPECT_EQ(j.ref.Judge(AddressOf(static_cast<AircraftIndex>(a))), AdsbReference::Verdict::kNotJudged);
  j.ref.Solve();
  ASSERT_EQ(j.ref.excluded(), std::vector<std::uint32_t>{bad});
  EXPECT_EQ(j.ref.stats().aircraft_excluded, 1);
  const auto plots_of_bad = std::count_if(sc.plots.begin(), sc.plots.end(), [](const Plot& p) { return p.aircraft == 3; });
  EXPECT_EQ(j.ref.stats().plots_excluded, plots_of_bad);
  EXPECT_EQ(j.ref.Judge(bad), AdsbReference::Verdict::kExcluded);
  EXPECT_EQ(j.ref.Judge(AddressOf(0)), AdsbReference::Verdict::kGood);
  EXPECT_EQ(j.ref.Judge(0x777777), AdsbReference::Verdict::kNotJudged);
  ExpectExact(j.ref.estimates(), sc.truth);
  // Without the check the same data pulls the estimate.
  AdsbOptions blind;
  blind.bad_chi2_per_dof = 1e30;
  blind.bad_delay_sigmas = 1e30;
  Judge b(sc, blind);
  b.Feed(sc.plots, ExactReports(sc, 1.0, 9, {{bad, Vec2(700.0, -700.0)}}));
  b.ref.Solve();
  EXPECT_TRUE(b.ref.excluded().empty());
  EXPECT_GT(std::abs(b.ref.estimates()[0].bias.range_bias_m - sc.truth[0].range_bias_m), 1.0);
}

TEST(AdsbReference, TooFewPlotsAreNotJudgedAndAircraftGoneLongerThanTheWindowAreForgotten) {
  const test::TestScenario sc = test::PaperLike(false, 7);
  AdsbOptions o;
  o.judge_window_s = 100.0;
  Judge j(sc, o);
  // Aircraft 0's plots up to 50 s (more than bad_min_plots), aircraft 1's
  // of the last 8 s (fewer), the others' all.
  std::vector<Plot> plots;
  for (const Plot& p : sc.plots)
    if ((p.aircraft != 0 || p.time_s < 50.0) && (p.aircraft != 1 || p.time_s > sc.duration_s - 8.0)) plots.push_back(p);
  ASSERT_LT(std::count_if(plots.begin(), plots.end(), [](const Plot& p) { return p.aircraft == 1; }), o.bad_min_plots);
  ASSERT_GT(std::count_if(plots.begin(), plots.end(), [](const Plot& p) { return p.aircraft == 0; }), o.bad_min_plots);
  j.Feed(plots, ExactReports(sc, 1.0, 10));
  j.ref.Solve();
  EXPECT_EQ(j.ref.Judge(AddressOf(0)), AdsbReference::Verdict::kNotJudged);  // forgotten
  EXPECT_EQ(j.ref.Judge(AddressOf(1)), AdsbReference::Verdict::kNotJudged);  // 4 < bad_min_plots
  EXPECT_EQ(j.ref.Judge(AddressOf(2)), AdsbReference::Verdict::kGood);
  // The forgotten aircraft's plots are out of the sums too.
  std::int64_t radar0 = 0;
  for (const Plot& p : plots) radar0 += p.radar == 0 && p.aircraft != 0;
  EXPECT_EQ(j.ref.estimates()[0].plots, radar0);
}

TEST(AdsbReference, ACheckpointContinuesExactlyAndADamagedOneIsRefused) {
  const test::TestScenario sc = test::PaperLike(true, 8);
  const std::uint32_t bad = AddressOf(5);
  const std::vector<AdsbReport> reports = ExactReports(sc, 1.0, 9, {{bad, Vec2(-900.0, 400.0)}});
  const std::vector<Plot> first(sc.plots.begin(), sc.plots.begin() + sc.plots.size() / 2);
  const std::vector<Plot> second(sc.plots.begin() + sc.plots.size() / 2, sc.plots.end());
  Judge a(sc, AdsbOptions{});
  a.Feed(first, reports);
  a.ref.Solve();
  std::vector<double> v;
  StateOut out(&v);
  a.ref.Save(&out);
  Judge b(sc, AdsbOptions{});
  StateIn in(v);
  ASSERT_TRUE(b.ref.Load(&in));
  EXPECT_TRUE(in.done());
  EXPECT_EQ(b.ref.excluded(), a.ref.excluded());
  EXPECT_EQ(b.ref.Judge(bad), a.ref.Judge(bad));
  // Both go on with the same store and plots: the same sums, the same solve.
  for (const Plot& p : second) {
    for (; a.next < reports.size() && reports[a.next].time_s <= p.time_s + a.gap; ++a.next)
      (void)a.tracks.Push(reports[a.next]);
    a.ref.OnPlot(p, AddressOf(p.aircraft), kNaN, a.tracks);
    b.ref.OnPlot(p, AddressOf(p.aircraft), kNaN, a.tracks);
  }
  a.ref.Solve();
  b.ref.Solve();
  EXPECT_EQ(b.ref.excluded(), std::vector<std::uint32_t>{bad});
  EXPECT_EQ(b.ref.stats().plots_matched, a.ref.stats().plots_matched);
  EXPECT_EQ(b.ref.stats().plots_excluded, a.ref.stats().plots_excluded);
  // To rounding: the sums over aircraft run in the hash map's order, which a
  // restored map need not share.
  for (int r = 0; r < 2; ++r) {
    const AdsbRadarEstimate &ea = a.ref.estimates()[r], &eb = b.ref.estimates()[r];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(eb.bias.vec()[k], ea.bias.vec()[k], 1e-9 * std::abs(ea.bias.vec()[k])) << r << " " << k;
      EXPECT_NEAR(eb.covariance(k, k), ea.covariance(k, k), 1e-9 * ea.covariance(k, k)) << r << " " << k;
    }
  }
  // Refused: a sum that is not finite, a radar the network does not have, a cut stream.
  // Layout: 4 counts, latest, aircraft count, then per aircraft [address,
  // excluded, judged, last, radars, (radar, 9 sums, n)...].
  const std::size_t radar0 = 11;
  std::vector<double> bad_sum = v;
  bad_sum[radar0 + 1] = kNaN;
  StateIn in_sum(bad_sum);
  EXPECT_FALSE(Judge(sc, AdsbOptions{}).ref.Load(&in_sum));
  std::vector<double> bad_radar = v;
  bad_radar[radar0] = 2.0;
  StateIn in_radar(bad_radar);
  EXPECT_FALSE(Judge(sc, AdsbOptions{}).ref.Load(&in_radar));
  std::vector<double> cut(v.begin(), v.end() - 1);
  StateIn in_cut(cut);
  EXPECT_FALSE(Judge(sc, AdsbOptions{}).ref.Load(&in_cut));
}

}  // namespace
}  // namespace ssrbias
