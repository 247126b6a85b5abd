// Scenario files (YAML) for ssrbias-sim. Format (units: m, s, degrees, m/s):
//
//   seed: 1                      # default run seed (--seed overrides)
//   duration_s: 600
//   start_time_s: 0              # data time of the first instant
//   track_period_s: 1            # track feed rate
//   track_velocity_sigma_mps: 1  # noise of the track velocities, per axis
//   track_velocity_correlation_s: 0   # its correlation time (0 = white)
//   track_position_sigma_m: 0    # noise of tracks.csv x_m, y_m
//   generate_tracks: true
//   columns: {track_id: true, mode_s: true, mode_3a: true, flight_level: true}
//   radars:
//     - id: R1                   # required
//       sac: 25                  # optional
//       sic: 11
//       position: {x_m: 0, y_m: 0}   # required
//       sigma_range_m: 30
//       sigma_azimuth_deg: 0.05
//       max_range_m: 474000
//       scan_period_s: 4
//       bias: {range_bias_m: 100, range_gain: 3.16e-4, azimuth_bias_deg: 0.04}
//       noise: {sigma_range_m: 0, sigma_azimuth_deg: 0}  # optional: injected
//                                    # noise if not the configured σ (0 = none)
//       detection_probability: 1     # optional
//       min_range_m: 1000            # optional, cone of silence
//       antenna_phase: 0.25          # optional, fraction of a turn at t = 0
//       outages: [{start_s: 120, end_s: 240}]   # optional
//   aircraft:
//     - track_id: "1001"         # absent → default; null/"" → column absent
//       mode_s: 3C4A21
//       mode_3a: "1234"
//       flight_level: 350        # null → no Mode C
//       start: {x_m: 100000, y_m: -60000}
//       heading_deg: 0
//       speed_mps: 200
//       transponder_bias_m: 50
//       start_s: 0               # optional appearance / disappearance
//       end_s: 600
//       legs:                    # straight after the last leg
//         - {duration_s: 120, turn_rate_deg_s: 0}
//         - {turn_deg: 90, turn_rate_deg_s: 3}     # duration = 90/3 s
//   random_aircraft:
//     count: 0
//     seed: 7                    # optional: fixed traffic for every run seed
//     area: {x_min_m: -2e5, x_max_m: 2e5, y_min_m: -2e5, y_max_m: 2e5}
//     speed_mps: [100, 260]
//     flight_level: [100, 400]
//     transponder_sigma_m: 0
//     manoeuvres: true
//     turn_rate_deg_s: [1, 3]
//     first_track_id: 5001
//   service:                     # service config sections, into config.yaml
//     estimation: {block_period_s: 60, estimator: mse, scheme: 4, combination: bayes, ...}
//     transponder: {enabled: true, ...}
//     state: {...}, logging: {...}, dds: {...}   # optional, passed through
//
// `service` is read by the service's own config loader (io::ParseConfig), so
// it takes exactly the keys of docs/design.md "Configuration" and config.yaml always
// loads; estimation.track_velocity_sigma_mps defaults to the feed's
// track_velocity_sigma_mps. `system` and `radars` of config.yaml come from the
// scenario (flat projection; the radars' sites and σ, never their biases).
//
// Unknown keys, wrong types and out-of-range values are refused with one line
// "<file>: <key> = <value>: <rule>" (ScenarioError).
#pragma once

#include "ssrbias/io/config.hpp"
#include "ssrbias/sim/scenario.hpp"

#include <stdexcept>
#include <string>

namespace ssrbias::sim {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parsed scenario file with the service config its `service` section
/// gives (radars filled in from the scenario).
struct ScenarioFile {
  Scenario scenario;
  std::string source;
  io::ServiceConfig service;
};

ScenarioFile ParseScenarioFile(const std::string& yaml_text, const std::string& source = "<string>");
ScenarioFile LoadScenarioFile(const std::string& path);
/// Convenience: just the scenario. Throws ScenarioError.
Scenario LoadScenario(const std::string& path);
Scenario ParseScenario(const std::string& yaml_text, const std::string& source = "<string>");

}  // namespace ssrbias::sim
