// Scale benchmark of the network estimator (Google Benchmark): a 30-radar,
// 2,000-aircraft scenario against the paper's two radars.
//   plot_ns        per-plot path (validate, correct, pair/group, accumulate),
//                  plots that close a block excluded
//   block_ms_*     the block path (all pairs / the network filter, the
//                  combination, the transponder restarts), median and max,
//                  after the first block; first_block_ms the cold start
//   heap_MB        heap held by the pipeline after the run (glibc mallinfo2)
//   plot_cpu_ns, block_cpu_ms_median, first_block_cpu_ms: the same in
//                  thread CPU time (read every 64 plots; a segment holding a
//                  block's plot gives the block its CPU beyond the segment's
//                  other plots at the clean segments' mean), what a loaded
//                  machine does not inflate
//   peak_rss_MB    the process's peak RSS so far (getrusage; the simulated
//                  input included)
//   realtime_cpu   the per-plot path's CPU share at the scenario's real plot
//                  rate (plots / simulated time), one core
// A national network: 8 × 8 radars (the limit before the radar
// sets were widened) and 10 × 10 (100 radars; the limit is now kMaxRadars,
// 128), 150 km apart, 250 km coverage, each at its own scan period
// 4–4.75 s, 10,000 aircraft, 180 s of data (three 60 s blocks): BM_National*.
// Run: build/tests/bench/network_bench --benchmark_counters_tabular=true
//      build/tests/bench/network_bench --benchmark_filter=National --benchmark_counters_tabular=true
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <benchmark/benchmark.h>

#include <malloc.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace ssrbias {
namespace {

double ThreadCpuNs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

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

const sim::SimOutput& Scenario(int cols, int rows, int aircraft, double duration_s) {
  static std::map<std::tuple<int, int, int, double>, std::unique_ptr<sim::SimOutput>> cache;
  auto& slot = cache[{cols, rows, aircraft, duration_s}];
  if (!slot) slot = std::make_unique<sim::SimOutput>(sim::Simulate(Grid(cols, rows, aircraft, duration_s), 7));
  return *slot;
}

void Run(benchmark::State& state, int cols, int rows, int aircraft, int scheme, Coupling coupling,
         double duration_s = 300.0, bool time_bias = false) {
  const sim::SimOutput& out = Scenario(cols, rows, aircraft, duration_s);
  PipelineOptions o = out.options;
  o.estimation.scheme = scheme;
  o.estimation.coupling = coupling;
  o.estimation.time_bias = time_bias;
  std::vector<double> plot_ns, block_ms, block_cpu_ms;
  double heap = 0.0, first_block_ms = 0.0, plot_cpu_ns = 0.0, first_block_cpu_ms = 0.0;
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
    // CPU segments of 64 plots: (cpu ns, plots, blocks fired in it).
    struct Segment {
      double cpu_ns = 0.0;
      int plots = 0;
      int blocks = 0;
    };
    std::vector<Segment> segments;
    Segment seg;
    double cpu0 = ThreadCpuNs();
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
        ++seg.blocks;
      } else {
        plot_total += ns;
        ++plot_count;
      }
      if (++seg.plots == 64) {
        const double cpu1 = ThreadCpuNs();
        seg.cpu_ns = cpu1 - cpu0;
        cpu0 = cpu1;
        segments.push_back(seg);
        seg = Segment{};
      }
    }
    p->Finish();
    if (!blocks.empty()) {
      first_block_ms = blocks.front();
      blocks.erase(blocks.begin());
    }
    heap = static_cast<double>(mallinfo2().uordblks - heap0);
    const double per_plot = plot_total / static_cast<double>(plot_count);
    double clean_cpu = 0.0, clean_plots = 0.0;
    for (const Segment& g : segments) {
      if (g.blocks == 0) {
        clean_cpu += g.cpu_ns;
        clean_plots += g.plots;
      }
    }
    const double cpu_per_plot = clean_plots > 0 ? clean_cpu / clean_plots : 0.0;
    std::vector<double> block_cpu;
    for (const Segment& g : segments) {
      if (g.blocks > 0) block_cpu.push_back((g.cpu_ns - (g.plots - g.blocks) * cpu_per_plot) * 1e-6 / g.blocks);
    }
    if (plot_ns.empty() || per_plot < plot_ns.back()) {
      plot_ns.assign(1, per_plot);
      block_ms = blocks;
      plot_cpu_ns = cpu_per_plot;
      first_block_cpu_ms = block_cpu.empty() ? 0.0 : block_cpu.front();
      block_cpu_ms.assign(block_cpu.begin() + (block_cpu.empty() ? 0 : 1), block_cpu.end());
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
  std::sort(block_cpu_ms.begin(), block_cpu_ms.end());
  state.counters["plot_cpu_ns"] = plot_cpu_ns;
  state.counters["block_cpu_ms_median"] = block_cpu_ms.empty() ? 0.0 : block_cpu_ms[block_cpu_ms.size() / 2];
  state.counters["first_block_cpu_ms"] = first_block_cpu_ms;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["peak_rss_MB"] = static_cast<double>(ru.ru_maxrss) / 1024.0;
  const double rate = static_cast<double>(out.plots.size()) / duration_s;
  state.counters["plots_per_s"] = rate;
  state.counters["realtime_cpu"] = rate * plot_cpu_ns * 1e-9;
}

// Paper geometry: 2 radars, 200 aircraft (the reference for plot_ns).
void BM_TwoRadars(benchmark::State& s) { Run(s, 2, 1, 200, 4, Coupling::kAuto); }
void BM_TwoRadarsPairFilter(benchmark::State& s) { Run(s, 2, 1, 200, 4, Coupling::kPair); }
// The same traffic as the 30-radar case (2,000 aircraft): the per-plot
// reference at equal working set.
void BM_TwoRadars2000(benchmark::State& s) { Run(s, 2, 1, 2000, 4, Coupling::kAuto); }
// 30 radars (6 × 5, 150 km apart, 250 km coverage), 2,000 aircraft.
void BM_ThirtyRadarsNetwork(benchmark::State& s) { Run(s, 6, 5, 2000, 4, Coupling::kNetwork); }
// The same with the time-stamp bias estimated (estimation.time_bias: 4N terms).
void BM_ThirtyRadarsNetworkTimeBias(benchmark::State& s) { Run(s, 6, 5, 2000, 4, Coupling::kNetwork, 300.0, true); }
void BM_ThirtyRadarsPairFilters(benchmark::State& s) { Run(s, 6, 5, 2000, 4, Coupling::kPair); }
void BM_ThirtyRadarsScheme2(benchmark::State& s) { Run(s, 6, 5, 2000, 2, Coupling::kAuto); }
// Memory scaling: half the aircraft, half the radars.
void BM_ThirtyRadarsNetwork1000(benchmark::State& s) { Run(s, 6, 5, 1000, 4, Coupling::kNetwork); }
void BM_FifteenRadarsNetwork2000(benchmark::State& s) { Run(s, 5, 3, 2000, 4, Coupling::kNetwork); }
// A national network in one process: 64 radars (8 × 8), 10,000 aircraft,
// 180 s (three blocks), the joint network filter and the per-pair bank.
void BM_NationalNetwork(benchmark::State& s) { Run(s, 8, 8, 10000, 4, Coupling::kNetwork, 180.0); }
void BM_NationalPairFilters(benchmark::State& s) { Run(s, 8, 8, 10000, 4, Coupling::kPair, 180.0); }
// 100 radars (10 × 10), 10,000 aircraft over the larger grid.
void BM_National100Network(benchmark::State& s) { Run(s, 10, 10, 10000, 4, Coupling::kNetwork, 180.0); }
void BM_National100PairFilters(benchmark::State& s) { Run(s, 10, 10, 10000, 4, Coupling::kPair, 180.0); }

BENCHMARK(BM_TwoRadars)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoRadarsPairFilter)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwoRadars2000)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsNetwork)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsNetworkTimeBias)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsPairFilters)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsScheme2)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThirtyRadarsNetwork1000)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FifteenRadarsNetwork2000)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NationalNetwork)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NationalPairFilters)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_National100Network)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_National100PairFilters)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ssrbias

BENCHMARK_MAIN();
