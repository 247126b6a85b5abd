#include "ssrbias/core/projection.hpp"

#include <cmath>

namespace ssrbias {

FlatProjection::FlatProjection(const std::vector<RadarSite>& radars) {
  sites_.reserve(radars.size());
  for (const auto& r : radars) sites_.emplace_back(r.x_m, r.y_m);
}

// Paper eqs (9)–(11), ATC azimuth: x = D·sin θ, y = D·cos θ.
Projected FlatProjection::Project(RadarIndex radar, double range_m, double azimuth_rad,
                                  double /*height_m*/) const {
  const double s = std::sin(azimuth_rad);
  const double c = std::cos(azimuth_rad);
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
