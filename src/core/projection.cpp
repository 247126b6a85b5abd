#include "ssrbias/core/projection.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ssrbias {

namespace {
// sin and cos of the last few angles projected: one plot's corrected azimuth
// is projected several times (own kinematics, correction, the network's
// linearisation), and sin/cos are pure, so a remembered pair is the very
// result (matched on the angle's bits: sin(−0) is −0).
struct SinCosMemo {
  static constexpr int kSize = 4;
  std::uint64_t bits[kSize] = {~0ull, ~0ull, ~0ull, ~0ull};  // a NaN's bits: no angle matches
  double sin[kSize] = {}, cos[kSize] = {};
  int next = 0;
};
thread_local SinCosMemo memo;

void SinCos(double a, double* s, double* c) {
  std::uint64_t b;
  std::memcpy(&b, &a, sizeof b);
  SinCosMemo& m = memo;
  for (int i = 0; i < SinCosMemo::kSize; ++i)
    if (m.bits[i] == b) {
      *s = m.sin[i];
      *c = m.cos[i];
      return;
    }
  *s = std::sin(a);
  *c = std::cos(a);
  m.bits[m.next] = b;
  m.sin[m.next] = *s;
  m.cos[m.next] = *c;
  m.next = (m.next + 1) % SinCosMemo::kSize;
}
}  // namespace

FlatProjection::FlatProjection(const std::vector<RadarSite>& radars) {
  sites_.reserve(radars.size());
  for (const auto& r : radars) sites_.emplace_back(r.x_m, r.y_m);
}

// Paper eqs (9)–(11), ATC azimuth: x = D·sin θ, y = D·cos θ.
Projected FlatProjection::Project(RadarIndex radar, double range_m, double azimuth_rad,
                                  double /*height_m*/) const {
  double s, c;
  SinCos(azimuth_rad, &s, &c);
  Projected out;
  out.dp_drange = Vec2(s, c);
  out.dp_dazimuth = Vec2(range_m * c, -range_m * s);
  out.p = sites_[radar] + range_m * out.dp_drange;
  return out;
}

void FlatProjection::Measure(RadarIndex radar, const Vec2& p, double /*height_m*/,
                             double* range_m, double* azimuth_rad) const {
  const Vec2 d = p - sites_[radar];
  *range_m = d.norm();
  double az = std::atan2(d.x(), d.y());
  if (az < 0) az += 2.0 * kPi;
  *azimuth_rad = az;
}

}  // namespace ssrbias
