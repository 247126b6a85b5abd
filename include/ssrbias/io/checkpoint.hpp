// Checkpoint file (docs/design.md `state.checkpoint`): what a restart must not lose,
// the pipeline's whole state at the last block boundary (PipelineCheckpoint,
// pipeline.hpp). Written after every block with a temporary name of its own
// (path.tmp.<pid>.<n>), fsync of the file, rename, fsync of the directory:
// a crash at any moment leaves the old or the new file, never a torn one.
// Read at start (the track links, core/track_links.hpp, are one state
// section like the others: no format change). A line-oriented text format, version 4:
//   ssrbias-checkpoint 4
//   blocks <n> data_time <t>
//   radar <id> <status> <ΔR m> <K> <Δθ rad> <9 covariance values, row-major>
//         [time_bias <Δt s> <var> <relative var> <common var>]   (estimation.time_bias)
//   transponder <aircraft id> <bias m> <sigma m> <plots> <updates>
//   aircraft <index> <id>                  (registry numbering, 0, 1, … in order)
//   state <section> <count> <count numbers>   (one per stage, state_stream.hpp)
//   end <radars> <transponders> <aircraft> <states> <FNV-1a 64 of all before, hex>
// The radar and transponder lines are the published estimates (for reading,
// and what an older version had); the state lines are the full joint state:
// the network filter's 3N biases with the whole information, S and P
// (cross-radar blocks included) and every delay slot with its coupling to
// the radars, or the pair filters' 6×6 states with theirs; the §7
// transponder EKFs with their consider sensitivities; the aircraft
// kinematics, the open plot groups / last plots, the clocks. Numbers are
// printed with 17 significant digits (nan, inf spelled so): a round trip is
// exact. A file whose counts or checksum do not match is refused.
// Version 4 widened the radar sets in the state lines (a kept
// plot's pair marks, a delay slot's radars, state_stream.hpp) to two 32-bit
// halves per 64 radars of the network — a network of at most 64 has one
// word, exactly as version 3 wrote it — and gave a radar line an optional
// time_bias field (estimation.time_bias). A version 3 file is read
// as it is. Versions 1 (no end line) and 2 (end <radars> <transponders>
// <sum>) are still read: they have no state lines, and Pipeline::Resume resumes them
// conservatively (σ never smaller than the uninterrupted run's).
// Identities are percent-escaped (space, '%', control characters).
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include <optional>
#include <string>

namespace ssrbias::io {

/// Writes the checkpoint atomically. False (*error says why) on failure;
/// the previous file is then left intact. Test hook: with the environment
/// variable SSRBIAS_TEST_CHECKPOINT_PAUSE_MS=<ms> set (read once), the
/// writer sleeps that long between the temporary file's fsync and the
/// rename, so that a kill test can land inside a write; unset, nothing.
bool SaveCheckpoint(const std::string& path, const PipelineCheckpoint& checkpoint, std::string* error);

/// Reads a checkpoint. std::nullopt with *error empty when the file does not
/// exist; with *error set ("state.checkpoint F:LINE: …") when it is unusable.
std::optional<PipelineCheckpoint> LoadCheckpoint(const std::string& path, std::string* error);

/// A refused checkpoint is kept for inspection, never resumed: renamed to
/// `<path>.rejected-<n>` (the first n free). Returns the new name, empty
/// (*error says why) when it could not be moved.
std::string MoveCheckpointAside(const std::string& path, std::string* error);

/// Removes the temporary files of writers that are gone (`<path>.tmp.<pid>.<n>`
/// of a pid not running: a crash between create and rename). Returns how many.
int RemoveStaleCheckpointTemporaries(const std::string& path);

/// Text form (SaveCheckpoint writes it; ParseCheckpoint reads it).
std::string CheckpointToText(const PipelineCheckpoint& checkpoint);
std::optional<PipelineCheckpoint> ParseCheckpoint(const std::string& text, const std::string& source,
                                                  std::string* error);

}  // namespace ssrbias::io
