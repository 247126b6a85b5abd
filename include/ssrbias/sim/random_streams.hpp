// The simulator's random streams: one std::mt19937_64 per purpose (and radar,
// aircraft), seeded from (run seed, tag, a, b) by SplitMix64. Shared by every
// generator of the project (flat and WGS-84) so that the same seed gives the
// same draws, and adding a radar or an aircraft leaves the others' noise alone.
#pragma once

#include <cstdint>
#include <optional>
#include <random>

namespace ssrbias::sim {

/// Stream purposes. New generators add tags; existing values never change
/// (they are part of the reproducibility contract: same seed → same output).
enum StreamTag : std::uint64_t {
  kStreamLayout = 1,  ///< random traffic (random_aircraft)
  kStreamPhase = 2,   ///< antenna phase of a radar (a = radar)
  kStreamPlots = 3,   ///< detection and noise of a radar–aircraft (a = radar, b = aircraft)
  kStreamTracks = 4,  ///< track-feed noise of an aircraft (a = aircraft)
  kStreamVertical = 11,  ///< vertical profile of a random aircraft, wgs84 (a = aircraft)
  kStreamTerminal = 12,  ///< terminal-area traffic layout (terminal_area)
  /// Fault injection of a radar–aircraft (a = radar, b = aircraft). It shares
  /// tag 12 with kStreamTerminal (both were added at once and their tests and
  /// golden runs are recorded with 12): the two streams coincide only for
  /// radar 0 / aircraft 0 in a scenario with both faults and a terminal area
  /// without its own layout seed.
  kStreamFaults = 12,
  /// Identity faults and Mode A/C-only equipage (a = radar + 1 and b =
  /// aircraft for a plot's swap draw; a = 0, b = aircraft for the
  /// duplicate squawk; a = 2³², b = random aircraft for its equipage).
  kStreamIdentity = 13,
};

constexpr std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

inline std::mt19937_64 Stream(std::uint64_t seed, std::uint64_t tag, std::uint64_t a = 0,
                              std::uint64_t b = 0) {
  std::uint64_t h = SplitMix64(seed);
  h = SplitMix64(h ^ tag);
  h = SplitMix64(h ^ (a + 0x1000003ULL));
  h = SplitMix64(h ^ (b + 0x2000005ULL));
  return std::mt19937_64(h);
}

/// Uniform in [0, 1) and in [lo, hi).
inline double U01(std::mt19937_64& g) { return std::uniform_real_distribution<double>(0.0, 1.0)(g); }
inline double Uniform(std::mt19937_64& g, double lo, double hi) { return lo + (hi - lo) * U01(g); }

/// A radar's antenna phase at scenario time 0, as a fraction of a turn:
/// the configured one, else drawn from the run's seed.
inline double AntennaPhase(const std::optional<double>& configured, std::uint64_t seed, std::uint64_t radar) {
  if (configured) return *configured;
  std::mt19937_64 g = Stream(seed, kStreamPhase, radar);
  return U01(g);
}

}  // namespace ssrbias::sim
