// Scenario → plots, tracks and truth, in memory (for the Monte Carlo tests
// and for ssrbias-sim). Pure: Eigen + std, no files.
//
// Measurement model (paper eqs 1–2, docs/design.md "Conventions"), flat projection
// (paper eqs 9–11, the paper's 2-D model):
//   R = |p − site|, θ = atan2(dx, dy) mod 2π        (true ground range, azimuth)
//   R_m = (1 + K)·R + ΔR + b_aircraft + n_R,  n_R ~ N(0, σ_R²)
//   θ_m = θ + Δθ + n_θ (wrapped to [0, 2π)),   n_θ ~ N(0, σ_θ²)
// Each radar's antenna turns clockwise with its own period from a random
// phase; a plot is time-stamped when the antenna points at the aircraft, so
// the plots of two radars are not simultaneous.
//
// Determinism: every random stream is a std::mt19937_64 seeded from (seed,
// stream tag, radar, aircraft) by SplitMix64 (sim/random_streams.hpp, shared
// with the WGS-84 generator), so a run is reproducible and one
// radar's noise does not change when another radar or aircraft is added.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/sim/scenario.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ssrbias::sim {

/// An aircraft as simulated (explicit ones first, then random ones), indexed
/// by AircraftIndex.
struct SimAircraft {
  AircraftSpec spec;       ///< resolved: random traffic with its drawn legs
  std::string identity;    ///< AircraftIdentity(track_id, mode_s, mode_3a) of its plot columns
  std::int64_t plots = 0;  ///< plots generated
  /// random_aircraft.mode_ac_fraction drew it: no Mode S address, no track number.
  bool mode_ac_only = false;
};

/// What the fault injection did to a plot (FaultOptions).
enum class PlotFault : std::uint8_t {
  kNone = 0, kReflection, kMisassociation, kRangeGarble, kSplit,
  kIdentitySwap,     ///< another aircraft's track number, its own address and code
  kDuplicateSquawk,  ///< a Mode A/C-only aircraft's plot under the identity of the one whose code it squawks
};
constexpr int kPlotFaultKinds = 7;

/// Truth of one plot (parallel to SimOutput::plots).
struct PlotTruth {
  Vec2 p = Vec2::Zero();   ///< true position at the plot time
  Vec2 v = Vec2::Zero();   ///< true velocity
  double range_m = 0.0;    ///< true ground range R
  double azimuth_rad = 0.0;  ///< true azimuth θ
  double noise_range_m = 0.0;    ///< n_R drawn
  double noise_azimuth_rad = 0.0;  ///< n_θ drawn
  PlotFault fault = PlotFault::kNone;
};

struct SimOutput {
  /// Service options for this scenario: the radars as configured (sites,
  /// σ, max range, scan period; never the truth) and the scenario's
  /// estimation/transponder options.
  PipelineOptions options;

  /// Plots sorted by (time, radar, aircraft); radians; `aircraft` indexes
  /// aircraft_ids; `seq` = position in this vector. Each carries the Mode S
  /// address and Mode 3/A code of its columns and which column is its
  /// identity (as the CSV reader fills them).
  std::vector<Plot> plots;
  std::vector<PlotTruth> plot_truth;  ///< parallel to plots

  /// Track feed sorted by (time, aircraft); same aircraft indices.
  std::vector<TrackState> tracks;
  std::vector<Vec2> track_positions;  ///< parallel to tracks (tracks.csv x_m, y_m)

  /// Identity of each aircraft index, in index order: interning these in
  /// order into an AircraftRegistry gives the same indices.
  std::vector<std::string> aircraft_ids;
  std::vector<SimAircraft> aircraft;  ///< parallel to aircraft_ids

  // Truth.
  std::vector<RadarBias> radar_biases;     ///< by RadarIndex, at scenario time 0
  std::vector<RadarBias> radar_bias_rates;  ///< by RadarIndex, per second (SimRadar::bias_rate)
  std::vector<double> radar_time_biases_s;  ///< by RadarIndex (SimRadar::time_bias_s)
  std::vector<std::vector<SimRadar::BiasStep>> radar_bias_steps;  ///< by RadarIndex (SimRadar::bias_steps)
  /// Faulty plots generated, by PlotFault (index 0 unused).
  std::array<std::int64_t, kPlotFaultKinds> faults{};
  std::vector<double> transponder_bias_m;  ///< by AircraftIndex
  std::uint64_t seed = 0;
};

/// Same as ssrbias::AircraftIdentity (core/aircraft_registry.hpp): "track:<id>"
/// if track_id is set, else "mode_s:<hex>", else "mode_3a:<octal>", else "".
std::string FormatIdentity(std::string_view track_id, std::string_view mode_s,
                           std::string_view mode_3a);

/// The aircraft a run flies: explicit ones (identity columns filtered by
/// scenario.columns), then scenario.random_aircraft drawn from the seed.
std::vector<SimAircraft> ResolveAircraft(const Scenario& scenario, std::uint64_t seed);

/// Runs the scenario. Throws std::invalid_argument if !scenario.Validate().
SimOutput Simulate(const Scenario& scenario, std::uint64_t seed);

/// True biases of radar r at data time t (radar_biases + rates·(t − start)
/// + the steps at or before t).
RadarBias TrueRadarBias(const SimOutput& out, const Scenario& scenario, RadarIndex r, TimeS t);

}  // namespace ssrbias::sim
