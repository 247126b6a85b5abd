// Recorded trajectories (a tracker's system tracks, or any time-stamped
// position list) turned into the simulator's aircraft: each track is
// smoothed, then flown again as the closed-form legs of sim::Trajectory
// (turn rate, along-track acceleration and climb rate held over a leg), so
// a scenario can put real departures, arrivals, holds and vectoring in
// front of simulated radars whose truth is exact at every plot time.
//
// The fit is closed-loop: each leg's turn rate and acceleration are chosen
// (Gauss–Newton) to land the flown trajectory on the smoothed position and
// velocity at the leg's end, starting from where the flown trajectory
// actually is, so the position error does not accumulate over the track.
#pragma once

#include "ssrbias/core/types.hpp"
#include "ssrbias/sim/scenario.hpp"

#include <string>
#include <vector>

namespace ssrbias::sim {

/// One recorded position of a track.
struct TrackSample {
  double time_s = 0.0;               ///< scenario-relative time
  Vec2 position_m = Vec2::Zero();    ///< system plane
  double flight_level = kNaN;        ///< 100 ft units; NaN when not reported
};

/// One recorded aircraft: its samples in time order and its identity
/// (empty strings: not carried).
struct RecordedTrack {
  std::string track_id;
  std::string mode_s;
  std::string mode_3a;
  std::vector<TrackSample> samples;
};

struct TrackFitOptions {
  /// Length of each flown leg (s); the fit places a leg end at the first
  /// sample at least this long after the previous one.
  double leg_s = 4.0;
  /// Smoother: the recorded position's error (m, per axis; at least this,
  /// more when the track's own third differences show more) and the white
  /// jerk's spectral density (m²/s⁵) of its nearly-constant-acceleration model.
  double position_sigma_m = 25.0;
  double jerk_psd = 1.0;
  /// Robust passes: a position farther than outlier_sigmas·σ from the
  /// smoothed track has its variance scaled by the square of that ratio.
  int robust_passes = 3;
  double outlier_sigmas = 3.0;
  /// Weights of the leg fit: the position (m) and velocity (m/s) error at
  /// the leg's end that count as one unit.
  double fit_position_m = 20.0;
  double fit_velocity_mps = 2.0;
  /// Limits of a flown leg (a recording glitch never becomes an aerobatic figure).
  double max_turn_rate_deg_s = 6.0;
  double max_acceleration_mps2 = 4.0;
  double max_climb_rate_mps = 40.0;
  /// A gap between samples longer than this ends a track (a coasted or
  /// dropped track); the pieces shorter than min_duration_s are dropped.
  double max_gap_s = 30.0;
  double min_duration_s = 120.0;
  /// Speeds below this (m/s) are not flown (ground movements, hovering).
  double min_speed_mps = 40.0;
};

/// How well one flown track follows its recording.
struct TrackFit {
  AircraftSpec aircraft;
  int samples = 0;
  double rms_error_m = 0.0;  ///< flown trajectory vs the recorded samples
  double max_error_m = 0.0;
  /// Flown vs the smoothed track at the samples: how well the legs follow
  /// what the smoother believes (the recording's own jumps left out).
  double rms_fit_m = 0.0;
  double max_fit_m = 0.0;
};

/// Smoothed state of a track at each of its sample times.
struct SmoothedSample {
  double time_s = 0.0;
  Vec2 position_m = Vec2::Zero();
  Vec2 velocity_mps = Vec2::Zero();
  double flight_level = kNaN;
};

/// Fixed-interval (Rauch–Tung–Striebel) smoother of a nearly constant
/// acceleration model per axis; the flight level is smoothed the same way
/// where it is reported. Samples must be in strictly increasing time.
[[nodiscard]] std::vector<SmoothedSample> SmoothTrack(const std::vector<TrackSample>& samples,
                                                      const TrackFitOptions& options);

/// Splits a track at gaps longer than options.max_gap_s and drops the pieces
/// shorter than options.min_duration_s or slower than options.min_speed_mps
/// on average. Samples are sorted by time and repeated times dropped first.
[[nodiscard]] std::vector<RecordedTrack> SplitTrack(RecordedTrack track, const TrackFitOptions& options);

/// The aircraft that flies the track: smoothed, then fitted leg by leg.
/// The track needs at least 3 samples; its identity is carried over.
[[nodiscard]] TrackFit FitTrack(const RecordedTrack& track, const TrackFitOptions& options);

/// Gives every aircraft an identity of its own, as a scenario requires: a
/// repeated track number (a track split at a gap, a number reused) gets
/// 100000·k added for its k-th repeat; an aircraft without an address, or
/// with one an earlier aircraft has, gets one from the block F00000 up
/// (not allocated to any state). Mode 3/A codes are kept as recorded.
void MakeIdentitiesUnique(std::vector<AircraftSpec>* aircraft);

}  // namespace ssrbias::sim
