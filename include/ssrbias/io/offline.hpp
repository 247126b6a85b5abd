// Offline, deterministic run of the pipeline over a plot file (and optionally
// a track file): the body of `ssrbias-replay` without the command line, so
// other front-ends (e.g. a DDS recorder) write the very same files.
//
// The records come in the one processing order of io::RecordingSource
// (recording_source.hpp), the order the DDS replay publishes, and leave
// through its io::OutputSet: plots and tracks merged by data time up to the
// network clock's horizon (a track whose time is <= a plot's is delivered
// before it, tracks later than the last plot are not delivered), ADS-B read
// ahead by adsb.max_gap_s, an ASTERIX recording through its delay line.
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/io/recording_source.hpp"
#include "ssrbias/io/summary.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ssrbias::io {

struct OfflineFiles {
  std::string plots;      ///< required
  std::string tracks;     ///< optional ("" = none)
  std::string summary;    ///< outputs: "" = not written
  std::string estimates;
  std::string corrected;
  /// An ASTERIX recording (raw blocks, "final", pcap or pcapng) instead of
  /// `plots`/`tracks`: CAT048 plots, CAT062 track velocities (asterix_feed.hpp).
  std::string asterix;
  /// ASTERIX output (asterix_out.hpp): the corrected plots as CAT048 (the
  /// input's bytes with I048/040 replaced, or encoded fully from CSV) and a
  /// CAT063 per radar per block, raw data blocks. "" = not written.
  std::string asterix_out;
  /// I063/010 of that output: the data source ssrbias reports under.
  asterix::DataSource asterix_system{};
  /// ADS-B reports (adsb_csv.hpp; CSV path only): an absolute reference
  /// estimated beside the pipeline (core/adsb.hpp), in the summary's "adsb".
  /// With `asterix`, the recording's CAT021 records are the ADS-B reports
  /// (asterix_feed.hpp), placed by OfflineHooks::geodetic_to_plane.
  std::string adsb;
};

using OfflineProgress = RecordingProgress;

struct OfflineHooks {
  /// Every skipped line (reader) and every plot the pipeline refused, with a
  /// "file:line: what" message. The run goes on.
  IssueCallback on_issue;
  /// Called every 65536 plot lines and once at the end.
  std::function<void(const OfflineProgress&)> on_progress;
  /// wgs84 ADS-B positions (lat_deg, lon_deg) → system plane (the geo layer's
  /// plane; io does not link it). Empty: only x_m, y_m ADS-B files are read.
  std::function<bool(double, double, Vec2*)> geodetic_to_plane;
};

struct OfflineResult {
  Summary summary;
  double wall_seconds = 0.0;  ///< reading, processing and writing
  asterix::OutputStats asterix_out;  ///< what went to files.asterix_out
  asterix::DecodeStats asterix_decode;  ///< --asterix: records per category, malformed input
  AsterixFeedStats asterix_feed;        ///< --asterix: plots, tracks, ADS-B reports, skips by reason
};

/// Runs the whole file through a fresh Pipeline. All output files are opened
/// before the first plot so a bad path fails at once. `projection`: the plane
/// projection for system.projection wgs84 (io does not link the geo layer:
/// the application makes it, e.g. geo::MakeWgs84Projection); null = the
/// core's flat projection, which is only valid for system.projection flat.
/// Throws IoError (unusable input/output file, read error) or ConfigError
/// (options the core refuses, wgs84 without a projection).
OfflineResult RunOffline(const ServiceConfig& config, const OfflineFiles& files, const OfflineHooks& hooks = {},
                         std::shared_ptr<const PlaneProjection> projection = nullptr);

/// "plots.csv:17: time_s 12.5 goes backwards for radar "R1" (last plot at 13)"
/// and the like: the message for a plot the core refused.
std::string DescribeReject(Reject reason, const PlotRecord& record, const std::string& file,
                           const RadarSite& site, double last_time_s);

}  // namespace ssrbias::io
