// Files of a simulated run (DESIGN "Files"): config.yaml, plots.csv,
// tracks.csv, truth.json. Buffered, std::to_chars (shortest round-trip
// doubles), so a million plots take well under a second.
#pragma once

#include "ssrbias/io/config.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <cstddef>
#include <limits>
#include <string>

namespace ssrbias::sim {

/// Service config for the scenario (DESIGN "Configuration"), written by the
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
/// tracks.csv: time_s,track_id,mode_s,mode_3a,vx_mps,vy_mps,x_m,y_m.
void WriteTracksCsv(const SimOutput& out, const std::string& path);
/// truth.json, the shape of the summary JSON with σ = 0.
std::string TruthJson(const SimOutput& out);
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace ssrbias::sim
