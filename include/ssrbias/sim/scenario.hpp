// Scenario of the ssrbias simulator: radars with their true biases, aircraft
// and their trajectories, and the service options to emit with it.
//
// Reference ("the paper"): A. Soto Jaramillo et al., "On-line Bias Estimation
// of Secondary Radar Networks for ATC", §2 (measurement model, eqs 1–2) and §8
// (the simulated scenario). Conventions of docs/design.md: system plane x
// east, y north; azimuth and heading clockwise from north. Units here are the
// core's internal ones (metres, seconds, radians); the YAML reader converts.
//
// Pure data + Validate(): no files, no YAML (scenario_yaml.hpp reads them).
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ssrbias::sim {

/// Scenario-relative interval [start_s, end_s) (seconds after start_time_s).
struct Interval {
  double start_s = 0.0;
  double end_s = 0.0;
};

/// One radar: its site (as the service will be configured) and its truth.
struct SimRadar {
  RadarSite site;
  RadarBias bias;  ///< true ΔR, K, Δθ injected by eqs (1)–(2)
  /// Probability that an aircraft in coverage gives a plot on a scan.
  double detection_probability = 1.0;
  /// Cone of silence: no plot below this true ground range (azimuth is
  /// meaningless at the site itself).
  double min_range_m = 1000.0;
  /// Scenario-relative periods with no plots from this radar (outage tests).
  std::vector<Interval> outages;
  /// Noise actually injected, when it should differ from the σ the service is
  /// configured with (site.sigma_*; must be > 0 for the service): 0 gives
  /// noiseless plots for unit tests, other values a mis-modelled service.
  std::optional<double> noise_sigma_range_m;
  std::optional<double> noise_sigma_azimuth_rad;
  /// Antenna phase at start_time_s as a fraction of a turn in [0, 1);
  /// unset = drawn from the seed (so radars are not synchronised).
  std::optional<double> antenna_phase;
  /// Drift of the true biases per second: at scenario time t the radar's
  /// biases are bias + bias_rate·t (bias-ramp tests; default: constant).
  RadarBias bias_rate{0.0, 0.0, 0.0};
  /// True time-stamp bias Δt (s; docs/design.md "Time-stamp bias"): a plot detected
  /// at t is stamped t + Δt (scenario key radars[].time_bias_s).
  double time_bias_s = 0.0;
  /// Steps of the true biases (maintenance, a changed range offset): from
  /// time_s on, the radar's biases are bias + the sum of the steps so far.
  struct BiasStep {
    double time_s = 0.0;  ///< scenario-relative
    RadarBias delta{0.0, 0.0, 0.0};
  };
  std::vector<BiasStep> bias_steps;
};

/// A fixed transponder (site monitor) at a surveyed position: a stationary
/// target every radar in range detects on every scan. The service is told
/// its position, identity and calibrated delay (fixed_transponders in
/// config, core FixedTransponderSite).
struct SimFixedTransponder {
  std::string id;
  std::string mode_s;   ///< identity (6 hex digits) — mode_s or mode_3a required
  std::string mode_3a;  ///< 4 octal digits
  Vec2 position_m = Vec2::Zero();
  double delay_m = 0.0;  ///< true transponder delay (range offset)
  /// Delay the service is configured with (unset = the true one) and its σ.
  std::optional<double> configured_delay_m;
  double sigma_delay_m = 1.0;
};

/// A trajectory segment: constant turn rate (0 = straight), constant
/// along-track acceleration (0 = constant speed) and constant climb rate
/// (0 = level; the Mode C of the plots follows). A coordinated turn of rate
/// ω > 0 turns right (heading increases).
struct Leg {
  double duration_s = 0.0;
  double turn_rate_rad_s = 0.0;
  double acceleration_mps2 = 0.0;
  double climb_rate_mps = 0.0;  ///< vertical speed (m/s, > 0 climbs)
};

/// One aircraft. Its identity columns are the plot CSV's (docs/design.md "Files");
/// an empty string means the column is absent for this aircraft.
struct AircraftSpec {
  std::string track_id;  ///< tracker track number
  std::string mode_s;    ///< 24-bit address, 6 hex digits (upper case)
  std::string mode_3a;   ///< 4 octal digits
  double flight_level = 300.0;  ///< Mode C (100 ft units); NaN = no Mode C
  Vec2 start_m = Vec2::Zero();  ///< position at start_s, system plane
  double heading_rad = 0.0;     ///< at start_s, clockwise from north
  double speed_mps = 200.0;
  double transponder_bias_m = 0.0;  ///< b_aircraft of eq. (1), truth
  double start_s = 0.0;             ///< scenario-relative time it appears
  double end_s = kNaN;              ///< time it disappears (NaN = never)
  /// Flown in order from start_s; straight and level after the last one.
  std::vector<Leg> legs;
};

/// Random traffic added to the explicit aircraft.
struct RandomAircraft {
  int count = 0;
  /// Start positions uniform in this rectangle of the system plane.
  double x_min_m = -200000.0;
  double x_max_m = 200000.0;
  double y_min_m = -200000.0;
  double y_max_m = 200000.0;
  double speed_min_mps = 100.0;
  double speed_max_mps = 260.0;
  double flight_level_min = 100.0;
  double flight_level_max = 400.0;
  /// Delay of each random aircraft ~ N(0, σ²); 0 = all delays zero.
  double transponder_sigma_m = 0.0;
  /// true: random straight legs and turns that keep the aircraft near the
  /// area; false: straight and level on a uniform random heading.
  bool manoeuvres = true;
  double turn_rate_min_rad_s = 1.0 * kDegToRad;
  double turn_rate_max_rad_s = 3.0 * kDegToRad;
  /// Fixed seed of the traffic layout; unset = derived from the run's seed
  /// (then each Monte Carlo run also draws new traffic).
  std::optional<std::uint64_t> seed;
  /// Track numbers of random aircraft start here (after explicit ones).
  int first_track_id = 5001;
  /// Share of the random aircraft with a Mode A/C transponder only: no Mode
  /// S address, and no track number on their plots (as a radar-only feed
  /// delivers them), so their identity is the Mode 3/A code. Drawn per
  /// aircraft from its own stream (kStreamIdentity): 0 leaves every other
  /// draw as it was.
  double mode_ac_fraction = 0.0;
};

/// Terminal-area traffic around one runway (added after the random
/// aircraft; scenario_yaml.hpp `terminal_area`): what straight lines hide
/// from the service's own kinematics.
///  - departures: from the runway threshold at 80 m/s, accelerating
///    (acceleration drawn in [accel_min, accel_max]) and climbing, then a
///    standard-rate turn (accelerating on) to a random departure heading,
///    accelerating again to the climb speed, until they leave;
///  - arrivals: from `arrival_radius_m` on a random bearing towards the
///    final approach fix, descending and decelerating, a standard-rate turn
///    onto the final approach, decelerating to 70 m/s on a 3° descent, gone
///    at the threshold;
///  - holding: racetracks at the hold fix (1 min legs, 180° standard-rate
///    turns), level or descending, for the whole run.
/// One departure and one arrival every `interval_s` (plus jitter).
struct TerminalArea {
  int departures = 0;
  int arrivals = 0;
  int holding = 0;
  Vec2 runway_m = Vec2::Zero();  ///< threshold of the runway in use
  double runway_heading_rad = 0.0;
  Vec2 hold_fix_m = Vec2(0.0, 30000.0);
  double interval_s = 90.0;
  double accel_min_mps2 = 1.0;
  double accel_max_mps2 = 2.0;
  double turn_rate_rad_s = 3.0 * kDegToRad;  ///< standard rate
  double arrival_radius_m = 60000.0;
  /// Fixed layout seed; unset = from the run's seed.
  std::optional<std::uint64_t> seed;
  int first_track_id = 7001;
  [[nodiscard]] int count() const { return departures + arrivals + holding; }
};

/// Faulty plots, as real plot streams have them (robustness tests). Each rate
/// is the probability per generated plot; 0 (default) = none, and the clean
/// plots are then exactly those of a run without the section (the faults
/// draw from their own random stream, kStreamFaults).
struct FaultOptions {
  /// Reflection (multipath false target): an extra plot with the aircraft's
  /// identity at azimuth ± U(azimuth_deg) and range + U(−range_m, range_m);
  /// it is time-stamped when the antenna points at its (false) azimuth.
  double reflection_rate = 0.0;
  double reflection_azimuth_min_deg = 5.0;
  double reflection_azimuth_max_deg = 40.0;
  double reflection_range_m = 3000.0;
  /// Mis-association: the plot carries another aircraft's identity (a
  /// duplicate Mode 3/A code, a tracker identity swap).
  double misassociation_rate = 0.0;
  /// Garbled range: range ± U(range_garble_min_m, range_garble_max_m).
  double range_garble_rate = 0.0;
  double range_garble_min_m = 2000.0;
  double range_garble_max_m = 8000.0;
  /// Split plot: a second plot of the aircraft in the same scan, 0–50 ms
  /// later, range ± U(split_range_min_m, split_range_max_m), azimuth ±
  /// U(0, split_azimuth_max_deg).
  double split_rate = 0.0;
  double split_range_min_m = 200.0;
  double split_range_max_m = 1000.0;
  double split_azimuth_max_deg = 0.3;
  /// Tracker identity swap (identity faults, drawn from their own stream
  /// kStreamIdentity): the plot keeps its own Mode S address and Mode 3/A
  /// code but carries another aircraft's track number (plots whose
  /// identity is a track number, of an aircraft whose partner has one).
  double identity_swap_rate = 0.0;
  /// Duplicate squawk: each traffic aircraft with this probability squawks
  /// another one's Mode 3/A code for the whole run (a Mode A/C-only one
  /// another Mode A/C-only one's, whose identity its plots then carry).
  double duplicate_squawk_rate = 0.0;
  [[nodiscard]] bool any() const {
    return reflection_rate > 0.0 || misassociation_rate > 0.0 || range_garble_rate > 0.0 || split_rate > 0.0 ||
           identity_swap_rate > 0.0 || duplicate_squawk_rate > 0.0;
  }
};

/// Which identity/Mode C columns the plots carry (all aircraft).
struct Columns {
  bool track_id = true;
  bool mode_s = true;
  bool mode_3a = true;
  bool flight_level = true;
};

struct Scenario {
  std::vector<SimRadar> radars;
  std::vector<AircraftSpec> aircraft;
  RandomAircraft random_aircraft;
  TerminalArea terminal_area;
  /// Site monitors; simulated as stationary aircraft after the random ones.
  std::vector<SimFixedTransponder> fixed_transponders;
  Columns columns;
  FaultOptions faults;

  TimeS start_time_s = 0.0;  ///< data time of scenario time 0 (e.g. time of day)
  double duration_s = 600.0;
  std::uint64_t seed = 1;    ///< default seed of the app (Simulate takes its own)

  /// Track feed: one TrackState per aircraft per period while in coverage
  /// of at least one radar, true velocity + N(0, σ_v²) per axis.
  bool generate_tracks = true;
  double track_period_s = 1.0;
  double track_velocity_sigma_mps = 1.0;
  /// Correlation time of that velocity error (first-order Gauss–Markov, as a
  /// tracker's smoothed output); 0 = white, independent at every state.
  double track_velocity_correlation_s = 0.0;
  /// Noise of the track positions written to tracks.csv (x_m, y_m), per axis.
  double track_position_sigma_m = 0.0;

  /// Service options emitted with the scenario (config.yaml / SimOutput).
  EstimationOptions estimation;
  TransponderOptions transponder;

  /// Checks every field; *error names it as the scenario file does
  /// ("radars[1].scan_period_s = -4: must be > 0").
  [[nodiscard]] bool Validate(std::string* error) const;
};

}  // namespace ssrbias::sim
