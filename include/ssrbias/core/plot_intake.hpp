// The intake stage: every plot is checked before anything else reads it.
// A refused plot is counted by reason (Reject) and goes no further.
#pragma once

#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/types.hpp"

#include <limits>
#include <vector>

namespace ssrbias {

class PlotIntake {
 public:
  explicit PlotIntake(const PipelineContext& ctx)
      : ctx_(ctx), last_time_(ctx.n_radars, -std::numeric_limits<double>::infinity()) {}

  /// Why the plot cannot be used, or Reject::kNone.
  [[nodiscard]] Reject Check(const Plot& p) const {
    if (p.radar < 0 || p.radar >= ctx_.n_radars) return Reject::kUnknownRadar;
    if (!std::isfinite(p.time_s) || !std::isfinite(p.range_m) || !std::isfinite(p.azimuth_rad))
      return Reject::kNotFinite;
    if (p.range_m < 0.0) return Reject::kNegativeRange;
    if (p.azimuth_rad < 0.0 || p.azimuth_rad >= 2.0 * kPi) return Reject::kAzimuthOutOfRange;
    if (p.range_m > 2.0 * ctx_.site(p.radar).max_range_m) return Reject::kBeyondMaxRange;
    if (p.time_s < last_time_[p.radar]) return Reject::kTimeBackwards;
    return Reject::kNone;
  }
  /// The plot was accepted: its radar's clock and the data time advance.
  void Accept(const Plot& p) {
    last_time_[p.radar] = p.time_s;
    if (p.time_s > data_time_) data_time_ = p.time_s;
  }
  /// Latest accepted plot time (−∞ before the first).
  [[nodiscard]] TimeS data_time() const { return data_time_; }

 private:
  const PipelineContext& ctx_;
  std::vector<TimeS> last_time_;
  TimeS data_time_ = -std::numeric_limits<double>::infinity();
};

}  // namespace ssrbias
