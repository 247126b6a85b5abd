// Files of a simulated run (docs/design.md "Files"): config.yaml, plots.csv,
// tracks.csv, truth.json. Buffered, std::to_chars (shortest round-trip
// doubles), so a million plots take well under a second.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <utility>

namespace ssrbias::sim {

/// Service config for the scenario (docs/design.md "Configuration"), written by the
/// service's own io::ConfigToYaml so that it loads with io::LoadConfig: flat
/// projection, the radars as the service must be configured (never their
/// true biases), the scenario's estimation/transponder options, and the other
/// sections of `base` (the scenario file's `service`) when given.
std::string ServiceConfigYaml(const Scenario& scenario, const io::ServiceConfig* base = nullptr,
                              const std::string& header_comment = "");

/// plots.csv: time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level
/// (at most max_plots rows). Throws std::runtime_error on I/O failure.
void WritePlotsCsv(const SimOutput& out, const std::string& path,
                   std::size_t max_plots = std::numeric_limits<std::size_t>::max());
/// How plots.csv writes a run: the flat one writes each aircraft's Mode C
/// and numbers in fixed notation; the WGS-84 one each plot's own Mode C (a
/// climbing aircraft's, quantised) and numbers in the shortest form.
struct PlotsCsvStyle {
  bool plot_mode_c = false;
  bool general_numbers = false;
};
void WritePlotsCsv(const SimOutput& out, const std::string& path, std::size_t max_plots, const PlotsCsvStyle& style);
/// tracks.csv: time_s,track_id,mode_s,mode_3a,vx_mps,vy_mps,x_m,y_m.
void WriteTracksCsv(const SimOutput& out, const std::string& path);
/// The run as an ASTERIX recording (docs/design.md `ssrbias-sim --asterix`): CAT048
/// target reports (I048/010 the radar's sac/sic, /140 time of day, /020 TYP 5
/// Mode S roll-call or 2 SSR, /040, /070, /090, /220) and, when the run has a
/// track feed, CAT062 system tracks (I062/010 `sdps`, /070, /100, /185,
/// /060, /380 ADR, /040, /080), in time order: a track update whose time is
/// <= a plot's comes before it (the offline replay's merge). Records share
/// a data block per radar per second (tracks: per second), at most 1400 bytes.
/// Framing by the file name: ".pcap" pcap, ".pcapng" pcapng (UDP datagrams to
/// port 8600, captured at the block's data time), otherwise raw data blocks.
/// Every radar needs sac/sic. Throws std::runtime_error (I/O, a value that
/// does not fit its item). Returns {CAT048 records, CAT062 records}. With
/// `adsb`, its reports go in as CAT021 (below).
/// ADS-B reports to write into the recording as CAT021 (edition 2.7): I021/010
/// the ground station `sac`/`sic`, /040 (24-bit ICAO address), /071 and /073
/// (the report's time; 1/128 s), /131 (WGS-84 of the plane position through
/// `plane_to_geodetic`), /080, /090 (MOPS version 2: NIC in the primary
/// subfield, 0 when not given; NACp in the first extension), /210 (version 2,
/// 1090 ES), in time order with the plots.
struct AsterixAdsb {
  const std::vector<AdsbReport>* reports = nullptr;
  /// System plane → latitude, longitude (degrees); false: not writable.
  std::function<bool(const Vec2& p, double* lat_deg, double* lon_deg)> plane_to_geodetic;
  int sac = 25;
  int sic = 50;
  std::size_t written = 0;  ///< out: CAT021 records written
};
std::pair<std::size_t, std::size_t> WriteAsterixRecording(const SimOutput& out, const std::string& path,
                                                          int sdps_sac = 25, int sdps_sic = 100,
                                                          AsterixAdsb* adsb = nullptr);
/// truth.json, the shape of the summary JSON with σ = 0.
std::string TruthJson(const SimOutput& out);
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace ssrbias::sim
