// The per-plot path on the whole-loop benchmark's file: the
// 200,000 plots of throughput_4radar (4 radars, 600 manoeuvring aircraft,
// plots only, Mode S addresses: tools/bench_dds_replay.py) read once into
// memory, then Pipeline::Process over all of them — the work the daemon and
// the offline replay do per plot, without CSV, DDS or output. The plots carry
// Mode S addresses, which the simulator's in-memory plots (core_bench) do
// not: this is where the ADS-B stage's per-plot cost shows.
//
// Run (after tools/bench_dds_replay.py has made the file, or point
// SSRBIAS_BENCH_DATA at an `ssrbias-sim --plots-only` output directory):
//   build/tests/bench/replay_bench --benchmark_repetitions=5
// Arg adsb_stage: 0 = adsb.enabled false (the offline replay of a file without
// ADS-B, the daemon configured without it), 1 = on (the results are the same).
// Times are CPU times (the figure that does not depend on other load).
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

namespace ssrbias {
namespace {

struct FileData {
  io::ServiceConfig config;
  std::vector<Plot> plots;
  std::vector<std::string> aircraft;  ///< identities in the reader's numbering
  std::string error;
};

const FileData& Data() {
  static const FileData data = [] {
    FileData f;
    const char* env = std::getenv("SSRBIAS_BENCH_DATA");
    const std::string dir = env != nullptr ? env : "out/bench_dds_replay/n200000";
    try {
      f.config = io::LoadConfig(dir + "/config.yaml");
      Pipeline p(f.config.pipeline);
      io::PlotCsvReader reader(io::CsvLineSource::OpenFile(dir + "/plots.csv"), f.config.pipeline.network,
                               &p.aircraft());
      io::PlotRecord rec;
      while (reader.Next(&rec)) f.plots.push_back(rec.plot);
      for (std::size_t a = 0; a < p.aircraft().size(); ++a)
        f.aircraft.push_back(p.aircraft().Name(static_cast<AircraftIndex>(a)));
    } catch (const std::exception& e) {
      f.error = dir + ": " + e.what() + " (run tools/bench_dds_replay.py once, or set SSRBIAS_BENCH_DATA)";
    }
    return f;
  }();
  return data;
}

void BM_ReplayFilePerPlot(benchmark::State& state) {
  const FileData& d = Data();
  if (!d.error.empty()) {
    state.SkipWithError(d.error.c_str());
    return;
  }
  PipelineOptions o = d.config.pipeline;
  o.adsb.enabled = state.range(0) != 0;
  CorrectedPlot out;
  for (auto _ : state) {
    Pipeline p(o);
    for (const std::string& name : d.aircraft) (void)p.aircraft().Intern(name);
    for (const Plot& plot : d.plots) {
      benchmark::DoNotOptimize(p.Process(plot, &out));
      if (p.has_reports()) benchmark::DoNotOptimize(p.TakeReports());  // as the service does
    }
    p.Finish();
    benchmark::DoNotOptimize(p.TakeReports());
  }
  const auto n = static_cast<double>(d.plots.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(d.plots.size()));
  state.counters["plots"] = n;
  state.counters["us_per_plot"] =
      benchmark::Counter(n * 1e-6 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate |
                                                                                  benchmark::Counter::kInvert);
}
BENCHMARK(BM_ReplayFilePerPlot)->ArgName("adsb_stage")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ssrbias

BENCHMARK_MAIN();
