// Core benchmarks (Google Benchmark): the per-plot pipeline in memory and
// the block path. Run: build/tests/bench/core_bench --benchmark_repetitions=5
#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "test_scenario.hpp"

#include <benchmark/benchmark.h>

#include <random>

namespace ssrbias {
namespace {

// The paper's two radars with `n` aircraft for `duration` seconds.
test::TestScenario Busy(int n, double duration) {
  test::TestScenario sc;
  sc.options = test::TwoRadarOptions();
  sc.truth = {RadarBias{100.0, 3.2e-4, 0.04 * kDegToRad}, RadarBias{-60.0, -1.6e-4, -0.03 * kDegToRad}};
  sc.duration_s = duration;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(-150000.0, 350000.0), uy(-250000.0, 250000.0), uh(0, 2 * kPi),
      us(120.0, 250.0), ub(-30.0, 30.0);
  for (int k = 0; k < n; ++k) {
    const double h = uh(rng), s = us(rng);
    sc.aircraft.push_back({Vec2(ux(rng), uy(rng)), Vec2(s * std::sin(h), s * std::cos(h)), ub(rng)});
  }
  test::Generate(&sc, true, 2);
  return sc;
}

void Feed(Pipeline& p, const test::TestScenario& sc, CorrectedPlot* out) {
  std::size_t ti = 0;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    benchmark::DoNotOptimize(p.Process(pl, out));
    if (p.has_reports()) benchmark::DoNotOptimize(p.TakeReports());  // as the service does after each plot
  }
}

// Whole pipeline per plot: validate, correct, transponder EKF, pairing, block
// accumulation, and the block path every 60 s of data (included in the time).
void BM_PipelinePlots(benchmark::State& state) {
  const auto sc = Busy(static_cast<int>(state.range(0)), 1800.0);
  PipelineOptions o = sc.options;
  o.estimation.estimator = static_cast<Estimator>(state.range(1));
  CorrectedPlot out;
  for (auto _ : state) {
    Pipeline p(o);
    Feed(p, sc, &out);
    p.Finish();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sc.plots.size()));
  state.counters["plots"] = static_cast<double>(sc.plots.size());
}
BENCHMARK(BM_PipelinePlots)
    ->ArgsProduct({{10, 200}, {static_cast<int>(Estimator::kMse), static_cast<int>(Estimator::kLse),
                               static_cast<int>(Estimator::kEkf)}})
    ->ArgNames({"aircraft", "estimator"})
    ->Unit(benchmark::kMillisecond);

// Without a track feed: the pipeline's own per-aircraft velocity filter.
void BM_PipelinePlotsOwnVelocity(benchmark::State& state) {
  const auto sc = Busy(200, 1800.0);
  CorrectedPlot out;
  for (auto _ : state) {
    Pipeline p(sc.options);
    for (const auto& pl : sc.plots) benchmark::DoNotOptimize(p.Process(pl, &out));
    p.Finish();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sc.plots.size()));
}
BENCHMARK(BM_PipelinePlotsOwnVelocity)->Unit(benchmark::kMillisecond);

// The identity check's cost (identity_check.hpp): the plots carry a track
// number, a Mode S address and a Mode 3/A code, as a tracker's CSV does;
// identity_check 0 (off) / 1 (on), the same plots (the addresses also send
// both through the ADS-B stage).
void BM_PipelinePlotsIdentity(benchmark::State& state) {
  auto sc = Busy(200, 1800.0);
  for (Plot& p : sc.plots) {
    p.identity_kind = IdentityKind::kTrack;
    p.mode_s = 0x400000u + static_cast<std::uint32_t>(p.aircraft);
    p.mode_3a = static_cast<std::uint16_t>(01000 + p.aircraft);
  }
  PipelineOptions o = sc.options;
  o.estimation.identity_check = state.range(0) != 0;
  CorrectedPlot out;
  for (auto _ : state) {
    Pipeline p(o);
    Feed(p, sc, &out);
    p.Finish();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(sc.plots.size()));
}
BENCHMARK(BM_PipelinePlotsIdentity)->Arg(0)->Arg(1)->ArgName("identity_check")->Unit(benchmark::kMillisecond);

// One MSE block solve of a pair with `n` aircraft slots (eq. 34 + Schur).
void BM_MseBlockSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  BlockAccumulator acc;
  acc.EnsureSlots(n);
  for (int k = 0; k < 20 * n; ++k) {
    PairSample s;
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 6; ++j) s.H(i, j) = g(rng) * (j % 3 == 1 ? 1e5 : 1.0);
    s.h = Vec2(g(rng), g(rng));
    s.z = Vec2(g(rng), g(rng));
    s.R = Mat2::Identity() * 900.0;
    s.slot = k % n;
    acc.Add(s);
  }
  EstimationOptions o;
  o.max_condition_number = 1e300;
  for (auto _ : state) benchmark::DoNotOptimize(SolveMse(acc, Mat6::Zero(), 1.0 / 900.0, o));
}
BENCHMARK(BM_MseBlockSolve)->Arg(10)->Arg(100)->Arg(2000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ssrbias

BENCHMARK_MAIN();
