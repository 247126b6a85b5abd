// Recorded trajectories from files, and the fitted aircraft to a scenario
// file's `aircraft:` list (include/ssrbias/sim/scenario_yaml.hpp reads it).
#pragma once

#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/sim/recorded_track.hpp"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace ssrbias::sim {

/// What reading a recording found.
struct RecordingTracks {
  std::vector<RecordedTrack> tracks;  ///< one per (SDPS, track number) or track_id, samples in file order
  double first_time_s = 0.0;          ///< data time of the earliest sample: scenario time 0
  std::uint64_t records = 0;          ///< CAT062 records, or data lines of a position list, read
  std::uint64_t records_without_position = 0;  ///< no position of the kind asked, no I062/040 or no time; skipped lines
  double mean_lat_deg = 0.0;          ///< of every position read
  double mean_lon_deg = 0.0;
};

/// Geodetic → system plane (metres); returns false for a point it refuses.
using GeodeticProjection = std::function<bool(double lat_deg, double lon_deg, Vec2* plane_m)>;

/// Which position of a CAT062 record a track sample takes.
enum class TrackPosition {
  kGeodetic,   ///< I062/105 latitude and longitude, through the caller's projection
  kCartesian,  ///< I062/100 x and y as they are: the SDPS's plane is the system plane
};

/// The CAT062 system tracks of an ASTERIX recording (raw blocks, final
/// format, pcap or pcapng): positions, I062/136 flight levels, I062/380
/// addresses and I062/060 codes, grouped by I062/010 and I062/040. For
/// kGeodetic, `project` maps the positions; when it is empty, only the mean
/// position is gathered (a first pass that picks the origin). Throws io::IoError.
[[nodiscard]] RecordingTracks ReadCat062Tracks(const std::string& path, TrackPosition position,
                                               const GeodeticProjection& project);

/// A time-stamped position list (CSV, docs/reference/file-formats.md): one
/// line per position, columns time_s (s, any epoch), track_id, and lat_deg,
/// lon_deg (kGeodetic, through `project`) or x_m, y_m (kCartesian: the
/// system plane); optional flight_level, mode_s (6 hex digits), mode_3a (4
/// octal digits). Lines are grouped by track_id; a bad line is counted in
/// records_without_position and reported through `on_issue`. Throws
/// io::IoError when the file cannot be read or lacks a required column.
[[nodiscard]] RecordingTracks ReadPositionCsv(const std::string& path, TrackPosition position,
                                              const GeodeticProjection& project, const io::IssueCallback& on_issue);

/// Writes the aircraft as a scenario file's `aircraft:` list, one flow-style
/// entry each, every number in its shortest round-trip form.
void WriteAircraftYaml(std::ostream& out, const std::vector<AircraftSpec>& aircraft);

}  // namespace ssrbias::sim
