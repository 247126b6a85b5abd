// libFuzzer harness of the plot and track CSV readers (io/csv_reader.hpp).
// Byte 0 chooses the reader (bit 0: plots / tracks) and, for plots,
// SetForwardInvalid (bit 1); the rest is the file's text. Beyond "no crash,
// no leak, no UB, no exception but IoError at open" it checks what the
// readers promise:
//  - a delivered plot has a known radar, finite time and range ≥ 0, an
//    azimuth in [0, 2π), a finite or absent (NaN) flight level, an identity
//    the registry knows; seq counts the delivered plots 0, 1, 2…;
//  - a forward_only record names a reason other than malformed and no radar;
//  - a delivered track has finite time and velocity and a known identity;
//  - every data line is delivered or counted skipped, exactly once:
//    data_lines = records + skipped; one issue reported per skipped line.
#include "fuzz_util.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <cmath>
#include <string>

namespace {

using namespace ssrbias;
using namespace ssrbias::io;
using fuzz::Require;

NetworkOptions Network() {
  NetworkOptions n;
  for (const char* id : {"R1", "R2", "R3"}) {
    RadarSite s;
    s.id = id;
    n.radars.push_back(s);
  }
  return n;
}

void Plots(std::string text, bool forward_invalid) {
  static const NetworkOptions network = Network();
  AircraftRegistry aircraft;
  std::uint64_t issues = 0;
  try {
    PlotCsvReader reader(CsvLineSource::FromText(std::move(text), "plots.csv"), network, &aircraft);
    reader.SetForwardInvalid(forward_invalid);
    reader.SetIssueCallback([&](const LineIssue& i) {
      Require(i.message.rfind("plots.csv:", 0) == 0 && i.line > 0, "issue names file:line");
      ++issues;
    });
    PlotRecord r;
    std::uint64_t delivered = 0, forwarded = 0;
    while (reader.Next(&r)) {
      if (r.forward_only) {
        Require(r.reason != LineError::kMalformed && r.reason != LineError::kCount, "forward_only has a reason");
        Require(r.plot.radar == -1 && r.plot.aircraft == kNoAircraft, "forward_only goes nowhere");
        Require(forward_invalid, "forward_only only when asked");
        ++forwarded;
        continue;
      }
      const Plot& p = r.plot;
      Require(p.seq == delivered++, "seq counts the delivered plots");
      Require(p.radar >= 0 && p.radar < 3, "radar known");
      Require(std::isfinite(p.time_s), "time finite");
      Require(std::isfinite(p.range_m) && p.range_m >= 0.0, "range finite, not negative");
      Require(p.azimuth_rad >= 0.0 && p.azimuth_rad < 2.0 * kPi, "azimuth in [0, 2pi)");
      Require(std::isnan(p.flight_level) || std::isfinite(p.flight_level), "flight level finite or absent");
      Require(p.aircraft == kNoAircraft ||
                  (p.aircraft >= 0 && static_cast<std::size_t>(p.aircraft) < aircraft.size()),
              "identity interned");
    }
    Require(reader.read_error().empty(), "no read error from text");
    const ReadStats& s = reader.stats();
    Require(s.records == delivered, "records counted");
    Require(s.data_lines == s.records + s.total_skipped(), "every data line delivered or skipped once");
    Require(issues == s.total_skipped(), "one issue per skipped line");
    Require(forwarded <= s.total_skipped(), "forwarded lines are counted skipped");
  } catch (const IoError& e) {
    Require(std::string(e.what()).rfind("plots.csv", 0) == 0, "IoError names the file");
  }
}

void Tracks(std::string text) {
  AircraftRegistry aircraft;
  std::uint64_t issues = 0;
  try {
    TrackCsvReader reader(CsvLineSource::FromText(std::move(text), "tracks.csv"), &aircraft);
    reader.SetIssueCallback([&](const LineIssue& i) {
      Require(i.message.rfind("tracks.csv:", 0) == 0 && i.line > 0, "issue names file:line");
      ++issues;
    });
    TrackRecord r;
    std::uint64_t delivered = 0;
    while (reader.Next(&r)) {
      ++delivered;
      const TrackState& t = r.track;
      Require(std::isfinite(t.time_s) && std::isfinite(t.vx_mps) && std::isfinite(t.vy_mps), "track finite");
      Require(t.aircraft >= 0 && static_cast<std::size_t>(t.aircraft) < aircraft.size(), "identity interned");
    }
    const ReadStats& s = reader.stats();
    Require(s.records == delivered, "records counted");
    Require(s.data_lines == s.records + s.total_skipped(), "every data line delivered or skipped once");
    Require(issues == s.total_skipped(), "one issue per skipped line");
  } catch (const IoError& e) {
    Require(std::string(e.what()).rfind("tracks.csv", 0) == 0, "IoError names the file");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Bytes in(data, size);
  const std::uint8_t mode = in.U8();
  std::string text(in.Rest());
  if (mode & 1) {
    Tracks(std::move(text));
  } else {
    Plots(std::move(text), (mode & 2) != 0);
  }
  return 0;
}
