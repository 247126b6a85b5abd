// Cost of the metrics on the per-plot path and of one scrape.
//   build/tests/bench/ops_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "ssrbias/ops/metrics.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

ssrbias::ops::MetricsOptions Options(int radars) {
  ssrbias::ops::MetricsOptions o;
  for (int r = 0; r < radars; ++r) {
    std::string id = std::to_string(r + 1);  // ("R" + to_string(): a GCC 12 -Wrestrict false positive)
    id.insert(id.begin(), 'R');
    o.radars.push_back(id);
  }
  o.reject_reasons = {"not_finite", "unknown_radar", "negative_range", "azimuth_out_of_range", "time_backwards",
                      "beyond_max_range", "edge_unknown_radar", "edge_radar_topic_mismatch", "edge_field_too_long"};
  return o;
}

// What the service does for one corrected plot: received (listener), in, out,
// four stage latencies.
void BM_MetricsPerPlot(benchmark::State& state) {
  ssrbias::ops::Metrics m(Options(2));
  std::int64_t i = 0;
  for (auto _ : state) {
    const auto r = static_cast<ssrbias::RadarIndex>(i & 1);
    m.PlotReceived(r);
    m.PlotIn(r);
    m.ObserveStage(ssrbias::ops::Stage::kQueue, std::chrono::nanoseconds{20000 + (i & 1023)});
    m.ObserveStage(ssrbias::ops::Stage::kProcess, std::chrono::nanoseconds{300 + (i & 255)});
    m.ObserveStage(ssrbias::ops::Stage::kWrite, std::chrono::nanoseconds{15000 + (i & 4095)});
    m.ObserveStage(ssrbias::ops::Stage::kTotal, std::chrono::nanoseconds{40000 + (i & 8191)});
    m.PlotOut(r);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MetricsPerPlot);

// One /metrics body (the HTTP thread), after a block.
void BM_RenderPrometheus(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  ssrbias::ops::Metrics m(Options(n));
  ssrbias::BlockReport report;
  report.radars.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      ssrbias::PairReport p;
      p.i = i;
      p.j = j;
      p.pairs = 100;
      report.pair_reports.push_back(p);
    }
  }
  m.OnBlock(report, ssrbias::ops::Clock::now());
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = m.RenderPrometheus(ssrbias::ops::Clock::now());
    bytes = text.size();
    benchmark::DoNotOptimize(text.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderPrometheus)->Arg(2)->Arg(30)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
