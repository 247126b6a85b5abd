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

Trajectory::Trajectory(const AircraftSpec& spec) : start_s_(spec.start_s), end_s_(spec.end_s) {
  segments_.reserve(spec.legs.size() + 1);
  const double fl_per_m = 1.0 / (100.0 * 0.3048);
  Segment s{spec.start_s, spec.start_m, spec.heading_rad, 0.0, spec.speed_mps, 0.0, spec.flight_level, 0.0};
  for (const Leg& leg : spec.legs) {
    s.omega = leg.turn_rate_rad_s;
    s.accel = leg.acceleration_mps2;
    s.climb_fl_s = leg.climb_rate_mps * fl_per_m;
    segments_.push_back(s);
    const double d = leg.duration_s;
    const KinematicState end = Propagate(s, d);
    const double fl = s.climb_fl_s != 0.0 ? std::round(4.0 * (s.fl0 + s.climb_fl_s * d)) / 4.0 : s.fl0;
    s = Segment{s.t0 + d, end.p, s.h0 + s.omega * d, 0.0, s.v0 + s.accel * d, 0.0, fl, 0.0};
  }
  s.omega = 0.0;  // straight, level and at constant speed after the last leg
  s.accel = 0.0;
  s.climb_fl_s = 0.0;
  segments_.push_back(s);
}

// Heading h(t) = h0 + ω·t, speed V(t) = V0 + a·t, with ẋ = V·sin h,
// ẏ = V·cos h (clockwise from north):
//   straight: p = p0 + (V0·t + a·t²/2)·(sin h0, cos h0)
//   turn:     p = p0 + (V0/ω)·(cos h0 − cos h, sin h − sin h0)
//                    + a·(−t·cos h/ω + (sin h − sin h0)/ω², t·sin h/ω + (cos h − cos h0)/ω²)
// (∫s·sin(h0+ωs)ds and ∫s·cos(h0+ωs)ds by parts). The a-term cancels to
// relative 1e-16/|ωt|: for |ωt| < 1e-6 the straight form (error < 1e-6 of
// the displacement) is used.
KinematicState Trajectory::Propagate(const Segment& s, double dt) {
  KinematicState out;
  const double h = s.h0 + s.omega * dt;
  const double sh = std::sin(h);
  const double ch = std::cos(h);
  const double speed = s.accel != 0.0 ? s.v0 + s.accel * dt : s.v0;
  if (s.accel == 0.0) {
    if (std::abs(s.omega * dt) < 1e-9) {
      out.p = s.p0 + speed * dt * Vec2(sh, ch);
    } else {
      const double r = speed / s.omega;
      out.p = s.p0 + r * Vec2(std::cos(s.h0) - ch, sh - std::sin(s.h0));
    }
  } else if (std::abs(s.omega * dt) < 1e-6) {
    out.p = s.p0 + (s.v0 * dt + 0.5 * s.accel * dt * dt) * Vec2(sh, ch);
  } else {
    const double w = s.omega;
    const double sh0 = std::sin(s.h0), ch0 = std::cos(s.h0);
    const Vec2 base = (s.v0 / w) * Vec2(ch0 - ch, sh - sh0);
    const Vec2 acc(-dt * ch / w + (sh - sh0) / (w * w), dt * sh / w + (ch - ch0) / (w * w));
    out.p = s.p0 + base + s.accel * acc;
  }
  out.v = speed * Vec2(sh, ch);
  out.heading_rad = Wrap(h);
  out.speed_mps = speed;
  if (s.climb_fl_s != 0.0 && std::isfinite(s.fl0)) {
    out.flight_level = std::round(4.0 * (s.fl0 + s.climb_fl_s * dt)) / 4.0;
  } else {
    out.flight_level = s.fl0;
  }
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
  return s.t0 + s_exit / s.v0;  // a stationary site monitor inside: +inf (in range for ever)
}

KinematicState Trajectory::At(double t) const {
  if (segments_.empty()) return {};
  if (t <= segments_.front().t0) return Propagate(segments_.front(), 0.0);
  // Last segment whose t0 <= t.
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double tt, const Segment& s) { return tt < s.t0; });
  const Segment& s = *(it - 1);
  return Propagate(s, t - s.t0);
}

}  // namespace ssrbias::sim
