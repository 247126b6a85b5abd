// The paper's four schemes (§6) compared on a simulated network, Monte Carlo
// with fixed seeds: RMSE / CRLB per bias term (CRLB from the joint
// 3N-parameter Fisher information of the network, network_cramer_rao.hpp),
// mean NEES of the per-radar estimates, and block-solve time. Prints the
// README's markdown table. Run through tools/compare_schemes.sh.
//
//   compare_schemes --scenario config/scenarios/network_4radar.yaml [--runs 100] [--seed 1000]
#include "ssrbias/core/cramer_rao.hpp"
#include "ssrbias/core/network_cramer_rao.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

using namespace ssrbias;

struct Variant {
  const char* name;
  int scheme;
  Coupling coupling;
};

const Variant kVariants[] = {
    {"1 combination of totals, then time filter", 1, Coupling::kAuto},
    {"2 combination of differential corrections, then time filter", 2, Coupling::kAuto},
    {"3 uncoupled per-pair time filters, then combination", 3, Coupling::kAuto},
    {"4 coupled per-pair filters (Fig. 5), then combination", 4, Coupling::kPair},
    {"4 coupled, network filter (default)", 4, Coupling::kNetwork},
};
constexpr int kN = sizeof(kVariants) / sizeof(kVariants[0]);

struct Acc {
  std::vector<double> se;  // per term
  double nees = 0.0;
  int nees_n = 0;
  std::vector<double> block_ms;  ///< after the first block of each run
  std::vector<double> first_ms;  ///< the first block (cold start: Gauss–Newton iterations)
};

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path;
  int runs = 100;
  std::uint64_t seed = 1000;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scenario") && i + 1 < argc) scenario_path = argv[++i];
    else if (!std::strcmp(argv[i], "--runs") && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: compare_schemes --scenario S.yaml [--runs N] [--seed S]\n");
      return 2;
    }
  }
  if (scenario_path.empty() || runs < 1) {
    std::fprintf(stderr, "usage: compare_schemes --scenario S.yaml [--runs N] [--seed S]\n");
    return 2;
  }
  sim::Scenario base;
  try {
    base = sim::LoadScenario(scenario_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  const int n = static_cast<int>(base.radars.size());
  std::vector<Acc> acc(kN);
  for (auto& a : acc) a.se.assign(3 * n, 0.0);
  std::vector<double> crlb(3 * n, 0.0), crlb_pairwise(3 * n, 0.0);
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(base, seed + run);
    const CramerRaoResult crb =
        NetworkCramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks, &out.aircraft_ids);
    const CramerRaoResult naive = CramerRaoBound(out.options, out.radar_biases, out.plots, out.tracks);
    if (!crb.ok() || !naive.ok()) {
      std::fprintf(stderr, "run %d: Fisher information singular\n", run);
      return 1;
    }
    for (int k = 0; k < 3 * n; ++k) {
      crlb[k] += crb.covariance(k, k);
      crlb_pairwise[k] += naive.covariance(k, k);
    }
    for (int v = 0; v < kN; ++v) {
      PipelineOptions o = out.options;
      o.estimation.scheme = kVariants[v].scheme;
      o.estimation.coupling = kVariants[v].coupling;
      Pipeline p(o);
      for (const auto& id : out.aircraft_ids) p.aircraft().Intern(id);
      std::size_t ti = 0;
      CorrectedPlot c;
      for (const auto& pl : out.plots) {
        while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p.OnTrack(out.tracks[ti++]);
        const std::int64_t before = p.blocks_fired();
        const auto t0 = std::chrono::steady_clock::now();
        (void)p.Process(pl, &c);
        const auto t1 = std::chrono::steady_clock::now();
        if (p.blocks_fired() != before) {  // this plot closed a block: the block path (one plot included)
          const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
          (before == 0 ? acc[v].first_ms : acc[v].block_ms).push_back(ms);
        }
      }
      p.Finish();
      for (int r = 0; r < n; ++r) {
        const RadarEstimate& e = p.radar_estimate(r);
        const Vec3 err = e.bias.vec() - out.radar_biases[r].vec();
        if (e.status == EstimateStatus::kNoEstimate) continue;
        acc[v].nees += err.dot(e.covariance.ldlt().solve(err));
        acc[v].nees_n++;
        for (int k = 0; k < 3; ++k) acc[v].se[3 * r + k] += err[k] * err[k];
      }
    }
  }
  // Per term type: mean and worst over the radars of RMSE/CRLB.
  std::printf("\n%s — %d radars, %d Monte Carlo runs (seeds %llu…), CRLB: network bound (network_cramer_rao.hpp)\n\n",
              scenario_path.c_str(), n, runs, static_cast<unsigned long long>(seed));
  std::printf("| scheme | ΔR RMSE/CRLB mean (worst) | K RMSE/CRLB mean (worst) | Δθ RMSE/CRLB mean (worst) | mean NEES (3 = consistent) | block solve median / max (ms) | first block (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int v = 0; v < kN; ++v) {
    std::printf("| %s |", kVariants[v].name);
    for (int t = 0; t < 3; ++t) {
      double mean = 0.0, worst = 0.0;
      for (int r = 0; r < n; ++r) {
        const double ratio = std::sqrt(acc[v].se[3 * r + t] / crlb[3 * r + t]);
        mean += ratio / n;
        worst = std::max(worst, ratio);
      }
      std::printf(" %.2f (%.2f) |", mean, worst);
    }
    auto& b = acc[v].block_ms;
    auto& f = acc[v].first_ms;
    std::sort(b.begin(), b.end());
    std::sort(f.begin(), f.end());
    const double med = b.empty() ? 0.0 : b[b.size() / 2], mx = b.empty() ? 0.0 : b.back();
    std::printf(" %.2f | %.3f / %.3f | %.2f |\n", acc[v].nees / std::max(1, acc[v].nees_n), med, mx,
                f.empty() ? 0.0 : f[f.size() / 2]);
  }
  std::printf("\nPair-wise bound (cramer_rao.hpp, every pair difference counted as independent) / network bound, σ ratio:");
  for (int t = 0; t < 3; ++t) {
    double mean = 0.0;
    for (int r = 0; r < n; ++r) mean += std::sqrt(crlb_pairwise[3 * r + t] / crlb[3 * r + t]) / n;
    std::printf(" %s %.2f", t == 0 ? "ΔR" : (t == 1 ? "K" : "Δθ"), mean);
  }
  std::printf("\n");
  return 0;
}
