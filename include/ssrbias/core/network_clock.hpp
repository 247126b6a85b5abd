// The network clock: which plots are on time (docs/design.md "time rules").
//
// The block path runs on data time, so a wrong time stamp must not be able to
// move it: one plot stamped t = 1e5 in a ten-minute file would otherwise fire
// a thousand empty blocks and leave every later plot "backwards". Rules:
//  - the network's current time `now` is the latest on-time plot;
//  - a plot within clock_window_s of now is on time, unless it is earlier
//    than its own radar's previous plot by more than late_tolerance_s
//    (time_backwards);
//  - any other plot is a clock outlier: forwarded with the current
//    corrections, kept out of estimation; it moves nothing;
//  - epochs: a radar whose plots keep arriving consistently away from now
//    (at least kConsensusPlots of them, each within the window of the
//    previous) has moved to a new epoch. When most radars active in the
//    network (a strict majority, the movers counted) have moved, the network
//    follows: a data gap, a recording restarted, or a wrong first plot. One
//    radar whose clock jumps stays an outlier until its clock comes back, and
//    never stops the others.
//  - a time beyond ±kMaxTimeS is an outlier whatever the epoch (no float →
//    integer conversion of it happens anywhere).
#pragma once

#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/state_stream.hpp"
#include "ssrbias/core/types.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace ssrbias {

class NetworkClock {
 public:
  /// Larger |t| is refused: 1e11 s is over 3000 years of seconds.
  static constexpr double kMaxTimeS = 1e11;
  /// Consistent plots of one radar that make it a mover to a new epoch.
  static constexpr int kConsensusPlots = 3;

  enum class Verdict {
    kOnTime,     ///< use it
    kJump,       ///< on time in a new epoch the network just moved to (the block clock restarts)
    kBackwards,  ///< earlier than its radar's previous plot beyond the tolerance
    kOutlier,    ///< far from the network's time
  };

  explicit NetworkClock(const PipelineContext& ctx)
      : window_(ctx.options.estimation.clock_window_s),
        late_(ctx.options.estimation.late_tolerance_s),
        radar_(ctx.n_radars) {}

  Verdict Judge(RadarIndex r, TimeS t);

  [[nodiscard]] bool started() const { return started_; }
  /// Would a plot at t be on time now (ignoring its radar's own order)?
  [[nodiscard]] bool WithinWindow(TimeS t) const {
    return !started_ ? std::abs(t) <= kMaxTimeS : (t >= now_ - window_ && t <= now_ + window_);
  }
  /// Merging a track feed with the plots by time: the tracks with time <= this
  /// go in before a plot at t (Pipeline::TrackHorizon; io::TrackHorizonClock
  /// asks the same of its own clock). t when it is on time; otherwise the
  /// earlier of the network's time and t, so that a wild time stamp cannot
  /// pull the whole track feed in early.
  [[nodiscard]] TimeS TrackHorizon(TimeS t) const;
  /// The network's current data time (latest on-time plot).
  [[nodiscard]] TimeS now() const { return now_; }
  /// Epoch changes so far.
  [[nodiscard]] std::int64_t jumps() const { return jumps_; }

  /// Checkpoint (state_stream.hpp): the network's time and each radar's.
  void Save(StateOut* out) const {
    out->PutInt(started_ ? 1 : 0);
    out->Put(now_);
    out->PutInt(jumps_);
    out->PutInt(static_cast<std::int64_t>(radar_.size()));
    for (const Radar& r : radar_) {
      out->PutInt(r.on_time_once ? 1 : 0);
      out->Put(r.last);
      out->PutInt(r.pending);
      out->Put(r.pending_last);
    }
  }
  bool Load(StateIn* in) {
    const bool started = in->GetBool();
    const double now = in->Get();
    const auto jumps = in->GetInt(0, 1ll << 52);
    if (in->GetInt(0, 1 << 20) != static_cast<std::int64_t>(radar_.size()) || !in->ok()) return false;
    std::vector<Radar> radar(radar_.size());
    for (Radar& r : radar) {
      r.on_time_once = in->GetBool();
      r.last = in->Get();
      r.pending = static_cast<int>(in->GetInt(0, 1ll << 31));
      r.pending_last = in->Get();
    }
    if (!in->ok() || std::isnan(now)) return false;
    started_ = started;
    now_ = now;
    jumps_ = jumps;
    radar_ = std::move(radar);
    return true;
  }

 private:
  struct Radar {
    bool on_time_once = false;
    TimeS last = -std::numeric_limits<double>::infinity();  ///< latest on-time plot
    int pending = 0;                ///< consecutive consistent outliers (a candidate epoch)
    TimeS pending_last = 0.0;
  };
  double window_, late_;
  std::vector<Radar> radar_;
  bool started_ = false;
  TimeS now_ = -std::numeric_limits<double>::infinity();
  std::int64_t jumps_ = 0;
};

}  // namespace ssrbias
