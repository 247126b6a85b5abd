// WGS-84 mode of the simulator (`system.projection: wgs84`): the exact
// forward model of a real SSR network, for the Monte Carlo tests and for
// ssrbias-sim on the *_wgs84 scenarios.
//
// Reference ("the paper"): A. Soto Jaramillo et al., "On-line Bias Estimation
// of Secondary Radar Networks for ATC", eqs (1)–(2), §8. Here the paper's
// flat geometry is replaced by the real one, and only the geometry:
//   - horizontal motion: the flat simulator's trajectories (sim/trajectory.hpp)
//     flown in the system plane (ObliqueStereographic at system.origin), so
//     the track feed's velocities are system-plane velocities as a tracker
//     gives them;
//   - vertical motion: a VerticalProfile per aircraft (level, climbs and
//     descents at constant rate), flight level FL(t); in the simulated
//     atmosphere (the ISA) the aircraft's height above the ellipsoid is
//     h(t) = EllipsoidHeightFromFlightLevel(FL(t), N) (geo/mode_c_height.hpp);
//   - the plot: plane point → geodetic (φ, λ) → ECEF of (φ, λ, h) with
//     GeographicLib::Geocentric → true slant range ρ = |X − S| and azimuth
//     θ = atan2(e·(X−S), n·(X−S)) at the antenna S (lat, lon, alt) —
//     Wgs84Projection::MeasureGeodetic, no approximation;
//   - eqs (1)–(2) on slant range: R_m = (1 + K)ρ + ΔR + b + n_R, θ_m = θ + Δθ + n_θ;
//   - Mode C: FL(t) rounded to mode_c_resolution_fl (Mode S 25 ft = 0.25 FL
//     by default; 0 = exact), or absent for aircraft with mode_c = false;
//   - radar horizon: a plot only when the aircraft is above the radio horizon
//     of a k-earth (k = 4/3 by default): D ≤ √(2kR h_r) + √(2kR h_a), heights
//     above MSL. (Refraction's effect on the measured range is what K models.)
// Antenna timing, detection, outages, noise streams, the biases (drift,
// steps, time-stamp bias), fault injection, identities and the track feed
// are the flat simulator's own code (src/sim/plot_generation.hpp, shared by
// both; same seeds → same draws): only what a radar sees differs.
#pragma once

#include "ssrbias/geo/wgs84_projection.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ssrbias::sim {

/// One vertical segment: a constant rate for a duration, or until a level.
struct VerticalLeg {
  double rate_fl_per_s = 0.0;        ///< + climb, − descent (1000 ft/min = 1/6 FL/s)
  double duration_s = kNaN;          ///< either this ...
  double to_flight_level = kNaN;     ///< ... or the level where it ends
};

/// Flight level against scenario time: level at `flight_level` until
/// start_s, then the legs in order, level after the last.
class VerticalProfile {
 public:
  VerticalProfile() = default;
  VerticalProfile(double start_s, double flight_level, const std::vector<VerticalLeg>& legs);
  [[nodiscard]] double FlightLevelAt(double t) const;
  [[nodiscard]] double RateAt(double t) const;  ///< FL per second
  [[nodiscard]] double MinFlightLevel() const;
  [[nodiscard]] double MaxFlightLevel() const;

 private:
  struct Segment {
    double t0, fl0, rate;
  };
  std::vector<Segment> segments_{{0.0, 0.0, 0.0}};
};

/// Vertical profiles drawn for the random aircraft.
struct RandomVertical {
  double climbing_fraction = 0.0;    ///< share of random aircraft that climb ...
  double descending_fraction = 0.0;  ///< ... and that descend (once, after a random delay)
  double rate_min_fl_per_s = 1000.0 / 6000.0;  ///< 1000 ft/min
  double rate_max_fl_per_s = 3000.0 / 6000.0;  ///< 3000 ft/min
};

struct Wgs84Settings {
  double origin_lat_deg = 40.0;   ///< system.origin
  double origin_lon_deg = -3.5;
  /// system.default_height_m: the service's height for a plot without Mode C.
  double default_height_m = 6000.0;
  /// Geoid undulation N of the simulated world (m). The service config has no
  /// key for it (it assumes 0): a non-zero value is a height error of N.
  double geoid_undulation_m = 0.0;
  /// Mode C resolution in flight levels (0.25 = Mode S 25 ft; 1 = Mode C
  /// 100 ft; 0 = exact, not quantised).
  double mode_c_resolution_fl = 0.25;
  /// Effective earth factor of the radio horizon (0 = no horizon).
  double radar_horizon_k = 4.0 / 3.0;

  [[nodiscard]] bool Validate(std::string* error) const;
};

struct Wgs84Scenario {
  /// The flat scenario: radar sites with lat_deg, lon_deg, alt_m AND x_m, y_m
  /// = their system-plane positions (geo::AssignPlanePositions); aircraft
  /// starts and legs in the system plane; flight_level = the start level.
  Scenario base;
  Wgs84Settings wgs84;
  /// Per explicit aircraft (index as base.aircraft; missing = level flight).
  std::vector<std::vector<VerticalLeg>> vertical;
  /// Per explicit aircraft: false = no Mode C in its plots (the service's
  /// fallback height applies). Missing = true.
  std::vector<bool> mode_c;
  RandomVertical random_vertical;

  [[nodiscard]] bool Validate(std::string* error) const;
};

/// 3-D truth of one plot (parallel to SimOutput::plots).
struct Wgs84PlotTruth {
  double lat_deg = 0.0, lon_deg = 0.0;
  double height_m = 0.0;        ///< above the ellipsoid
  double flight_level = 0.0;    ///< true (not quantised)
  double elevation_rad = 0.0;   ///< geometric elevation at the antenna
};

struct Wgs84SimOutput {
  /// plots: slant range; plot_truth[i].range_m = true slant range ρ,
  /// azimuth_rad = true azimuth; .p, .v in the system plane; Plot::flight_level
  /// = the reported Mode C of that plot (NaN when absent).
  SimOutput sim;
  std::vector<Wgs84PlotTruth> truth3d;  ///< parallel to sim.plots
  std::vector<VerticalProfile> profiles;  ///< by AircraftIndex
  Wgs84Settings wgs84;
};

/// The projection the service uses for this scenario: system.origin,
/// default_height_m, Mode C heights as the core passes them
/// (HeightInput::kPressureAltitude), geoid 0 (the service has no key).
std::shared_ptr<const geo::Wgs84Projection> ServiceProjection(const Wgs84Scenario& scenario);

/// Runs the scenario. Throws std::invalid_argument if !scenario.Validate().
Wgs84SimOutput SimulateWgs84(const Wgs84Scenario& scenario, std::uint64_t seed);

}  // namespace ssrbias::sim
