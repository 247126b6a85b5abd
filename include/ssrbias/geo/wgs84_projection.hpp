// WGS-84 plot geometry (`system.projection: wgs84`, docs/design.md): slant range,
// azimuth and aircraft height → system plane, and back.
//
// The paper works on a flat earth "for simplification" (§2). Here the radars
// sit on the WGS-84 ellipsoid at (lat, lon, antenna height), the radar
// measures SLANT range ρ and azimuth θ (clockwise from true north in the
// radar's local horizontal plane, i.e. about the ellipsoid normal at the
// site), and the aircraft is at height h above the ellipsoid. The biases stay
// on ρ and θ, as in eqs (1)–(2); only the plane projection P(ρ, θ) changes,
// and the core takes its Jacobians ∂P/∂ρ, ∂P/∂θ from here by the chain rule
// (measurement_model.hpp).
//
// Project(r, ρ, θ, h), for radar r at ECEF S with local east/north/up (e, n, u):
//   (1) the line-of-sight direction with elevation ε
//         d(θ, ε) = cos ε sin θ · e + cos ε cos θ · n + sin ε · u,  X = S + ρ d;
//   (2) ε is the root of  f(ε) = height(X) − h = 0  (height above the
//       ellipsoid, GeographicLib::Geocentric::Reverse): initial value in
//       closed form on a sphere of the local radius of curvature in the
//       azimuth direction,
//         sin ε = ((R_α + h)² − (R_α + h_r)² − ρ²) / (2ρ (R_α + h_r)),
//       then Newton on the ellipsoid height, f'(ε) = ρ U·∂d/∂ε with U the
//       ellipsoid normal at X (∇height = U exactly) — 2–3 iterations to
//       |f| < 1e-7 m;
//   (3) X → geodetic (φ, λ) → ObliqueStereographic plane at system.origin.
// The plane point is the aircraft's foot point on the ellipsoid, projected.
//
// Jacobians: analytic chain rule through the implicit elevation,
//   ∂ε/∂ρ = −U·d / (ρ U·d_ε),  ∂ε/∂θ = −U·d_θ / (U·d_ε),
//   ∂X/∂ρ = d + ρ d_ε ∂ε/∂ρ,    ∂X/∂θ = ρ (d_θ + d_ε ∂ε/∂θ),
//   ∂φ = N_X·∂X / (M + h),      ∂λ = E_X·∂X / ((N + h) cos φ),
//   ∂p = ∂p/∂φ ∂φ + ∂p/∂λ ∂λ    (ObliqueStereographic::ForwardWithDerivatives),
// with (E_X, N_X, U) the local axes at X's foot point, M, N the meridian and
// prime-vertical radii. Exact (tested against central differences).
//
// Measure(r, p, h) is the exact inverse: plane → (φ, λ), ECEF of (φ, λ, h)
// (Geocentric::Forward), then ρ = |X − S|, θ = atan2(e·(X − S), n·(X − S)).
//
// No solution: if ρ < |h − h_r| (roughly: the aircraft cannot be at that
// height at that slant range, e.g. a gross Mode C error) the elevation is
// clamped to ±90° and the plot placed straight above/below the radar;
// `reachable` is false in Solve() and the Jacobians are those at fixed ε.
// A slant range beyond 2,000 km (a garbled value; no SSR sees that far) is
// solved at 2,000 km along its azimuth, also with `reachable` false, so that a
// plot with finite inputs always leaves with a finite position.
//
// The aircraft height h: see HeightInput and mode_c_height.hpp.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/geo/oblique_stereographic.hpp"

#include <memory>
#include <string>
#include <vector>

namespace ssrbias::geo {

/// What the `height_m` argument of Project/Measure holds.
enum class HeightInput {
  /// Height above the WGS-84 ellipsoid (what PlaneProjection documents).
  kEllipsoidal,
  /// Mode C pressure altitude in metres, FL · 30.48 — what the core's
  /// pipeline passes today (HeightOf in src/core/pipeline.cpp). Converted with
  /// the ISA and `geoid_undulation_m` (EllipsoidHeightFromPressureAltitude).
  kPressureAltitude,
};

struct Wgs84Options {
  /// system.origin: tangent point of the system plane, degrees.
  double origin_lat_deg = 40.0;
  double origin_lon_deg = -3.5;
  HeightInput height_input = HeightInput::kPressureAltitude;
  /// Geoid undulation N (m), constant over the coverage: h = z_MSL + N.
  double geoid_undulation_m = 0.0;
  /// Height above the ellipsoid used when height_m is NaN (no Mode C and no
  /// track height): system.default_height_m. Never converted.
  double default_height_m = 6000.0;
  /// Newton tolerance on the height residual |f(ε)|, metres.
  double height_tolerance_m = 1e-7;

  /// Names the field and the rule on failure ("origin_lat_deg = 95: must be in (-90, 90)").
  [[nodiscard]] bool Validate(std::string* error) const;
};

/// Full result of the slant-range solution (diagnostics and tests).
struct SlantSolution {
  Vec2 p = Vec2::Zero();
  Vec2 dp_drange = Vec2::Zero();
  Vec2 dp_dazimuth = Vec2::Zero();
  double lat_deg = 0.0;       ///< foot point of the aircraft
  double lon_deg = 0.0;
  double height_m = 0.0;      ///< ellipsoid height actually used
  double elevation_rad = 0.0; ///< ε at the radar (geodetic local level)
  bool reachable = true;      ///< false: ε clamped to ±90° (see header)
  bool default_height = false;  ///< height_m was NaN: default_height_m used
  int iterations = 0;         ///< Newton steps
};

class Wgs84Projection final : public PlaneProjection {
 public:
  /// radars: lat_deg, lon_deg, alt_m (antenna height above the ellipsoid)
  /// must be finite. Throws std::invalid_argument otherwise, or if
  /// !options.Validate() (start-up only).
  Wgs84Projection(const std::vector<RadarSite>& radars, const Wgs84Options& options);

  [[nodiscard]] Projected Project(RadarIndex radar, double range_m, double azimuth_rad,
                                  double height_m) const override;
  void Measure(RadarIndex radar, const Vec2& p, double height_m, double* range_m,
               double* azimuth_rad) const override;

  /// Project with every intermediate; height_m as in Project (HeightInput).
  [[nodiscard]] SlantSolution Solve(RadarIndex radar, double range_m, double azimuth_rad, double height_m) const;
  /// The ellipsoid height Project uses for a height_m argument (conversion
  /// and NaN fallback).
  [[nodiscard]] double EllipsoidHeight(double height_m) const;

  /// Exact measurement of a point given geodetic (degrees, ellipsoid height):
  /// the simulator's forward model through ECEF.
  void MeasureGeodetic(RadarIndex radar, double lat_deg, double lon_deg, double height_above_ellipsoid_m,
                       double* range_m, double* azimuth_rad, double* elevation_rad = nullptr) const;
  /// Same from an ECEF point (metres).
  void MeasureEcef(RadarIndex radar, const Vec3& ecef, double* range_m, double* azimuth_rad,
                   double* elevation_rad = nullptr) const;

  [[nodiscard]] const ObliqueStereographic& plane() const { return plane_; }
  [[nodiscard]] const Wgs84Options& options() const { return options_; }
  /// Radar site in the system plane (x east, y north).
  [[nodiscard]] Vec2 site_plane(RadarIndex radar) const { return sites_[radar].plane; }
  [[nodiscard]] Vec3 site_ecef(RadarIndex radar) const { return sites_[radar].ecef; }
  [[nodiscard]] std::size_t size() const { return sites_.size(); }

 private:
  struct Site {
    Vec3 ecef;
    Vec3 e, n, u;     ///< local east, north, up at the antenna (ECEF)
    double alt_m;     ///< antenna height above the ellipsoid
    double M, N;      ///< meridian and prime-vertical radii at the site
    Vec2 plane;
  };
  Wgs84Options options_;
  ObliqueStereographic plane_;
  std::vector<Site> sites_;

  [[nodiscard]] SlantSolution SolveEllipsoidal(RadarIndex radar, double range_m, double azimuth_rad,
                                               double h) const;
};

/// The factory of docs/design.md: the system plane at (origin_lat, origin_lon), Mode C
/// heights as the core passes them (HeightInput::kPressureAltitude), no geoid
/// offset, default height 6000 m. Throws std::invalid_argument.
std::shared_ptr<const PlaneProjection> MakeWgs84Projection(const std::vector<RadarSite>& radars,
                                                           double origin_lat_deg, double origin_lon_deg);
/// Same with every option.
std::shared_ptr<const Wgs84Projection> MakeWgs84Projection(const std::vector<RadarSite>& radars,
                                                           const Wgs84Options& options);

/// System-plane position (x east, y north) of a site's lat/lon.
Vec2 SitePlanePosition(const RadarSite& site, double origin_lat_deg, double origin_lon_deg);
/// Fills every site's x_m, y_m with its system-plane position, so flat-mode
/// users of RadarSite::x_m/y_m (e.g. the paper's flat processing) still make
/// sense. Throws std::invalid_argument on a site without finite lat/lon.
void AssignPlanePositions(std::vector<RadarSite>* sites, double origin_lat_deg, double origin_lon_deg);

/// A surveyed position, degrees (a fixed transponder's in the config).
struct GeodeticSite {
  double lat_deg = kNaN;
  double lon_deg = kNaN;
};

/// system.projection wgs84, the one set-up every program uses (ssrbiasd and
/// ssrbias-replay must prepare it identically for their estimates to agree):
///  (1) each radar's x_m, y_m = its system-plane position (the pair selection
///      and the coverage tests read them);
///  (2) each fixed transponder's x_m, y_m likewise from fixed_geodetic[i];
///  (3) the projection, with options' origin and default height.
/// Throws std::invalid_argument (a site without finite lat/lon, bad options).
std::shared_ptr<const PlaneProjection> PrepareWgs84Network(NetworkOptions* network,
                                                           const std::vector<GeodeticSite>& fixed_geodetic,
                                                           const Wgs84Options& options);

}  // namespace ssrbias::geo
