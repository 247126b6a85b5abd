// Piecewise trajectory of one aircraft: straight legs and coordinated turns at
// constant speed, evaluated in closed form (no integration error), so the
// truth at any plot time is exact.
#pragma once

#include "ssrbias/core/types.hpp"
#include "ssrbias/sim/scenario.hpp"

#include <vector>

namespace ssrbias::sim {

/// Kinematic state at one time.
struct KinematicState {
  Vec2 p = Vec2::Zero();  ///< position, system plane (m)
  Vec2 v = Vec2::Zero();  ///< velocity east/north (m/s)
  double heading_rad = 0.0;
};

class Trajectory {
 public:
  Trajectory() = default;
  /// Segments from the spec's legs; time axis is scenario-relative seconds.
  explicit Trajectory(const AircraftSpec& spec);

  /// State at scenario-relative time t (t < start: the start state; after the
  /// last leg: straight and level). Heading wrapped to [0, 2π).
  [[nodiscard]] KinematicState At(double t) const;
  /// Whether the aircraft exists at t: [start_s, end_s).
  [[nodiscard]] bool Exists(double t) const { return t >= start_s_ && !(t >= end_s_); }
  /// A time after which the aircraft stays farther than `range_m` from
  /// `site` for ever (it flies straight on after its last leg): when it
  /// leaves the circle on its last leg, else the start of that leg.
  [[nodiscard]] double LeavesRangeAt(const Vec2& site, double range_m) const;
  [[nodiscard]] double start_s() const { return start_s_; }
  [[nodiscard]] double end_s() const { return end_s_; }

 private:
  struct Segment {
    double t0;
    Vec2 p0;
    double h0;
    double omega;  ///< turn rate, rad/s (0 = straight)
  };
  std::vector<Segment> segments_;  ///< sorted by t0; the last is open-ended
  double speed_ = 0.0;
  double start_s_ = 0.0;
  double end_s_ = kNaN;

  [[nodiscard]] static KinematicState Propagate(const Segment& s, double speed, double dt);
};

}  // namespace ssrbias::sim
