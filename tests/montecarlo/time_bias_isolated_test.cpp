// Monte Carlo of a radar that only ADS-B sees, with time-stamp biases
// (config/scenarios/time_bias_isolated_3radar.yaml): RA and RB overlap, RC is
// 700 km away with no radar partner; Δt = +60, −40, +100 ms. ADS-B at 1 Hz,
// NACp 9, every aircraft equipped, RA's busiest aircraft stating NACp 6 (left
// out) and RC's reporting 1 km off with NACp 9 (bad avionics, judged out).
// Fixed seeds, new traffic every run, 100 runs, without a track feed (the
// service's own kinematics, the case measured in the field) and with one:
//  - every radar gets all four terms: each term within 4σ of the truth in
//    every run, RMS z of each term and the pooled NEES (4 dof) sensible;
//  - the filter's σ of each term within 1.5× the network Cramér–Rao bound
//    of the 4-term model with the ADS-B rows (network_cramer_rao.hpp:
//    computed from the true geometry, independently of the estimator);
//  - the network-common Δt observed (the summary's
//    common_time_bias_observable) in every run;
//  - no term biased: with the track feed its mean error within 4 standard
//    errors; without it within 0.75σ (RB's Δt keeps +0.5σ: the own
//    kinematics' velocity that extrapolates a joining plot has seen the
//    group's first plot, docs/results/time-bias.md).
// And a restart at a block boundary continues exactly (the velocity the
// reference gave member 0 is in the bank's checkpoint).
// Printed figures are docs/results/time-bias.md's ("A radar only ADS-B sees").
#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/units.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"
#include "../common/sim_feed.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

namespace ssrbias {
namespace {

constexpr int kTerms = 4;  // ΔR, K, Δθ, Δt per radar
const char* const kTerm[kTerms] = {"range_bias", "range_gain", "azimuth_bias", "time_bias"};

sim::Scenario Isolated() {
  return sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/time_bias_isolated_3radar.yaml");
}

// One run's data: plots with their addresses, the reports (one aircraft at
// NACp 6, one 1 km off), and the bad aircraft's address.
struct RunData {
  sim::SimOutput out;
  std::vector<Plot> plots;
  std::vector<AdsbReport> reports;
  std::uint32_t bad = 0;
};

// The aircraft of radar r with the most plots, other than `but`.
std::uint32_t BusiestOf(const RunData& d, int r, std::uint32_t but) {
  std::map<std::uint32_t, int> plots;
  for (const Plot& p : d.plots)
    if (p.radar == r && p.mode_s != 0 && p.mode_s != but) ++plots[p.mode_s];
  std::uint32_t best = 0;
  int most = 0;
  for (const auto& [address, k] : plots)
    if (k > most) {
      best = address;
      most = k;
    }
  return best;
}

RunData Simulated(const sim::Scenario& base, std::uint64_t seed) {
  RunData d;
  d.out = sim::Simulate(base, seed);
  // The simulated ADS-B errors are white, and so is the model the bound is
  // computed for: the default adsb.error_tau_s (safe for real, slowly
  // wandering GNSS errors) would discard information this test measures.
  d.out.options.adsb.error_tau_s = 0.0;
  d.plots = test::PlotsWithAddress(d.out);
  sim::AdsbSimOptions ao;
  ao.seed = seed + 500;
  // The bad avionics on the isolated radar's busiest aircraft (no radar
  // partner there to contradict it), the poor quality on RA's.
  d.bad = BusiestOf(d, 2, 0);
  const std::uint32_t poor = BusiestOf(d, 0, d.bad);
  EXPECT_NE(d.bad, 0u);
  EXPECT_NE(poor, 0u);
  ao.nacp_of[poor] = 6;                      // below adsb.min_nacp: not a reference
  ao.offset_m[d.bad] = Vec2(700.0, -700.0);  // a wrong position source (1 km off), stated NACp 9
  d.reports = sim::SimulateAdsb(base, d.out, ao);
  return d;
}

// The run fed with or without the track feed (without: own kinematics).
void Feed(const RunData& d, bool tracks, Pipeline* p) {
  sim::SimOutput feed;
  feed.aircraft_ids = d.out.aircraft_ids;
  if (tracks) feed.tracks = d.out.tracks;
  test::FeedWithAdsb(feed, d.plots, d.reports, p);
}

struct Terms {
  explicit Terms(int n) : se(kTerms * n, 0.0), err(kTerms * n, 0.0), z2(kTerms * n, 0.0), sig2(kTerms * n, 0.0),
                          crlb(kTerms * n, 0.0), worst_z(kTerms * n, 0.0) {}
  std::vector<double> se, err, z2, sig2, crlb, worst_z;
  double nees = 0.0;
  int nees_n = 0, common_observable = 0, runs = 0;
  std::int64_t members = 0;
};

// Radar r's four terms: the estimate's error, its σ and the bound's variance.
void AddRadar(const RadarEstimate& e, const RunData& d, const CramerRaoResult& crb, int r, int n, Terms* t) {
  Eigen::Vector4d err, var;
  err.head<3>() = e.bias.vec() - d.out.radar_biases[r].vec();
  err[3] = e.time_bias_s - d.out.radar_time_biases_s[r];
  var.head<3>() = e.covariance.diagonal();
  var[3] = e.time_bias_var;
  for (int k = 0; k < kTerms; ++k) {
    const int i = kTerms * r + k;
    const int bi = k < 3 ? 3 * r + k : 3 * n + r;
    t->se[i] += err[k] * err[k];
    t->err[i] += err[k];
    t->z2[i] += err[k] * err[k] / var[k];
    t->sig2[i] += var[k];
    t->crlb[i] += crb.covariance(bi, bi);
    t->worst_z[i] = std::max(t->worst_z[i], std::abs(err[k]) / std::sqrt(var[k]));
  }
  // NEES of the three biases (the reported covariance) and Δt (its marginal;
  // the cross terms are not published): 4 dof.
  t->nees += err.head<3>().dot(e.covariance.ldlt().solve(err.head<3>())) + err[3] * err[3] / var[3];
  t->nees_n++;
}

Terms RunMonteCarlo(const sim::Scenario& base, int runs, std::uint64_t seed0, bool tracks) {
  const int n = static_cast<int>(base.radars.size());
  Terms t(n);
  t.runs = runs;
  for (int run = 0; run < runs; ++run) {
    const RunData d = Simulated(base, seed0 + run);
    Pipeline p(d.out.options);
    Feed(d, tracks, &p);
    const std::vector<std::uint32_t> excluded{d.bad};  // the bound leaves the bad avionics out, as the judge must
    EXPECT_EQ(p.adsb().reference().excluded(), excluded) << "run " << run;
    const CramerRaoResult crb = NetworkCramerRaoBound(d.out.options, d.out.radar_biases, d.plots, d.out.tracks,
                                                      &d.out.aircraft_ids, nullptr, &d.reports, &excluded);
    EXPECT_TRUE(crb.ok());
    t.members += p.adsb().counters().members;
    const double half = 0.5 * d.out.options.estimation.time_bias_prior_sigma_s;
    bool common = true;
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      EXPECT_EQ(e.status, EstimateStatus::kValid) << "run " << run << " R" << r;
      EXPECT_TRUE(e.has_time_bias);
      common = common && e.common_time_bias_var < half * half;  // the summary's common_time_bias_observable
      AddRadar(e, d, crb, r, n, &t);
    }
    t.common_observable += common;
  }
  return t;
}

int Runs() {
  const char* e = std::getenv("SSRBIAS_ISOLATED_RUNS");
  return e != nullptr ? std::atoi(e) : 100;
}

// The table of docs/results/time-bias.md and the assertions of the header;
// max_bias: the largest |mean error| / σ allowed (the standard error of a
// mean over `runs` runs is 1/√runs).
void Check(const sim::Scenario& base, const Terms& t, const char* feed, double max_bias) {
  const int n = static_cast<int>(base.radars.size()), runs = t.runs;
  std::printf("isolated radar, time_bias on, ADS-B (NACp 9, one at 6, one 1 km off), %s, %d runs, "
              "%lld ADS-B members\n", feed, runs, static_cast<long long>(t.members));
  std::printf("term                 RMSE        sigma       CRLB        RMSE/CRLB sigma/CRLB mean/sigma RMS z  worst |z|\n");
  for (int i = 0; i < kTerms * n; ++i) {
    const int r = i / kTerms, k = i % kTerms;
    const double rmse = std::sqrt(t.se[i] / runs), sigma = std::sqrt(t.sig2[i] / runs);
    const double bound = std::sqrt(t.crlb[i] / runs), rmsz = std::sqrt(t.z2[i] / runs);
    const double u = k == 2 ? kRadToDeg : 1.0;
    std::printf("%s %-13s %11.4g %11.4g %11.4g %9.3f %10.3f %+10.2f %6.3f %8.2f\n", base.radars[r].site.id.c_str(),
                kTerm[k], rmse * u, sigma * u, bound * u, rmse / bound, sigma / bound, t.err[i] / runs / sigma, rmsz,
                t.worst_z[i]);
    const std::string what = base.radars[r].site.id + " " + kTerm[k];
    EXPECT_LT(t.worst_z[i], 4.0) << what;   // every run, every term within 4σ of the truth
    EXPECT_LE(sigma, 1.5 * bound) << what;  // estimated to its bound
    EXPECT_GE(sigma, 0.9 * bound) << what;  // and not beyond it
    EXPECT_LE(rmse, 1.5 * bound) << what;
    // Its σ says what its error is: not overconfident by more than 30 %,
    // and conservative by at most as much (probation and gating leave the
    // filter a little less information than the bound counts).
    EXPECT_GT(rmsz, 0.7) << what;
    EXPECT_LT(rmsz, 1.3) << what;
    EXPECT_LT(std::abs(t.err[i] / runs / sigma), max_bias) << what;
  }
  const auto [lo, hi] = test::NeesBand(t.nees_n, kTerms);
  std::printf("NEES %.3f (4 dof, 95%% band [%.3f, %.3f]); network-common time bias observable in %d of %d runs\n",
              t.nees / t.nees_n, lo, hi, t.common_observable, runs);
  EXPECT_GT(t.nees / t.nees_n, lo);
  EXPECT_LT(t.nees / t.nees_n, hi);
  EXPECT_EQ(t.common_observable, runs);
  EXPECT_GT(t.members, 1000 * runs);
}

// The field's case: no track feed.
TEST(TimeBiasIsolatedMonteCarlo, ARadarOnlyAdsbSeesGetsAllFourTermsAtTheBound) {
  const sim::Scenario base = Isolated();
  Check(base, RunMonteCarlo(base, Runs(), 7100, /*tracks=*/false), "no track feed", 0.75);
}

// The same runs with the tracker's velocities: no term biased.
TEST(TimeBiasIsolatedMonteCarlo, WithATrackFeedNoTermIsBiased) {
  const sim::Scenario base = Isolated();
  const int runs = Runs();
  Check(base, RunMonteCarlo(base, runs, 7100, /*tracks=*/true), "track feed", 4.0 / std::sqrt(static_cast<double>(runs)));
}

// A restart at a block boundary: the groups' members keep the velocity an
// ADS-B reference gave member 0 (the bank's checkpoint section), so the
// resumed run continues exactly as the uninterrupted one, time biases
// included.
TEST(TimeBiasIsolated, ACheckpointContinuesExactly) {
  const RunData d = Simulated(Isolated(), 7900);
  Pipeline u(d.out.options);
  Feed(d, /*tracks=*/false, &u);
  ASSERT_GT(u.adsb().counters().members, 1000);
  const double ahead = d.out.options.adsb.max_gap_s;
  CorrectedPlot c;
  auto step = [&](Pipeline* p, std::size_t i, std::size_t* k) {
    for (; *k < d.reports.size() && d.reports[*k].time_s <= d.plots[i].time_s + ahead; ++*k)
      (void)p->OnAdsb(d.reports[*k]);
    (void)p->Process(d.plots[i], &c);
    (void)p->TakeReports();
  };
  PipelineCheckpoint cp;
  std::size_t closing = 0, k_c = 0;
  {
    Pipeline p(d.out.options);
    for (const auto& id : d.out.aircraft_ids) p.aircraft().Intern(id);
    (void)p.Checkpoint();  // as the daemon: boundary states kept from the start
    std::size_t k = 0;
    for (std::size_t i = 0; i < d.plots.size(); ++i) {
      const std::size_t k0 = k;
      step(&p, i, &k);
      if (p.blocks_fired() == 5) {
        closing = i;
        k_c = k0;
        break;
      }
    }
    ASSERT_GT(closing, 0u);
    cp = p.Checkpoint();
  }
  Pipeline q(d.out.options);
  for (const auto& id : d.out.aircraft_ids) q.aircraft().Intern(id);
  std::string error;
  ASSERT_TRUE(q.Resume(cp, &error)) << error;
  EXPECT_TRUE(q.resumed_full_state()) << q.resume_note();
  std::size_t k = k_c;
  for (std::size_t i = closing; i < d.plots.size(); ++i) step(&q, i, &k);
  for (; k < d.reports.size(); ++k) (void)q.OnAdsb(d.reports[k]);
  q.Finish();
  q.JudgeAdsb();
  for (int r = 0; r < 3; ++r) {
    const RadarEstimate& a = u.radar_estimate(r);
    const RadarEstimate& b = q.radar_estimate(r);
    for (int t = 0; t < 3; ++t) EXPECT_NEAR(a.bias.vec()[t], b.bias.vec()[t], 1e-12 * std::abs(a.bias.vec()[t])) << r;
    EXPECT_NEAR(a.time_bias_s, b.time_bias_s, 1e-12 * std::abs(a.time_bias_s)) << r;
    EXPECT_NEAR(a.time_bias_var, b.time_bias_var, 1e-12 * a.time_bias_var) << r;
  }
  EXPECT_EQ(u.adsb().counters().members, q.adsb().counters().members);
}

}  // namespace
}  // namespace ssrbias
