// Scale benchmark of the network estimator (Google Benchmark): a 30-radar,
// 2,000-aircraft scenario against the paper's two radars.
//   plot_ns        per-plot path (validate, correct, pair/group, accumulate),
//                  plots that close a block excluded
//   block_ms_*     the block path (all pairs / the network filter, the
//                  combination, the transponder restarts), median and max,
//                  after the first block; first_block_ms the cold start
//   heap_MB        heap held by the pipeline after the run (glibc mallinfo2)
// Run: build/tests/bench/network_bench --benchmark_counters_tabular=true
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace ssrbias {
namespace {

// Radars on a grid, `spacing` apart, each with `range` of coverage;
// `aircraft` random manoeuvring aircraft over the grid, delays N(0, 30 m).
sim::Scenario Grid(int cols, int rows, int aircraft, double duration_s) {
  sim::Scenario sc;
  const double spacing = 150000.0;
  int k = 0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i, ++k) {
      sim::SimRadar r;
      char id[16];
      std::snprintf(id, sizeof id, "R%d", k + 1);
      r.site.id = id;
      r.site.x_m = (i - 0.5 * (cols - 1)) * spacing;
      r.site.y_m = (j - 0.5 * (rows - 1)) * spacing;
      r.site.max_range_m = cols * rows <= 2 ? 474000.0 : 250000.0;
      r.site.scan_period_s = 4.0 + 0.25 * (k % 4);
      r.site.sigma_range_m = k % 2 == 0 ? 30.0 : 15.0;
      r.site.sigma_azimuth_rad = (k % 2 == 0 ? 0.05 : 0.035) * kDegToRad;
      r.bias = RadarBias{20.0 + 10.0 * (k % 7) - 30.0, (k % 5 - 2) * 1e-4, ((k % 9) - 4) * 0.01 * kDegToRad};
      sc.radars.push_back(r);
    }
  }
  const double half_x = std::max(0.5 * (cols - 1) * spacing + 50000.0, 150000.0);
  const double half_y = std::max(0.5 * (rows - 1) * spacing + 50000.0, 150000.0);
  sc.random_aircraft.count = aircraft;
  sc.random_aircraft.x_min_m = -half_x;
  sc.random_aircraft.x_max_m = half_x;
  sc.random_aircraft.y_min_m = -half_y;
  sc.random_aircraft.y_max_m = half_y;
  sc.random_aircraft.transponder_sigma_m = 30.0;
  sc.random_aircraft.seed = 30;
  sc.duration_s = duration_s;
  sc.track_period_s = 4.0;
  sc.track_velocity_sigma_mps = 1.0;
  sc.estimation.track_velocity_sigma_mps = 1.0;
  return sc;
}

const sim::SimOutput& Scenario(int cols, int rows, int aircraft) {
  static std::map<std::tuple<int, int, int>, std::unique_ptr<sim::SimOutput>> cache;
  auto& slot = cache[{cols, rows, aircraft}];
  if (!slot) slot = std::make_unique<sim::SimOutput>(sim::Simulate(Grid(cols, rows, aircraft, 300.0), 7));
  return *slot;
}

void Run(benchmark::State& state, int cols, int rows, int aircraft, int scheme, Coupling coupling) {
  const sim::SimOutput& out = Scenario(cols, rows, aircraft);
  PipelineOptions o = out.options;
  o.estimation.scheme = scheme;
  o.estimation.coupling = coupling;
  std::vector<double> plot_ns, block_ms;
  double heap = 0.0, first_block_ms = 0.0;
  int pairs = 0;
  for (auto _ : state) {  // the figures of the fastest iteration (shared machines)
    std::vector<double> blocks;
    const std::size_t heap0 = mallinfo2().uordblks;
    auto p = std::make_unique<Pipeline>(o);
    for (const auto& id : out.aircraft_ids) p->aircraft().Intern(id);
    std::size_t ti = 0;
    CorrectedPlot c;
    double plot_total = 0.0;
    std::int64_t plot_count = 0;
    for (const auto& pl : out.plots) {
      while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p->OnTrack(out.tracks[ti++]);
      const std::int64_t before = p->blocks_fired();
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(p->Process(pl, &c));
      const auto t1 = std::chrono::steady_clock::now();
      const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count();
      if (p->blocks_fired() != before) {
        blocks.push_back(ns * 1e-6);
        for (const BlockReport& b : p->TakeReports()) pairs = static_cast<int>(b.pair_reports.size());
      } else {
        plot_total += ns;
        ++plot_count;
      }
    }
    p->Finish();
    if (!blocks.empty()) {
      first_block_ms = blocks.front();
      blocks.erase(blocks.begin());
    }
    heap = static_cast<double>(mallinfo2().uordblks - heap0);
    const double per_plot = plot_total / static_cast<double>(plot_count);
    if (plot_ns.empty() || per_plot < plot_ns.back()) {
      plot_ns.assign(1, per_plot);
      block_ms = blocks;
    }
  }
  // Radars that see the aircraft of a plot (true range within coverage): the
  // size of the plot groups, which sets the per-plot work.
  double seen = 0.0;
  for (std::size_t i = 0; i < out.plots.size(); ++i) {
    int m = 0;
    for (const auto& r : o.network.radars)
      m += (out.plot_truth[i].p - Vec2(r.x_m, r.y_m)).norm() <= r.max_range_m ? 1 : 0;
    seen += m;
  }
  state.counters["radars_per_plot"] = seen / static_cast<double>(out.plots.size());
  std::sort(block_ms.begin(), block_ms.end());
  // The first block of a cold start runs the Gauss–Newton iterations over
  // its stored measurements (Bootstrap): reported apart from the steady state.
  state.counters["first_block_ms"] = first_block_ms;
  state.counters["radars"] = cols * rows;
  state.counters["aircraft"] = aircraft;
  state.counters["pairs"] = pairs;
  state.counters["plots"] = static_cast<double>(out.plots.size());
  state.counters["plot_ns"] = plot_ns.empty() ? 0.0 : plot_ns.back();
  state.counters["block_ms_median"] = block_ms.empty() ? 0.0 : block_ms[block_ms.size() / 2];
  state.counters["block_ms_max"] = block_ms.empty() ? 0.0 : block_ms.back();  // steady state
  state.counters["heap_MB"] = heap / 1e6;
}

// Paper geometry: 2 radars, 200 aircraft (the reference for plot_ns).
void BM_TwoRadars(benchmark::State& s) { Run(s, 2, 1, 200, 4, Coupling::kAuto); }
void BM_TwoRadarsPairFilter(benchmark::State& s) { Run(s, 2, 1, 200, 4, Coupling::kPair); }
// The same traffic as the 30-radar case (2,000 aircraft): the per-plot
// reference at equal working set.
void BM_TwoRadars2000(benchmark::State& s) { Run(s, 2, 1, 2000, 4, Coupling::kAuto); }
// 30 radars (6 × 5, 150 km apart, 250 km coverage), 2,000 aircraft.
void BM_ThirtyRadarsNetwork(benchmark::State& s) { Run(s, 6, 5, 2000, 4, Coupling::kNetwork); }
void BM_ThirtyRadarsPairFilters(benchmark::State& s) { Run(s, 6, 5, 2000, 4, Coupling::kPair); }
void BM_ThirtyRadarsScheme2(benchmark::State& s) { Run(s, 6, 5, 2000, 2, Coupling::kAuto); }
// Memory scaling: half the aircraft, half the radars.
void BM_ThirtyRadarsNetwork1000(benchmark::State& s) { Run(s, 6, 5, 1000, 4, Coupling::kNetwork); }
void BM_FifteenRadarsNetwork2000(benchmark::State& s) { Run(s, 5, 3, 2000, 4, Coupling::kNetwork); }

BENCHMARK(BM_TwoRadars)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoRadarsPairFilter)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoRadars2000)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsNetwork)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsPairFilters)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsScheme2)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsNetwork1000)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FifteenRadarsNetwork2000)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ssrbias

BENCHMARK_MAIN();
