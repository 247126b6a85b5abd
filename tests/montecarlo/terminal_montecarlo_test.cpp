// Monte Carlo of terminal-area traffic (issue 15) on the shipped
// config/scenarios/terminal_3radar.yaml: departures accelerating and turning,
// arrivals, holds; three radars. The traffic layout is fixed, only the noise
// changes with the seed, so an error that survives the average over seeds is
// a bias of the method, not noise.
//
// Per term (3 radars × ΔR, K, Δθ): z = (estimate − truth)/σ_reported over
// the runs; mean z within ±tol and RMS z ≤ 1.2, without a track feed (the
// service's own kinematics) and with the tracker's velocities. tol is 0.3
// plus the sampling error of a mean of n z's, 2.5/√n (0.3 alone is ~1σ of
// the mean of 11 runs); the full count (SSRBIAS_TERMINAL_RUNS=100,
// tools/terminal_montecarlo.sh) gives the README's figures.
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

namespace ssrbias {
namespace {

const char* const kTerm[3] = {"dR", "K", "dTheta"};

int Runs(int reduced) {
  const char* env = std::getenv("SSRBIAS_TERMINAL_RUNS");
  if (env != nullptr && std::atoi(env) > 0) return std::atoi(env);
  return reduced;
}

struct TermStats {
  int runs = 0;
  std::array<double, 9> z{}, z2{}, sigma{};
  Counters counters;  ///< summed over the runs
  [[nodiscard]] double mean(int i) const { return z[i] / runs; }
  [[nodiscard]] double rms(int i) const { return std::sqrt(z2[i] / runs); }
  [[nodiscard]] double mean_sigma(int i) const { return sigma[i] / runs; }
};

TermStats RunTerminal(const sim::Scenario& base, bool tracks, int runs, std::uint64_t seed0,
              const std::function<void(PipelineOptions*)>& tweak = {}) {
  sim::Scenario sc = base;
  sc.generate_tracks = tracks;
  TermStats st;
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(sc, seed0 + run);
    PipelineOptions o = out.options;
    if (tweak) tweak(&o);
    Pipeline p(o);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
    for (int r = 0; r < 3; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      EXPECT_EQ(e.status, EstimateStatus::kValid) << "run " << run << " radar " << r;
      const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
      for (int k = 0; k < 3; ++k) {
        const double s = std::sqrt(e.covariance(k, k));
        const double z = err[k] / s;
        st.z[3 * r + k] += z;
        st.z2[3 * r + k] += z * z;
        st.sigma[3 * r + k] += s;
      }
    }
    const Counters& c = p.counters();
    st.counters.pairs += c.pairs;
    st.counters.pairs_gated += c.pairs_gated;
    st.counters.pairs_no_velocity += c.pairs_no_velocity;
    st.counters.plots_in += c.plots_in;
  }
  st.runs = runs;
  return st;
}

void Print(const char* what, const TermStats& st) {
  std::printf("%s (%d runs): pairs %.0f/run, gated %.0f/run, no velocity %.0f/run\n", what, st.runs,
              double(st.counters.pairs) / st.runs, double(st.counters.pairs_gated) / st.runs,
              double(st.counters.pairs_no_velocity) / st.runs);
  for (int i = 0; i < 9; ++i)
    std::printf("  T%d %-7s mean z %+6.2f  RMS z %5.2f  mean sigma %.4g\n", i / 3 + 1, kTerm[i % 3], st.mean(i),
                st.rms(i), st.mean_sigma(i));
}

void ExpectUnbiased(const TermStats& st) {
  const double tol = 0.3 + 2.5 / std::sqrt(static_cast<double>(st.runs));
  for (int i = 0; i < 9; ++i) {
    EXPECT_LE(std::abs(st.mean(i)), tol) << "T" << i / 3 + 1 << " " << kTerm[i % 3];
    EXPECT_LE(st.rms(i), 1.2 + 1.0 / std::sqrt(static_cast<double>(st.runs)))
        << "T" << i / 3 + 1 << " " << kTerm[i % 3];
  }
}

sim::Scenario Terminal() {
  return sim::LoadScenario(SSRBIAS_SOURCE_DIR "/config/scenarios/terminal_3radar.yaml");
}

TEST(TerminalMonteCarlo, NoTrackFeedIsUnbiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/false, Runs(12), 15000);
  Print("no track feed", st);
  ExpectUnbiased(st);
}

TEST(TerminalMonteCarlo, TrackerVelocitiesAreUnbiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/true, Runs(12), 15000);
  Print("tracker velocities", st);
  ExpectUnbiased(st);
}

}  // namespace
}  // namespace ssrbias
