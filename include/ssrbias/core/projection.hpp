// Measurement → system plane. The flat projection is the paper's (eqs 9–11,
// in the ATC azimuth convention of docs/design.md); the WGS-84 one lives in the geo
// layer and implements the same interface, so the estimator's Jacobians come
// from whichever transform is configured (chain rule in measurement_model.hpp).
#pragma once

#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

/// Plane position of a measurement and its derivatives w.r.t. range and azimuth.
struct Projected {
  Vec2 p;          ///< system-plane position (x east, y north), m
  Vec2 dp_drange;  ///< ∂p/∂R
  Vec2 dp_dazimuth;  ///< ∂p/∂θ (per radian)
  /// False when no point at the given height has this range (WGS-84: the
  /// slant range is shorter than the height difference — a gross Mode C
  /// error); p is then only a placeholder above the radar.
  bool reachable = true;
};

class PlaneProjection {
 public:
  virtual ~PlaneProjection() = default;
  /// range_m: range as the radar measures it (ground range for flat, slant for
  /// wgs84), corrected for biases; height_m: the aircraft's Mode C height as
  /// the core passes it — pressure altitude, FL × 30.48 m (ISA) — which the
  /// projection converts to its own vertical datum; NaN when the plot has no
  /// Mode C (the implementation applies its documented fallback).
  [[nodiscard]] virtual Projected Project(RadarIndex radar, double range_m, double azimuth_rad,
                                          double height_m) const = 0;
  /// Inverse for the simulator and tests: plane point (+ height) → range, azimuth.
  virtual void Measure(RadarIndex radar, const Vec2& p, double height_m, double* range_m,
                       double* azimuth_rad) const = 0;
};

/// Flat earth (paper eqs 9–11): p = radar + D·(sin θ, cos θ).
class FlatProjection final : public PlaneProjection {
 public:
  explicit FlatProjection(const std::vector<RadarSite>& radars);
  [[nodiscard]] Projected Project(RadarIndex radar, double range_m, double azimuth_rad,
                                  double height_m) const override;
  void Measure(RadarIndex radar, const Vec2& p, double height_m, double* range_m,
               double* azimuth_rad) const override;

 private:
  std::vector<Vec2> sites_;
};

}  // namespace ssrbias
