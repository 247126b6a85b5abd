// The simulator's random streams: one std::mt19937_64 per purpose (and radar,
// aircraft), seeded from (run seed, tag, a, b) by SplitMix64. Shared by every
// generator of the project (flat and WGS-84) so that the same seed gives the
// same draws, and adding a radar or an aircraft leaves the others' noise alone.
#pragma once

#include <cstdint>
#include <random>

namespace ssrbias::sim {

/// Stream purposes. New generators add tags; existing values never change
/// (they are part of the reproducibility contract: same seed → same output).
enum StreamTag : std::uint64_t {
  kStreamLayout = 1,  ///< random traffic (random_aircraft)
  kStreamPhase = 2,   ///< antenna phase of a radar (a = radar)
  kStreamPlots = 3,   ///< detection and noise of a radar–aircraft (a = radar, b = aircraft)
  kStreamTracks = 4,  ///< track-feed noise of an aircraft (a = aircraft)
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

}  // namespace ssrbias::sim
