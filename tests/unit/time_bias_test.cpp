// Time-stamp bias (estimation.time_bias, docs/design.md "Time-stamp bias"): a plot
// stamped t_m = t + Δt shows the aircraft where it was at t_m − Δt; the
// network filter's fourth per-radar term, with Jacobian column −v.
//  - the column against finite differences of the measured plot position
//    (through the projection) and of a group's information vector;
//  - a plot group's time rows equal the dense GLS with the column;
//  - noiseless recovery of the relative time biases and the 12 other terms;
//    the same data with time_bias off is biased;
//  - the Cramér–Rao bound: the network-common time bias carries only its
//    prior (not observable from radar pairs);
//  - the filter's checkpoint round trip, and a 3-term state refused.
#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/network_filter_bank.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>

namespace ssrbias {
namespace {

using test::FourRadar;

const double kTimeBias[4] = {0.040, -0.025, 0.0, 0.010};

// The scenario's plots stamped t + Δt_r (the test generator measures at t).
test::TestScenario WithTimeBias(test::TestScenario sc, const double* dt) {
  for (Plot& p : sc.plots) p.time_s += dt[p.radar];
  std::stable_sort(sc.plots.begin(), sc.plots.end(), [](const Plot& x, const Plot& y) { return x.time_s < y.time_s; });
  for (std::size_t i = 0; i < sc.plots.size(); ++i) sc.plots[i].seq = i;
  return sc;
}

// ∂g/∂Δt of the measured plot's plane position at a fixed stamp t_m: the
// plot shows p(t_m − Δt), so the derivative is −v (central differences
// through the radar measurement and Linearise's correction).
TEST(TimeBias, JacobianColumnAgainstFiniteDifferences) {
  const test::TestScenario sc = FourRadar(false, 3);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p0(40000.0, -15000.0), v(170.0, -110.0);
  const double tm = 12.0, dt0 = 0.03, h = 1e-3;
  for (int r = 0; r < 4; ++r) {
    auto g = [&](double dt) {
      double R, A;
      proj.Measure(r, p0 + v * (tm - dt), kNaN, &R, &A);
      return Linearise(proj, sc.options.network.radars[r], r, R, A, kNaN, RadarBias{}, 0.0).g;
    };
    const Vec2 fd = (g(dt0 + h) - g(dt0 - h)) / (2.0 * h);
    const Vec2 column = -v;
    EXPECT_NEAR(fd.x(), column.x(), 1e-4 * v.norm()) << "radar " << r;
    EXPECT_NEAR(fd.y(), column.y(), 1e-4 * v.norm()) << "radar " << r;
  }
}

// A group of four plots, each extrapolated from its corrected time with
// shift v·(t₀ − t_k) + v·(Δt̂_k − Δt̂_0) as the bank does: its information
// vector moves with the linearisation point Δt̂ by −F·δ (differential
// estimation) — the finite-difference check of the time column inside the
// group — and its time rows equal the dense GLS with A_k = [J_k  −v  j_b].
TEST(TimeBias, GroupTimeRowsEqualTheDenseLeastSquares) {
  const test::TestScenario sc = FourRadar(false, 6);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(30000.0, -20000.0), v(150.0, -90.0);
  const double times[4] = {0.0, 1.3, 2.1, 3.7};
  const double q_per_s2 = 4.0;
  std::array<Linearised, 4> L;
  for (int k = 0; k < 4; ++k) {
    double R, A;
    proj.Measure(k, p + v * (times[k] - kTimeBias[k]), kNaN, &R, &A);  // stamped times[k]
    L[k] = Linearise(proj, sc.options.network.radars[k], k, R + 7.0 * k, A, kNaN, RadarBias{}, 0.0);
  }
  auto flush = [&](const Eigen::Vector4d& tlin, NetworkBlock* block) {
    block->EnsureSlots(1);
    PlotGroup g;
    for (int k = 0; k < 4; ++k) {
      g.Add(k, L[k], -v * times[k] + v * (tlin[k] - tlin[0]), q_per_s2 * times[k] * times[k]);
      g.SetTimeColumn(k, -v);
      if (k == 1) g.Flush(0, 0, block);  // a block fires after the second plot
    }
    g.Flush(2, 0, block);
    block->Complete();
  };
  NetworkBlock b0(4, true);
  const Eigen::Vector4d lin0(0.01, -0.02, 0.005, 0.0);
  flush(lin0, &b0);
  // Dense: θ = (12 biases, 4 time biases, delay).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 17), C = Eigen::MatrixXd::Zero(8, 8), E(8, 2);
  for (int k = 0; k < 4; ++k) {
    A.block<2, 3>(2 * k, 3 * k) = L[k].J;
    A.block<2, 1>(2 * k, 12 + k) = -v;
    A.block<2, 1>(2 * k, 16) = L[k].jb;
    C.block<2, 2>(2 * k, 2 * k) = L[k].Rn + q_per_s2 * times[k] * times[k] * Mat2::Identity();
    E.block<2, 2>(2 * k, 0) = Mat2::Identity();
  }
  const Eigen::MatrixXd Ci = C.inverse();
  const Eigen::MatrixXd G = Ci - Ci * E * (E.transpose() * Ci * E).inverse() * E.transpose() * Ci;
  const Eigen::MatrixXd F = A.transpose() * G * A;
  Eigen::VectorXd y(8);
  for (int k = 0; k < 4; ++k) y.segment<2>(2 * k) = L[k].g - v * times[k] + v * (lin0[k] - lin0[0]);
  const Eigen::VectorXd e = A.transpose() * G * y;
  for (int a = 0; a < 16; ++a) {
    for (int b = 0; b < 16; ++b) {
      const double scale = std::sqrt(F(a, a) * F(b, b));
      EXPECT_NEAR(b0.Lrr(a, b), F(a, b), 1e-9 * scale) << a << "," << b;
    }
    EXPECT_NEAR(b0.er[a], e[a], 1e-8 * std::sqrt(F(a, a) * (y.transpose() * G * y)(0, 0))) << a;
  }
  for (int r = 0; r < 4; ++r) {
    const int idx = b0.slots[0].lrb.Find(r);
    ASSERT_GE(idx, 0);
    EXPECT_NEAR(b0.slots[0].lrb.t[idx], F(12 + r, 16), 1e-9 * std::sqrt(F(12 + r, 12 + r) * F(16, 16)));
  }
  // Finite differences in the linearisation point of each time bias:
  // e(lin + h·u_r) − e(lin) = −F u_r h exactly (the shift is linear in Δt̂).
  const double h = 1e-3;
  for (int r = 1; r < 4; ++r) {
    Eigen::Vector4d lin1 = lin0;
    lin1[r] += h;
    NetworkBlock b1(4, true);
    flush(lin1, &b1);
    for (int a = 0; a < 16; ++a) {
      const double fd = (b1.er[a] - b0.er[a]) / h;
      EXPECT_NEAR(fd, -b0.Lrr(a, 12 + r), 1e-6 * std::sqrt(F(a, a) * F(12 + r, 12 + r)) + 1e-9) << a << "," << r;
    }
  }
}

PipelineOptions TimeBiasOptions(const test::TestScenario& sc, bool on) {
  PipelineOptions o = sc.options;
  o.estimation.time_bias = on;
  std::string err;
  EXPECT_TRUE(o.Validate(&err)) << err;
  return o;
}

// Noiseless data with time biases +40, −25, 0, +10 ms: the relative time
// biases (Δt − mean) and the twelve other terms are recovered exactly; the
// network-common part stays at the prior's mean (0), so each Δt̂ is the truth
// minus the true mean. With time_bias off the same data biases the others.
TEST(TimeBias, NoiselessRecoveryOfTheRelativeTimeBiases) {
  const test::TestScenario sc = WithTimeBias(FourRadar(false, 71, 12, 0.0), kTimeBias);
  const test::ScenarioRun on = test::RunScenario(sc, TimeBiasOptions(sc, true));
  ASSERT_FALSE(on.blocks.empty());
  const BlockReport& last = on.blocks.back();
  const double mean = (kTimeBias[0] + kTimeBias[1] + kTimeBias[2] + kTimeBias[3]) / 4.0;
  double worst_rel = 0.0, worst_time = 0.0;
  for (int r = 0; r < 4; ++r) {
    const RadarEstimate& e = last.radars[r];
    ASSERT_TRUE(e.has_time_bias);
    worst_rel = std::max(worst_rel, test::RelErr(e.bias, sc.truth[r]));
    worst_time = std::max(worst_time, std::abs(e.time_bias_s - (kTimeBias[r] - mean)));
    EXPECT_GT(e.time_bias_var, e.relative_time_bias_var);  // the common part is the prior's
    EXPECT_GT(e.relative_time_bias_var, 0.0);
  }
  std::printf("noiseless, time_bias on: worst relative error of the 12 terms %.3g, worst |relative time bias error| %.3g s\n",
              worst_rel, worst_time);
  EXPECT_LT(worst_rel, 1e-6);
  EXPECT_LT(worst_time, 1e-8);
  // The common-mode σ is the prior's.
  const double sc_prior = sc.options.estimation.time_bias_prior_sigma_s;
  EXPECT_NEAR(std::sqrt(last.radars[0].common_time_bias_var), sc_prior, 1e-3 * sc_prior);

  const test::ScenarioRun off = test::RunScenario(sc, TimeBiasOptions(sc, false));
  double worst_off = 0.0;
  for (int r = 0; r < 4; ++r) {
    EXPECT_FALSE(off.blocks.back().radars[r].has_time_bias);
    worst_off = std::max(worst_off, test::RelErr(off.blocks.back().radars[r].bias, sc.truth[r]));
  }
  std::printf("noiseless, time_bias off: worst relative error %.3g\n", worst_off);
  EXPECT_GT(worst_off, 1e-3);
}

// Two radars 1,000 km apart (no radar partner for either), noiseless plots
// and noiseless ADS-B every second at GNSS time (a track feed: the exact
// velocities). A group of one plot and its reference has the time column of
// the reference's own velocity (network_group.hpp), so each radar's Δt
// comes from its plots against the reports alone.
// silent: a third radar configured that sends no plots (no aircraft in its
// coverage, 4,000 km away).
std::vector<RadarEstimate> TwoRadarsWithoutPartner(const double* dt, std::int64_t* members, bool silent = false) {
  test::TestScenario sc;
  sc.options = test::TwoRadarOptions();
  sc.options.network.radars[1].x_m = 1000e3;
  sc.truth = {RadarBias{80.0, 2e-4, 0.04 * kDegToRad}, RadarBias{-50.0, -1.5e-4, -0.03 * kDegToRad}};
  if (silent) {
    RadarSite far = sc.options.network.radars[1];
    far.id = "R3";
    far.x_m = 4000e3;
    sc.options.network.radars.push_back(far);
    sc.truth.push_back(RadarBias{});
  }
  for (RadarSite& r : sc.options.network.radars) r.max_range_m = 300e3;
  for (int k = 0; k < 12; ++k) {  // six aircraft over each radar, flying in varied directions
    const double h = 0.52 * k, v = 150.0 + 8.0 * k;
    const Vec2 at((k % 2) * 1000e3 + 120e3 * std::cos(1.1 * k), 120e3 * std::sin(1.1 * k));
    sc.aircraft.push_back({at, Vec2(v * std::sin(h), v * std::cos(h)), 0.0});
  }
  test::Generate(&sc, false, 3);
  sc = WithTimeBias(sc, dt);
  PipelineOptions o = TimeBiasOptions(sc, true);
  // The reports' errors here are white (none at all): so is the model, or the
  // default adsb.error_tau_s would decorrelate away the information measured.
  o.adsb.error_tau_s = 0.0;
  Pipeline p(o);
  std::size_t ti = 0;
  double t_report = 0.0;
  CorrectedPlot c;
  for (Plot pl : sc.plots) {
    for (; t_report <= pl.time_s + o.adsb.max_gap_s; t_report += 1.0)
      for (std::size_t a = 0; a < sc.aircraft.size(); ++a) {
        AdsbReport r;
        r.time_s = t_report;
        r.address = static_cast<std::uint32_t>(0x400000 + a);
        r.p = sc.aircraft[a].p0 + sc.aircraft[a].v * t_report;
        r.nacp = 9;
        EXPECT_EQ(p.OnAdsb(r), AdsbTracks::Add::kAccepted);
      }
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    pl.mode_s = static_cast<std::uint32_t>(0x400000 + pl.aircraft);
    (void)p.Process(pl, &c);
    (void)p.TakeReports();
  }
  p.Finish();
  *members = p.adsb().counters().members;
  std::vector<RadarEstimate> e;
  if (silent) EXPECT_EQ(p.radar_estimate(2).status, EstimateStatus::kNoEstimate);
  for (int r = 0; r < 2; ++r) {
    e.push_back(p.radar_estimate(r));
    EXPECT_EQ(e.back().status, EstimateStatus::kValid) << r;
    EXPECT_TRUE(e.back().has_time_bias) << r;
    // The ADS-B-alone path's own accuracy here (noiseless, not iterated): the
    // early blocks' linearisation error, second order in the estimate's error
    // then (radar 0: 1.0e-3 with the Jacobians at the plots, 1.4e-3 at the
    // fused position, which the reference pulls to the true one).
    EXPECT_LT(test::RelErr(e.back().bias, sc.truth[r]), 2e-3) << r;
  }
  return e;
}

// The same noiseless data stamped +50 and −50 ms, and not at all: each Δt̂
// moves by exactly its radar's Δt and nothing else moves — the time model is
// exact for a radar ADS-B alone sees — and the Δt's σ and the network-common
// σ are the data's, far below the prior's. (Without the reference's time
// column both Δt stayed at 0 with σ 71 s, and the unmodelled stamps moved
// the other terms by up to 49 %.)
TEST(TimeBias, RadarsWithNoPartnerGetTheirTimeBiasesFromAdsbAlone) {
  const double dt[2] = {0.050, -0.050}, none[2] = {0.0, 0.0};  // network mean 0: the common prior pulls nowhere
  std::int64_t members = 0, members0 = 0;
  const std::vector<RadarEstimate> on = TwoRadarsWithoutPartner(dt, &members);
  const std::vector<RadarEstimate> zero = TwoRadarsWithoutPartner(none, &members0);
  EXPECT_GT(members, 1000);
  EXPECT_EQ(members, members0);
  const double prior = EstimationOptions{}.time_bias_prior_sigma_s;
  double worst_dt = 0.0, worst_rel = 0.0;
  for (int r = 0; r < 2; ++r) {
    worst_dt = std::max(worst_dt, std::abs(on[r].time_bias_s - zero[r].time_bias_s - dt[r]));
    worst_rel = std::max(worst_rel, test::RelErr(on[r].bias, zero[r].bias));
    EXPECT_LT(std::abs(on[r].time_bias_s - dt[r]), 1e-4) << r;
    EXPECT_LT(std::sqrt(on[r].time_bias_var), 0.25 * prior) << r;         // the data's, not the prior's
    EXPECT_LT(std::sqrt(on[r].common_time_bias_var), 0.25 * prior) << r;  // the common part observed
  }
  std::printf("two radars without partner, ADS-B alone: time biases %+.9f, %+.9f s (truth %+.3f, %+.3f), sigma "
              "%.2g, %.2g s; against the unstamped data: worst |shift - dt| %.3g s, worst relative change %.3g\n",
              on[0].time_bias_s, on[1].time_bias_s, dt[0], dt[1], std::sqrt(on[0].time_bias_var),
              std::sqrt(on[1].time_bias_var), worst_dt, worst_rel);
  EXPECT_LT(worst_dt, 1e-8);
  EXPECT_LT(worst_rel, 1e-7);
}

// A third radar configured that sends no plots has no time information: the
// network mean (the summary's relative and common parts) is over the radars
// with an estimate, so the two others stay observed — absolute Δt, common
// and relative parts alike — as without it.
TEST(TimeBias, ARadarThatSendsNoPlotsDoesNotHideTheOthersTimeBiases) {
  const double dt[2] = {0.050, -0.050};
  std::int64_t members = 0;
  const std::vector<RadarEstimate> with = TwoRadarsWithoutPartner(dt, &members, /*silent=*/true);
  const double half = 0.5 * EstimationOptions{}.time_bias_prior_sigma_s;
  for (int r = 0; r < 2; ++r) {
    EXPECT_LT(std::abs(with[r].time_bias_s - dt[r]), 1e-4) << r;
    EXPECT_LT(with[r].relative_time_bias_var, half * half) << r;  // relative_time_bias_observable
    EXPECT_LT(with[r].common_time_bias_var, half * half) << r;    // common_time_bias_observable
  }
}

// The network bound with time biases: along the network-common direction
// (every Δt moved together, nothing else) the information is the prior's
// alone — radar pairs do not see it — while every relative direction is
// informed by the data far beyond the prior.
TEST(TimeBias, CramerRaoCommonTimeBiasIsThePriorOnly) {
  test::TestScenario sc = WithTimeBias(FourRadar(true, 5), kTimeBias);
  PipelineOptions o = TimeBiasOptions(sc, true);
  const CramerRaoResult crb = NetworkCramerRaoBound(o, sc.truth, sc.plots, sc.tracks);
  ASSERT_TRUE(crb.ok());
  ASSERT_EQ(crb.information.rows(), 16);
  // The prior N(0, σ²) of the mean of the four Δt: along the unit vector
  // u = 1/2 (all Δt together, mean = u/2) the information is 1/(4σ²).
  const double prior = 1.0 / (o.estimation.time_bias_prior_sigma_s * o.estimation.time_bias_prior_sigma_s) / 4.0;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(16);
  u.tail(4).setConstant(0.5);  // unit vector, all Δt together
  EXPECT_NEAR(u.dot(crb.information * u), prior, 1e-6 * prior);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(16);
  w[12] = std::sqrt(0.5);
  w[13] = -std::sqrt(0.5);  // Δt_1 − Δt_2
  EXPECT_GT(w.dot(crb.information * w), 100 * prior);
  // Without time biases the bound is the 3-term one, unchanged.
  PipelineOptions o3 = TimeBiasOptions(sc, false);
  const CramerRaoResult crb3 = NetworkCramerRaoBound(o3, sc.truth, sc.plots, sc.tracks);
  ASSERT_EQ(crb3.information.rows(), 12);
  // Adding parameters can only loosen the bound of the others.
  for (int k = 0; k < 12; ++k) EXPECT_GE(crb.covariance(k, k), crb3.covariance(k, k) * (1 - 1e-9)) << k;
}

// Checkpoint of the joint filter with time biases: the state round-trips bit
// for bit; a state written without time biases does not fit (and vice versa).
TEST(TimeBias, FilterCheckpointRoundTripAndMismatchRefused) {
  const test::TestScenario sc = WithTimeBias(FourRadar(true, 8), kTimeBias);
  PipelineOptions o = TimeBiasOptions(sc, true);
  test::BankHarness h(o);
  NetworkFilterBank bank(h.env);
  h.Feed(bank, sc, sc.plots, 0.0, 60.0);
  (void)h.Fire(bank, 60.0);
  bank.EndBlock();
  std::vector<double> v1, v2, v3;
  StateOut out(&v1);
  bank.Save(&out);
  NetworkFilterBank again(h.env);
  StateIn in(v1);
  ASSERT_TRUE(again.Load(&in));
  StateOut out2(&v2);
  again.Save(&out2);
  ASSERT_EQ(v1.size(), v2.size());
  for (std::size_t i = 0; i < v1.size(); ++i) ASSERT_EQ(std::memcmp(&v1[i], &v2[i], sizeof(double)), 0) << i;
  // A 3-term bank's state into a time-bias bank, and the reverse: refused.
  PipelineOptions o3 = TimeBiasOptions(sc, false);
  test::BankHarness h3(o3);
  NetworkFilterBank bank3(h3.env);
  h3.Feed(bank3, sc, sc.plots, 0.0, 60.0);
  (void)h3.Fire(bank3, 60.0);
  StateOut out3(&v3);
  bank3.Save(&out3);
  NetworkFilterBank tb(h.env);
  StateIn in3(v3);
  EXPECT_FALSE(tb.Load(&in3));
  NetworkFilterBank plain(h3.env);
  StateIn in4(v1);
  EXPECT_FALSE(plain.Load(&in4));
}

// Configuration: time_bias needs the network filter; its prior σ in range.
TEST(TimeBias, OptionsRefuseOtherCouplingsAndBadPrior) {
  PipelineOptions o = test::FourRadar(false, 1).options;
  o.estimation.time_bias = true;
  std::string err;
  EXPECT_TRUE(o.Validate(&err)) << err;
  o.estimation.coupling = Coupling::kPair;
  EXPECT_FALSE(o.Validate(&err));
  EXPECT_EQ(err, "estimation.time_bias = true: needs the network filter (scheme 4, coupling network or auto with "
                 "estimator mse and pairs all)");
  o.estimation.coupling = Coupling::kAuto;
  o.estimation.scheme = 3;
  EXPECT_FALSE(o.Validate(&err));
  o.estimation.scheme = 4;
  o.estimation.time_bias_prior_sigma_s = 0.0;
  EXPECT_FALSE(o.Validate(&err));
  EXPECT_EQ(err, "estimation.time_bias_prior_sigma_s = 0: must be in [0.001, 10]");
}

}  // namespace
}  // namespace ssrbias
