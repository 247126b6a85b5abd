// Tests of the WGS-84 slant-range projection: round trips to millimetres over
// the whole coverage (256 NM, FL 0–600, all azimuths, sites up to 380 km from
// the origin), Jacobians against central differences, the azimuth/elevation
// convention against GeographicLib::LocalCartesian, the height fallback.
#include "ssrbias/geo/wgs84_projection.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/geo/mode_c_height.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace ssrbias::geo {
namespace {

constexpr double kNm = 1852.0;
constexpr double kCoverage = 256 * kNm;  // 474 km

RadarSite Site(const char* id, double lat, double lon, double alt) {
  RadarSite s;
  s.id = id;
  s.lat_deg = lat;
  s.lon_deg = lon;
  s.alt_m = alt;
  return s;
}

// Origin in central Spain; sites at the origin, near it and 300+ km away in
// several directions (incl. one 2000 m high).
std::vector<RadarSite> Sites() {
  return {Site("ORIGIN", 40.0, -3.5, 0.0),       Site("MADRID", 40.45, -3.72, 780.0),
          Site("NORTH", 42.95, -3.40, 1200.0),   Site("SE", 37.95, -0.60, 300.0),
          Site("SW", 37.20, -6.20, 2000.0),      Site("WEST", 40.10, -8.20, 150.0)};
}

Wgs84Options Ellipsoidal() {
  Wgs84Options o;
  o.origin_lat_deg = 40.0;
  o.origin_lon_deg = -3.5;
  o.height_input = HeightInput::kEllipsoidal;
  return o;
}

TEST(Wgs84Projection, SitesFarFromTheOriginAreFar) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  EXPECT_NEAR(proj.site_plane(0).norm(), 0.0, 1e-9);
  for (RadarIndex r = 2; r < 6; ++r) EXPECT_GT(proj.site_plane(r).norm(), 300e3) << r;
}

// measurement → plane → measurement, whole coverage.
TEST(Wgs84Projection, MeasurementRoundTripMillimetresWholeCoverage) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  double worst_r = 0, worst_t = 0;
  int n = 0, iters_max = 0;
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(proj.size()); ++r) {
    const double alt = Sites()[r].alt_m;
    for (double fl : {0.0, 10.0, 50.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0}) {
      const double h = EllipsoidHeightFromFlightLevel(fl, 0.0);
      for (double az = 0.0; az < 360.0; az += 5.0) {
        for (int k = 0; k <= 40; ++k) {
          // slant ranges from just above |h − h_r| (nearly overhead) to 256 NM
          const double rmin = std::max(1000.0, 1.02 * std::abs(h - alt));
          const double rho = rmin * std::pow(kCoverage / rmin, k / 40.0);
          const double th = (az + 0.37) * kDegToRad;
          const SlantSolution s = proj.Solve(r, rho, th, h);
          ASSERT_TRUE(s.reachable) << r << " " << fl << " " << az << " " << rho;
          ASSERT_NEAR(s.height_m, h, 0.0);
          iters_max = std::max(iters_max, s.iterations);
          double rho2, th2;
          proj.Measure(r, s.p, h, &rho2, &th2);
          worst_r = std::max(worst_r, std::abs(rho2 - rho));
          worst_t = std::max(worst_t, rho * std::abs(std::remainder(th2 - th, 2 * kPi)));
          ++n;
        }
      }
    }
  }
  std::printf("[ metrics ] measurement->plane->measurement, %d cases: |drho| <= %.2e m, rho*|dtheta| <= %.2e m, "
              "Newton <= %d steps\n", n, worst_r, worst_t, iters_max);
  EXPECT_LT(worst_r, 1e-3);
  EXPECT_LT(worst_t, 1e-3);
  EXPECT_LE(iters_max, 6);
}

// plane → measurement → plane (the simulator's direction), whole coverage.
TEST(Wgs84Projection, PlaneRoundTripMillimetresWholeCoverage) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  const auto& geod = GeographicLib::Geodesic::WGS84();
  double worst = 0, worst_h = 0;
  int n = 0;
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(proj.size()); ++r) {
    const RadarSite site = Sites()[r];
    for (double fl : {0.0, 50.0, 150.0, 290.0, 400.0, 600.0}) {
      const double h = EllipsoidHeightFromFlightLevel(fl, 0.0);
      for (double az = 0.0; az < 360.0; az += 7.5) {
        for (int k = 0; k <= 30; ++k) {
          // ground distance 500 m .. 256 NM along the geodesic from the site
          const double D = 500.0 * std::pow(kCoverage / 500.0, k / 30.0);
          double lat, lon;
          geod.Direct(site.lat_deg, site.lon_deg, az + 0.21, D, lat, lon);
          const Vec2 p = proj.plane().Forward(lat, lon);
          double rho, th;
          proj.Measure(r, p, h, &rho, &th);
          if (rho > kCoverage) continue;
          const SlantSolution s = proj.Solve(r, rho, th, h);
          ASSERT_TRUE(s.reachable);
          worst = std::max(worst, (s.p - p).norm());
          worst_h = std::max(worst_h, std::abs(s.height_m - h));
          ++n;
        }
      }
    }
  }
  std::printf("[ metrics ] plane->measurement->plane, %d cases: |dp| <= %.2e m\n", n, worst);
  EXPECT_LT(worst, 1e-3);
}

// The forward model against an independent one: GeographicLib::LocalCartesian
// at the antenna gives ENU; slant range = |ENU|, azimuth = atan2(E, N),
// elevation = asin(U/|ENU|).
TEST(Wgs84Projection, AzimuthElevationConventionMatchesLocalCartesian) {
  const auto sites = Sites();
  const Wgs84Projection proj(sites, Ellipsoidal());
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> dlat(-3.0, 3.0), dlon(-4.0, 4.0), hd(0.0, 18000.0);
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(sites.size()); ++r) {
    const GeographicLib::LocalCartesian lc(sites[r].lat_deg, sites[r].lon_deg, sites[r].alt_m);
    for (int i = 0; i < 200; ++i) {
      const double lat = sites[r].lat_deg + dlat(g), lon = sites[r].lon_deg + dlon(g), h = hd(g);
      double x, y, z;
      lc.Forward(lat, lon, h, x, y, z);
      double rho, th, el;
      proj.MeasureGeodetic(r, lat, lon, h, &rho, &th, &el);
      const double rr = std::sqrt(x * x + y * y + z * z);
      EXPECT_NEAR(rho, rr, 1e-6);
      EXPECT_NEAR(std::remainder(th - std::atan2(x, y), 2 * kPi), 0.0, 1e-12);
      EXPECT_NEAR(el, std::asin(z / rr), 1e-12);
      // ... and the solution recovers the elevation
      const SlantSolution s = proj.Solve(r, rho, th, h);
      EXPECT_NEAR(s.elevation_rad, el, 1e-9);
      EXPECT_NEAR(s.lat_deg, lat, 1e-9);
      EXPECT_NEAR(std::remainder(s.lon_deg - lon, 360.0), 0.0, 1e-9);
    }
  }
}

// ∂p/∂ρ and ∂p/∂θ against central differences of Project itself. Steps: ρ ±1 m,
// θ ±2e-6 rad (±1 m at 500 km): truncation error O(step²·p''') ≈ 1e-12 m,
// rounding ≈ 1e-16·|p|/step ≈ 1e-10, Newton residual ≤ 1e-7 m·|tan ε|.
TEST(Wgs84Projection, JacobiansMatchCentralDifferences) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  std::mt19937_64 g(17);
  std::uniform_real_distribution<double> az_d(0, 2 * kPi), fl_d(0, 600), u(0, 1);
  double worst_r = 0, worst_t = 0;
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(proj.size()); ++r) {
    for (int i = 0; i < 300; ++i) {
      const double h = EllipsoidHeightFromFlightLevel(fl_d(g), 0.0);
      const double rmin = std::max(2000.0, 1.2 * std::abs(h - Sites()[r].alt_m));
      const double rho = rmin * std::pow(kCoverage / rmin, u(g));
      const double th = az_d(g);
      const Projected P = proj.Project(r, rho, th, h);
      const double dr = 1.0, dt = 2e-6;
      const Vec2 nr = (proj.Project(r, rho + dr, th, h).p - proj.Project(r, rho - dr, th, h).p) / (2 * dr);
      const Vec2 nt = (proj.Project(r, rho, th + dt, h).p - proj.Project(r, rho, th - dt, h).p) / (2 * dt);
      worst_r = std::max(worst_r, (nr - P.dp_drange).norm() / P.dp_drange.norm());
      worst_t = std::max(worst_t, (nt - P.dp_dazimuth).norm() / P.dp_dazimuth.norm());
    }
  }
  std::printf("[ metrics ] Jacobians vs central differences: dp/drho rel %.2e, dp/dtheta rel %.2e\n", worst_r,
              worst_t);
  EXPECT_LT(worst_r, 1e-6);
  EXPECT_LT(worst_t, 1e-6);
}

// Near the radar and low, the wgs84 plane point is close to the flat one:
// slant ≈ ground range, azimuth ≈ grid bearing (+ convergence).
TEST(Wgs84Projection, ReducesToFlatNearTheOriginAtLowHeight) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  for (double az = 0; az < 360; az += 30) {
    const Projected P = proj.Project(0, 20e3, az * kDegToRad, 0.0);
    const Vec2 flat = 20e3 * Vec2(std::sin(az * kDegToRad), std::cos(az * kDegToRad));
    EXPECT_LT((P.p - flat).norm(), 1.0) << az;  // curvature: ρ³/24R² ≈ 0.01 m, + convergence
    EXPECT_NEAR(P.dp_drange.norm(), 1.0, 1e-3);
  }
}

TEST(Wgs84Projection, ElevationFromSlantRangeAndHeightGeometry) {
  // Radar at 0 m at the origin, aircraft at 10 km: ground distance follows
  // from the slant range by the law of cosines on the local sphere, within metres.
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  const double h = 10000.0;
  const double rho = 200e3;
  const SlantSolution s = proj.Solve(0, rho, 0.0, h);
  const double R = 6371e3;  // rough
  const double psi = std::acos(((R) * (R) + (R + h) * (R + h) - rho * rho) / (2 * R * (R + h)));
  EXPECT_NEAR(s.p.norm(), R * psi, 500.0);
  EXPECT_GT(s.elevation_rad, 0.0);
  EXPECT_LT(s.p.norm(), rho);
}

TEST(Wgs84Projection, UnreachableHeightIsFlaggedAndFinite) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  const SlantSolution s = proj.Solve(0, 5000.0, 1.0, 12000.0);  // 12 km up at 5 km slant
  EXPECT_FALSE(s.reachable);
  EXPECT_NEAR(s.elevation_rad, kPi / 2, 1e-12);
  EXPECT_TRUE(s.p.allFinite());
  EXPECT_TRUE(s.dp_drange.allFinite());
  EXPECT_TRUE(s.dp_dazimuth.allFinite());
  const SlantSolution z = proj.Solve(0, 0.0, 1.0, 0.0);
  EXPECT_TRUE(z.p.allFinite() && z.dp_drange.allFinite() && z.dp_dazimuth.allFinite());
}

// A garbled slant range (up to DBL_MAX: ρ² overflows) is placed at 2,000 km
// along its azimuth, flagged, finite: the in-line guarantee's "a plot with
// finite inputs leaves with a finite position" (fuzz finding, pipeline_fuzz).
TEST(Wgs84Projection, GarbledSlantRangeIsPlacedAtTheLimitFlaggedAndFinite) {
  const Wgs84Projection proj(Sites(), Ellipsoidal());
  for (const double rho : {2.5e6, 1e12, 1e200, std::numeric_limits<double>::max()}) {
    for (const double theta : {0.3, 8.8, -2.0}) {
      const SlantSolution s = proj.Solve(0, rho, theta, 10000.0);
      EXPECT_FALSE(s.reachable) << rho;
      ASSERT_TRUE(s.p.allFinite() && s.dp_drange.allFinite() && s.dp_dazimuth.allFinite()) << rho << " " << theta;
      // The same point as a plot measured at the limit (before the clamp).
      const SlantSolution limit = proj.Solve(0, 2.0e6, theta, 10000.0);
      EXPECT_NEAR((s.p - limit.p).norm(), 0.0, 1e-6) << rho << " " << theta;
      // Along the measured azimuth, from the site at the origin.
      const double bearing = std::atan2(s.p.x(), s.p.y());
      EXPECT_NEAR(std::remainder(bearing - theta, 2 * kPi), 0.0, 0.05) << rho << " " << theta;
      EXPECT_GT(s.p.norm(), 1.5e6);
    }
  }
  EXPECT_TRUE(proj.Solve(0, 400e3, 1.0, 10000.0).reachable);  // inside the limit: unchanged
}

TEST(Wgs84Projection, PressureAltitudeInputAndDefaultHeightFallback) {
  Wgs84Options o = Ellipsoidal();
  o.height_input = HeightInput::kPressureAltitude;
  o.geoid_undulation_m = 51.0;
  o.default_height_m = 7500.0;
  const Wgs84Projection pa(Sites(), o);
  const Wgs84Projection el(Sites(), Ellipsoidal());
  const double fl = 350.0;
  const double h = EllipsoidHeightFromFlightLevel(fl, 51.0);
  const SlantSolution a = pa.Solve(1, 250e3, 1.2, fl * 30.48);  // what the core passes
  const SlantSolution b = el.Solve(1, 250e3, 1.2, h);
  EXPECT_NEAR((a.p - b.p).norm(), 0.0, 1e-9);
  EXPECT_NEAR(a.height_m, h, 1e-9);
  EXPECT_FALSE(a.default_height);
  // No Mode C → system.default_height_m, flagged; never converted.
  const SlantSolution c = pa.Solve(1, 250e3, 1.2, kNaN);
  EXPECT_TRUE(c.default_height);
  EXPECT_DOUBLE_EQ(c.height_m, 7500.0);
  EXPECT_NEAR((c.p - el.Solve(1, 250e3, 1.2, 7500.0).p).norm(), 0.0, 1e-9);
  // Measure uses the same convention (simulator consistency).
  double rho, th;
  pa.Measure(1, a.p, fl * 30.48, &rho, &th);
  EXPECT_NEAR(rho, 250e3, 1e-4);
  EXPECT_NEAR(th, 1.2, 1e-10);
}

TEST(Wgs84Projection, FactoryAndPlanePositions) {
  auto sites = Sites();
  const auto base = MakeWgs84Projection(sites, 40.0, -3.5);
  ASSERT_NE(base, nullptr);
  const auto* proj = dynamic_cast<const Wgs84Projection*>(base.get());
  ASSERT_NE(proj, nullptr);
  EXPECT_EQ(proj->options().height_input, HeightInput::kPressureAltitude);
  AssignPlanePositions(&sites, 40.0, -3.5);
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(sites.size()); ++r) {
    EXPECT_DOUBLE_EQ(sites[r].x_m, proj->site_plane(r).x());
    EXPECT_DOUBLE_EQ(sites[r].y_m, proj->site_plane(r).y());
    const Vec2 q = SitePlanePosition(sites[r], 40.0, -3.5);
    EXPECT_DOUBLE_EQ(q.x(), sites[r].x_m);
  }
  // Madrid-ish site: ~ 18 km west, 50 km north of the origin.
  EXPECT_NEAR(sites[1].x_m, -18.8e3, 1e3);
  EXPECT_NEAR(sites[1].y_m, 50.0e3, 1e3);
}

// The set-up ssrbiasd and ssrbias-replay share: radar and fixed-transponder
// plane positions and the projection, all from one origin.
TEST(Wgs84Projection, PrepareNetworkPlacesRadarsAndFixedTransponders) {
  NetworkOptions network;
  network.radars = Sites();
  network.fixed_transponders.resize(2);
  const std::vector<GeodeticSite> fixed = {{40.05, -3.0}, {39.8, -3.9}};
  Wgs84Options w;
  w.origin_lat_deg = 40.0;
  w.origin_lon_deg = -3.5;
  w.default_height_m = 7000.0;
  const auto base = PrepareWgs84Network(&network, fixed, w);
  const auto* proj = dynamic_cast<const Wgs84Projection*>(base.get());
  ASSERT_NE(proj, nullptr);
  EXPECT_EQ(proj->options().default_height_m, 7000.0);
  for (RadarIndex r = 0; r < static_cast<RadarIndex>(network.radars.size()); ++r) {
    EXPECT_DOUBLE_EQ(network.radars[r].x_m, proj->site_plane(r).x());
    EXPECT_DOUBLE_EQ(network.radars[r].y_m, proj->site_plane(r).y());
  }
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    const Vec2 q = proj->plane().Forward(fixed[i].lat_deg, fixed[i].lon_deg);
    EXPECT_DOUBLE_EQ(network.fixed_transponders[i].x_m, q.x());
    EXPECT_DOUBLE_EQ(network.fixed_transponders[i].y_m, q.y());
  }
  // 0.5° east of the origin at 40°N ≈ 42.7 km.
  EXPECT_NEAR(network.fixed_transponders[0].x_m, 42.7e3, 0.5e3);
  network.fixed_transponders[0].id = std::string("P");
  EXPECT_THROW(PrepareWgs84Network(&network, {{kNaN, -3.0}}, w), std::invalid_argument);
}

TEST(Wgs84Projection, RejectsSitesWithoutGeodeticPosition) {
  std::vector<RadarSite> s = {RadarSite{}};
  s[0].id = "R1";
  EXPECT_THROW(Wgs84Projection(s, Ellipsoidal()), std::invalid_argument);
  Wgs84Options bad = Ellipsoidal();
  bad.origin_lat_deg = 95;
  std::string err;
  EXPECT_FALSE(bad.Validate(&err));
  EXPECT_NE(err.find("origin_lat_deg = 95"), std::string::npos) << err;
  EXPECT_THROW(Wgs84Projection(Sites(), bad), std::invalid_argument);
}

// The core's Linearise through this projection: the estimator Jacobian
// columns are the chain rule of dp/dρ, dp/dθ (measurement_model.hpp).
TEST(Wgs84Projection, CoreLineariseUsesTheFullTransform) {
  const auto sites = Sites();
  const Wgs84Projection proj(sites, Ellipsoidal());
  const RadarBias bias{100.0, 3e-4, 0.04 * kDegToRad};
  const double h = 9000.0;
  const Linearised L = Linearise(proj, sites[2], 2, 300e3, 2.0, h, bias, 20.0);
  // −∂g/∂ΔR by central difference of the correction + projection.
  auto g_of = [&](const RadarBias& b) {
    double rc, tc;
    CorrectMeasurement(300e3, 2.0, b, 20.0, &rc, &tc);
    return proj.Project(2, rc, tc, h).p;
  };
  RadarBias bp = bias, bm = bias;
  bp.range_bias_m += 1.0;
  bm.range_bias_m -= 1.0;
  const Vec2 num = -(g_of(bp) - g_of(bm)) / 2.0;
  EXPECT_LT((num - L.J.col(kRangeBias)).norm(), 1e-6);
  bp = bias;
  bm = bias;
  bp.azimuth_bias_rad += 1e-6;
  bm.azimuth_bias_rad -= 1e-6;
  const Vec2 numt = -(g_of(bp) - g_of(bm)) / 2e-6;
  EXPECT_LT((numt - L.J.col(kAzimuthBias)).norm() / numt.norm(), 1e-6);
}

}  // namespace
}  // namespace ssrbias::geo
