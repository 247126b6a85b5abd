// Monte Carlo of the paper's §8 scenario (config/scenarios/paper_2radar.yaml)
// with fixed seeds: accuracy against the Cramér–Rao bound of the model the
// estimator uses (delays as nuisance parameters with their prior, docs/design.md),
// consistency of the reported σ (NEES), and the crossing aircraft's delay.
//
// The nine other aircraft get delays drawn from the fleet distribution the
// estimator assumes, N(0, σ_b²) (the paper's §3: delays as white noise over
// the fleet). Two experiments:
//  - consistency: the crossing aircraft's delay is drawn from the prior too,
//    so the estimator's model is the truth: NEES of the radar biases and of
//    every delay must sit in the 95% band;
//  - the paper's case: the crossing aircraft keeps its 50 m (1.7σ of the
//    prior): accuracy against the bound, and that aircraft's delay judged by
//    its own σ (docs/design.md) — the prior pulls it towards 0 by (σ_post/σ_b)²·50 m.
#include "ssrbias/core/cramer_rao.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>

namespace ssrbias {
namespace {

using test::NeesBand;

struct Stats {
  test::RadarErrorStats radars{2};
  test::ScalarErrorStats crossing;  ///< the crossing aircraft's delay
  test::ScalarErrorStats fleet;     ///< every aircraft's delay
};

Stats RunMonteCarlo(const sim::Scenario& base, int runs, Estimator estimator, bool crossing_from_prior) {
  Stats st;
  for (int run = 0; run < runs; ++run) {
    sim::Scenario scenario = base;
    std::mt19937_64 rng(9000 + run);
    const double sb = scenario.estimation.transponder_prior_sigma_m;
    std::normal_distribution<double> fleet(0.0, sb);
    for (auto& a : scenario.aircraft)
      if (a.track_id != "1001" || crossing_from_prior) a.transponder_bias_m = fleet(rng);
    const sim::SimOutput out = sim::Simulate(scenario, 1000 + run);
    PipelineOptions o = out.options;
    o.estimation.estimator = estimator;
    Pipeline p(o);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
    const CramerRaoResult crb = CramerRaoBound(o, out.radar_biases, out.plots, out.tracks);
    EXPECT_TRUE(crb.ok());
    for (int r = 0; r < 2; ++r) st.radars.Add(r, p.radar_estimate(r), out.radar_biases[r], &crb.covariance);
    for (std::size_t a = 0; a < out.aircraft_ids.size(); ++a) {
      const TransponderEstimate t = p.transponder(static_cast<AircraftIndex>(a));
      if (t.updates == 0) continue;
      st.fleet.Add(t.bias_m, out.transponder_bias_m[a], t.sigma_m);
      if (out.aircraft_ids[a] == "track:1001") st.crossing.Add(t.bias_m, out.transponder_bias_m[a], t.sigma_m);
    }
  }
  return st;
}

class PaperMonteCarlo : public ::testing::TestWithParam<Estimator> {};

TEST_P(PaperMonteCarlo, ReportedSigmaIsHonest) {
  const sim::Scenario base = sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml");
  const Stats st = RunMonteCarlo(base, 150, GetParam(), /*crossing_from_prior=*/true);
  st.radars.ExpectNeesInBand();
  const double fnees = st.fleet.Nees();
  const auto [flo, fhi] = NeesBand(st.fleet.n, 1);
  std::printf("delay NEES %.3f  band [%.3f, %.3f] over %d estimates\n", fnees, flo, fhi, st.fleet.n);
  EXPECT_GT(fnees, flo);
  EXPECT_LT(fnees, fhi);
}

TEST_P(PaperMonteCarlo, PaperCaseAtTheCramerRaoBound) {
  const sim::Scenario base = sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml");
  const int runs = 150;
  const Stats st = RunMonteCarlo(base, runs, GetParam(), /*crossing_from_prior=*/false);
  st.radars.ExpectAtBound(runs, 1.25);
  std::printf("radar NEES %.3f\n", st.radars.Nees());
  // The crossing aircraft (50 m): judged by its own σ.
  const double tp_rmse = st.crossing.Rmse();
  std::printf("crossing aircraft delay RMSE %.2f m, NEES %.3f, within 3 sigma in %d/%d runs\n", tp_rmse,
              st.crossing.Nees(), st.crossing.in3, st.crossing.n);
  EXPECT_EQ(st.crossing.n, runs);
  EXPECT_GE(st.crossing.in3, static_cast<int>(0.95 * runs));
  EXPECT_LT(tp_rmse, 20.0);
}

INSTANTIATE_TEST_SUITE_P(Estimators, PaperMonteCarlo, ::testing::Values(Estimator::kMse, Estimator::kEkf),
                         [](const auto& param_info) { return std::string(ToString(param_info.param)); });

}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// docs/design.md, measured fact: a transponder delay treated as white noise (the
// paper's §3) leaks into the radar biases; estimated as a nuisance it does not.
TEST(PaperMonteCarloNuisance, DelayAsNoisePoisonsTheRangeBias) {
  sim::Scenario base = sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml");
  const int runs = 60;
  auto rmse_dr = [&](bool nuisance, double* nees) {
    double se = 0.0, ne = 0.0;
    for (int run = 0; run < runs; ++run) {
      const sim::SimOutput out = sim::Simulate(base, 5000 + run);
      PipelineOptions o = out.options;
      o.estimation.transponder_nuisance = nuisance;
      Pipeline p(o);
      test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
      for (int r = 0; r < 2; ++r) {
        const RadarEstimate& e = p.radar_estimate(r);
        const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
        se += err[0] * err[0];
        ne += err.dot(e.covariance.ldlt().solve(err));
      }
    }
    *nees = ne / (2 * runs);
    return std::sqrt(se / (2 * runs));
  };
  double nees_noise = 0.0, nees_nuisance = 0.0;
  const double as_noise = rmse_dr(false, &nees_noise);
  const double as_nuisance = rmse_dr(true, &nees_nuisance);
  std::printf("delta-R RMSE: delays as noise %.1f m (NEES %.1f), as nuisance %.1f m (NEES %.2f)\n", as_noise,
              nees_noise, as_nuisance, nees_nuisance);
  EXPECT_GT(as_noise, 2.0 * as_nuisance);
  EXPECT_GT(nees_noise, 10.0);   // and its σ is dishonest
  EXPECT_LT(nees_nuisance, 4.0);
}

}  // namespace
}  // namespace ssrbias
