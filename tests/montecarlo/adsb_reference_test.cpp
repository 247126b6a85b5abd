// ADS-B as an absolute reference (core/adsb.hpp) on the simulator's paper
// scenario (the unit tests, on the core's own geometry:
// tests/unit/adsb_test.cpp):
//  - exact recovery of every radar's ΔR, K, Δθ on noiseless data;
//  - Monte Carlo on the paper's scenario (fixed seeds): error/σ RMS near 1
//    and NEES in its 95 % band per radar, delays drawn from the prior;
//  - a radar with no partner (only its own plots) is estimated;
//  - an aircraft with a 1 km ADS-B position error (bad avionics) is excluded
//    and leaves every estimate within 3σ; without the exclusion it pulls them.
#include "ssrbias/core/adsb.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

struct RefRun {
  std::vector<AdsbRadarEstimate> est;
  AdsbStats stats;
  std::vector<std::uint32_t> excluded;
};

// Plots and reports merged in time: the reports up to max_gap_s after a plot
// are in the store when the plot is matched (a live service holds plots that
// long).
RefRun Reference(const sim::SimOutput& out, const std::vector<AdsbReport>& reports, const AdsbOptions& o,
              int only_radar = -1) {
  const FlatProjection proj(out.options.network.radars);
  std::vector<double> sr, st;
  test::RadarSigmas(out.options.network.radars, &sr, &st);
  AdsbTracks tracks(o);
  AdsbReference ref(proj, sr, st, o);
  std::size_t k = 0;
  for (const Plot& p : out.plots) {
    for (; k < reports.size() && reports[k].time_s <= p.time_s + o.max_gap_s; ++k) (void)tracks.Push(reports[k]);
    if (only_radar >= 0 && p.radar != only_radar) continue;
    const std::uint32_t address = sim::ParseModeS(out.aircraft[static_cast<std::size_t>(p.aircraft)].spec.mode_s);
    ref.OnPlot(p, address, p.flight_level * 30.48, tracks);
  }
  ref.Solve();
  return {ref.estimates(), ref.stats(), ref.excluded()};
}

sim::Scenario Paper() { return sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml"); }

TEST(AdsbReference, NoiselessDataIsRecoveredExactly) {
  sim::Scenario sc = Paper();
  for (auto& r : sc.radars) {
    r.noise_sigma_range_m = 0.0;
    r.noise_sigma_azimuth_rad = 0.0;
  }
  for (auto& a : sc.aircraft) {
    a.transponder_bias_m = 0.0;
    a.legs.clear();  // straight lines: linear interpolation of the reports is then exact
  }
  const sim::SimOutput out = sim::Simulate(sc, 5);
  sim::AdsbSimOptions exact;
  exact.nacp = 0;  // σ NaN: no noise drawn...
  std::vector<AdsbReport> reports = sim::SimulateAdsb(sc, out, exact);
  for (auto& r : reports) r.nacp = 11;  // ...but a stated quality the reference accepts
  AdsbOptions o;
  const RefRun run = Reference(out, reports, o);
  ASSERT_GT(run.stats.plots_matched, 1000);
  for (int r = 0; r < 2; ++r) {
    const AdsbRadarEstimate& e = run.est[r];
    ASSERT_TRUE(e.observable) << r;
    EXPECT_NEAR(e.bias.range_bias_m, out.radar_biases[r].range_bias_m, 1e-6) << r;
    EXPECT_NEAR(e.bias.range_gain, out.radar_biases[r].range_gain, 1e-11) << r;
    EXPECT_NEAR(e.bias.azimuth_bias_rad, out.radar_biases[r].azimuth_bias_rad, 1e-11) << r;
  }
  EXPECT_EQ(run.stats.aircraft_excluded, 0);
}

TEST(AdsbReferenceMonteCarlo, PaperScenarioErrorsMatchTheirSigmaAndNeesIsInBand) {
  const sim::Scenario base = Paper();
  constexpr int kRuns = 40;
  double z2[6] = {0};
  double nees = 0.0;
  int n = 0, beyond3 = 0;
  for (int run = 0; run < kRuns; ++run) {
    sim::Scenario sc = base;
    std::mt19937_64 rng(7100 + run);
    std::normal_distribution<double> fleet(0.0, sc.estimation.transponder_prior_sigma_m);
    for (auto& a : sc.aircraft) a.transponder_bias_m = fleet(rng);
    const sim::SimOutput out = sim::Simulate(sc, 7200 + run);
    sim::AdsbSimOptions ao;
    ao.seed = 7300 + run;
    const RefRun res = Reference(out, sim::SimulateAdsb(sc, out, ao), AdsbOptions{});
    EXPECT_EQ(res.stats.aircraft_excluded, 0) << run;  // no false alarm on good avionics
    for (int r = 0; r < 2; ++r) {
      const AdsbRadarEstimate& e = res.est[r];
      ASSERT_TRUE(e.observable);
      const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
      nees += err.dot(e.covariance.ldlt().solve(err));
      ++n;
      for (int k = 0; k < 3; ++k) {
        const double z = err[k] / std::sqrt(e.covariance(k, k));
        z2[3 * r + k] += z * z;
        beyond3 += std::abs(z) > 3.0;
      }
    }
  }
  const auto band = test::NeesBand(n, 3);
  std::printf("ADS-B reference, paper scenario, %d runs: NEES %.2f (band %.2f–%.2f); RMS error/σ", kRuns, nees / n,
              band.first, band.second);
  for (int k = 0; k < 6; ++k) std::printf(" %.2f", std::sqrt(z2[k] / kRuns));
  std::printf("; beyond 3σ %d of %d\n", beyond3, 6 * kRuns);
  EXPECT_GE(nees / n, band.first);
  EXPECT_LE(nees / n, band.second);
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(std::sqrt(z2[k] / kRuns), 0.7) << k;
    EXPECT_LT(std::sqrt(z2[k] / kRuns), 1.3) << k;
  }
  EXPECT_LE(beyond3, 3);
}

TEST(AdsbReference, ARadarWithNoPartnerIsEstimatedFromAdsbAlone) {
  const sim::Scenario sc = Paper();
  const sim::SimOutput out = sim::Simulate(sc, 11);
  sim::AdsbSimOptions ao;
  ao.seed = 12;
  const RefRun res = Reference(out, sim::SimulateAdsb(sc, out, ao), AdsbOptions{}, /*only_radar=*/1);
  EXPECT_FALSE(res.est[0].observable);
  const AdsbRadarEstimate& e = res.est[1];
  ASSERT_TRUE(e.observable);
  const Vec3 err = e.bias.vec() - out.radar_biases[1].vec();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 3.5 * std::sqrt(e.covariance(k, k))) << k;
  // Δθ to a few thousandths of a degree, ΔR within the fleet-delay prior's reach.
  EXPECT_LT(std::sqrt(e.covariance(2, 2)) * kRadToDeg, 0.005);
  EXPECT_LT(std::sqrt(e.covariance(0, 0)), 30.0);
}

TEST(AdsbReference, BadAvionicsAreExcludedAndCannotPullAnyRadar) {
  const sim::Scenario sc = Paper();
  int pulled = 0;
  for (int run = 0; run < 5; ++run) {
    const sim::SimOutput out = sim::Simulate(sc, 21 + run);
    sim::AdsbSimOptions ao;
    ao.seed = 40 + run;
    // Aircraft 3 reports a position 1 km off (a wrong position source) with NACp 9.
    const std::uint32_t bad = sim::ParseModeS(sc.aircraft[3].mode_s);
    ASSERT_NE(bad, 0u);
    ao.offset_m[bad] = Vec2(700.0, -700.0);
    const auto reports = sim::SimulateAdsb(sc, out, ao);
    const RefRun res = Reference(out, reports, AdsbOptions{});
    ASSERT_EQ(res.excluded.size(), 1u) << run;
    EXPECT_EQ(res.excluded[0], bad);
    EXPECT_EQ(res.stats.aircraft_excluded, 1);
    EXPECT_GT(res.stats.plots_excluded, 50);
    AdsbOptions off;  // the same data with the check disabled
    off.bad_chi2_per_dof = 1e30;
    off.bad_delay_sigmas = 1e30;
    const RefRun blind = Reference(out, reports, off);
    for (int r = 0; r < 2; ++r) {
      const Vec3 err = res.est[r].bias.vec() - out.radar_biases[r].vec();
      const Vec3 err_blind = blind.est[r].bias.vec() - out.radar_biases[r].vec();
      double worst_blind = 0.0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT(std::abs(err[k]), 3.5 * std::sqrt(res.est[r].covariance(k, k))) << run << " " << r << " " << k;
        worst_blind = std::max(worst_blind, std::abs(err_blind[k]) / std::sqrt(blind.est[r].covariance(k, k)));
      }
      pulled += worst_blind > 4.0;
    }
  }
  EXPECT_GE(pulled, 8);  // of 10 radar estimates: the bad aircraft does pull when not excluded
}

}  // namespace
}  // namespace ssrbias
