// The network clock (network_clock.hpp).
#include "ssrbias/core/network_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssrbias {

TimeS NetworkClock::TrackHorizon(TimeS t) const {
  constexpr TimeS kNever = -std::numeric_limits<double>::infinity();
  if (!std::isfinite(t)) return started_ ? now_ : kNever;
  // Before the first plot its time is the only one there is (a track at or
  // before it goes in first).
  if (WithinWindow(t)) return t;
  // An outlier: no later than the network's time, no later than itself (a
  // wrong clock start must not pull the feed in either).
  return started_ ? std::min(now_, t) : kNever;
}

NetworkClock::Verdict NetworkClock::Judge(RadarIndex r, TimeS t) {
  if (!(std::abs(t) <= kMaxTimeS)) return Verdict::kOutlier;
  Radar& rd = radar_[r];
  if (!started_) {
    started_ = true;
    now_ = t;
  }
  if (t >= now_ - window_ && t <= now_ + window_) {
    if (t < rd.last - late_) return Verdict::kBackwards;
    rd.on_time_once = true;
    rd.last = std::max(rd.last, t);
    rd.pending = 0;
    now_ = std::max(now_, t);
    return Verdict::kOnTime;
  }
  // An outlier: does it continue this radar's candidate epoch?
  if (rd.pending > 0 && t >= rd.pending_last - late_ && t - rd.pending_last <= window_) {
    rd.pending++;
    rd.pending_last = std::max(rd.pending_last, t);
  } else {
    rd.pending = 1;
    rd.pending_last = t;
  }
  if (rd.pending < kConsensusPlots) return Verdict::kOutlier;
  // Consensus: the movers to this epoch against the radars active at now.
  int movers = 0, active = 0;
  for (const Radar& q : radar_) {
    const bool mover = q.pending >= kConsensusPlots && std::abs(q.pending_last - t) <= window_;
    const bool on_time = q.on_time_once && q.last >= now_ - window_;
    movers += mover;
    active += mover || on_time;
  }
  if (2 * movers <= active) return Verdict::kOutlier;
  now_ = t;
  for (Radar& q : radar_) {
    if (q.pending >= kConsensusPlots && std::abs(q.pending_last - t) <= window_) {
      q.on_time_once = true;
      q.last = q.pending_last;
      q.pending = 0;
    } else {
      // A radar left in the old epoch starts over: its next plot is judged
      // against the new time only.
      q.last = std::min(q.last, now_);
    }
  }
  rd.last = t;
  ++jumps_;
  return Verdict::kJump;
}

}  // namespace ssrbias
