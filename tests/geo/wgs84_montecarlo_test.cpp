// Monte Carlo on the WGS-84 scenarios (config/scenarios/*_wgs84.yaml), fixed
// seeds: the same accuracy as on the flat one (tests/montecarlo) — each bias
// RMSE within 1.25× its Cramér–Rao bound (Bayesian, delays as nuisance
// parameters with their prior, through the wgs84 projection), mean NEES of
// the radar biases inside its 95% band.
//
// Every run redraws the noise, the antenna phases and the aircraft delays
// (from the prior N(0, σ_b²), so the estimator's model is the truth; the
// crossing aircraft of the paper scenario keeps its 50 m in the accuracy
// experiment, as in the flat test). The regional scenario also redraws the
// traffic each run; its bound is averaged over the runs. The bound is that of
// the network filter (scheme 4 with coupling auto/network: plot groups,
// NetworkCramerRaoBound); the pairwise bound is printed beside it. Each
// scenario also runs its flat twin — the same scenario, seeds and noise
// draws simulated and processed flat — for "the same accuracy as flat".

#include "ssrbias/core/cramer_rao.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/simulate.hpp"
#include "ssrbias/sim/wgs84_scenario_yaml.hpp"
#include "ssrbias/sim/wgs84_simulate.hpp"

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
  explicit Stats(int n) : radars(n), crlb_pair(3 * n, 0.0) {}
  test::RadarErrorStats radars;  ///< against the network bound (the model estimated)
  std::vector<double> crlb_pair;  ///< the pairwise bound, per term
  int runs = 0;
  std::size_t plots = 0;

  void Add(const Pipeline& p, const sim::SimOutput& out, const CramerRaoResult& crb, const CramerRaoResult& crp) {
    for (int r = 0; r < static_cast<int>(out.radar_biases.size()); ++r) {
      radars.Add(r, p.radar_estimate(r), out.radar_biases[r], &crb.covariance);
      for (int k = 0; k < 3; ++k) crlb_pair[3 * r + k] += crp.covariance(3 * r + k, 3 * r + k);
    }
    plots += out.plots.size();
    runs++;
  }
};

Stats RunMonteCarlo(const sim::Wgs84Scenario& base, int runs, bool keep_crossing_delay, std::uint64_t seed0) {
  const int nr = static_cast<int>(base.base.radars.size());
  Stats st(nr);
  const auto projection = sim::ServiceProjection(base);
  for (int run = 0; run < runs; ++run) {
    sim::Wgs84Scenario scenario = base;
    std::mt19937_64 rng(seed0 + 7 * run);
    std::normal_distribution<double> fleet(0.0, scenario.base.estimation.transponder_prior_sigma_m);
    for (auto& a : scenario.base.aircraft)
      if (!(keep_crossing_delay && a.track_id == "1001")) a.transponder_bias_m = fleet(rng);
    const sim::Wgs84SimOutput w = sim::SimulateWgs84(scenario, seed0 + run);
    const sim::SimOutput& out = w.sim;
    Pipeline p(out.options, projection);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
    const CramerRaoResult crb = NetworkCramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks,
                                                      &out.aircraft_ids, projection.get());
    const CramerRaoResult crp =
        CramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks, projection.get());
    EXPECT_TRUE(crb.ok() && crp.ok());
    if (!crb.ok() || !crp.ok()) continue;
    st.Add(p, out, crb, crp);
  }
  return st;
}

// The same network and traffic simulated and processed flat (the paper's
// model: radars at their plane positions, ground range): the yardstick of
// "the same accuracy as on the flat one" for the network.
Stats RunFlatMonteCarlo(const sim::Wgs84Scenario& base, int runs, std::uint64_t seed0) {
  const int nr = static_cast<int>(base.base.radars.size());
  Stats st(nr);
  for (int run = 0; run < runs; ++run) {
    sim::Scenario scenario = base.base;
    std::mt19937_64 rng(seed0 + 7 * run);
    std::normal_distribution<double> fleet(0.0, scenario.estimation.transponder_prior_sigma_m);
    for (auto& a : scenario.aircraft) a.transponder_bias_m = fleet(rng);
    const sim::SimOutput out = sim::Simulate(scenario, seed0 + run);
    Pipeline p(out.options);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
    const CramerRaoResult crb =
        NetworkCramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks, &out.aircraft_ids);
    const CramerRaoResult crp = CramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks);
    if (!crb.ok() || !crp.ok()) continue;
    st.Add(p, out, crb, crp);
  }
  return st;
}

void ExpectAtTheBound(const Stats& st, const std::vector<RadarSite>& radars, const char* label) {
  const char* names[3] = {"range_bias_m", "range_gain", "azimuth_bias_deg"};
  const double unit[3] = {1.0, 1.0, kRadToDeg};
  std::printf("[ metrics ] %s: %d runs, %.0f plots/run\n", label, st.runs,
              static_cast<double>(st.plots) / std::max(st.runs, 1));
  const test::RadarErrorStats& e = st.radars;
  for (std::size_t i = 0; i < e.se.size(); ++i) {
    const double rmse = e.Rmse(i, st.runs), bound = e.Bound(i, st.runs);
    std::printf("[ metrics ]   %-4s %-17s RMSE %-10.4g CRLB %-10.4g ratio %.3f  (pairwise bound: ratio %.3f)\n",
                radars[i / 3].id.c_str(), names[i % 3], rmse * unit[i % 3], bound * unit[i % 3], rmse / bound,
                std::sqrt(e.se[i] / st.crlb_pair[i]));
    EXPECT_LE(rmse, 1.25 * bound) << label << " " << radars[i / 3].id << " " << names[i % 3];
  }
  const auto [lo, hi] = NeesBand(e.nees_n, 3);
  const double nees = e.Nees();
  std::printf("[ metrics ]   radar-bias NEES %.3f, 95%% band [%.3f, %.3f]\n", nees, lo, hi);
  EXPECT_GT(nees, lo) << label;
  EXPECT_LT(nees, hi) << label;
}

std::vector<RadarSite> Sites(const sim::Wgs84Scenario& s) {
  std::vector<RadarSite> v;
  for (const auto& r : s.base.radars) v.push_back(r.site);
  return v;
}

TEST(Wgs84MonteCarlo, PaperTwoRadarsCentralSpainAtTheBound) {
  const sim::Wgs84Scenario base =
      sim::LoadWgs84ScenarioFile(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar_wgs84.yaml").scenario;
  const Stats st = RunMonteCarlo(base, 150, /*keep_crossing_delay=*/false, 31000);
  ExpectAtTheBound(st, Sites(base), "paper_2radar_wgs84");
  // The flat twin (same traffic, seeds and noise, flat world), for the README.
  const Stats f = RunFlatMonteCarlo(base, 150, 31000);
  for (std::size_t i = 0; i < f.radars.se.size(); ++i)
    std::printf("[ metrics ]   flat twin %s term %zu: RMSE/CRLB %.3f\n", base.base.radars[i / 3].site.id.c_str(), i % 3,
                std::sqrt(f.radars.se[i] / f.radars.crlb[i]));
  std::printf("[ metrics ]   flat twin NEES %.3f\n", f.radars.Nees());
}

TEST(Wgs84MonteCarlo, PaperTwoRadarsCrossingDelayOf50m) {
  const sim::Wgs84Scenario base =
      sim::LoadWgs84ScenarioFile(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar_wgs84.yaml").scenario;
  const Stats st = RunMonteCarlo(base, 150, /*keep_crossing_delay=*/true, 32000);
  // The paper's case: only the accuracy (the 50 m delay is 1.7σ of the prior,
  // so NEES is not expected to be χ²; the flat test does the same).
  const int runs = st.runs;
  for (std::size_t i = 0; i < st.radars.se.size(); ++i) {
    const double rmse = st.radars.Rmse(i, runs), bound = st.radars.Bound(i, runs);
    std::printf("[ metrics ] paper case (b = 50 m) %s term %zu: RMSE/CRLB %.3f\n",
                base.base.radars[i / 3].site.id.c_str(), i % 3, rmse / bound);
    EXPECT_LE(rmse, 1.25 * bound);
  }
}

// The regional network: each bias at its (network) bound and NEES in band,
// as for the paper scenario; and, on the same network, traffic, seeds and
// noise draws, wgs84 processing of wgs84 data as accurate relative to its
// bound as flat processing of flat data (the flat twin).
TEST(Wgs84MonteCarlo, RegionalFourRadarNetworkAtTheBoundAndAsFlat) {
  const sim::Wgs84Scenario base =
      sim::LoadWgs84ScenarioFile(SSRBIAS_SOURCE_DIR "/config/scenarios/regional_4radar_wgs84.yaml").scenario;
  const int runs = 80;
  const Stats w = RunMonteCarlo(base, runs, false, 41000);
  const Stats f = RunFlatMonteCarlo(base, runs, 41000);
  ASSERT_EQ(w.runs, runs);
  ASSERT_EQ(f.runs, runs);
  ExpectAtTheBound(w, Sites(base), "regional_4radar_wgs84");
  const char* names[3] = {"range_bias_m", "range_gain", "azimuth_bias_deg"};
  for (std::size_t i = 0; i < w.radars.se.size(); ++i) {
    const double rw = std::sqrt(w.radars.se[i] / w.radars.crlb[i]), rf = std::sqrt(f.radars.se[i] / f.radars.crlb[i]);
    std::printf("[ metrics ]   flat twin %-4s %-17s RMSE/CRLB %.3f (wgs84 %.3f)\n",
                base.base.radars[i / 3].site.id.c_str(), names[i % 3], rf, rw);
    EXPECT_LE(rw, 1.2 * rf) << base.base.radars[i / 3].site.id << " " << names[i % 3];
  }
  const double nw = w.radars.Nees(), nf = f.radars.Nees();
  std::printf("[ metrics ]   flat twin NEES %.3f (wgs84 %.3f), %.0f plots/run (wgs84 %.0f)\n", nf, nw,
              static_cast<double>(f.plots) / runs, static_cast<double>(w.plots) / runs);
  EXPECT_NEAR(nw / nf, 1.0, 0.2);
}

}  // namespace
}  // namespace ssrbias
