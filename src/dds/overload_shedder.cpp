// Overload shedding (overload_shedder.hpp).
#include "ssrbias/dds/overload_shedder.hpp"

#include <spdlog/spdlog.h>

namespace ssrbias::dds {

OverloadShedder::OverloadShedder(double shed_after_s, LogRateLimiter* limiter)
    : shed_after_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(shed_after_s))),
      shed_after_s_(shed_after_s),
      limiter_(limiter) {}

bool OverloadShedder::ShouldShed(Clock::duration waited, std::int64_t shed_so_far, Clock::time_point now) {
  if (!shedding_ && waited > shed_after_) {
    shedding_ = true;
    ++episodes_;
    shed_at_start_ = shed_so_far;
    shed_since_ = now;
    std::int64_t suppressed = 0;
    if (limiter_->Allow("overload", "estimation shed", now, &suppressed)) {
      spdlog::warn("overload: a plot waited {:.1f} ms in the input queue (dds.shed_backlog_s {} s): estimation shed, "
                   "every plot still corrected and forwarded (status shed) ({} similar suppressed)",
                   std::chrono::duration<double, std::milli>(waited).count(), shed_after_s_, suppressed);
    }
  } else if (shedding_ && waited < shed_after_ / 2) {
    shedding_ = false;
    last_episode_shed_ = shed_so_far - shed_at_start_;
    last_episode_duration_ = now - shed_since_;
    spdlog::info("overload over after {:.1f} s: {} plot(s) kept out of estimation",
                 std::chrono::duration<double>(last_episode_duration_).count(), last_episode_shed_);
  }
  return shedding_;
}

}  // namespace ssrbias::dds
