// state.checkpoint of the service (warm_start.hpp).
#include "ssrbias/dds/warm_start.hpp"

#include "ssrbias/io/checkpoint.hpp"
#include "ssrbias/io/config.hpp"

#include <spdlog/spdlog.h>

#include <memory>

namespace ssrbias::dds {

WarmStart::Outcome WarmStart::Start(Pipeline* pipeline) {
  if (path_.empty()) return Outcome::kOff;
  Outcome outcome = Outcome::kNone;
  std::string error;
  io::RemoveStaleCheckpointTemporaries(path_);
  const auto cp = io::LoadCheckpoint(path_, &error);
  bool refused = !cp && !error.empty();
  if (cp) {
    if (pipeline->Resume(*cp, &error)) {
      resumed_ = *cp;
      if (pipeline->resumed_full_state()) {
        outcome = Outcome::kResumedFull;
        spdlog::info("resumed from {}: {} radars, {} transponders, block {} (full state)", path_, cp->radars.size(),
                     cp->transponders.size(), cp->blocks);
      } else {
        outcome = Outcome::kResumedEstimates;
        spdlog::warn("resumed from {}: {} radars, block {} (estimates only, conservative: {})", path_,
                     cp->radars.size(), cp->blocks, pipeline->resume_note());
      }
    } else {
      error = path_ + ": " + error;
      refused = true;
    }
  }
  if (refused) {  // kept for inspection, never resumed
    outcome = Outcome::kMovedAside;
    std::string merror;
    const std::string aside = io::MoveCheckpointAside(path_, &merror);
    if (aside.empty()) spdlog::error("{}; {}; starting from no estimate", error, merror);
    else spdlog::error("{}; moved aside to {}, starting from no estimate", error, aside);
  }
  // The state resumed, or none, is kept.
  std::string werror;
  if (!io::SaveCheckpoint(path_, pipeline->Checkpoint(), &werror)) throw io::ConfigError(werror);
  return outcome;
}

void WarmStart::Restart(Pipeline* pipeline, const PipelineOptions& options,
                        std::shared_ptr<const PlaneProjection> projection) const {
  // In place: the options were accepted at start-up, so neither the
  // construction nor the Resume of the same checkpoint can fail now.
  std::destroy_at(pipeline);
  std::construct_at(pipeline, options, std::move(projection));
  if (resumed_) {
    std::string error;
    (void)pipeline->Resume(*resumed_, &error);
  }
}

void WarmStart::Save(const Pipeline& pipeline) {
  if (path_.empty()) return;
  std::string error;
  if (!io::SaveCheckpoint(path_, pipeline.Checkpoint(), &error)) {
    failures_.fetch_add(1, std::memory_order_relaxed);
    spdlog::error("{}", error);
  }
}

}  // namespace ssrbias::dds
