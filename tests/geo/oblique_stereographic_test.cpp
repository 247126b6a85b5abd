// Tests of the system plane (Gauss–Schreiber oblique stereographic, k0 = 1).
#include "ssrbias/geo/oblique_stereographic.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace ssrbias::geo {
namespace {

double MeridianRadius(double lat_deg) {
  const double f = GeographicLib::Constants::WGS84_f(), e2 = f * (2 - f);
  const double s = std::sin(lat_deg * kDegToRad), w2 = 1 - e2 * s * s;
  return GeographicLib::Constants::WGS84_a() * (1 - e2) / (w2 * std::sqrt(w2));
}
double PrimeVerticalRadius(double lat_deg) {
  const double f = GeographicLib::Constants::WGS84_f(), e2 = f * (2 - f);
  const double s = std::sin(lat_deg * kDegToRad);
  return GeographicLib::Constants::WGS84_a() / std::sqrt(1 - e2 * s * s);
}

// IOGP Guidance Note 7-2, Oblique Stereographic (EPSG 9809) worked example:
// Amersfoort / RD New, Bessel 1841, φ0 = 52°09'22.178"N, λ0 = 5°23'15.500"E,
// k0 = 0.9999079, FE = 155000 m, FN = 463000 m; (53°N, 6°E) →
// E = 196105.283 m, N = 557057.739 m. Our plane has k0 = 1 and no false
// origin, so it must give ((E − FE)/k0, (N − FN)/k0).
TEST(ObliqueStereographic, IogpWorkedExampleAmersfoort) {
  const double lat0 = 52.0 + 9.0 / 60 + 22.178 / 3600;
  const double lon0 = 5.0 + 23.0 / 60 + 15.500 / 3600;
  const ObliqueStereographic os(6377397.155, 1.0 / 299.15281, lat0, lon0);
  const double k0 = 0.9999079;
  const Vec2 p = os.Forward(53.0, 6.0);
  EXPECT_NEAR(p.x() * k0 + 155000.0, 196105.283, 1e-3);
  EXPECT_NEAR(p.y() * k0 + 463000.0, 557057.739, 1e-3);
  double lat, lon;
  os.Reverse(p, &lat, &lon);
  EXPECT_NEAR(lat, 53.0, 1e-11);
  EXPECT_NEAR(lon, 6.0, 1e-11);
}

TEST(ObliqueStereographic, OriginScaleOneAndNoConvergence) {
  for (double lat0 : {-60.0, -12.0, 0.0, 28.5, 40.0, 51.5, 70.0}) {
    const ObliqueStereographic os(lat0, -3.5);
    const Vec2 o = os.Forward(lat0, -3.5);
    EXPECT_NEAR(o.norm(), 0.0, 1e-9) << lat0;
    EXPECT_NEAR(os.Scale(lat0, -3.5), 1.0, 1e-13) << lat0;
    EXPECT_NEAR(os.Convergence(lat0, -3.5), 0.0, 1e-15) << lat0;
    // Gauss's sphere: scale stationary in latitude at the origin, so the
    // scale 1 km north/south differs from 1 by O(1e-8) only (second order),
    // ≈ (D/2R)² = 6e-9.
    EXPECT_NEAR(os.Scale(lat0 + 0.009, -3.5), 1.0, 2e-8) << lat0;
    EXPECT_NEAR(os.Scale(lat0 - 0.009, -3.5), 1.0, 2e-8) << lat0;
  }
}

// Conformality, numerically from Forward alone (no analytic derivatives):
// a small step of s metres north and east on the ellipsoid maps to two plane
// vectors of equal length, at right angles, east clockwise from north.
TEST(ObliqueStereographic, ConformalLocalIsotropyNumerically) {
  const ObliqueStereographic os(40.0, -3.5);
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> lat_d(34.0, 46.0), lon_d(-11.0, 4.0);
  double worst_aniso = 0, worst_angle = 0;
  for (int i = 0; i < 500; ++i) {
    const double lat = lat_d(g), lon = lon_d(g);
    const double s = 1.0;  // metres
    const double dlat = s / MeridianRadius(lat) * kRadToDeg;
    const double dlon = s / (PrimeVerticalRadius(lat) * std::cos(lat * kDegToRad)) * kRadToDeg;
    const Vec2 vn = (os.Forward(lat + dlat, lon) - os.Forward(lat - dlat, lon)) / 2.0;
    const Vec2 ve = (os.Forward(lat, lon + dlon) - os.Forward(lat, lon - dlon)) / 2.0;
    worst_aniso = std::max(worst_aniso, std::abs(vn.norm() / ve.norm() - 1.0));
    // east = north rotated 90° clockwise: (x, y) → (y, −x).
    const Vec2 rot(vn.y(), -vn.x());
    worst_angle = std::max(worst_angle, std::abs(std::atan2(rot.x() * ve.y() - rot.y() * ve.x(), rot.dot(ve))));
    // And the analytic scale agrees with the numerical one.
    EXPECT_NEAR(os.Scale(lat, lon), vn.norm() / s, 1e-8);
  }
  std::printf("[ metrics ] conformality over 34..46N, 11W..4E: |k_n/k_e - 1| <= %.2e, angle error <= %.2e rad\n",
              worst_aniso, worst_angle);
  EXPECT_LT(worst_aniso, 1e-8);
  EXPECT_LT(worst_angle, 1e-8);
}

TEST(ObliqueStereographic, RoundTripSubMillimetreOverAWideRegion) {
  for (double lat0 : {40.0, 28.0, 60.0}) {
    const ObliqueStereographic os(lat0, -3.5);
    const auto& earth = GeographicLib::Geocentric::WGS84();
    double worst_plane = 0, worst_ground = 0;
    for (double x = -800e3; x <= 800e3; x += 20e3) {
      for (double y = -800e3; y <= 800e3; y += 20e3) {
        const Vec2 p(x + 0.123, y - 0.456);
        double lat, lon;
        os.Reverse(p, &lat, &lon);
        const Vec2 q = os.Forward(lat, lon);
        worst_plane = std::max(worst_plane, (q - p).norm());
        // geodetic → plane → geodetic, measured on the ground (ECEF metres)
        double lat2, lon2;
        os.Reverse(q, &lat2, &lon2);
        double X1, Y1, Z1, X2, Y2, Z2;
        earth.Forward(lat, lon, 0, X1, Y1, Z1);
        earth.Forward(lat2, lon2, 0, X2, Y2, Z2);
        worst_ground = std::max(worst_ground, std::hypot(X1 - X2, Y1 - Y2, Z1 - Z2));
      }
    }
    std::printf("[ metrics ] stereographic round trip (lat0 %.0f, |x|,|y| <= 800 km): plane %.2e m, ground %.2e m\n",
                lat0, worst_plane, worst_ground);
    EXPECT_LT(worst_plane, 1e-6);
    EXPECT_LT(worst_ground, 1e-6);
  }
}

TEST(ObliqueStereographic, AnalyticDerivativesMatchCentralDifferences) {
  const ObliqueStereographic os(40.0, -3.5);
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> lat_d(35.0, 45.0), lon_d(-10.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const double lat = lat_d(g), lon = lon_d(g);
    const PlanePoint d = os.ForwardWithDerivatives(lat, lon);
    const double h = 1e-5;  // degrees (~1 m)
    const Vec2 num_lat = (os.Forward(lat + h, lon) - os.Forward(lat - h, lon)) / (2 * h * kDegToRad);
    const Vec2 num_lon = (os.Forward(lat, lon + h) - os.Forward(lat, lon - h)) / (2 * h * kDegToRad);
    EXPECT_LT((num_lat - d.dp_dlat).norm() / d.dp_dlat.norm(), 1e-8);
    EXPECT_LT((num_lon - d.dp_dlon).norm() / d.dp_dlon.norm(), 1e-8);
  }
}

// Independent check with GeographicLib::Geodesic: a point at geodesic
// distance D and azimuth α from the origin lands at plane bearing ≈ α and
// plane distance ≈ D + D³/(12 R²) (integral of k = 1 + r²/4R² along the ray).
TEST(ObliqueStereographic, RadialGeodesicsFromTheOrigin) {
  const ObliqueStereographic os(40.0, -3.5);
  const auto& geod = GeographicLib::Geodesic::WGS84();
  const double R = os.sphere_radius_m();
  double worst_d = 0, worst_b = 0;
  for (double az = 0; az < 360; az += 10) {
    for (double D = 10e3; D <= 480e3; D += 10e3) {
      double lat, lon;
      geod.Direct(40.0, -3.5, az, D, lat, lon);
      const Vec2 p = os.Forward(lat, lon);
      const double expect = D + D * D * D / (12 * R * R);
      worst_d = std::max(worst_d, std::abs(p.norm() - expect));
      double b = std::atan2(p.x(), p.y()) * kRadToDeg - az;
      b = std::remainder(b, 360.0);
      worst_b = std::max(worst_b, std::abs(b) * kDegToRad * D);  // lateral metres
    }
  }
  std::printf("[ metrics ] radial geodesics to 480 km: distance vs D + D^3/12R^2 within %.2f m, lateral %.2f m\n",
              worst_d, worst_b);
  EXPECT_LT(worst_d, 2.0);
  EXPECT_LT(worst_b, 5.0);
}

TEST(ObliqueStereographic, ScaleGrowsLikeStereographicAndConvergence) {
  const ObliqueStereographic os(40.0, -3.5);
  const double R = os.sphere_radius_m();
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double lat, lon;
  geod.Direct(40.0, -3.5, 45.0, 474e3, lat, lon);
  const double r = os.Forward(lat, lon).norm();
  EXPECT_NEAR(os.Scale(lat, lon), 1.0 + r * r / (4 * R * R), 2e-6);
  // Meridian convergence ≈ Δλ · sin φ0 (sphere), positive east of the origin.
  const double g = os.Convergence(40.0, -1.0);
  EXPECT_NEAR(g, 2.5 * kDegToRad * std::sin(40.0 * kDegToRad), 2e-4);
  EXPECT_GT(g, 0.0);
}

TEST(ObliqueStereographic, RejectsBadOrigin) {
  EXPECT_THROW(ObliqueStereographic(90.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ObliqueStereographic(std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(ObliqueStereographic(40.0, INFINITY), std::invalid_argument);
}

}  // namespace
}  // namespace ssrbias::geo
