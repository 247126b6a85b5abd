// Monte Carlo of the time-stamp bias (estimation.time_bias; docs/design.md
// "Time-stamp bias") on config/scenarios/time_bias_4radar.yaml: four radars
// with Δt = +40, −25, 0, +10 ms, fixed seeds, new traffic every run.
//  - time_bias on: the twelve radar terms and the four relative time biases
//    (Δt_r − network mean: what radar pairs observe) within 1.25× the network
//    Cramér–Rao bound of the 4-term model (network_cramer_rao.hpp, computed
//    independently of the estimator), NEES in the 95% band;
//  - time_bias off (today's 3-term model) on the same data: the mean error of
//    each term in units of its bound — the bias the time stamps leave in the
//    other terms — and, on, that bias gone;
//  - corrected plots carry the corrected time t_m − Δt̂: with ADS-B within 3σ
//    of the true detection time after convergence; the stamp itself with
//    time_bias off.
// Printed figures are the README's ("Time-stamp bias").
#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"
#include "../common/sim_feed.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

namespace ssrbias {
namespace {

const char* const kTerm[4] = {"range_bias", "range_gain", "azimuth_bias", "rel_time_bias"};

using test::NeesBand;

struct Stats {
  int runs = 0;
  std::vector<double> se, crlb, err;  ///< 4N: 3 terms per radar, then the relative time biases
  double nees = 0.0, nees_t = 0.0;
  int nees_n = 0, nees_t_n = 0;
};

// One configuration (time_bias on or off) over the same simulated runs.
// tracks false: without the track feed (the service's own kinematics).
Stats RunMonteCarlo(const sim::Scenario& base, int runs, std::uint64_t seed0, bool time_bias, bool tracks = true) {
  const int n = static_cast<int>(base.radars.size());
  Stats st;
  st.runs = runs;
  st.se.assign(4 * n, 0.0);
  st.crlb.assign(4 * n, 0.0);
  st.err.assign(4 * n, 0.0);
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(base, seed0 + run);
    PipelineOptions o = out.options;
    EXPECT_TRUE(o.estimation.time_bias);  // the scenario's service config
    o.estimation.time_bias = time_bias;
    Pipeline p(o);
    test::Feed(out.aircraft_ids, out.plots, tracks ? out.tracks : std::vector<TrackState>{}, &p);
    const CramerRaoResult crb = NetworkCramerRaoBound(o, out.radar_biases, out.plots, out.tracks, &out.aircraft_ids);
    EXPECT_TRUE(crb.ok());
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      EXPECT_EQ(e.status, EstimateStatus::kValid);
      const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
      st.nees += err.dot(e.covariance.ldlt().solve(err));
      st.nees_n++;
      for (int k = 0; k < 3; ++k) {
        st.se[3 * r + k] += err[k] * err[k];
        st.err[3 * r + k] += err[k];
        st.crlb[3 * r + k] += crb.covariance(3 * r + k, 3 * r + k);
      }
    }
    if (!time_bias) continue;
    // Relative time biases: Δt_r − mean over the radars, estimate and truth;
    // their bound is C·P_tt·Cᵀ, C = I − 11ᵀ/N.
    double mean_est = 0.0, mean_true = 0.0;
    for (int r = 0; r < n; ++r) {
      mean_est += p.radar_estimate(r).time_bias_s / n;
      mean_true += out.radar_time_biases_s[r] / n;
    }
    const Eigen::MatrixXd Ptt = crb.covariance.bottomRightCorner(n, n);
    const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
    const Eigen::MatrixXd Prel = C * Ptt * C.transpose();
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      const double err = (e.time_bias_s - mean_est) - (out.radar_time_biases_s[r] - mean_true);
      st.se[3 * n + r] += err * err;
      st.err[3 * n + r] += err;
      st.crlb[3 * n + r] += Prel(r, r);
      st.nees_t += err * err / e.relative_time_bias_var;
      st.nees_t_n++;
    }
  }
  return st;
}

const char* Name(int i, int n) { return i < 3 * n ? kTerm[i % 3] : kTerm[3]; }
int RadarOf(int i, int n) { return i < 3 * n ? i / 3 + 1 : i - 3 * n + 1; }

TEST(TimeBiasMonteCarlo, FourRadarsAtTheBoundAndTheThreeTermModelBiased) {
  const sim::Scenario base =
      sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + "time_bias_4radar.yaml");
  const int n = static_cast<int>(base.radars.size());
  const int runs = std::getenv("SSRBIAS_TB_RUNS") ? std::atoi(std::getenv("SSRBIAS_TB_RUNS")) : 40;
  const Stats on = RunMonteCarlo(base, runs, 5000, true);
  const Stats off = RunMonteCarlo(base, runs, 5000, false);
  std::printf("time_bias on, %d runs (RMSE / CRLB; mean error in units of the bound, on | off)\n", runs);
  double worst_off = 0.0, worst_on = 0.0;
  for (int i = 0; i < 4 * n; ++i) {
    const double rmse = std::sqrt(on.se[i] / runs), bound = std::sqrt(on.crlb[i] / runs);
    const double mean_on = on.err[i] / runs / bound;
    double mean_off = 0.0;
    if (i < 3 * n) {
      const double bound_off = std::sqrt(off.crlb[i] / runs);
      mean_off = off.err[i] / runs / bound_off;
      worst_off = std::max(worst_off, std::abs(mean_off));
      worst_on = std::max(worst_on, std::abs(mean_on));
      std::printf("R%d %-13s RMSE %.4g  CRLB %.4g  ratio %.3f   bias %+.2f sigma | off %+.2f sigma (RMSE/CRLB off %.2f)\n",
                  RadarOf(i, n), Name(i, n), rmse, bound, rmse / bound, mean_on, mean_off,
                  std::sqrt(off.se[i] / runs) / bound_off);
    } else {
      std::printf("R%d %-13s RMSE %.4g s  CRLB %.4g s  ratio %.3f   bias %+.2f sigma\n", RadarOf(i, n), Name(i, n),
                  rmse, bound, rmse / bound, mean_on);
    }
    EXPECT_LE(rmse, 1.25 * bound) << "R" << RadarOf(i, n) << " " << Name(i, n);
    // On: no bias left — the mean error within 3 standard errors of 0
    // (standard error of the mean ≈ bound/√runs).
    EXPECT_LT(std::abs(mean_on), 3.0 / std::sqrt(static_cast<double>(runs))) << "R" << RadarOf(i, n) << " " << Name(i, n);
  }
  const double nees = on.nees / on.nees_n;
  const auto [lo, hi] = NeesBand(on.nees_n, 3);
  const double nees_t = on.nees_t / on.nees_t_n;
  // Each radar's relative time bias, normalised by its own σ: 1 in
  // expectation. The n of one run sum to zero (n − 1 independent among n):
  // the band is that of runs·(n − 1) independent one-dof values.
  const auto [tlo, thi] = NeesBand(runs * (n - 1), 1);
  std::printf("radar NEES %.3f  95%% band [%.3f, %.3f]; relative time-bias NEES %.3f  band [%.3f, %.3f]\n", nees,
              lo, hi, nees_t, tlo, thi);
  EXPECT_GT(nees, lo);
  EXPECT_LT(nees, hi);
  EXPECT_GT(nees_t, tlo);
  EXPECT_LT(nees_t, thi);
  std::printf("worst |mean error| in units of the bound: off %.2f, on %.2f\n", worst_off, worst_on);
  // Off, the 3-term model is biased by the time stamps: some term's mean
  // error is many standard errors (bound/√runs) from 0.
  EXPECT_GT(worst_off, 5.0 / std::sqrt(static_cast<double>(runs)));
}

// Kept as a measurement of what is left (docs/results/time-bias.md, "A
// radar only ADS-B sees"): without a track feed the relative time biases are
// biased. The own kinematics' velocity that extrapolates a plot joining a
// group has already taken the group's first plot, and is correlated with its
// noise. The same runs with the track feed are unbiased (the test above).
TEST(TimeBiasMonteCarlo, WithoutATrackFeedTheRelativeTimeBiasesAreBiased) {
  const sim::Scenario base =
      sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + "time_bias_4radar.yaml");
  const int n = static_cast<int>(base.radars.size());
  const int runs = 40;
  const Stats st = RunMonteCarlo(base, runs, 5000, true, /*tracks=*/false);
  std::printf("time_bias on, no track feed, %d runs: RMSE / CRLB, mean error in units of the bound\n", runs);
  double worst = 0.0;
  for (int i = 3 * n; i < 4 * n; ++i) {
    const double rmse = std::sqrt(st.se[i] / runs), bound = std::sqrt(st.crlb[i] / runs);
    const double mean = st.err[i] / runs / bound;
    worst = std::max(worst, std::abs(mean));
    std::printf("R%d %-13s RMSE %.4g s  CRLB %.4g s  ratio %.3f   bias %+.2f sigma\n", RadarOf(i, n), Name(i, n), rmse,
                bound, rmse / bound, mean);
  }
  std::printf("relative time-bias NEES %.3f; worst |mean error| %.2f of the bound\n", st.nees_t / st.nees_t_n, worst);
  EXPECT_GT(worst, 5.0 / std::sqrt(static_cast<double>(runs)));  // beyond 5 standard errors: biased
}

// With ADS-B (GNSS time: its reference members have no time column) the
// network-common time bias becomes observable: every radar's absolute Δt,
// not only the differences, is estimated — within 1.25× its bound (the
// network bound with the ADS-B references), NEES of the absolute Δt in band,
// and σ far below the common prior's.
TEST(TimeBiasMonteCarlo, AdsbMakesTheAbsoluteTimeBiasObservable) {
  const sim::Scenario base =
      sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + "time_bias_4radar.yaml");
  const int n = static_cast<int>(base.radars.size());
  const int runs = 60;
  std::vector<double> se(n, 0.0), crlb(n, 0.0), sig2(n, 0.0);
  double nees = 0.0;
  int nees_n = 0;
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(base, 6000 + run);
    const std::vector<Plot> plots = test::PlotsWithAddress(out);
    sim::AdsbSimOptions ao;
    ao.seed = 6100 + run;
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    ASSERT_FALSE(reports.empty());
    PipelineOptions o = out.options;  // the simulated ADS-B errors are white: so is the model (and the bound's)
    o.adsb.error_tau_s = 0.0;
    Pipeline p(o);
    test::FeedWithAdsb(out, plots, reports, &p);
    const CramerRaoResult crb = NetworkCramerRaoBound(out.options, out.radar_biases, plots, out.tracks,
                                                      &out.aircraft_ids, nullptr, &reports);
    ASSERT_TRUE(crb.ok());
    EXPECT_GT(p.adsb().counters().members, 100) << run;
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      ASSERT_TRUE(e.has_time_bias);
      const double err = e.time_bias_s - out.radar_time_biases_s[r];
      se[r] += err * err;
      crlb[r] += crb.covariance(3 * n + r, 3 * n + r);
      sig2[r] += e.time_bias_var;
      nees += err * err / e.time_bias_var;
      nees_n++;
    }
  }
  const double prior = base.estimation.time_bias_prior_sigma_s;
  std::printf("with ADS-B (all equipped, NACp 9), %d runs: absolute time biases\n", runs);
  for (int r = 0; r < n; ++r) {
    const double rmse = std::sqrt(se[r] / runs), bound = std::sqrt(crlb[r] / runs), sigma = std::sqrt(sig2[r] / runs);
    std::printf("R%d time_bias  RMSE %.4g s  CRLB %.4g s  ratio %.3f  sigma %.4g s (prior %.3g s)\n", r + 1, rmse,
                bound, rmse / bound, sigma, prior);
    EXPECT_LE(rmse, 1.25 * bound) << "R" << r + 1;
    EXPECT_LT(sigma, 0.2 * prior) << "R" << r + 1;  // observed, not the prior's
  }
  const auto [lo, hi] = NeesBand(runs * (n - 1), 1);  // the four of a run share the ADS-B anchor: conservative
  std::printf("absolute time-bias NEES %.3f  band [%.3f, %.3f]\n", nees / nees_n, lo, hi);
  EXPECT_GT(nees / nees_n, lo);
  EXPECT_LT(nees / nees_n, hi);
}

// Corrected plots carry the corrected time t = t_m − Δt̂. With
// ADS-B the absolute Δt is observed, so after convergence (the second half of
// the data) every corrected plot's time_corrected_s is within 3σ of its true
// detection time t_m − Δt (σ the published marginal σ of Δt̂, a few ms: far
// below the ±40 ms the stamps are off, so a sign error or a stale table
// fails), it is computed from the table that corrected its range and
// azimuth, and it is nearer the truth than the stamp. With time_bias off on
// the same data it is the stamp, exactly.
TEST(TimeBiasMonteCarlo, CorrectedPlotsCarryTheCorrectedTime) {
  const sim::Scenario base =
      sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + "time_bias_4radar.yaml");
  const int runs = 4;
  std::int64_t checked = 0, within_2sigma = 0, off_checked = 0;
  double worst = 0.0, worst_sigma = 0.0, stamp_err2 = 0.0, corrected_err2 = 0.0;
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(base, 6400 + run);
    std::vector<Plot> plots;
    for (Plot p : out.plots) {
      if (p.aircraft >= 0) p.mode_s = sim::ParseModeS(out.aircraft[static_cast<std::size_t>(p.aircraft)].spec.mode_s);
      plots.push_back(p);
    }
    sim::AdsbSimOptions ao;
    ao.seed = 6500 + run;
    const std::vector<AdsbReport> reports = sim::SimulateAdsb(base, out, ao);
    for (const bool on : {true, false}) {
      PipelineOptions o = out.options;
      o.estimation.time_bias = on;
      o.adsb.error_tau_s = 0.0;  // the simulated ADS-B errors are white: so is the model
      Pipeline p(o);
      for (const auto& id : out.aircraft_ids) p.aircraft().Intern(id);
      const double ahead = p.options().adsb.max_gap_s;
      const double t_half = plots.front().time_s + 0.5 * (plots.back().time_s - plots.front().time_s);
      std::size_t ti = 0, k = 0;
      CorrectedPlot c;
      for (const Plot& pl : plots) {
        while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p.OnTrack(out.tracks[ti++]);
        for (; k < reports.size() && reports[k].time_s <= pl.time_s + ahead; ++k) (void)p.OnAdsb(reports[k]);
        c.time_corrected_s = kNaN;
        (void)p.Process(pl, &c);
        (void)p.TakeReports();
        if (!on) {
          ASSERT_EQ(c.time_corrected_s, pl.time_s);  // bit for bit
          ++off_checked;
          continue;
        }
        const RadarEstimate& e = p.radar_estimate(pl.radar);  // the table that corrected this plot
        if (!IsCorrected(c.status)) {
          ASSERT_EQ(c.time_corrected_s, pl.time_s);  // forwarded as measured
          continue;
        }
        ASSERT_EQ(c.time_corrected_s, pl.time_s - (e.has_time_bias ? e.time_bias_s : 0.0));
        if (pl.time_s < t_half) continue;
        ASSERT_TRUE(e.has_time_bias);
        const double truth = pl.time_s - out.radar_time_biases_s[static_cast<std::size_t>(pl.radar)];
        const double sigma = std::sqrt(e.time_bias_var);
        const double err = c.time_corrected_s - truth;
        EXPECT_LE(std::abs(err), 3.0 * sigma) << "run " << run << " radar " << pl.radar << " t " << pl.time_s;
        EXPECT_LT(sigma, 0.010);  // observed (ADS-B), not the 100 ms prior
        worst = std::max(worst, std::abs(err) / sigma);
        worst_sigma = std::max(worst_sigma, sigma);
        within_2sigma += std::abs(err) <= 2.0 * sigma;
        corrected_err2 += err * err;
        stamp_err2 += (pl.time_s - truth) * (pl.time_s - truth);
        ++checked;
      }
      p.Finish();
    }
  }
  const double rms_corrected = std::sqrt(corrected_err2 / checked), rms_stamp = std::sqrt(stamp_err2 / checked);
  std::printf("corrected time, %d runs, %lld plots after convergence: RMS error %.4g s (stamps %.4g s), worst |error|/sigma "
              "%.3f, largest sigma %.4g s, within 2 sigma %.1f %%; time_bias off: %lld plots, time_corrected_s == time_s\n",
              runs, static_cast<long long>(checked), rms_corrected, rms_stamp, worst, worst_sigma,
              100.0 * within_2sigma / checked, static_cast<long long>(off_checked));
  ASSERT_GT(checked, 10000);
  EXPECT_LT(rms_corrected, 0.25 * rms_stamp);
}

}  // namespace
}  // namespace ssrbias
