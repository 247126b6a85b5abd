// Radar networks (paper §5–§6): the network coupling of scheme 4, the four
// schemes, pair selection, fixed transponders, outages — on small
// deterministic scenarios (test_scenario.hpp); the statistics are the Monte
// Carlo tests' job (tests/montecarlo/network_montecarlo_test.cpp).
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

namespace ssrbias {
namespace {

// Four radars on a 200 km square, `n` aircraft over it, delays N(0, σ_b).
test::TestScenario FourRadar(bool noise, std::uint64_t seed, int n = 12, double delay_sigma_m = 20.0) {
  test::TestScenario sc;
  RadarSite s;
  s.sigma_range_m = 30.0;
  s.sigma_azimuth_rad = 0.05 * kDegToRad;
  const double xy[4][2] = {{-100000, -100000}, {100000, -100000}, {100000, 100000}, {-100000, 100000}};
  const double scan[4] = {4.0, 4.5, 4.0, 5.0};
  for (int r = 0; r < 4; ++r) {
    s.id = std::string(1, 'R') += std::to_string(r + 1);
    s.x_m = xy[r][0];
    s.y_m = xy[r][1];
    s.scan_period_s = scan[r];
    sc.options.network.radars.push_back(s);
  }
  const double K = 1.0 / 474000.0;
  sc.truth = {RadarBias{100.0, 150 * K, 0.04 * kDegToRad}, RadarBias{-60.0, 100 * K, -0.03 * kDegToRad},
              RadarBias{40.0, -50 * K, 0.02 * kDegToRad}, RadarBias{-20.0, 70 * K, -0.05 * kDegToRad}};
  std::mt19937_64 rng(seed * 31 + 5);
  std::uniform_real_distribution<double> ux(-250000.0, 250000.0), uh(0, 2 * kPi), us(120.0, 250.0);
  std::normal_distribution<double> nb(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const double h = uh(rng), v = us(rng);
    sc.aircraft.push_back({Vec2(ux(rng), ux(rng)), Vec2(v * std::sin(h), v * std::cos(h)), delay_sigma_m * nb(rng)});
  }
  test::Generate(&sc, noise, seed);
  return sc;
}

struct RunResult {
  std::vector<BlockReport> blocks;
  Counters counters;
};

RunResult RunPipeline(const test::TestScenario& sc, const PipelineOptions& o) {
  Pipeline p(o);
  RunResult r;
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  return r;
}

double RelErr(const RadarBias& e, const RadarBias& t) {
  return std::max({std::abs(e.range_bias_m - t.range_bias_m) / std::abs(t.range_bias_m),
                   std::abs(e.range_gain - t.range_gain) / std::abs(t.range_gain),
                   std::abs(e.azimuth_bias_rad - t.azimuth_bias_rad) / std::abs(t.azimuth_bias_rad)});
}

// With two radars a plot group is a measurement pair and the joint filter is
// the paper's coupled six-state filter: the two couplings give one result.
TEST(NetworkCoupling, EqualsThePairFilterWithTwoRadars) {
  const test::TestScenario sc = test::PaperLike(true, 46, 50.0, 20.0);
  PipelineOptions net = sc.options, pair = sc.options;
  net.estimation.coupling = Coupling::kNetwork;
  pair.estimation.coupling = Coupling::kPair;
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

// Paper §6: "the first method is totally equivalent to the second one". The
// pairs of a radar are all linearised at that radar's correction, so
// combining totals (lin + δ) or differential corrections δ is the same
// algebra; with drift (process noise) and both combination rules.
class SchemeOneAndTwo : public ::testing::TestWithParam<Combination> {};

TEST_P(SchemeOneAndTwo, GiveTheSameEstimates) {
  const test::TestScenario sc = FourRadar(true, 11);
  PipelineOptions o = sc.options;
  o.estimation.combination = GetParam();
  o.estimation.process_noise_range_bias_m = 0.2;
  o.estimation.process_noise_azimuth_deg = 1e-4;
  PipelineOptions o1 = o, o2 = o;
  o1.estimation.scheme = 1;
  o2.estimation.scheme = 2;
  const RunResult a = RunPipeline(sc, o1), b = RunPipeline(sc, o2);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  ASSERT_GE(a.blocks.size(), 9u);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    for (int r = 0; r < 4; ++r) {
      const RadarEstimate &x = a.blocks[k].radars[r], &y = b.blocks[k].radars[r];
      ASSERT_EQ(x.status, y.status);
      if (y.status == EstimateStatus::kNoEstimate) continue;
      for (int t = 0; t < 3; ++t) {
        const double scale = std::abs(y.bias.vec()[t]) + std::sqrt(y.covariance(t, t));
        worst = std::max(worst, std::abs(x.bias.vec()[t] - y.bias.vec()[t]) / scale);
        worst = std::max(worst, std::abs(x.covariance(t, t) - y.covariance(t, t)) / y.covariance(t, t));
      }
    }
  }
  std::printf("scheme 1 vs 2 (%s): largest relative difference %.2e\n", ToString(GetParam()), worst);
  EXPECT_LT(worst, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Rules, SchemeOneAndTwo, ::testing::Values(Combination::kBayes, Combination::kMean),
                         [](const auto& i) { return std::string(ToString(i.param)); });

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

// Paper §5: the three generalisations form N(N−1)/2, N/2 and (N/2..N) pairs.
TEST(PairSelection, AllDisjointAdjacent) {
  const test::TestScenario sc = FourRadar(true, 4);
  auto pairs_with_data = [&](PairSelection sel) {
    PipelineOptions o = sc.options;
    o.estimation.pairs = sel;
    const RunResult r = RunPipeline(sc, o);
    int n = 0;
    for (const auto& p : r.blocks.front().pair_reports) n += p.pairs > 0 ? 1 : 0;
    return std::make_pair(static_cast<int>(r.blocks.front().pair_reports.size()), n);
  };
  EXPECT_EQ(pairs_with_data(PairSelection::kAll), std::make_pair(6, 6));
  EXPECT_EQ(pairs_with_data(PairSelection::kDisjoint), std::make_pair(2, 2));
  const auto adj = pairs_with_data(PairSelection::kAdjacent);
  EXPECT_GE(adj.first, 2);
  EXPECT_LE(adj.first, 4);
}

// A pair whose radars share no coverage forms no pair; a pair without enough
// measurement pairs is refused by the observability guard.
TEST(PairSelection, PairsNeedOverlapAndEnoughMeasurementPairs) {
  test::TestScenario sc = FourRadar(true, 5, 4);
  sc.options.network.radars[3].x_m = 2.0e6;  // far away: no common coverage with anyone
  sc.options.estimation.min_pairs_per_block = 100000;
  for (Coupling c : {Coupling::kPair, Coupling::kNetwork}) {
    PipelineOptions o = sc.options;
    o.estimation.coupling = c;
    const RunResult r = RunPipeline(sc, o);
    EXPECT_EQ(r.blocks.front().pair_reports.size(), 3u);  // only pairs among R1..R3
    for (const auto& b : r.blocks)
      for (const auto& e : b.radars) EXPECT_EQ(e.status, EstimateStatus::kNoEstimate);
    EXPECT_GT(r.counters.blocks_unobservable, 0);
  }
}

// A plot group's information, flushed in two parts (as when a block fires
// in the middle of the group), equals the dense generalised least squares of
// the whole group with its unknown position eliminated (the closed form of
// network_cramer_rao.hpp): each plot is counted once, whatever the number of
// radars and wherever the block boundary falls.
TEST(PlotGroup, FlushedInPartsCarriesTheGroupInformation) {
  const test::TestScenario sc = FourRadar(false, 6);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(30000.0, -20000.0), v(150.0, -90.0);
  const double times[4] = {0.0, 1.3, 2.1, 3.7};
  const double q_per_s2 = 4.0;  // extrapolation variance per s²
  std::array<Linearised, 4> L;
  Eigen::VectorXd y(8);
  for (int k = 0; k < 4; ++k) {
    double R, A;
    proj.Measure(k, p + v * times[k], kNaN, &R, &A);
    L[k] = Linearise(proj, sc.options.network.radars[k], k, R + 7.0 * k, A, kNaN, RadarBias{}, 0.0);
    y.segment<2>(2 * k) = L[k].g - v * times[k];
  }
  NetworkBlock block(4);
  block.EnsureSlots(1);
  PlotGroup g;
  for (int k = 0; k < 4; ++k) {
    g.Add(k, L[k], -v * times[k], q_per_s2 * times[k] * times[k]);
    if (k == 1) g.Flush(0, 0, &block);  // a block fires after the second plot
  }
  g.Flush(2, 0, &block);
  block.Complete();
  EXPECT_EQ(block.count(0), 3);
  EXPECT_EQ(block.count(3), 1);
  // Dense: y = E x₀ + A θ + n, θ = (12 biases, delay), GLS with x₀ eliminated.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 13), C = Eigen::MatrixXd::Zero(8, 8), E(8, 2);
  for (int k = 0; k < 4; ++k) {
    A.block<2, 3>(2 * k, 3 * k) = L[k].J;
    A.block<2, 1>(2 * k, 12) = L[k].jb;
    C.block<2, 2>(2 * k, 2 * k) = L[k].Rn + q_per_s2 * times[k] * times[k] * Mat2::Identity();
    E.block<2, 2>(2 * k, 0) = Mat2::Identity();
  }
  const Eigen::MatrixXd Ci = C.inverse();
  const Eigen::MatrixXd G = Ci - Ci * E * (E.transpose() * Ci * E).inverse() * E.transpose() * Ci;
  const Eigen::MatrixXd F = A.transpose() * G * A;
  const Eigen::VectorXd e = A.transpose() * G * y;
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b) {
      const double scale = std::sqrt(F(a, a) * F(b, b));
      EXPECT_NEAR(block.Lrr(a, b), F(a, b), 1e-9 * scale) << a << "," << b;
    }
    EXPECT_NEAR(block.er[a], e[a], 1e-8 * std::sqrt(F(a, a) * (y.transpose() * G * y)(0, 0)));
    const double sb = std::sqrt(F(a, a) * F(12, 12));
    EXPECT_NEAR(block.slots[0].lrb.v[block.slots[0].lrb.Find(a / 3)][a % 3], F(a, 12), 1e-9 * sb);
  }
  EXPECT_NEAR(block.slots[0].lbb, F(12, 12), 1e-9 * F(12, 12));
}

// The estimator's reported covariance and the independently computed network
// bound agree on noiseless data (same groups, no gate at work).
TEST(NetworkCramerRao, MatchesTheFilterCovariance) {
  const test::TestScenario sc = FourRadar(false, 7);
  PipelineOptions o = sc.options;
  o.estimation.manoeuvre_sigma_mps2 = 0.0;
  Pipeline p(o);
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
  }
  p.Finish();
  const CramerRaoResult crb = NetworkCramerRaoBound(o, sc.truth, sc.plots, sc.tracks);
  ASSERT_TRUE(crb.ok());
  for (int r = 0; r < 4; ++r)
    for (int t = 0; t < 3; ++t) {
      const double est = p.radar_estimate(r).covariance(t, t), bound = crb.covariance(3 * r + t, 3 * r + t);
      EXPECT_NEAR(std::sqrt(est / bound), 1.0, 0.02) << "radar " << r << " term " << t;
    }
}

// Fixed transponders: R3 sees no traffic, only site monitors.
test::TestScenario WithMonitors(int monitors, std::uint64_t seed) {
  test::TestScenario sc = FourRadar(true, seed, 10, 0.0);
  sc.options.network.radars.resize(3);
  sc.truth.resize(3);
  RadarSite& r3 = sc.options.network.radars[2];
  r3.x_m = 900000.0;  // alone, far east
  r3.y_m = 0.0;
  r3.max_range_m = 200000.0;
  const Vec2 site(r3.x_m, r3.y_m);
  const Vec2 where[2] = {Vec2(30000.0, 10000.0), Vec2(-70000.0, -40000.0)};
  for (int f = 0; f < monitors; ++f) {
    FixedTransponderSite ft;
    ft.id = std::string("FT") += std::to_string(f + 1);
    ft.identity = std::string("mode_s:3CFF0") += std::to_string(f + 1);
    ft.x_m = site.x() + where[f].x();
    ft.y_m = site.y() + where[f].y();
    ft.sigma_delay_m = 1.0;
    sc.options.network.fixed_transponders.push_back(ft);
    sc.aircraft.push_back({Vec2(ft.x_m, ft.y_m), Vec2::Zero(), 0.0});
  }
  test::Generate(&sc, true, seed);
  return sc;
}

RunResult RunWithIdentities(const test::TestScenario& sc, const PipelineOptions& o) {
  Pipeline p(o);
  // Aircraft indices as the plots carry them; the monitors' identities last.
  const int n_traffic = static_cast<int>(sc.aircraft.size() - o.network.fixed_transponders.size());
  for (int a = 0; a < n_traffic; ++a) p.aircraft().Intern(std::string("track:") += std::to_string(1000 + a));
  for (const auto& ft : o.network.fixed_transponders) p.aircraft().Intern(ft.identity);
  RunResult r;
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  return r;
}

class FixedTransponders : public ::testing::TestWithParam<FixedTransponderMode> {};

// Paper end of §4: "if only one transponder is used, it is impossible to
// discriminate between ΔR and K". Detected, and published with K = 0 ± σ_K:
// ΔR then carries the range offset at the monitor, with σ ≈ ρ·σ_K.
TEST_P(FixedTransponders, OneMonitorConstrainsTheRangeGain) {
  const test::TestScenario sc = WithMonitors(1, 21);
  PipelineOptions o = sc.options;
  o.estimation.fixed_transponder_mode = GetParam();
  const RunResult r = RunWithIdentities(sc, o);
  EXPECT_GT(r.counters.fixed_transponder_plots, 100);
  const BlockReport& last = r.blocks.back();
  const RadarEstimate& e = last.radars[2];
  ASSERT_EQ(e.status, EstimateStatus::kValid);
  EXPECT_TRUE(last.radar_reports[2].range_gain_constrained);
  const double sk = o.estimation.fixed_transponder_range_gain_sigma;
  EXPECT_LT(std::abs(e.bias.range_gain), 3.0 * sk);
  EXPECT_LT(std::sqrt(e.covariance(1, 1)), 1.01 * sk);
  // What is observed is ΔR + K·ρ at the monitor's range ρ, and Δθ.
  const auto& ft = o.network.fixed_transponders[0];
  const RadarSite& s = o.network.radars[2];
  const double rho = std::hypot(ft.x_m - s.x_m, ft.y_m - s.y_m);
  const RadarBias& t = sc.truth[2];
  const double seen = e.bias.range_bias_m + e.bias.range_gain * rho, truth = t.range_bias_m + t.range_gain * rho;
  EXPECT_LT(std::abs(seen - truth), 10.0);
  EXPECT_LT(std::abs(e.bias.azimuth_bias_rad - t.azimuth_bias_rad), 4.0 * std::sqrt(e.covariance(2, 2)));
  EXPECT_GT(std::sqrt(e.covariance(0, 0)), 0.5 * rho * sk);  // honest: K's uncertainty is in ΔR's σ
  // The traffic radars are not constrained.
  EXPECT_FALSE(last.radar_reports[0].range_gain_constrained);
}

TEST_P(FixedTransponders, TwoMonitorsSeparateRangeBiasAndGain) {
  const test::TestScenario sc = WithMonitors(2, 22);
  PipelineOptions o = sc.options;
  o.estimation.fixed_transponder_mode = GetParam();
  const RunResult r = RunWithIdentities(sc, o);
  const BlockReport& last = r.blocks.back();
  const RadarEstimate& e = last.radars[2];
  ASSERT_EQ(e.status, EstimateStatus::kValid);
  EXPECT_FALSE(last.radar_reports[2].range_gain_constrained);
  const Vec3 err = e.bias.vec() - sc.truth[2].vec();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(e.covariance(k, k))) << k;
}

INSTANTIATE_TEST_SUITE_P(Modes, FixedTransponders,
                         ::testing::Values(FixedTransponderMode::kCentralised, FixedTransponderMode::kDistributed),
                         [](const auto& i) { return std::string(ToString(i.param)); });

// A radar that goes silent keeps its estimate, its σ grows (process noise)
// and its status says so; when it comes back it is valid again.
TEST(Outage, StaleWithGrowingSigmaThenValidAgain) {
  test::TestScenario sc = FourRadar(true, 8);
  sc.duration_s = 1200.0;
  test::Generate(&sc, true, 8);
  std::vector<Plot> plots;
  for (const auto& p : sc.plots)
    if (!(p.radar == 2 && p.time_s >= 350.0 && p.time_s < 780.0)) plots.push_back(p);
  sc.plots = plots;
  for (Coupling c : {Coupling::kNetwork, Coupling::kPair}) {
    PipelineOptions o = sc.options;
    o.estimation.coupling = c;
    o.estimation.process_noise_range_bias_m = 0.3;
    o.estimation.process_noise_azimuth_deg = 1.5e-4;
    o.estimation.stale_after_blocks = 3;
    const RunResult r = RunPipeline(sc, o);
    ASSERT_EQ(r.blocks.size(), 20u);
    const RadarEstimate& before = r.blocks[5].radars[2];  // block closing at 360 s
    EXPECT_EQ(before.status, EstimateStatus::kValid);
    EXPECT_EQ(r.blocks[6].radars[2].status, EstimateStatus::kUnobservable);
    EXPECT_EQ(r.blocks[8].radars[2].status, EstimateStatus::kStale);
    for (int k = 7; k <= 12; ++k) {
      const RadarEstimate &e = r.blocks[k].radars[2], &p = r.blocks[k - 1].radars[2];
      if (k >= 8) {
        EXPECT_EQ(e.status, EstimateStatus::kStale) << k;
      }
      EXPECT_EQ(e.bias.vec(), r.blocks[k].radars[2].bias.vec());
      EXPECT_GT(e.covariance(0, 0), p.covariance(0, 0)) << k;  // σ_ΔR grows
      EXPECT_GT(e.covariance(2, 2), p.covariance(2, 2)) << k;  // σ_Δθ grows
    }
    const RadarEstimate& back = r.blocks[14].radars[2];
    EXPECT_EQ(back.status, EstimateStatus::kValid);
    EXPECT_LT(back.covariance(2, 2), 0.5 * r.blocks[12].radars[2].covariance(2, 2));
    const RadarEstimate& last = r.blocks.back().radars[2];
    const Vec3 err = last.bias.vec() - sc.truth[2].vec();
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(last.covariance(k, k))) << k;
  }
}

// Network filter mechanics: slots marginalised exactly, the prediction grows
// the radars' covariance by Q·dt.
TEST(NetworkFilter, RemovingASlotKeepsTheRadarMarginal) {
  NetworkFilter f(2, Vec3(1e-6, 1e2, 1e2));
  const int s0 = f.AddSlot(1.0 / 900.0), s1 = f.AddSlot(1.0 / 900.0);
  NetworkBlock b(2);
  b.EnsureSlots(2);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 200; ++k) {
    NetSample s;
    s.m = 2;
    s.radar = {0, 1};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 3; ++j) {
        s.H[0](i, j) = n01(rng) * (j == 1 ? 1e5 : (j == 2 ? 1e5 : 1.0));
        s.H[1](i, j) = n01(rng) * (j == 1 ? 1e5 : (j == 2 ? 1e5 : 1.0));
      }
    s.h = Vec2(n01(rng), n01(rng));
    s.z = Vec2(n01(rng), n01(rng)) * 30.0;
    s.R = Mat2::Identity() * 900.0;
    s.slot = k % 2 == 0 ? s0 : s1;
    ASSERT_TRUE(b.Add(s));
  }
  b.Complete();
  f.Update(b, Eigen::VectorXd::Zero(6));
  const Eigen::MatrixXd P = f.P();
  f.RemoveSlot(s0);
  f.Predict(Vec3::Zero(), 60.0);  // no-op
  NetworkBlock empty(2);
  f.Update(empty, f.x());  // refreshes S and P
  EXPECT_LT((f.P() - P).norm(), 1e-9 * P.norm());
  const Eigen::MatrixXd P1 = f.P();
  f.Predict(Vec3(4.0, 1e-12, 1e-10), 60.0);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(f.P()(3 * r, 3 * r), P1(3 * r, 3 * r) + 240.0, 1e-6 * P1(3 * r, 3 * r));
    EXPECT_NEAR(f.P()(3 * r + 2, 3 * r + 2), P1(3 * r + 2, 3 * r + 2) + 6e-9, 1e-3 * 6e-9);
  }
}

TEST(FixedTransponderRule, ConstraintConditionsOnZeroGain) {
  Vec3 x(110.0, 2e-4, 1e-3);
  Mat3 P;
  P << 2.5e9, -5e3, 0.0, -5e3, 1e-2, 0.0, 0.0, 0.0, 1e-8;  // ΔR and K anticorrelated: ΔR + ρK known
  ConstrainRangeGain(1e-4, &x, &P);
  EXPECT_NEAR(x[kRangeGain], 2e-4 * 1e-8 / (1e-2 + 1e-8), 1e-12);
  EXPECT_LT(P(1, 1), 1e-8);
  EXPECT_NEAR(P(2, 2), 1e-8, 1e-20);
  EXPECT_LT(ScaledConditionNumber3(Mat3::Identity()), 1.0 + 1e-12);
  Mat3 singular = Mat3::Zero();
  singular(0, 0) = 1.0;
  EXPECT_FALSE(ScaledConditionNumber3(singular) < 1e300);
}

}  // namespace
}  // namespace ssrbias
