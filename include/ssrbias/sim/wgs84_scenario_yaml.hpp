// WGS-84 scenario files and the wgs84 run of ssrbias-sim.
//
// A wgs84 scenario is a flat scenario file (sim/scenario_yaml.hpp) with:
//
//   system:
//     projection: wgs84                  # required: this is what selects the mode
//     origin: {lat_deg: 40.0, lon_deg: -3.5}   # system plane tangent point (required)
//     default_height_m: 6000             # service fallback without Mode C
//     geoid_undulation_m: 0              # simulated world only (the service assumes 0)
//     mode_c_resolution_fl: 0.25         # Mode S 25 ft; 1 = Mode C 100 ft; 0 = exact
//     radar_horizon_k: 1.3333333         # k-earth radio horizon, 0 = none
//   radars:
//     - id: R1
//       position: {lat_deg: 40.0, lon_deg: -4.67, alt_m: 1200}   # instead of x_m, y_m
//   aircraft:
//     - ...
//       start: {lat_deg: 39.5, lon_deg: -3.5}   # or {x_m, y_m} in the system plane
//       flight_level: 80                 # the level at start_s (always the TRUE level)
//       mode_c: false                    # optional: plots without Mode C
//       vertical:                        # optional, in order; level after the last
//         - {duration_s: 60, rate_fpm: 0}
//         - {to_flight_level: 350, rate_fpm: 2000}
//   random_aircraft:
//     vertical: {climbing: 0.3, descending: 0.3, rate_fpm: [1000, 3000]}
//
// The wgs84 keys are taken out and the rest is read by the flat parser
// (ParseScenarioFile), so every other key means exactly what it means there;
// radar positions become their system-plane x_m, y_m. Errors: ScenarioError,
// one line "<file>: <key> = <value>: <rule>".
#pragma once

#include "ssrbias/io/config.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/wgs84_simulate.hpp"

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>

namespace ssrbias::sim {

struct Wgs84ScenarioFile {
  Wgs84Scenario scenario;
  std::string source;
  /// The service config for it: system.projection wgs84, origin,
  /// default_height_m; radars with lat/lon/alt (and x_m, y_m filled).
  io::ServiceConfig service;
};

/// Whether a scenario text / file says `system: {projection: wgs84}`.
bool IsWgs84ScenarioText(const std::string& yaml_text);
bool IsWgs84ScenarioFile(const std::string& path);

Wgs84ScenarioFile ParseWgs84ScenarioFile(const std::string& yaml_text, const std::string& source = "<string>");
Wgs84ScenarioFile LoadWgs84ScenarioFile(const std::string& path);

/// config.yaml for the run (io::ConfigToYaml of `service`).
std::string Wgs84ServiceConfigYaml(const Wgs84ScenarioFile& file, const std::string& header_comment = "");
/// plots.csv with each plot's own Mode C (climbing aircraft) and slant range.
void WriteWgs84PlotsCsv(const Wgs84SimOutput& out, const std::string& path,
                        std::size_t max_plots = std::numeric_limits<std::size_t>::max());

/// `ssrbias-sim --scenario S --out DIR [--seed N]` for a wgs84 scenario:
/// DIR/config.yaml, plots.csv, tracks.csv, truth.json (docs/design.md "Command
/// lines"). Returns the exit code (0; 2 bad scenario; 1 write failure);
/// messages on `err`, the one-line summary on `log`.
int RunWgs84Simulator(const std::string& scenario_path, const std::string& out_dir,
                      std::optional<std::uint64_t> seed, std::ostream& log, std::ostream& err);

}  // namespace ssrbias::sim
