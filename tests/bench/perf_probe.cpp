// The per-plot paths the instruction budget measures (tools/perf_budget.py),
// each in one function that callgrind counts alone (--toggle-collect), after
// the file has been read into memory:
//
//   perf_probe core DIR [--tracks]   Pipeline::Process over DIR/plots.csv (and
//                                    DIR/tracks.csv's states in time order,
//                                    as the offline replay merges them);
//   perf_probe batch DIR             the daemon's batch path without a DDS
//                                    participant: a radar's PlotBatch samples
//                                    (256 plots or 0.5 s) CDR-decoded (the
//                                    listener's take), FromMsg, Process, ToMsg
//                                    into the pending CorrectedPlotBatch, CDR
//                                    of each full batch (as ssrbiasd's loop and
//                                    tests/dds/batch_alloc_test.cpp do it).
//
// DIR is an `ssrbias-sim --out DIR` directory (config.yaml, plots.csv and,
// without --plots-only, tracks.csv). Prints "plots N" (the plots processed).
// Wall-clock timing belongs to replay_bench; this is for counting.
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#ifdef SSRBIAS_PERF_PROBE_DDS
#include "ssrbias/dds/mapping.hpp"

#include "ssrbias_msgsPubSubTypes.h"
#endif

#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ssrbias {
namespace {

struct Input {
  std::vector<Plot> plots;
  std::vector<TrackState> tracks;  // time order
#ifdef SSRBIAS_PERF_PROBE_DDS
  std::vector<dds::Identity> identity;  // per plot
#endif
};

Input Read(const std::string& dir, bool tracks, const io::ServiceConfig& config, Pipeline* p) {
  Input in;
  io::PlotCsvReader reader(io::CsvLineSource::OpenFile(dir + "/plots.csv"), config.pipeline.network, &p->aircraft());
  io::PlotRecord rec;
  while (reader.Next(&rec)) {
    in.plots.push_back(rec.plot);
#ifdef SSRBIAS_PERF_PROBE_DDS
    in.identity.push_back({std::string(rec.text[static_cast<int>(io::PlotColumn::kTrackId)]),
                           std::string(rec.text[static_cast<int>(io::PlotColumn::kModeS)]),
                           std::string(rec.text[static_cast<int>(io::PlotColumn::kMode3A)])});
#endif
  }
  if (tracks) {
    io::TrackCsvReader tr(io::CsvLineSource::OpenFile(dir + "/tracks.csv"), &p->aircraft());
    io::TrackRecord t;
    while (tr.Next(&t)) in.tracks.push_back(t.track);
  }
  return in;
}

// What callgrind counts (perf_budget.py: --toggle-collect=*MeasuredCore*).
[[gnu::noinline]] std::size_t MeasuredCore(Pipeline* p, const Input& in) {
  CorrectedPlot out;
  std::size_t ti = 0, n = 0;
  for (const Plot& plot : in.plots) {
    while (ti < in.tracks.size() && in.tracks[ti].time_s <= plot.time_s) (void)p->OnTrack(in.tracks[ti++]);
    (void)p->Process(plot, &out);
    if (p->has_reports()) (void)p->TakeReports();  // as the service does
    ++n;
  }
  p->Finish();
  (void)p->TakeReports();
  return n;
}

#ifdef SSRBIAS_PERF_PROBE_DDS
struct Batch {  // SerializedPayload_t owns raw memory: not copied, so held by pointer
  Batch(RadarIndex r, std::uint32_t size) : radar(r), payload(size) {}
  RadarIndex radar;
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
};

// The front-end's batches, CDR: per radar, 256 plots, or fewer once the data
// time is kBatchSpanS past the batch's first plot (ssrbias-replay --dds's
// default span at --speed F > 0), so each radar's plots come in bursts, as
// a live daemon sees them.
constexpr double kBatchSpanS = 0.5;
std::vector<std::unique_ptr<Batch>> WireBatches(const Input& in, const io::ServiceConfig& config) {
  const auto& radars = config.pipeline.network.radars;
  msg::PlotBatchPubSubType type;
  std::vector<msg::PlotBatch> pending(radars.size());
  std::vector<std::unique_ptr<Batch>> out;
  auto flush = [&](std::size_t r) {
    if (pending[r].plots().empty()) return;
    out.push_back(std::make_unique<Batch>(static_cast<RadarIndex>(r), type.m_typeSize));
    if (!type.serialize(&pending[r], &out.back()->payload)) throw std::runtime_error("PlotBatch serialize");
    pending[r].plots().clear();
  };
  std::vector<double> first(radars.size(), 0.0);
  msg::Plot m;
  for (std::size_t i = 0; i < in.plots.size(); ++i) {
    const Plot& p = in.plots[i];
    for (std::size_t r = 0; r < radars.size(); ++r)
      if (!pending[r].plots().empty() && p.time_s - first[r] > kBatchSpanS) flush(r);
    if (pending[p.radar].plots().empty()) first[p.radar] = p.time_s;
    if (dds::ToMsg(p, radars[p.radar].id, in.identity[i], &m) != dds::EdgeError::kNone)
      throw std::runtime_error("plot to wire");
    pending[p.radar].plots().push_back(m);
    if (pending[p.radar].plots().size() >= 256) flush(p.radar);
  }
  for (std::size_t r = 0; r < radars.size(); ++r) flush(r);
  return out;
}

[[gnu::noinline]] std::size_t MeasuredBatch(Pipeline* p, std::vector<std::unique_ptr<Batch>>* wire, const NetworkOptions& net) {
  msg::PlotBatchPubSubType in_type;
  msg::CorrectedPlotBatchPubSubType out_type;
  eprosima::fastrtps::rtps::SerializedPayload_t out_payload(out_type.m_typeSize);
  msg::PlotBatch sample;
  sample.plots().reserve(256);
  msg::CorrectedPlotBatch pending;
  pending.plots().reserve(256);
  msg::CorrectedPlot cm;
  CorrectedPlot corrected;
  Plot plot;
  std::size_t n = 0;
  auto write = [&] {
    out_payload.length = 0;
    (void)out_type.serialize(&pending, &out_payload);
    pending.plots().clear();
  };
  for (auto& b : *wire) {
    b->payload.pos = 0;
    if (!in_type.deserialize(&b->payload, &sample)) throw std::runtime_error("PlotBatch deserialize");
    for (const msg::Plot& m : sample.plots()) {
      if (dds::FromMsg(m, b->radar, net, &p->aircraft(), &plot) != dds::EdgeError::kNone) continue;
      (void)p->Process(plot, &corrected);
      if (p->has_reports()) (void)p->TakeReports();
      dds::ToMsg(corrected, m, &cm);
      pending.plots().push_back(cm);
      if (pending.plots().size() >= 256) write();
      ++n;
    }
    if (!pending.plots().empty()) write();  // the loop pass's pending batch
  }
  p->Finish();
  (void)p->TakeReports();
  return n;
}
#endif

int Main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: perf_probe core|batch DIR [--tracks]\n");
    return 2;
  }
  const std::string mode = argv[1], dir = argv[2];
  const bool tracks = argc > 3 && std::strcmp(argv[3], "--tracks") == 0;
  const io::ServiceConfig config = io::LoadConfig(dir + "/config.yaml");
  Pipeline p(config.pipeline);
  const Input in = Read(dir, tracks, config, &p);
  std::size_t n = 0;
  if (mode == "core") {
    n = MeasuredCore(&p, in);
#ifdef SSRBIAS_PERF_PROBE_DDS
  } else if (mode == "batch") {
    std::vector<std::unique_ptr<Batch>> wire = WireBatches(in, config);
    n = MeasuredBatch(&p, &wire, config.pipeline.network);
#endif
  } else {
    std::fprintf(stderr, "perf_probe: unknown mode %s\n", mode.c_str());
    return 2;
  }
  std::printf("plots %zu\n", n);
  return 0;
}

}  // namespace
}  // namespace ssrbias

int main(int argc, char** argv) {
  try {
    return ssrbias::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "perf_probe: %s\n", e.what());
    return 1;
  }
}
