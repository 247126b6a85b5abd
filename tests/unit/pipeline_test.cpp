// The whole per-plot pipeline on the paper-like two-radar geometry.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "test_network.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <map>

namespace ssrbias {
namespace {

struct RunResult {
  std::vector<BlockReport> blocks;
  std::vector<CorrectedPlot> corrected;
  Counters counters;
  std::vector<TransponderEstimate> transponders;
};

RunResult RunPipeline(const test::TestScenario& sc, const PipelineOptions& o, bool tracks = true,
              const std::vector<Plot>* plots = nullptr) {
  Pipeline p(o);
  RunResult r;
  std::size_t ti = 0;
  for (const auto& pl : plots ? *plots : sc.plots) {
    // Tracks merged by time, as the replay does.
    while (tracks && ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    CorrectedPlot c;
    if (p.Process(pl, &c) == Reject::kNone) r.corrected.push_back(c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  for (std::size_t a = 0; a < sc.aircraft.size(); ++a) r.transponders.push_back(p.transponder(static_cast<AircraftIndex>(a)));
  return r;
}

double RelErr(const RadarBias& e, const RadarBias& t) {
  return std::max({std::abs(e.range_bias_m - t.range_bias_m) / std::abs(t.range_bias_m),
                   std::abs(e.range_gain - t.range_gain) / std::abs(t.range_gain),
                   std::abs(e.azimuth_bias_rad - t.azimuth_bias_rad) / std::abs(t.azimuth_bias_rad)});
}

class NoiselessRecovery : public ::testing::TestWithParam<Estimator> {};

// Differential estimation removes the linearisation bias (paper, end of §4.3):
// on noiseless data every estimator reaches the true biases within three blocks.
TEST_P(NoiselessRecovery, AllSixBiasesWithinThreeBlocks) {
  test::TestScenario sc = test::PaperLike(false, 42);
  PipelineOptions o = sc.options;
  o.estimation.estimator = GetParam();
  o.estimation.block_period_s = 60.0;
  const RunResult r = RunPipeline(sc, o);
  ASSERT_GE(r.blocks.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    for (int radar = 0; radar < 2; ++radar) {
      EXPECT_EQ(r.blocks[k].radars[radar].status, EstimateStatus::kValid) << "block " << k;
    }
  }
  const BlockReport& third = r.blocks[2];
  for (int radar = 0; radar < 2; ++radar) {
    EXPECT_LT(RelErr(third.radars[radar].bias, sc.truth[radar]), 1e-6) << "radar " << radar;
  }
}

// Without the cold-start iterations the first block is linearised at zero
// biases once (the paper's scheme) and the time filter keeps that error with
// weight Λ₁/Λ_total: it is there, and it shrinks block after block.
TEST(Pipeline, OneShotFirstBlockKeepsALinearisationError) {
  test::TestScenario sc = test::PaperLike(false, 42);
  PipelineOptions o = sc.options;
  o.estimation.bootstrap_iterations = 0;
  const RunResult r = RunPipeline(sc, o);
  const double e0 = RelErr(r.blocks[0].radars[0].bias, sc.truth[0]);
  const double e9 = RelErr(r.blocks.back().radars[0].bias, sc.truth[0]);
  EXPECT_GT(e0, 1e-4);
  EXPECT_LT(e9, 0.3 * e0);
}

INSTANTIATE_TEST_SUITE_P(All, NoiselessRecovery, ::testing::Values(Estimator::kLse, Estimator::kMse, Estimator::kEkf),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(Pipeline, ExtrapolationUsesTheTrackVelocity) {
  test::TestScenario sc = test::PaperLike(false, 43);
  // Without velocities (tracks say 0 m/s) the pair differences carry the
  // aircraft's motion between the two detections and the estimate is wrong.
  test::TestScenario still = sc;
  for (auto& t : still.tracks) t.vx_mps = t.vy_mps = 0.0;
  PipelineOptions o = sc.options;
  o.estimation.gate_chi2 = limits::kGateChi2.hi;  // let the wrong pairs in, to see their effect
  const RunResult good = RunPipeline(sc, o), bad = RunPipeline(still, o);
  EXPECT_LT(RelErr(good.blocks.back().radars[0].bias, sc.truth[0]), 1e-6);
  EXPECT_GT(RelErr(bad.blocks.back().radars[0].bias, sc.truth[0]), 1e-2);
}

TEST(Pipeline, EachPlotIsUsedAtMostOncePerRadarPair) {
  test::TestScenario sc = test::PaperLike(true, 44);
  const RunResult r = RunPipeline(sc, sc.options);
  // Every pair takes one plot of each radar, each plot at most once: per
  // aircraft, pairs ≤ min(plots of radar 1, plots of radar 2).
  std::map<std::pair<int, int>, int> n;
  for (const auto& p : sc.plots) n[{p.aircraft, p.radar}]++;
  std::int64_t bound = 0;
  for (std::size_t a = 0; a < sc.aircraft.size(); ++a) {
    const int ai = static_cast<int>(a);
    bound += std::min(n[{ai, 0}], n[{ai, 1}]);
  }
  EXPECT_LE(r.counters.pairs + r.counters.pairs_gated, bound);
  // …and almost every plot finds its partner (4 s scans, gap = 4 s).
  EXPECT_GT(r.counters.pairs, 0.95 * bound);
}

TEST(Pipeline, CorrectorInvertsTheModelOnceConverged) {
  test::TestScenario sc = test::PaperLike(false, 45);
  const RunResult r = RunPipeline(sc, sc.options);
  FlatProjection proj(sc.options.network.radars);
  int checked = 0;
  for (const auto& c : r.corrected) {
    if (c.plot.time_s < 240.0) continue;  // from the fifth block on
    const auto& ac = sc.aircraft[c.plot.aircraft];
    const Vec2 truth = ac.p0 + ac.v * c.plot.time_s;
    double R, az;
    proj.Measure(c.plot.radar, truth, kNaN, &R, &az);
    EXPECT_NEAR(c.range_corrected_m, R, 1e-3);
    EXPECT_NEAR(std::remainder(c.azimuth_corrected_rad - az, 2 * kPi), 0.0, 1e-9);
    EXPECT_NEAR((Vec2(c.x_m, c.y_m) - truth).norm(), 0.0, 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

// One noisy run as a smoke test (4σ: six terms, so a false alarm is ~4e-4);
// the statistics are the Monte Carlo test's job (tests/integration).
TEST(Pipeline, NoisyPaperScenarioWithinFourSigma) {
  test::TestScenario sc = test::PaperLike(true, 46, 50.0);
  const RunResult r = RunPipeline(sc, sc.options);
  const BlockReport& last = r.blocks.back();
  for (int radar = 0; radar < 2; ++radar) {
    const RadarEstimate& e = last.radars[radar];
    EXPECT_EQ(e.status, EstimateStatus::kValid);
    const Vec3 err = e.bias.vec() - sc.truth[radar].vec();
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(e.covariance(k, k))) << radar << "," << k;
  }
  // The crossing aircraft's delay, judged by its own σ (docs/design.md).
  const TransponderEstimate& t = r.transponders.back();
  EXPECT_GT(t.updates, 100);
  EXPECT_LT(std::abs(t.bias_m - 50.0), 4.0 * t.sigma_m) << t.bias_m << " ± " << t.sigma_m;
  EXPECT_LT(t.sigma_m, 20.0);
}

TEST(Pipeline, BadInputIsCountedAndDoesNotChangeTheEstimate) {
  test::TestScenario sc = test::PaperLike(true, 47);
  std::vector<Plot> dirty;
  std::size_t k = 0;
  for (const auto& p : sc.plots) {
    dirty.push_back(p);
    if (++k % 97 != 0) continue;
    Plot b = p;
    switch ((k / 97) % 6) {
      case 0: b.range_m = kNaN; break;
      case 1: b.azimuth_rad = std::numeric_limits<double>::infinity(); break;
      case 2: b.radar = 7; break;
      case 3: b.range_m = -5.0; break;
      case 4: b.azimuth_rad = 2 * kPi; break;
      case 5: b.time_s -= 50.0; break;  // backwards within its radar
    }
    dirty.push_back(b);
  }
  const RunResult clean = RunPipeline(sc, sc.options), d = RunPipeline(sc, sc.options, true, &dirty);
  const auto& rej = d.counters.rejected;
  EXPECT_GT(rej[static_cast<int>(Reject::kNotFinite)], 0);
  EXPECT_GT(rej[static_cast<int>(Reject::kUnknownRadar)], 0);
  EXPECT_GT(rej[static_cast<int>(Reject::kNegativeRange)], 0);
  EXPECT_GT(rej[static_cast<int>(Reject::kAzimuthOutOfRange)], 0);
  EXPECT_GT(rej[static_cast<int>(Reject::kTimeBackwards)], 0);
  EXPECT_EQ(d.counters.plots_rejected(), static_cast<std::int64_t>(dirty.size() - sc.plots.size()));
  ASSERT_EQ(clean.blocks.size(), d.blocks.size());
  for (std::size_t b = 0; b < clean.blocks.size(); ++b)
    for (int radar = 0; radar < 2; ++radar) {
      EXPECT_EQ(clean.blocks[b].radars[radar].bias.vec(), d.blocks[b].radars[radar].bias.vec());
      EXPECT_EQ(clean.blocks[b].radars[radar].covariance, d.blocks[b].radars[radar].covariance);
    }
}

TEST(Pipeline, OneAircraftIsUnobservableAndMovesNothing) {
  test::TestScenario sc;
  sc.options = test::TwoRadarOptions();
  sc.truth = {RadarBias{100.0, 3e-4, 7e-4}, RadarBias{-50.0, 1e-4, -5e-4}};
  sc.aircraft = {{Vec2(100000.0, 50000.0), Vec2(0.0, 1.0), 0.0}};  // nearly stationary
  sc.duration_s = 300.0;
  test::Generate(&sc, true, 5);
  const RunResult r = RunPipeline(sc, sc.options);
  ASSERT_FALSE(r.blocks.empty());
  for (const auto& b : r.blocks) {
    for (const auto& e : b.radars) {
      EXPECT_EQ(e.status, EstimateStatus::kNoEstimate);
      EXPECT_EQ(e.bias.vec(), Vec3::Zero());
    }
  }
  // Why: the guard (blocks_unobservable), or — since the cold start re-weights
  // the first block against its own solve — that ill-posed solve
  // refusing the block's pairs (pairs_gated).
  EXPECT_GT(r.counters.blocks_unobservable + r.counters.pairs_gated, 0);
  // …and its plots are still corrected (with zero) and forwarded.
  EXPECT_EQ(r.corrected.size(), sc.plots.size());
}

TEST(Pipeline, OwnVelocityEstimateWhenNoTrackFeed) {
  test::TestScenario sc = test::PaperLike(true, 48);
  const RunResult r = RunPipeline(sc, sc.options, /*tracks=*/false);
  // Until its own velocity filter has three plots an aircraft cannot be
  // extrapolated: those pairs are counted, not formed.
  EXPECT_GT(r.counters.pairs_no_velocity, 0);
  EXPECT_LT(r.counters.pairs_no_velocity, r.counters.pairs / 10);
  const BlockReport& last = r.blocks.back();
  for (int radar = 0; radar < 2; ++radar) {
    const RadarEstimate& e = last.radars[radar];
    const Vec3 err = e.bias.vec() - sc.truth[radar].vec();
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(e.covariance(k, k))) << radar << "," << k;
  }
}

TEST(Pipeline, BlocksFireOnDataTime) {
  test::TestScenario sc = test::PaperLike(true, 49);
  const RunResult r = RunPipeline(sc, sc.options);
  // 600 s of data, T = 60 s: blocks close at 60, 120, …, 540 and Finish()
  // closes the last partial one at the last plot's time.
  ASSERT_EQ(r.blocks.size(), 10u);
  for (std::size_t b = 0; b + 1 < r.blocks.size(); ++b) {
    EXPECT_EQ(r.blocks[b].block, static_cast<std::int64_t>(b));
    EXPECT_DOUBLE_EQ(r.blocks[b].time_s, 60.0 * (b + 1));
  }
}

}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// A tiny partial block at the end of a file (a few pairs) is no outage: the
// final status stays valid.
TEST(Pipeline, ShortLastBlockKeepsAValidStatus) {
  test::TestScenario sc = test::PaperLike(true, 50);
  sc.duration_s = 361.5;  // six full blocks and 1.5 s more
  test::Generate(&sc, true, 50);
  const RunResult r = RunPipeline(sc, sc.options);
  ASSERT_EQ(r.blocks.size(), 7u);
  EXPECT_LT(r.blocks.back().pairs, sc.options.estimation.min_pairs_per_block);
  for (const auto& e : r.blocks.back().radars) EXPECT_EQ(e.status, EstimateStatus::kValid);
}

}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// Plots without Mode C use the aircraft's last Mode C (≤ 60 s), else the
// configured default — and the corrected plot says which.
TEST(Pipeline, HeightFallbackIsFlagged) {
  test::TestScenario sc = test::PaperLike(true, 53);
  Pipeline p(sc.options);
  Plot a = sc.plots[0];
  a.flight_level = 300.0;
  Plot b = a;
  b.time_s += 4.0;
  b.flight_level = kNaN;
  Plot c = b;
  c.time_s += 120.0;  // its last Mode C is now too old
  Plot d = c;
  d.aircraft = kNoAircraft;  // no identity: nothing to fall back on
  d.time_s += 4.0;           // (not a duplicate of c)
  CorrectedPlot out;
  ASSERT_EQ(p.Process(a, &out), Reject::kNone);
  EXPECT_EQ(out.height_source, HeightSource::kModeC);
  ASSERT_EQ(p.Process(b, &out), Reject::kNone);
  EXPECT_EQ(out.height_source, HeightSource::kLastModeC);
  ASSERT_EQ(p.Process(c, &out), Reject::kNone);
  EXPECT_EQ(out.height_source, HeightSource::kDefault);
  ASSERT_EQ(p.Process(d, &out), Reject::kNone);
  EXPECT_EQ(out.height_source, HeightSource::kDefault);
  EXPECT_STREQ(ToString(HeightSource::kLastModeC), "last_mode_c");
}

}  // namespace
}  // namespace ssrbias

// The pipeline in network mode (scheme 4, coupling network vs pair) on the
// four-radar scenario of test_network.hpp.
namespace ssrbias {
namespace {

using test::FourRadar;

// With two radars a plot group is a measurement pair and the joint filter is
// the paper's coupled six-state filter: the two couplings give one result.
TEST(NetworkCoupling, EqualsThePairFilterWithTwoRadars) {
  const test::TestScenario sc = test::PaperLike(true, 46, 50.0, 20.0);
  PipelineOptions net = sc.options, pair = sc.options;
  net.estimation.coupling = Coupling::kNetwork;
  pair.estimation.coupling = Coupling::kPair;
  // The identity is that of the least-squares filters: the robust loss
  // weighs each innovation against a different prediction in the
  // two (the network's gate terms are its radars' marginals), and the jump
  // detection has no pair-filter counterpart.
  net.estimation.robust_loss = EstimationOptions::RobustLoss::kNone;
  pair.estimation.robust_loss = EstimationOptions::RobustLoss::kNone;
  net.estimation.jump_detection = false;
  const RunResult a = RunPipeline(sc, net), b = RunPipeline(sc, pair);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  EXPECT_EQ(a.counters.pairs, b.counters.pairs);
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    for (int r = 0; r < 2; ++r) {
      const RadarEstimate &x = a.blocks[k].radars[r], &y = b.blocks[k].radars[r];
      EXPECT_EQ(x.status, y.status);
      const Vec3 sd = y.covariance.diagonal().cwiseSqrt();
      for (int t = 0; t < 3; ++t) {
        EXPECT_NEAR(x.bias.vec()[t], y.bias.vec()[t], 1e-6 * sd[t]) << "block " << k << " radar " << r;
        EXPECT_NEAR(x.covariance(t, t), y.covariance(t, t), 1e-6 * y.covariance(t, t));
      }
    }
  }
}

// Every scheme, every coupling and pair selection reaches the truth on
// noiseless data (differential estimation, end of §4.3).
struct Variant {
  const char* name;
  int scheme;
  Coupling coupling;
  PairSelection pairs;
  Combination combination;
};

class NoiselessNetwork : public ::testing::TestWithParam<Variant> {};

TEST_P(NoiselessNetwork, RecoversAllTwelveBiases) {
  const test::TestScenario sc = FourRadar(false, 3, 12, 0.0);  // delays would be shrunk by their prior
  PipelineOptions o = sc.options;
  o.estimation.scheme = GetParam().scheme;
  o.estimation.coupling = GetParam().coupling;
  o.estimation.pairs = GetParam().pairs;
  o.estimation.combination = GetParam().combination;
  const RunResult r = RunPipeline(sc, o);
  ASSERT_GE(r.blocks.size(), 4u);
  const BlockReport& last = r.blocks.back();
  for (int radar = 0; radar < 4; ++radar) {
    EXPECT_EQ(last.radars[radar].status, EstimateStatus::kValid) << radar;
    EXPECT_LT(RelErr(last.radars[radar].bias, sc.truth[radar]), 1e-5) << "radar " << radar;
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, NoiselessNetwork,
    ::testing::Values(Variant{"s1", 1, Coupling::kAuto, PairSelection::kAll, Combination::kBayes},
                      Variant{"s2", 2, Coupling::kAuto, PairSelection::kAll, Combination::kBayes},
                      Variant{"s3", 3, Coupling::kAuto, PairSelection::kAll, Combination::kBayes},
                      Variant{"s3_mean", 3, Coupling::kAuto, PairSelection::kAll, Combination::kMean},
                      Variant{"s4_pair", 4, Coupling::kPair, PairSelection::kAll, Combination::kBayes},
                      Variant{"s4_network", 4, Coupling::kNetwork, PairSelection::kAll, Combination::kBayes},
                      Variant{"s4_disjoint", 4, Coupling::kAuto, PairSelection::kDisjoint, Combination::kBayes},
                      Variant{"s4_adjacent", 4, Coupling::kAuto, PairSelection::kAdjacent, Combination::kBayes},
                      Variant{"s2_adjacent", 2, Coupling::kAuto, PairSelection::kAdjacent, Combination::kMean}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// ---- The ADS-B stage switch (AdsbOptions::enabled) -------------
// Plots carry Mode S addresses; the run feeds `reports` by time, up to 1 s
// ahead of the plots (as the offline replay reads them ahead).
struct AdsbRun {
  RunResult r;
  AdsbCounters adsb;
};
AdsbRun RunWithAdsb(const std::vector<Plot>& plots, const std::vector<AdsbReport>& reports, const PipelineOptions& o,
                    int* refused_off = nullptr) {
  Pipeline p(o);
  AdsbRun out;
  std::size_t k = 0;
  for (const Plot& pl : plots) {
    for (; k < reports.size() && reports[k].time_s <= pl.time_s + 1.0; ++k)
      if (p.OnAdsb(reports[k]) == AdsbTracks::Add::kOff && refused_off) ++*refused_off;
    CorrectedPlot c;
    if (p.Process(pl, &c) == Reject::kNone) out.r.corrected.push_back(c);
    for (auto& b : p.TakeReports()) out.r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) out.r.blocks.push_back(std::move(b));
  p.JudgeAdsb();
  out.r.counters = p.counters();
  out.adsb = p.adsb().counters();
  return out;
}

// Bit for bit: every corrected plot, every block's estimates and covariances.
void ExpectSameRun(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.corrected.size(), b.corrected.size());
  for (std::size_t i = 0; i < a.corrected.size(); ++i) {
    ASSERT_EQ(a.corrected[i].x_m, b.corrected[i].x_m) << i;
    ASSERT_EQ(a.corrected[i].y_m, b.corrected[i].y_m) << i;
    ASSERT_EQ(a.corrected[i].range_corrected_m, b.corrected[i].range_corrected_m) << i;
    ASSERT_EQ(a.corrected[i].status, b.corrected[i].status) << i;
  }
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k)
    for (std::size_t r = 0; r < a.blocks[k].radars.size(); ++r) {
      const RadarEstimate &x = a.blocks[k].radars[r], &y = b.blocks[k].radars[r];
      ASSERT_EQ(x.status, y.status) << "block " << k << " radar " << r;
      for (int i = 0; i < 3; ++i) {
        ASSERT_EQ(x.bias.vec()[i], y.bias.vec()[i]) << "block " << k << " radar " << r;
        for (int j = 0; j < 3; ++j) ASSERT_EQ(x.covariance(i, j), y.covariance(i, j)) << "block " << k;
      }
    }
  EXPECT_EQ(a.counters.plots_accepted, b.counters.plots_accepted);
  EXPECT_EQ(a.counters.pairs, b.counters.pairs);
  EXPECT_EQ(a.counters.pairs_manoeuvre, b.counters.pairs_manoeuvre);
  EXPECT_EQ(a.counters.plots_kinematic_outlier, b.counters.plots_kinematic_outlier);
}

struct AdsbSwitchData {
  test::TestScenario sc;
  std::vector<Plot> plots;  ///< with Mode S addresses
  std::vector<AdsbReport> reports;
  PipelineOptions options;  ///< scheme 4, coupling network, own kinematics (no tracks)
};
AdsbSwitchData MakeAdsbSwitchData() {
  AdsbSwitchData d;
  d.sc = FourRadar(true, 7);
  d.plots = d.sc.plots;
  for (Plot& p : d.plots) p.mode_s = 0x400000u + static_cast<std::uint32_t>(p.aircraft);
  for (double t = 0.0; t < d.sc.duration_s; t += 1.0)
    for (std::size_t a = 0; a < d.sc.aircraft.size(); ++a) {
      AdsbReport r;
      r.time_s = t;
      r.address = 0x400000u + static_cast<std::uint32_t>(a);
      r.p = d.sc.aircraft[a].p0 + d.sc.aircraft[a].v * t;
      r.nacp = 10;
      d.reports.push_back(r);
    }
  d.options = d.sc.options;
  d.options.estimation.scheme = 4;
  d.options.estimation.coupling = Coupling::kNetwork;
  return d;
}

// On with no report is the same run as off: the stage holds every plot's
// address and queues it for a report that never comes, and none of that may
// change a result.
TEST(AdsbStageSwitch, OnWithoutReportsEqualsOff) {
  const AdsbSwitchData d = MakeAdsbSwitchData();
  PipelineOptions on = d.options, off = d.options;
  on.adsb.enabled = true;
  off.adsb.enabled = false;
  const AdsbRun a = RunWithAdsb(d.plots, {}, on), b = RunWithAdsb(d.plots, {}, off);
  ASSERT_GE(a.r.blocks.size(), 4u);
  ASSERT_GT(a.r.counters.pairs, 1000);
  ExpectSameRun(a.r, b.r);
  EXPECT_EQ(a.adsb.reports + a.adsb.reports_refused + a.adsb.members, 0);
}

// Off, reports are refused (AdsbTracks::Add::kOff, counted) and the run is
// the one without them; on, the same reports join the filter and change the
// estimates — so the switch is what keeps them out.
TEST(AdsbStageSwitch, OffRefusesReportsAndOnUsesThem) {
  const AdsbSwitchData d = MakeAdsbSwitchData();
  PipelineOptions on = d.options, off = d.options;
  off.adsb.enabled = false;
  int refused_off = 0;
  const AdsbRun none = RunWithAdsb(d.plots, {}, off);
  const AdsbRun offr = RunWithAdsb(d.plots, d.reports, off, &refused_off);
  EXPECT_EQ(refused_off, static_cast<int>(d.reports.size()));
  EXPECT_EQ(offr.adsb.reports, 0);
  EXPECT_EQ(offr.adsb.reports_refused, static_cast<std::int64_t>(d.reports.size()));
  EXPECT_EQ(offr.adsb.members + offr.adsb.probation, 0);
  ExpectSameRun(none.r, offr.r);
  const AdsbRun onr = RunWithAdsb(d.plots, d.reports, on);
  EXPECT_EQ(onr.adsb.reports, static_cast<std::int64_t>(d.reports.size()));
  EXPECT_GT(onr.adsb.members, 100);
  ASSERT_EQ(onr.r.blocks.size(), none.r.blocks.size());
  EXPECT_NE(onr.r.blocks.back().radars[0].bias.range_bias_m, none.r.blocks.back().radars[0].bias.range_bias_m);
}

}  // namespace
}  // namespace ssrbias
