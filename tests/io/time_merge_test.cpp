// io::TimeMerge: the plot/track order shared by the offline run and the DDS
// replay — tracks at or before a plot's time first, equal times tracks first,
// file order kept, tracks after the last plot dropped.
#include "ssrbias/io/time_merge.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

NetworkOptions OneRadar() {
  NetworkOptions n;
  n.radars.resize(1);
  n.radars[0].id = std::string("R1");
  return n;
}

// "P<line>" / "T<line>" in merge order; also checks the interning order.
std::vector<std::string> Merge(const std::string& plots_csv, const std::string& tracks_csv,
                               std::vector<std::string>* interned = nullptr, bool forward_invalid = false) {
  AircraftRegistry aircraft;
  PlotCsvReader plots(CsvLineSource::FromText(plots_csv, "p.csv"), OneRadar(), &aircraft);
  plots.SetForwardInvalid(forward_invalid);
  std::optional<TrackCsvReader> tracks;
  if (!tracks_csv.empty()) tracks.emplace(CsvLineSource::FromText(tracks_csv, "t.csv"), &aircraft);
  TimeMerge merge(&plots, tracks ? &*tracks : nullptr);
  std::vector<std::string> order;
  for (TimeMerge::Kind k; (k = merge.Next()) != TimeMerge::Kind::kEnd;) {
    std::string entry(1, k == TimeMerge::Kind::kPlot ? 'P' : 'T');
    entry += std::to_string(k == TimeMerge::Kind::kPlot ? merge.plot().line : merge.track().line);
    order.push_back(entry);
  }
  EXPECT_EQ(merge.Next(), TimeMerge::Kind::kEnd);  // stays at the end
  if (interned != nullptr) {
    for (std::size_t i = 0; i < aircraft.size(); ++i) interned->push_back(aircraft.Name(static_cast<AircraftIndex>(i)));
  }
  return order;
}

const char* kPlots =
    "time_s,radar,range_m,azimuth_deg,track_id\n"
    "10,R1,1000,1,A\n"   // line 2
    "20,R1,1000,1,B\n"   // line 3
    "20,R1,1000,1,A\n"   // line 4
    "30,R1,1000,1,C\n";  // line 5
const char* kTracks =
    "time_s,track_id,vx_mps,vy_mps\n"
    "5,A,1,1\n"    // line 2: before the first plot
    "10,B,1,1\n"   // line 3: equal time: before the plot
    "15,C,1,1\n"   // line 4
    "20,D,1,1\n"   // line 5: equal to two plots: before both
    "31,E,1,1\n";  // line 6: after the last plot: dropped

TEST(TimeMerge, TracksAtOrBeforeAPlotComeFirstAndLateTracksAreDropped) {
  EXPECT_EQ(Merge(kPlots, kTracks), (std::vector<std::string>{"T2", "T3", "P2", "T4", "T5", "P3", "P4", "P5"}));
}

TEST(TimeMerge, WithoutTracksThePlotsInFileOrder) {
  EXPECT_EQ(Merge(kPlots, ""), (std::vector<std::string>{"P2", "P3", "P4", "P5"}));
}

TEST(TimeMerge, OnlyTracksBeforeNoPlotMeansNothing) {
  EXPECT_TRUE(Merge("time_s,radar,range_m,azimuth_deg\n", kTracks).empty());
}

// A forward-only record (a value the pipeline cannot use, e.g. an unknown
// radar) comes out as soon as it is read: no track is delivered for it.
TEST(TimeMerge, ForwardOnlyRecordsDoNotMoveTheTracks) {
  const std::string plots =
      "time_s,radar,range_m,azimuth_deg,track_id\n"
      "10,R1,1000,1,A\n"   // line 2
      "25,R9,1000,1,B\n"   // line 3: unknown radar, forwarded as measured
      "30,R1,1000,1,C\n";  // line 4
  EXPECT_EQ(Merge(plots, kTracks, nullptr, true), (std::vector<std::string>{"T2", "T3", "P2", "P3", "T4", "T5", "P4"}));
  EXPECT_EQ(Merge(plots, kTracks, nullptr, false), (std::vector<std::string>{"T2", "T3", "P2", "T4", "T5", "P4"}));
}

TEST(TimeMerge, IdentitiesAreInternedInTheOfflineReadOrder) {
  // Reads: track 2 (A) at construction, plot 2 (A), track 3 (B), track 4 (C)...
  // the track reader one record ahead — the order the aircraft are numbered in.
  std::vector<std::string> interned;
  (void)Merge(kPlots, kTracks, &interned);
  EXPECT_EQ(interned, (std::vector<std::string>{"track:A", "track:B", "track:C", "track:D", "track:E"}));
}

}  // namespace
}  // namespace ssrbias::io
