// Checkpoint file (DESIGN `state.checkpoint`): what a restart must not lose —
// each radar's estimate with its covariance and each aircraft's transponder
// delay. Written atomically (temporary file + rename) after every block,
// read at start. A line-oriented text format, versioned:
//   ssrbias-checkpoint 1
//   blocks <n> data_time <t>
//   radar <id> <status> <ΔR m> <K> <Δθ rad> <9 covariance values, row-major>
//   transponder <aircraft id> <bias m> <sigma m> <plots> <updates>
// Identities are percent-escaped (space, '%', control characters).
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include <optional>
#include <string>

namespace ssrbias::io {

/// Writes the checkpoint atomically. False (*error says why) on failure;
/// the previous file is then left intact.
bool SaveCheckpoint(const std::string& path, const PipelineCheckpoint& checkpoint, std::string* error);

/// Reads a checkpoint. std::nullopt with *error empty when the file does not
/// exist; with *error set ("state.checkpoint F:LINE: …") when it is unusable.
std::optional<PipelineCheckpoint> LoadCheckpoint(const std::string& path, std::string* error);

/// Text form (SaveCheckpoint writes it; ParseCheckpoint reads it).
std::string CheckpointToText(const PipelineCheckpoint& checkpoint);
std::optional<PipelineCheckpoint> ParseCheckpoint(const std::string& text, const std::string& source,
                                                  std::string* error);

}  // namespace ssrbias::io
