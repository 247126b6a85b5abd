// io::RecordingSource: the one processing order of a recording, shared by the
// offline run and the DDS replay — the CSV merge up to the network clock's
// horizon (a wild time stamp pulls no track in early), the ADS-B read-ahead,
// as-measured lines in place, the ASTERIX delay line — and
// TrackHorizonClock, the source's own clock, equal to the pipeline's.
#include "asterix_test_util.hpp"

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/recording_source.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

std::string TempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "recording_source_" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

ServiceConfig TwoRadars() {
  ServiceConfig c;
  c.path = "test.yaml";
  RadarSite r1;
  r1.id = "R1";
  r1.sac = 25;
  r1.sic = 11;
  r1.max_range_m = 400000.0;
  RadarSite r2 = r1;
  r2.id = "R2";
  r2.sic = 12;
  r2.x_m = 200000.0;
  c.pipeline.network.radars = {r1, r2};
  return c;
}

// "P<line>", "M<line>" (as measured), "T<line>", "A<time>" in the source's order.
std::vector<std::string> Order(RecordingSource* s) {
  std::vector<std::string> order;
  for (RecordingSource::Kind k; (k = s->Next()) != RecordingSource::Kind::kEnd;) {
    switch (k) {
      case RecordingSource::Kind::kPlot: order.push_back("P" + std::to_string(s->plot().line)); break;
      case RecordingSource::Kind::kAsMeasured: order.push_back("M" + std::to_string(s->plot().line)); break;
      case RecordingSource::Kind::kTrack: order.push_back("T" + std::to_string(s->track().line)); break;
      case RecordingSource::Kind::kAdsb:
        order.push_back("A" + std::to_string(static_cast<int>(s->adsb().report.time_s)));
        break;
      default: order.push_back("?"); break;
    }
  }
  EXPECT_EQ(s->Next(), RecordingSource::Kind::kEnd);  // stays at the end
  return order;
}

const char* kWildPlots =
    "time_s,radar,range_m,azimuth_deg,track_id\n"
    "10,R1,100000,1,A\n"    // line 2
    "20,R2,100000,1,A\n"    // line 3
    "5000,R1,100000,1,A\n"  // line 4: a wild stamp (beyond clock_window_s)
    "30,R1,100000,1,A\n"    // line 5
    "31,R9,100000,1,A\n"    // line 6: unknown radar, as measured
    "40,R2,100000,1,A\n";   // line 7
const char* kTracks =
    "time_s,track_id,vx_mps,vy_mps\n"
    "5,A,1,1\n"     // line 2
    "25,A,1,1\n"    // line 3
    "35,A,1,1\n"    // line 4
    "4999,A,1,1\n"  // line 5: after the last (real) plot: never delivered
    "";

TEST(RecordingSource, CsvWildStampPullsNoTrackInEarly) {
  const ServiceConfig cfg = TwoRadars();
  RecordingFiles f;
  f.plots = TempFile("wild_plots.csv", kWildPlots);
  f.tracks = TempFile("wild_tracks.csv", kTracks);
  AircraftRegistry aircraft;
  auto s = OpenRecording(cfg, f, &aircraft, {});
  EXPECT_FALSE(s->is_asterix());
  // Without the horizon the plot at 5000 would take T3, T4 and T5 in before it.
  EXPECT_EQ(Order(s.get()), (std::vector<std::string>{"T2", "P2", "P3", "P4", "T3", "P5", "M6", "T4", "P7"}));
  EXPECT_EQ(s->plot_stats().data_lines, 6U);
  EXPECT_EQ(s->track_stats().data_lines, 4U);
}

TEST(RecordingSource, CsvAdsbReadAheadByMaxGapAndTheRestAtTheEnd) {
  ServiceConfig cfg = TwoRadars();
  cfg.pipeline.adsb.max_gap_s = 3.0;
  RecordingFiles f;
  f.plots = TempFile("adsb_plots.csv",
                     "time_s,radar,range_m,azimuth_deg,mode_s\n"
                     "10,R1,100000,1,400001\n"     // line 2
                     "nan,R1,100000,1,400001\n"    // line 3: not finite: as measured, moves nothing
                     "20,R2,100000,1,400001\n");   // line 4
  f.adsb = TempFile("adsb.csv",
                    "time_s,mode_s,x_m,y_m\n"
                    "12,400001,0,0\n"    // <= 10 + 3: before P2
                    "14,400001,0,0\n"    // before P4
                    "23,400001,0,0\n"    // = 20 + 3: before P4
                    "24,400001,0,0\n");  // after the last plot: at the end
  AircraftRegistry aircraft;
  auto s = OpenRecording(cfg, f, &aircraft, {});
  EXPECT_EQ(Order(s.get()), (std::vector<std::string>{"A12", "P2", "M3", "A14", "A23", "P4", "A24"}));
  EXPECT_TRUE(s->has_adsb());
  EXPECT_EQ(s->adsb_stats().records, 4U);

  cfg.pipeline.adsb.enabled = false;  // a file that would not be used is refused
  EXPECT_THROW((void)OpenRecording(cfg, f, &aircraft, {}), ConfigError);
}

TEST(RecordingSource, PlotsOnlyPassGivesThePlotsInTheSameOrder) {
  const ServiceConfig cfg = TwoRadars();
  RecordingFiles f;
  f.plots = TempFile("wild_plots2.csv", kWildPlots);
  f.tracks = TempFile("wild_tracks2.csv", kTracks);
  AircraftRegistry a1, a2;
  RecordingOptions plots_only;
  plots_only.plots_only = true;
  auto all = OpenRecording(cfg, f, &a1, {});
  auto pass = OpenRecording(cfg, f, &a2, plots_only);
  std::vector<std::string> plots;
  for (const std::string& e : Order(all.get())) {
    if (e[0] == 'P' || e[0] == 'M') plots.push_back(e);
  }
  EXPECT_EQ(Order(pass.get()), plots);
}

// The source's clock is the pipeline's: the same horizon for every plot of a
// sequence with wild stamps, a NaN, a radar going backwards and an epoch jump.
TEST(TrackHorizonClock, EqualsThePipelinesHorizonPlotByPlot) {
  const ServiceConfig cfg = TwoRadars();
  Pipeline pipeline(cfg.pipeline);
  TrackHorizonClock clock(cfg.pipeline);
  const std::vector<std::pair<int, double>> plots = {
      {0, 1000.0}, {1, 1001.0}, {0, 1e6},  {0, 1002.0}, {1, kNaN},   {0, 990.0},  {1, 1003.0},
      {0, -5e5},   {5, 1004.0}, {0, 5000}, {1, 5001.0}, {0, 5002.0}, {1, 5003.0}, {0, 5004.0},
      {1, 5005.0}, {0, 1005.0}, {0, 2e11}, {1, 5006.0}};
  int i = 0;
  int differing_from_own_time = 0;
  for (const auto& [radar, t] : plots) {
    Plot p;
    p.radar = radar;
    p.time_s = t;
    p.range_m = 100000.0;
    p.azimuth_rad = 0.5;
    const TimeS a = pipeline.TrackHorizon(p), b = clock.Horizon(p);
    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << "plot " << i << ": " << a << " vs " << b;
    differing_from_own_time += !(b == t);
    (void)pipeline.Process(p, nullptr);
    clock.Observe(p);
    ++i;
  }
  EXPECT_GE(differing_from_own_time, 4);  // the wild stamps were held back
  EXPECT_GE(pipeline.counters().clock_jumps, 1);  // the epoch jump happened in both
}

// ASTERIX: recording order; from the first CAT021 report on, the plots wait
// until the recording has passed their time by adsb.max_gap_s; a wild stamp
// moves the recording's time and lets what waits go.
TEST(RecordingSource, AsterixDelayLineAfterTheFirstCat021) {
  using asterix::testing::Bytes;
  ServiceConfig cfg = TwoRadars();
  cfg.pipeline.adsb.max_gap_s = 3.0;
  Bytes pcap;
  asterix::AppendPcapHeader(&pcap);
  double wall = 1000.0;
  auto plot = [&](double tod) {
    Bytes block;
    EXPECT_TRUE(asterix::AppendDataBlock(48, asterix::testing::Encode048(asterix::testing::Plot048(
                                                 tod, 0x400001, 90000.0, 45.0)),
                                         &block));
    asterix::AppendPcapUdp(wall += 0.1, block, &pcap);
  };
  plot(100.0);
  // CAT021 at 102 s (I021/071 = 0x003300 / 128).
  asterix::AppendPcapUdp(wall += 0.1,
                         asterix::testing::Block(21, {0x8D, 0x10, 0x00, 0x01, 0x00, 0x33, 0x00, 0x20, 0x00, 0x00,
                                                      0xFF, 0x00, 0x00, 0x40, 0x00, 0x01}),
                         &pcap);
  plot(101.0);  // waits: released once the recording is past 104
  plot(103.0);
  plot(104.5);  // passes 101 + 3: P101 goes
  plot(40000.0);  // a wild stamp ahead: everything waiting goes, then it waits itself
  plot(105.0);
  const std::string path = TempFile("delay.pcap", std::string(pcap.begin(), pcap.end()));
  RecordingFiles f;
  f.asterix = path;
  RecordingOptions o;
  o.adsb_geodetic_only = true;
  AircraftRegistry aircraft;
  auto s = OpenRecording(cfg, f, &aircraft, o);
  EXPECT_TRUE(s->is_asterix());
  std::vector<std::string> order;
  for (RecordingSource::Kind k; (k = s->Next()) != RecordingSource::Kind::kEnd;) {
    const bool p = k == RecordingSource::Kind::kPlot;
    const double t = p ? s->plot().plot.time_s : s->adsb().report.time_s;
    order.push_back((p ? "P" : "A") + std::to_string(static_cast<long>(t * 10)));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"P1000", "A1020", "P1010", "P1030", "P1045", "P400000", "P1050"}));
  EXPECT_EQ(s->plot_stats().records, 6U);
  EXPECT_TRUE(s->has_adsb());
}

// The output set opens every file before the first record: the ASTERIX
// output's sac/sic check holds for an ASTERIX input as for a CSV one.
TEST(OutputSet, AsterixOutNeedsEverySacSicWhateverTheInput) {
  ServiceConfig cfg = TwoRadars();
  cfg.pipeline.network.radars[1].sac = -1;
  RecordingFiles f;
  f.plots = TempFile("sacsic_plots.csv", kWildPlots);
  AircraftRegistry aircraft;
  auto s = OpenRecording(cfg, f, &aircraft, {});
  OutputFiles out;
  out.asterix_out = ::testing::TempDir() + "recording_source_out.ast";
  EXPECT_THROW(((void)OutputSet(cfg, out, *s)), ConfigError);
  out.asterix_out.clear();
  out.summary = "/nonexistent-dir/summary.json";
  EXPECT_THROW(((void)OutputSet(cfg, out, *s)), IoError);
}

}  // namespace
}  // namespace ssrbias::io
