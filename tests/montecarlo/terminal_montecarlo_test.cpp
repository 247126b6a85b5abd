// Monte Carlo of terminal-area traffic on the shipped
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
// tools/terminal_montecarlo.sh) is held to ±0.3 and 1.2 exactly and gives
// the README's figures.
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// `drop` (optional) removes track states (a feed with outages).
TermStats RunTerminal(const sim::Scenario& base, bool tracks, int runs, std::uint64_t seed0,
                      const std::function<void(PipelineOptions*)>& tweak = {},
                      const std::function<bool(const TrackState&)>& drop = {}) {
  sim::Scenario sc = base;
  sc.generate_tracks = tracks;
  TermStats st;
  for (int run = 0; run < runs; ++run) {
    sim::SimOutput out = sim::Simulate(sc, seed0 + run);
    if (drop) std::erase_if(out.tracks, drop);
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
    st.counters.pairs_manoeuvre += c.pairs_manoeuvre;
    st.counters.plots_in += c.plots_in;
  }
  st.runs = runs;
  return st;
}

void Print(const char* what, const TermStats& st) {
  std::printf("%s (%d runs): pairs %.0f/run, gated %.0f/run, no velocity %.0f/run, manoeuvre %.0f/run\n", what,
              st.runs, double(st.counters.pairs) / st.runs, double(st.counters.pairs_gated) / st.runs,
              double(st.counters.pairs_no_velocity) / st.runs, double(st.counters.pairs_manoeuvre) / st.runs);
  for (int i = 0; i < 9; ++i)
    std::printf("  T%d %-7s mean z %+6.2f  RMS z %5.2f  mean sigma %.4g\n", i / 3 + 1, kTerm[i % 3], st.mean(i),
                st.rms(i), st.mean_sigma(i));
}

// At the full count (≥ 100 runs: σ of a mean z ≈ 0.1) the bounds
// as they are; with fewer runs (SSRBIAS_TERMINAL_RUNS) widened by the
// sampling error, 3/√n − 0.3 on the mean and 1/√n on the RMS.
void ExpectUnbiased(const TermStats& st) {
  const double n = st.runs;
  const double tol = std::max(0.3, 3.0 / std::sqrt(n));
  const double rms = n >= 100 ? 1.2 : 1.2 + 1.0 / std::sqrt(n);
  for (int i = 0; i < 9; ++i) {
    EXPECT_LE(std::abs(st.mean(i)), tol) << "T" << i / 3 + 1 << " " << kTerm[i % 3];
    EXPECT_LE(st.rms(i), rms) << "T" << i / 3 + 1 << " " << kTerm[i % 3];
  }
}

// SSRBIAS_TERMINAL_SCENARIO names another 3-radar scenario to run the same
// tests on: tools/recorded_montecarlo.sh gives one flying recorded
// trajectories (ssrbias-trajectories), which the repository does not hold.
sim::Scenario Terminal() {
  const char* other = std::getenv("SSRBIAS_TERMINAL_SCENARIO");
  return sim::LoadScenario(other != nullptr && *other != '\0'
                               ? std::string(other)
                               : std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/terminal_3radar.yaml"));
}

constexpr int kRuns = 40;  // ctest; tools/terminal_montecarlo.sh runs 100 (the README's figures)

TEST(TerminalMonteCarlo, NoTrackFeedIsUnbiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/false, Runs(kRuns), 15000);
  Print("no track feed, own kinematics imm", st);
  ExpectUnbiased(st);
  EXPECT_GT(st.counters.pairs_manoeuvre, 0);
}

TEST(TerminalMonteCarlo, TrackerVelocitiesAreUnbiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/true, Runs(kRuns), 15000);
  Print("tracker velocities", st);
  ExpectUnbiased(st);
}

// Tracks that stop for 2 min in every 5 (a feed dropping out): the own
// estimate takes over and hands back.
TEST(TerminalMonteCarlo, TrackFeedDroppingOutIsUnbiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/true, Runs(kRuns), 15000, {},
                                   [](const TrackState& t) { return std::fmod(t.time_s, 300.0) >= 180.0; });
  Print("tracker velocities, 2 min outage every 5 min", st);
  ExpectUnbiased(st);
}

// The failure, kept as a measurement: the constant-velocity own
// filter of earlier versions is biased on this traffic (the test that the
// scenario can tell a biased kinematic model from an unbiased one).
TEST(TerminalMonteCarlo, ConstantVelocityOwnFilterIsBiased) {
  const TermStats st = RunTerminal(Terminal(), /*tracks=*/false, Runs(kRuns), 15000,
                                   [](PipelineOptions* o) { o->estimation.own_kinematics = OwnKinematics::kCv; });
  Print("no track feed, own kinematics cv (earlier versions)", st);
  double worst = 0.0, worst_rms = 0.0;
  for (int i = 0; i < 9; ++i) worst = std::max(worst, std::abs(st.mean(i))), worst_rms = std::max(worst_rms, st.rms(i));
  EXPECT_GT(worst, 1.0);
  EXPECT_GT(worst_rms, 1.5);
}

// What the manoeuvre exclusions cost and buy: the same runs with every pair
// in (the imm's variance only). The σ ratio is the information lost.
TEST(TerminalMonteCarlo, ManoeuvreExclusionsCostLittleInformation) {
  const int runs = Runs(kRuns);
  const TermStats with = RunTerminal(Terminal(), false, runs, 15000);
  const TermStats without = RunTerminal(Terminal(), false, runs, 15000,
                                        [](PipelineOptions* o) { o->estimation.manoeuvre_exclusion = false; });
  Print("no track feed, imm without manoeuvre exclusions", without);
  std::printf("pairs excluded for manoeuvre: %.1f%% of pairs\n",
              100.0 * double(with.counters.pairs_manoeuvre) / double(with.counters.pairs + with.counters.pairs_manoeuvre));
  double worst_ratio = 0.0;
  for (int i = 0; i < 9; ++i) {
    const double ratio = with.mean_sigma(i) / without.mean_sigma(i);
    std::printf("  T%d %-7s sigma with/without exclusions %.3f\n", i / 3 + 1, kTerm[i % 3], ratio);
    worst_ratio = std::max(worst_ratio, ratio);
  }
  // Measured: 0.98–1.00. Leaving a manoeuvring member out closes the
  // network group, so the next plots start a new group with short
  // extrapolations instead of joining one across a long gap: the exclusions
  // lose ~5% of the pairs and no information.
  EXPECT_LT(worst_ratio, 1.10);
  EXPECT_EQ(without.counters.pairs_manoeuvre, 0);
}

}  // namespace
}  // namespace ssrbias
