// ADS-B inside the joint network filter (adsb_stage.hpp,
// plot_group.hpp reference members), against the Cramér–Rao bound of the
// same model computed independently (network_cramer_rao.hpp with ADS-B):
//  - mixed equipage (60 % of aircraft) and quality (NACp 7–10): RMSE within
//    1.25× the bound and NEES in its 95 % band, per radar and term;
//  - the gain from ADS-B: the same runs without it (σ per term, printed for
//    the README);
//  - a radar with no partner is estimated from ADS-B alone (and is not
//    without it);
//  - one aircraft with bad ADS-B (1 km off, NACp 9) is judged bad and
//    cannot pull any radar; without the judge it does;
//  - ADS-B errors correlated over minutes (the simulator's Gauss–Markov
//    error): with the default assumed correlation time the NEES stays in
//    its band from white to τ = 300 s; taken as white, it does not.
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
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <utility>

namespace ssrbias {
namespace {

using test::kRadarTerm;

sim::Scenario Paper() { return sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml"); }

using test::FeedWithAdsb;
using test::PlotsWithAddress;

sim::SimOutput Simulated(const sim::Scenario& base, std::uint64_t seed) {
  sim::Scenario sc = base;
  std::mt19937_64 rng(seed * 7 + 1);
  std::normal_distribution<double> fleet(0.0, sc.estimation.transponder_prior_sigma_m);
  for (auto& a : sc.aircraft) a.transponder_bias_m = fleet(rng);  // from the filter's delay prior
  return sim::Simulate(sc, seed);
}

// Mixed equipage and quality.
sim::AdsbSimOptions Mixed(const sim::Scenario& sc, std::uint64_t seed) {
  sim::AdsbSimOptions ao;
  ao.seed = seed;
  ao.equipage = 0.6;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> q(7, 10);
  for (const auto& a : sc.aircraft) {
    const std::uint32_t address = sim::ParseModeS(a.mode_s);
    if (address != 0) ao.nacp_of[address] = q(rng);
  }
  return ao;
}

struct Stats {
  explicit Stats(int n) : radars(n) {}
  test::RadarErrorStats radars;
  int valid = 0;
  std::int64_t members = 0, probation = 0;
};

// Every aircraft equipped (NACp 9) when `full`, else mixed equipage and quality.
void AtTheBound(bool full) {
  const sim::Scenario base = Paper();
  constexpr int kRuns = 100;
  const int n = static_cast<int>(base.radars.size());
  Stats with(n), without(n);
  for (int run = 0; run < kRuns; ++run) {
    const sim::SimOutput out = Simulated(base, 8100 + run);
    const std::vector<Plot> plots = PlotsWithAddress(out);
    sim::AdsbSimOptions ao = Mixed(base, 8300 + run);
    if (full) {
      ao.equipage = 1.0;
      ao.nacp_of.clear();
    }
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    // The simulated errors are white: the filter assumes so (adsb.error_tau_s
    // 0), the model the bound is of.
    PipelineOptions o = out.options;
    o.adsb.error_tau_s = 0.0;
    for (Stats* s : {&with, &without}) {
      const bool use = s == &with;
      Pipeline p(o);
      FeedWithAdsb(out, plots, use ? reports : std::vector<AdsbReport>{}, &p);
      const CramerRaoResult crb = NetworkCramerRaoBound(out.options, out.radar_biases, plots, out.tracks,
                                                        &out.aircraft_ids, nullptr, use ? &reports : nullptr);
      ASSERT_TRUE(crb.ok());
      if (use) {
        EXPECT_EQ(p.adsb().reference().stats().aircraft_excluded, 0) << run;  // no false alarm
        s->members += p.adsb().counters().members;
        s->probation += p.adsb().counters().probation;
      }
      for (int r = 0; r < n; ++r) {
        const RadarEstimate& e = p.radar_estimate(r);
        if (e.status != EstimateStatus::kValid) continue;
        s->valid++;
        s->radars.Add(r, e, out.radar_biases[r], &crb.covariance);
      }
    }
  }
  ASSERT_EQ(with.valid, kRuns * n);
  ASSERT_EQ(without.valid, kRuns * n);
  std::printf("ADS-B in the joint filter, paper scenario, %d runs, %s: %lld members, %lld on probation\n", kRuns,
              full ? "all equipped, NACp 9" : "60% equipped, NACp 7-10", static_cast<long long>(with.members),
              static_cast<long long>(with.probation));
  std::printf("term             sigma without  sigma with  gain   RMSE with  CRLB with  ratio\n");
  for (int i = 0; i < 3 * n; ++i) {
    const double u = i % 3 == 2 ? kRadToDeg : 1.0;  // azimuth printed in degrees
    const double s0 = without.radars.Sigma(i, kRuns), s1 = with.radars.Sigma(i, kRuns);
    const double rmse = with.radars.Rmse(i, kRuns), bound = with.radars.Bound(i, kRuns);
    std::printf("R%d %-12s  %12.5g  %10.5g  %5.2f  %10.5g  %9.5g  %.3f\n", i / 3 + 1, kRadarTerm[i % 3], s0 * u, s1 * u,
                s0 / s1, rmse * u, bound * u, rmse / bound);
    EXPECT_LE(rmse, 1.25 * bound) << "R" << i / 3 + 1 << " " << kRadarTerm[i % 3];
    EXPECT_LT(s1, s0) << "ADS-B adds information: R" << i / 3 + 1 << " " << kRadarTerm[i % 3];
    // The filter's σ is its model's: at most the bound's, a little above (probation).
    EXPECT_GT(s1, 0.9 * bound) << i;
  }
  with.radars.ExpectNeesInBand("with ADS-B: radar");
  without.radars.ExpectNeesInBand("without ADS-B: radar");
  EXPECT_GT(with.members, 100 * kRuns);
}

TEST(AdsbFilterMonteCarlo, MixedEquipageAndQualityAtTheBound) { AtTheBound(false); }

// Real GNSS errors are correlated over minutes (NACp is a 95 % bound on a
// slowly wandering error). The simulator's first-order Gauss–Markov error
// (AdsbSimOptions::error_tau_s, same stationary σ) for τ = 0, 10, 60 and
// 300 s, all equipped, reports every second, NACp 9, 8 and 7: with the default
// assumed τ (adsb.error_tau_s) the NEES of the final estimates stays in its
// band for every τ; the filter that takes the errors as white (assumed τ 0)
// leaves it. Printed for docs/results/adsb.md ("Correlated ADS-B errors"):
// NEES, RMSE/σ per term, and the RMSE of the default against the white
// filter's on the same data (what the default costs).
struct CorrelatedRuns {
  std::vector<sim::SimOutput> outs;
  std::vector<std::vector<Plot>> plots;
};

// The radar estimates of the runs with ADS-B of one NACp and true τ, fed to
// filters assuming each τ of `assumed` (one statistic per assumed τ).
std::vector<test::RadarErrorStats> CorrelatedCase(const sim::Scenario& base, const CorrelatedRuns& runs, int nacp,
                                                  double tau, const std::vector<double>& assumed) {
  const int n = static_cast<int>(base.radars.size());
  std::vector<test::RadarErrorStats> st(assumed.size(), test::RadarErrorStats(n));
  for (std::size_t run = 0; run < runs.outs.size(); ++run) {
    const sim::SimOutput& out = runs.outs[run];
    sim::AdsbSimOptions ao;
    ao.seed = 8800 + run;
    ao.nacp = nacp;
    ao.error_tau_s = tau;
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    for (std::size_t a = 0; a < assumed.size(); ++a) {
      PipelineOptions o = out.options;
      o.adsb.error_tau_s = assumed[a];
      Pipeline p(o);
      FeedWithAdsb(out, runs.plots[run], reports, &p);
      for (int r = 0; r < n; ++r) {
        const RadarEstimate& e = p.radar_estimate(r);
        EXPECT_EQ(e.status, EstimateStatus::kValid) << "tau " << tau << " run " << run;
        if (e.status == EstimateStatus::kValid) st[a].Add(r, e, out.radar_biases[r]);
      }
    }
  }
  return st;
}

// A case's row: NEES of the default and of the white filter, then per term
// (ΔR, K, Δθ; R1 R2 each) RMSE/σ of the default, and the default's RMSE and
// σ over the white filter's on the same data.
void PrintCorrelatedRow(int nacp, double tau, const test::RadarErrorStats& d, const test::RadarErrorStats& w, int n) {
  std::printf("%4d %5.0f  %5.2f %5.2f |", nacp, tau, d.Nees(), w.Nees());
  auto group = [&](auto value) {
    for (int k = 0; k < 3; ++k)
      for (int r = 0; r < n; ++r) std::printf(" %5.2f", value(3 * r + k));
    std::printf(" |");
  };
  group([&](int i) { return std::sqrt(d.se[i] / d.sigma2[i]); });
  group([&](int i) { return std::sqrt(d.se[i] / w.se[i]); });
  group([&](int i) { return std::sqrt(d.sigma2[i] / w.sigma2[i]); });
  std::printf("\n");
}

// A comma-separated list of numbers from the environment, or `fallback`.
std::vector<double> EnvNumbers(const char* name, std::vector<double> fallback) {
  const char* env = std::getenv(name);
  if (env == nullptr) return fallback;
  std::vector<double> v;
  for (const char* p = env; *p != '\0';) {
    char* end = nullptr;
    v.push_back(std::strtod(p, &end));
    if (end == p) return fallback;
    p = *end == ',' ? end + 1 : end;
  }
  return v.empty() ? fallback : v;
}

// docs/results/adsb.md also quotes other settings, from the environment (the
// asserts then hold for those): SSRBIAS_ADSB_CORR_RUNS (runs, and the band
// of that many), SSRBIAS_ADSB_CORR_TAUS (the true τ list) and
// SSRBIAS_ADSB_CORR_ASSUMED (the assumed τ in place of the default).
TEST(AdsbFilterMonteCarlo, CorrelatedAdsbErrorAndTheNees) {
  const sim::Scenario base = Paper();
  const int kRuns = std::max(2, static_cast<int>(EnvNumbers("SSRBIAS_ADSB_CORR_RUNS", {40.0})[0]));
  const std::vector<double> taus = EnvNumbers("SSRBIAS_ADSB_CORR_TAUS", {0.0, 10.0, 60.0, 300.0});
  const int n = static_cast<int>(base.radars.size());
  const double tau_default = EnvNumbers("SSRBIAS_ADSB_CORR_ASSUMED", {AdsbOptions{}.error_tau_s})[0];
  CorrelatedRuns runs;
  for (int run = 0; run < kRuns; ++run) {
    runs.outs.push_back(Simulated(base, 8700 + run));
    runs.plots.push_back(PlotsWithAddress(runs.outs.back()));
    ASSERT_EQ(runs.outs.back().options.adsb.error_tau_s, AdsbOptions{}.error_tau_s);  // the scenario keeps the default
  }
  const auto [lo, hi] = test::NeesBand(kRuns * n, 3);
  std::printf("correlated ADS-B error, paper scenario, %d runs, all equipped, 1 Hz; assumed tau %.0f s "
              "and 0 (white); NEES band [%.3f, %.3f]\n",
              kRuns, tau_default, lo, hi);
  std::printf("NACp tau_s  NEES white | RMSE/sigma: dR R1 R2, K R1 R2, dTheta R1 R2 | RMSE/RMSE(white): same |"
              " sigma/sigma(white): same\n");
  for (const int nacp : {9, 8, 7}) {
    for (const double tau : taus) {
      const std::vector<test::RadarErrorStats> st = CorrelatedCase(base, runs, nacp, tau, {tau_default, 0.0});
      PrintCorrelatedRow(nacp, tau, st[0], st[1], n);
      EXPECT_GT(st[0].Nees(), lo) << "NACp " << nacp << " tau " << tau;
      EXPECT_LT(st[0].Nees(), hi) << "NACp " << nacp << " tau " << tau;
      if (nacp == 9 && tau == 0.0) {  // white errors: the white model is right too
        EXPECT_GT(st[1].Nees(), lo);
        EXPECT_LT(st[1].Nees(), hi);
      }
      // Correlated over minutes, the white model counts one wandering error
      // as many independent ones, and is overconfident.
      if (nacp == 9 && tau == 300.0) {
        EXPECT_GT(st[1].Nees(), hi);
      }
    }
  }
}
TEST(AdsbFilterMonteCarlo, FullEquipageAtTheBound) { AtTheBound(true); }

// R2's plots alone, with ADS-B whose error has correlation time `tau` and a
// filter assuming `tau_assumed`: estimated from ADS-B alone; the NEES (its
// 95 % band `band`).
double AloneWithAdsb(double tau, double tau_assumed, std::pair<double, double>* band) {
  const sim::Scenario base = Paper();
  int in3 = 0, total = 0;
  double nees = 0.0;
  constexpr int kRuns = 10;
  for (int run = 0; run < kRuns; ++run) {
    const sim::SimOutput out = Simulated(base, 8500 + run);
    const std::vector<Plot> plots = PlotsWithAddress(out, /*only_radar=*/1);
    sim::AdsbSimOptions ao;
    ao.seed = 8600 + run;
    ao.error_tau_s = tau;
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    PipelineOptions o = out.options;
    o.adsb.error_tau_s = tau_assumed;
    Pipeline alone(o);
    FeedWithAdsb(out, plots, {}, &alone);
    EXPECT_NE(alone.radar_estimate(1).status, EstimateStatus::kValid);  // no partner, no ADS-B: nothing
    Pipeline p(o);
    FeedWithAdsb(out, plots, reports, &p);
    const RadarEstimate& e = p.radar_estimate(1);
    if (e.status != EstimateStatus::kValid) {
      ADD_FAILURE() << "no estimate, run " << run;
      return kNaN;
    }
    EXPECT_NE(p.radar_estimate(0).status, EstimateStatus::kValid);
    const Vec3 err = e.bias.vec() - out.radar_biases[1].vec();
    nees += err.dot(e.covariance.ldlt().solve(err));
    for (int k = 0; k < 3; ++k) {
      in3 += std::abs(err[k]) < 3.0 * std::sqrt(e.covariance(k, k));
      ++total;
    }
    if (run == 0)
      std::printf("R2 alone with ADS-B (tau %.0f s, assumed %.0f s): sigma dR %.2f m, K %.3g, dTheta %.5f deg\n", tau,
                  tau_assumed, std::sqrt(e.covariance(0, 0)), std::sqrt(e.covariance(1, 1)),
                  std::sqrt(e.covariance(2, 2)) * kRadToDeg);
    EXPECT_LT(std::sqrt(e.covariance(2, 2)) * kRadToDeg, 0.005);
  }
  const auto [lo, hi] = test::NeesBand(kRuns, 3);
  std::printf("R2 alone: NEES %.2f band [%.2f, %.2f], %d of %d terms within 3 sigma\n", nees / kRuns, lo, hi, in3,
              total);
  EXPECT_GE(in3, total - 1);
  *band = {lo, hi};
  return nees / kRuns;
}

// White errors with the white model: NEES in band. Errors correlated over
// 300 s with the default assumed τ: not overconfident (the inflation's bound
// is loose over tracks of only 2τ, docs/results/adsb.md: conservative).
TEST(AdsbFilter, ARadarWithNoPartnerIsEstimatedFromAdsbAlone) {
  std::pair<double, double> band;
  const double white = AloneWithAdsb(0.0, 0.0, &band);
  EXPECT_GT(white, band.first);
  EXPECT_LT(white, band.second);
  const double correlated = AloneWithAdsb(300.0, AdsbOptions{}.error_tau_s, &band);
  EXPECT_LT(correlated, band.second);
}

TEST(AdsbFilter, BadAvionicsAreJudgedOutAndCannotPullAnyRadar) {
  const sim::Scenario base = Paper();
  int pulled = 0, judged = 0;
  constexpr int kRuns = 5;
  for (int run = 0; run < kRuns; ++run) {
    const sim::SimOutput out = Simulated(base, 8700 + run);
    const std::vector<Plot> plots = PlotsWithAddress(out);
    sim::AdsbSimOptions ao;
    ao.seed = 8800 + run;
    const std::uint32_t bad = sim::ParseModeS(base.aircraft[3].mode_s);
    ASSERT_NE(bad, 0u);
    ao.offset_m[bad] = Vec2(700.0, -700.0);  // a wrong position source, stated NACp 9
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    Pipeline p(out.options);
    FeedWithAdsb(out, plots, reports, &p);
    const std::vector<std::uint32_t> ex = p.adsb().reference().excluded();
    judged += ex.size() == 1 && ex[0] == bad;
    PipelineOptions blind_o = out.options;  // the same data without the judge
    blind_o.adsb.bad_chi2_per_dof = 1e6;
    blind_o.adsb.bad_delay_sigmas = 1e6;
    Pipeline blind(blind_o);
    FeedWithAdsb(out, plots, reports, &blind);
    for (int r = 0; r < 2; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      const RadarEstimate& b = blind.radar_estimate(r);
      ASSERT_EQ(e.status, EstimateStatus::kValid);
      const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
      const Vec3 errb = b.bias.vec() - out.radar_biases[r].vec();
      double worst_blind = 0.0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT(std::abs(err[k]), 3.5 * std::sqrt(e.covariance(k, k))) << run << " R" << r + 1 << " " << kRadarTerm[k];
        worst_blind = std::max(worst_blind, std::abs(errb[k]) / std::sqrt(b.covariance(k, k)));
      }
      pulled += worst_blind > 4.0;
    }
    if (run == 0)
      std::printf("bad avionics: %lld matches refused as excluded, %lld gated; blind filter took %lld members\n",
                  static_cast<long long>(p.adsb().counters().excluded),
                  static_cast<long long>(p.adsb().counters().members_gated),
                  static_cast<long long>(blind.adsb().counters().members));
  }
  EXPECT_EQ(judged, kRuns);
  EXPECT_GE(pulled, 1);  // without the judge the bad aircraft does reach the estimate
}

// A restart at a block boundary: the checkpoint carries the ADS-B stage
// (store, judge, counters) with the filter, and the resumed run continues
// exactly as the uninterrupted one.
TEST(AdsbFilter, ACheckpointCarriesTheAdsbStageAndTheRunContinuesExactly) {
  const sim::Scenario base = Paper();
  const sim::SimOutput out = Simulated(base, 8900);
  const std::vector<Plot> plots = PlotsWithAddress(out);
  sim::AdsbSimOptions ao;
  ao.seed = 8901;
  const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
  Pipeline u(out.options);
  FeedWithAdsb(out, plots, reports, &u);
  ASSERT_GT(u.adsb().counters().members, 1000);

  const double ahead = out.options.adsb.max_gap_s;
  CorrectedPlot c;
  auto step = [&](Pipeline* p, std::size_t i, std::size_t* ti, std::size_t* k) {
    const Plot& pl = plots[i];
    while (*ti < out.tracks.size() && out.tracks[*ti].time_s <= pl.time_s) p->OnTrack(out.tracks[(*ti)++]);
    for (; *k < reports.size() && reports[*k].time_s <= pl.time_s + ahead; ++*k) (void)p->OnAdsb(reports[*k]);
    (void)p->Process(pl, &c);
  };
  PipelineCheckpoint cp;
  std::size_t closing = 0, ti_c = 0, k_c = 0;
  {
    Pipeline p(out.options);
    for (const auto& id : out.aircraft_ids) p.aircraft().Intern(id);
    (void)p.Checkpoint();  // as the daemon: boundary states kept from the start
    std::size_t ti = 0, k = 0;
    for (std::size_t i = 0; i < plots.size(); ++i) {
      const std::size_t ti0 = ti, k0 = k;
      step(&p, i, &ti, &k);
      if (p.blocks_fired() == 4) {
        closing = i;
        ti_c = ti0;
        k_c = k0;
        break;
      }
    }
    ASSERT_GT(closing, 0u);
    cp = p.Checkpoint();
    ASSERT_EQ(cp.blocks, 4);
  }
  bool has_section = false;
  for (const auto& sec : cp.state) has_section = has_section || sec.name == "adsb";
  EXPECT_TRUE(has_section);
  Pipeline q(out.options);
  for (const auto& id : out.aircraft_ids) q.aircraft().Intern(id);
  std::string error;
  ASSERT_TRUE(q.Resume(cp, &error)) << error;
  EXPECT_TRUE(q.resumed_full_state()) << q.resume_note();
  // Reports up to the closing plot's look-ahead were in the store at the
  // boundary: the resumed run feeds on from there.
  std::size_t ti = ti_c, k = k_c;
  for (std::size_t i = closing; i < plots.size(); ++i) step(&q, i, &ti, &k);
  for (; k < reports.size(); ++k) (void)q.OnAdsb(reports[k]);
  q.Finish();
  q.JudgeAdsb();
  for (int r = 0; r < 2; ++r) {
    const RadarEstimate& a = u.radar_estimate(r);
    const RadarEstimate& b = q.radar_estimate(r);
    for (int t = 0; t < 3; ++t) {
      EXPECT_NEAR(a.bias.vec()[t], b.bias.vec()[t], 1e-12 * (std::abs(a.bias.vec()[t]) + 1e-300)) << r << t;
      EXPECT_NEAR(a.covariance(t, t), b.covariance(t, t), 1e-12 * a.covariance(t, t)) << r << t;
    }
  }
  EXPECT_EQ(u.adsb().counters().members, q.adsb().counters().members);
  EXPECT_EQ(u.adsb().counters().probation, q.adsb().counters().probation);
  EXPECT_EQ(u.adsb().reference().stats().plots_matched, q.adsb().reference().stats().plots_matched);
}

// The judge forgets an aircraft it has not seen for judge_window_s (bounded
// memory in a service that runs for months), and judges it again when it
// returns.
TEST(AdsbFilter, TheJudgeForgetsAircraftGoneLongerThanItsWindow) {
  const sim::Scenario base = Paper();
  const sim::SimOutput out = Simulated(base, 8950);
  const std::vector<Plot> plots = PlotsWithAddress(out);
  sim::AdsbSimOptions ao;
  ao.seed = 8951;
  const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
  const std::uint32_t early = plots.front().mode_s;
  ASSERT_NE(early, 0u);
  const double t0 = plots.front().time_s, t_end = plots.back().time_s;
  ASSERT_GT(t_end - t0, 400.0);
  for (const double window : {21600.0, 120.0}) {
    AdsbOptions o = out.options.adsb;
    o.judge_window_s = window;
    const FlatProjection proj(out.options.network.radars);
    std::vector<double> sr, st;
    test::RadarSigmas(out.options.network.radars, &sr, &st);
    AdsbTracks tracks(o);
    AdsbReference ref(proj, sr, st, o);
    std::size_t k = 0;
    for (const Plot& p : plots) {
      for (; k < reports.size() && reports[k].time_s <= p.time_s + o.max_gap_s; ++k) (void)tracks.Push(reports[k]);
      if (p.mode_s == early && p.time_s > t0 + 90.0) continue;  // the early aircraft leaves after 90 s
      ref.OnPlot(p, p.mode_s, FlightLevelToMetres(p.flight_level), tracks);
    }
    ref.Solve();
    if (window > 1e4) {
      EXPECT_EQ(ref.Judge(early), AdsbReference::Verdict::kGood);
    } else {
      EXPECT_EQ(ref.Judge(early), AdsbReference::Verdict::kNotJudged);  // forgotten
      EXPECT_TRUE(ref.estimates()[0].observable);                      // the others still judge the radars
    }
  }
}

// A live feed: every report arrives after the plots of its time. The judge's
// matches wait for the report that brackets them (adsb_stage.hpp), and the
// groups take theirs when they flush, so ADS-B still joins the filter.
TEST(AdsbFilter, LiveOrderReportsStillJoinTheFilter) {
  const sim::Scenario base = Paper();
  const sim::SimOutput out = Simulated(base, 8970);
  const std::vector<Plot> plots = PlotsWithAddress(out);
  sim::AdsbSimOptions ao;
  ao.seed = 8971;
  const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
  Pipeline ahead(out.options), live(out.options), none(out.options);
  FeedWithAdsb(out, plots, reports, &ahead);
  FeedWithAdsb(out, plots, reports, &live, /*live=*/true);
  FeedWithAdsb(out, plots, {}, &none);
  const AdsbCounters& a = ahead.adsb().counters();
  const AdsbCounters& l = live.adsb().counters();
  std::printf("ADS-B members: reports ahead %lld, live order %lld; judge's matches %lld / %lld\n",
              static_cast<long long>(a.members), static_cast<long long>(l.members),
              static_cast<long long>(ahead.adsb().reference().stats().plots_matched),
              static_cast<long long>(live.adsb().reference().stats().plots_matched));
  EXPECT_EQ(live.adsb().reference().stats().plots_matched, ahead.adsb().reference().stats().plots_matched);
  EXPECT_GT(l.members, a.members * 8 / 10);
  for (int r = 0; r < 2; ++r) {
    const RadarEstimate& e = live.radar_estimate(r);
    ASSERT_EQ(e.status, EstimateStatus::kValid);
    const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(err[k]), 3.5 * std::sqrt(e.covariance(k, k))) << r << k;
      EXPECT_LT(e.covariance(k, k), none.radar_estimate(r).covariance(k, k)) << r << k;  // ADS-B was used
    }
  }
}

}  // namespace
}  // namespace ssrbias
