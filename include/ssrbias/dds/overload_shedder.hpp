// Overload shedding of ssrbiasd (docs/design.md "In-line guarantee"): a live
// plot that waited in its input queue longer than dds.shed_backlog_s is still
// corrected and forwarded at once, but kept out of estimation, until the
// backlog has fallen below half of that (hysteresis: no flapping at the
// threshold). No Fast DDS header: unit-tested on its own.
#pragma once

#include "ssrbias/dds/log_rate_limiter.hpp"

#include <chrono>
#include <cstdint>

namespace ssrbias::dds {

class OverloadShedder {
 public:
  using Clock = std::chrono::steady_clock;

  /// `shed_after_s`: dds.shed_backlog_s. Logs its episodes through `limiter`.
  OverloadShedder(double shed_after_s, LogRateLimiter* limiter);

  /// Whether the plot that waited `waited` is shed. `shed_so_far`: the
  /// pipeline's plots_shed before this plot (the episode's count is the
  /// difference at its end); `now`: the time of the decision.
  bool ShouldShed(Clock::duration waited, std::int64_t shed_so_far, Clock::time_point now);

  [[nodiscard]] bool shedding() const { return shedding_; }
  /// Episodes begun since start.
  [[nodiscard]] std::int64_t episodes() const { return episodes_; }
  /// Plots kept out of estimation by the last episode that ended.
  [[nodiscard]] std::int64_t last_episode_shed() const { return last_episode_shed_; }
  /// How long the last episode that ended lasted.
  [[nodiscard]] Clock::duration last_episode_duration() const { return last_episode_duration_; }

 private:
  Clock::duration shed_after_;
  double shed_after_s_;
  LogRateLimiter* limiter_;
  bool shedding_ = false;
  std::int64_t shed_at_start_ = 0;  // plots shed when the episode began
  Clock::time_point shed_since_{};
  std::int64_t episodes_ = 0;
  std::int64_t last_episode_shed_ = 0;
  Clock::duration last_episode_duration_{};
};

}  // namespace ssrbias::dds
