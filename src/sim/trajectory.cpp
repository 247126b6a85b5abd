// Closed-form piecewise trajectory: straight legs and coordinated turns.
#include "ssrbias/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias::sim {
namespace {

double Wrap(double a) {
  a = std::fmod(a, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a >= 2.0 * kPi ? 0.0 : a;
}

}  // namespace

Trajectory::Trajectory(const AircraftSpec& spec)
    : speed_(spec.speed_mps), start_s_(spec.start_s), end_s_(spec.end_s) {
  segments_.reserve(spec.legs.size() + 1);
  Segment s{spec.start_s, spec.start_m, spec.heading_rad, 0.0};
  for (const Leg& leg : spec.legs) {
    s.omega = leg.turn_rate_rad_s;
    segments_.push_back(s);
    const KinematicState end = Propagate(s, speed_, leg.duration_s);
    s = Segment{s.t0 + leg.duration_s, end.p, s.h0 + s.omega * leg.duration_s, 0.0};
  }
  s.omega = 0.0;  // straight and level after the last leg
  segments_.push_back(s);
}

// Heading h(t) = h0 + ω·t, with ẋ = V·sin h, ẏ = V·cos h (clockwise from north):
//   straight: p = p0 + V·t·(sin h0, cos h0)
//   turn:     p = p0 + (V/ω)·(cos h0 − cos h, sin h − sin h0)
KinematicState Trajectory::Propagate(const Segment& s, double speed, double dt) {
  KinematicState out;
  const double h = s.h0 + s.omega * dt;
  const double sh = std::sin(h);
  const double ch = std::cos(h);
  if (std::abs(s.omega * dt) < 1e-9) {
    out.p = s.p0 + speed * dt * Vec2(sh, ch);
  } else {
    const double r = speed / s.omega;
    out.p = s.p0 + r * Vec2(std::cos(s.h0) - ch, sh - std::sin(s.h0));
  }
  out.v = speed * Vec2(sh, ch);
  out.heading_rad = Wrap(h);
  return out;
}

// Last (open-ended, straight) segment: p(t) = p0 + V·(t − t0)·u. Along-track
// distance of closest approach s_ca = −(p0 − site)·u, miss distance d_ca; the
// aircraft leaves the circle at s_ca + √(R² − d_ca²).
double Trajectory::LeavesRangeAt(const Vec2& site, double range_m) const {
  if (segments_.empty()) return start_s_;
  const Segment& s = segments_.back();
  const Vec2 u(std::sin(s.h0), std::cos(s.h0));
  const Vec2 w = s.p0 - site;
  const double s_ca = -w.dot(u);
  const double d2 = w.squaredNorm() - s_ca * s_ca;
  const double r2 = range_m * range_m;
  if (d2 >= r2) return s.t0;  // the last leg's line misses the circle
  const double s_exit = s_ca + std::sqrt(r2 - d2);
  if (s_exit < 0.0) return s.t0;  // already outside and flying away
  return s.t0 + s_exit / speed_;
}

KinematicState Trajectory::At(double t) const {
  if (segments_.empty()) return {};
  if (t <= segments_.front().t0) return Propagate(segments_.front(), speed_, 0.0);
  // Last segment whose t0 <= t.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double tt, const Segment& s) { return tt < s.t0; });
  const Segment& s = *(it - 1);
  return Propagate(s, speed_, t - s.t0);
}

}  // namespace ssrbias::sim
