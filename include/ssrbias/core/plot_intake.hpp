// The intake stage: every plot is checked before anything else reads it.
//  - fields (CheckFields): a plot whose values cannot be corrected (unknown
//    radar, NaN, negative range, azimuth outside [0, 360°), range beyond
//    twice the radar's coverage) is forwarded as measured;
//  - duplicates (IsDuplicate): the same radar, time, range and azimuth as one
//    of its radar's last kRecent plots (A/B redundant feeds, a record
//    delivered twice) enters estimation once;
//  - Mode C plausibility (PlausibleFlightLevel): outside −15…1500 FL no
//    aircraft flies; such a Mode C is not used to place the plot.
// Times are judged by the NetworkClock (network_clock.hpp).
#pragma once

#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/types.hpp"

#include <array>
#include <cmath>
#include <vector>

namespace ssrbias {

class PlotIntake {
 public:
  static constexpr double kMinFlightLevel = -15.0;
  static constexpr double kMaxFlightLevel = 1500.0;

  explicit PlotIntake(const PipelineContext& ctx) : ctx_(ctx), recent_(ctx.n_radars) {}

  /// Why the plot's values cannot be corrected, or Reject::kNone.
  [[nodiscard]] Reject CheckFields(const Plot& p) const {
    if (p.radar < 0 || p.radar >= ctx_.n_radars) return Reject::kUnknownRadar;
    if (!std::isfinite(p.time_s) || !std::isfinite(p.range_m) || !std::isfinite(p.azimuth_rad))
      return Reject::kNotFinite;
    if (p.range_m < 0.0) return Reject::kNegativeRange;
    if (p.azimuth_rad < 0.0 || p.azimuth_rad >= 2.0 * kPi) return Reject::kAzimuthOutOfRange;
    if (p.range_m > 2.0 * ctx_.site(p.radar).max_range_m) return Reject::kBeyondMaxRange;
    return Reject::kNone;
  }

  /// True when the plot repeats one of its radar's recent plots; otherwise
  /// it is remembered. O(kRecent), no allocation.
  bool IsDuplicate(const Plot& p) {
    Recent& r = recent_[p.radar];
    for (const Key& k : r.keys)
      if (k.t == p.time_s && k.range == p.range_m && k.azimuth == p.azimuth_rad) return true;
    r.keys[r.next] = {p.time_s, p.range_m, p.azimuth_rad};
    r.next = (r.next + 1) % kRecent;
    return false;
  }

  /// A Mode C an aircraft can have (NaN, no Mode C, is plausible).
  [[nodiscard]] static bool PlausibleFlightLevel(double fl) {
    return !std::isfinite(fl) || (fl >= kMinFlightLevel && fl <= kMaxFlightLevel);
  }

 private:
  static constexpr int kRecent = 16;
  struct Key {
    double t = std::nan(""), range = std::nan(""), azimuth = std::nan("");  ///< NaN never matches
  };
  struct Recent {
    std::array<Key, kRecent> keys{};
    int next = 0;
  };
  const PipelineContext& ctx_;
  std::vector<Recent> recent_;
};

}  // namespace ssrbias
