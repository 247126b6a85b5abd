// Simulated ADS-B reports of a simulated run: each equipped
// aircraft broadcasts its true position every period_s with white noise of
// its NACp's σ (core/adsb.hpp NacpSigmaM), optionally with a constant offset
// (bad avionics: a wrong position source or a spoofer). Pure, deterministic
// (its own random stream per aircraft, sim/random_streams.hpp).
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <cstdint>
#include <map>
#include <vector>

namespace ssrbias::sim {

struct AdsbSimOptions {
  double period_s = 1.0;
  double equipage = 1.0;  ///< share of aircraft with a Mode S address that broadcast
  int nacp = 9;           ///< stated quality of every report (σ 12.3 m per axis)
  /// Per address: a constant position error (bad avionics), system plane, m.
  std::map<std::uint32_t, Vec2> offset_m;
  /// Per address: another NACp than `nacp` (mixed equipage quality).
  std::map<std::uint32_t, int> nacp_of;
  /// Correlation time of the position error (s). 0: white, independent from
  /// report to report (the filter's model). > 0: per aircraft and axis a
  /// first-order Gauss–Markov process with the same stationary σ,
  /// e_k = ρ·e_{k−1} + √(1−ρ²)·σ·w_k, ρ = exp(−Δt/τ) — as GNSS errors are,
  /// correlated over minutes. The same random draws either way.
  double error_tau_s = 0.0;
  std::uint64_t seed = 1;
};

/// Reports of every equipped aircraft over the scenario, sorted by time.
std::vector<AdsbReport> SimulateAdsb(const Scenario& scenario, const SimOutput& run, const AdsbSimOptions& options);

/// The 24-bit address of a 6-hex-digit Mode S text, 0 when it is not one.
std::uint32_t ParseModeS(const std::string& hex);

}  // namespace ssrbias::sim
