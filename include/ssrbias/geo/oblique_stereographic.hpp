// The system plane of the wgs84 projection: an oblique conformal stereographic
// projection of the WGS-84 ellipsoid tangent at `system.origin`, the plane ATC
// multi-radar trackers work in.
//
// GeographicLib has no oblique stereographic class, so this is built on its
// ellipsoid functions. The method is the "double stereographic" of Gauss and
// Schreiber (EPSG method 9809, "Oblique Stereographic"; IOGP Guidance Note
// 7-2 §3.2.2.1), in two exact conformal steps:
//   (1) ellipsoid → Gauss conformal sphere: longitude Λ = n·(λ − λ0),
//       latitude χ from the isometric latitude ψ(φ)
//       (GeographicLib::Ellipsoid::IsometricLatitude):
//           asinh(tan χ) = n·ψ(φ) + ln(c)/2,
//       with n = sqrt(1 + e² cos⁴φ0 / (1 − e²)), sin χ0 = sin φ0 / n and the
//       sphere radius R = sqrt(M0·N0) (Gaussian mean radius at the origin).
//       Gauss's choice of (n, c, R) makes the scale of this step 1 at φ0 with
//       zero first and second derivative in latitude there, so the plane is
//       as close to "no distortion" around the origin as a conformal map can be.
//   (2) sphere → plane: the ordinary oblique stereographic projection
//       tangent at (χ0, 0), scale factor k0 = 1 at the origin:
//           B = 1 + sin χ sin χ0 + cos χ cos χ0 cos Λ
//           x = 2R cos χ sin Λ / B,   y = 2R (sin χ cos χ0 − cos χ sin χ0 cos Λ) / B.
// Point scale: k = 1 at the origin, ≈ 1 + (D/2R)² at a distance D (1.0014 at
// 474 km = 256 NM); grid north differs from true north by the meridian
// convergence (≈ Δλ·sin φ0). No false easting/northing: the origin is (0, 0).
//
// Both directions are closed form; Reverse∘Forward is exact to ~1e-9 m.
//
// (EUROCONTROL ARTAS calls this the "stereographic projection on the
// conformal sphere"; some ATC systems use the conformal latitude of
// Ellipsoid::ConformalLatitude with n = 1 instead, which has a first-order
// scale gradient in latitude; Gauss's sphere is the better-conditioned choice.)
#pragma once

#include "ssrbias/core/types.hpp"

namespace ssrbias::geo {

/// Plane position and its derivatives w.r.t. geodetic latitude and longitude
/// (per radian).
struct PlanePoint {
  Vec2 p;
  Vec2 dp_dlat;
  Vec2 dp_dlon;
};

class ObliqueStereographic {
 public:
  /// WGS-84, tangent at (lat0, lon0) degrees, k0 = 1. Throws
  /// std::invalid_argument unless |lat0| < 90 and lon0 is finite.
  ObliqueStereographic(double lat0_deg, double lon0_deg);
  /// Any ellipsoid (a metres, flattening f), for tests.
  ObliqueStereographic(double a, double f, double lat0_deg, double lon0_deg);

  /// Geodetic (degrees) → plane (x east, y north, metres).
  [[nodiscard]] Vec2 Forward(double lat_deg, double lon_deg) const;
  /// Same with ∂p/∂φ and ∂p/∂λ (per radian), analytic.
  [[nodiscard]] PlanePoint ForwardWithDerivatives(double lat_deg, double lon_deg) const;
  /// Plane → geodetic (degrees; longitude in [−180, 180)).
  void Reverse(const Vec2& p, double* lat_deg, double* lon_deg) const;

  /// Point scale factor k (plane length / ellipsoid length) at a point.
  [[nodiscard]] double Scale(double lat_deg, double lon_deg) const;
  /// Meridian convergence γ (radians), GeographicLib's convention: the
  /// bearing of grid north (+y) clockwise from true north (positive east of
  /// the origin in the northern hemisphere); a true azimuth α has the grid
  /// bearing α − γ.
  [[nodiscard]] double Convergence(double lat_deg, double lon_deg) const;

  [[nodiscard]] double lat0_deg() const { return lat0_deg_; }
  [[nodiscard]] double lon0_deg() const { return lon0_deg_; }
  [[nodiscard]] double sphere_radius_m() const { return R_; }
  [[nodiscard]] double n() const { return n_; }

 private:
  double a_, f_, e2_, e_;
  double lat0_deg_, lon0_deg_;
  double n_;          ///< Gauss sphere longitude factor
  double half_ln_c_;  ///< ln(c)/2
  double R_;          ///< Gauss sphere radius sqrt(M0 N0)
  double sin_chi0_, cos_chi0_;

  /// Isometric latitude ψ(φ) in radians (GeographicLib).
  [[nodiscard]] double Psi(double lat_deg) const;
};

}  // namespace ssrbias::geo
