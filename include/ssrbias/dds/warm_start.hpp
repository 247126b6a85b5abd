// The service's state.checkpoint (docs/design.md "state.checkpoint"): the warm
// start at construction and the save after each block. What was estimated
// before a restart applies from the first plot; an unusable file never stops
// the service: it is moved aside (kept for inspection) and the service starts
// from no estimate. No Fast DDS header: unit-tested on its own.
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace ssrbias::dds {

class WarmStart {
 public:
  /// What Start() did.
  enum class Outcome { kOff, kNone, kResumedFull, kResumedEstimates, kMovedAside };

  /// `path`: state.checkpoint; empty: no checkpoint (every call does nothing).
  explicit WarmStart(std::string path) : path_(std::move(path)) {}

  /// Removes stale temporaries, loads and resumes the checkpoint into
  /// `pipeline` (an unusable one is moved aside), then saves once: an
  /// unwritable state directory is found at start, not after the first hour
  /// of data. Throws io::ConfigError when that first save fails.
  Outcome Start(Pipeline* pipeline);

  /// Replay mode, at the start of each replayed stream: `pipeline` rebuilt as
  /// at start-up (options, projection) and resumed from the checkpoint Start()
  /// resumed, if it did: every stream starts from the daemon's starting state,
  /// never from the previous stream's.
  void Restart(Pipeline* pipeline, const PipelineOptions& options,
               std::shared_ptr<const PlaneProjection> projection) const;

  /// Saves the pipeline's state; a failure is logged and counted.
  void Save(const Pipeline& pipeline);

  [[nodiscard]] bool enabled() const { return !path_.empty(); }
  /// Saves that failed (thread-safe).
  [[nodiscard]] std::int64_t failures() const { return failures_.load(std::memory_order_relaxed); }

 private:
  std::string path_;
  std::optional<PipelineCheckpoint> resumed_;  ///< what Start() resumed (Restart resumes it again)
  std::atomic<std::int64_t> failures_{0};
};

}  // namespace ssrbias::dds
