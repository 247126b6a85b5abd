// What the block path reports (docs/design.md "Data flow"): per block, per
// radar pair and per radar, and each radar's health over the run. Values
// the stages fill (the banks, the fixed-transponder stage, the publication)
// and the facade (pipeline.hpp) hands out; the stages include this header,
// not the facade they feed.
#pragma once

#include "ssrbias/core/types.hpp"

#include <cstdint>
#include <vector>

namespace ssrbias {

/// What a block did for one radar pair (diagnostics: why a pair did or did
/// not move the estimate).
struct PairReport {
  RadarIndex i = -1, j = -1;
  int pairs = 0;               ///< measurement pairs in the block
  bool observable = false;     ///< the block passed the observability guard
  const char* reason = "";     ///< why not (static string)
  double condition = 0.0;      ///< scaled condition number of the block information
  /// This block alone: total biases (lin + δ) and σ. Network coupling: the
  /// joint filter's estimate of the two radars after the block (there is no
  /// estimate of a pair alone).
  Vec6 block_estimate = Vec6::Zero();
  Vec6 block_sigma = Vec6::Zero();
};

/// What a block did for one radar, beyond RadarEstimate (diagnostics).
struct RadarReport {
  int samples = 0;                  ///< measurements of the radar in the block (pairs, group innovations, fixed-transponder plots)
  int fixed_transponder_plots = 0;  ///< plots of fixed transponders seen by the radar in the block
  /// ΔR and K were not separable (a single fixed transponder, no traffic):
  /// the estimate is published with K constrained to 0 ± fixed_transponder_range_gain_sigma.
  bool range_gain_constrained = false;
  /// Consistency: this block's normalised innovation statistic,
  /// χ²/3 of the block-alone estimate of the radar against the filter's
  /// prediction with both covariances (≈ 1 when the model fits; NaN when the
  /// block did not test it), its mean over the last consistency_blocks
  /// blocks, and whether a bias jump was detected (CUSUM) at this block.
  double nis = kNaN;
  double consistency = kNaN;
  bool jump = false;
};

/// What a block did, for each radar, published once per block.
struct BlockReport {
  std::int64_t block = 0;      ///< block index (0-based, counts fired blocks)
  TimeS time_s = 0.0;          ///< data time at which the block closed
  std::vector<RadarEstimate> radars;  ///< indexed by RadarIndex
  int pairs = 0;               ///< measurement pairs accumulated in the block
  int pair_filters_updated = 0;
  std::vector<PairReport> pair_reports;  ///< one per radar pair
  std::vector<RadarReport> radar_reports;  ///< indexed by RadarIndex
};

/// On-line health of a radar's estimate, over the run: the
/// consistency figure (mean normalised innovation statistic of the last
/// consistency_blocks blocks, ≈ 1 when the model fits, NaN before the first
/// tested block) and the bias jumps detected.
struct RadarHealth {
  double consistency = kNaN;
  std::int64_t jumps = 0;
  TimeS last_jump_s = kNaN;  ///< data time of the block that detected the last jump
  /// Plots on the estimation path that a track served (a linked track with a
  /// recent state, core/track_links.hpp): with a track feed, about all of the
  /// radar's plots; 0 is a dead (or unlinked) feed.
  std::int64_t plots_served_by_track = 0;
};

}  // namespace ssrbias
