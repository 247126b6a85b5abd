// Piecewise trajectory of one aircraft: straight legs and coordinated turns,
// each with a constant along-track acceleration (take-off, approach speed
// changes) and a constant climb rate, evaluated in closed form (no
// integration error), so the truth at any plot time is exact.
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
  double speed_mps = 0.0;
  /// Mode C at that time (spec.flight_level + climb; NaN if none). While
  /// climbing, rounded to the 25 ft (0.25 FL) resolution of Mode C.
  double flight_level = kNaN;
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
    double v0;     ///< speed at t0
    double accel;  ///< along-track acceleration, m/s²
    double fl0;    ///< flight level at t0 (NaN: no Mode C)
    double climb_fl_s;  ///< FL per second
  };
  std::vector<Segment> segments_;  ///< sorted by t0; the last is open-ended
  double start_s_ = 0.0;
  double end_s_ = kNaN;

  [[nodiscard]] static KinematicState Propagate(const Segment& s, double dt);
};

}  // namespace ssrbias::sim
