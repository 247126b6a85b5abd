// WGS-84 slant-range geometry; see the header for the method and its equations.
#include "ssrbias/geo/wgs84_projection.hpp"

#include "ssrbias/geo/mode_c_height.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ssrbias::geo {

namespace {

const GeographicLib::Geocentric& Earth() { return GeographicLib::Geocentric::WGS84(); }

struct Axes {
  Vec3 e, n, u;
};

// Local east/north/up unit vectors (ECEF) at geodetic (φ, λ): the ellipsoid
// normal is u. Computed here instead of Geocentric's rotation-matrix overload,
// which takes a std::vector (an allocation per plot).
Axes LocalAxes(double lat_deg, double lon_deg) {
  const double sp = std::sin(lat_deg * kDegToRad), cp = std::cos(lat_deg * kDegToRad);
  const double sl = std::sin(lon_deg * kDegToRad), cl = std::cos(lon_deg * kDegToRad);
  return {Vec3(-sl, cl, 0.0), Vec3(-sp * cl, -sp * sl, cp), Vec3(cp * cl, cp * sl, sp)};
}

// Meridian (M) and prime-vertical (N) radii of curvature at latitude φ.
void Radii(double lat_deg, double* M, double* N) {
  const double a = GeographicLib::Constants::WGS84_a();
  const double f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2.0 - f);
  const double s = std::sin(lat_deg * kDegToRad);
  const double w2 = 1.0 - e2 * s * s;
  const double w = std::sqrt(w2);
  *N = a / w;
  *M = a * (1.0 - e2) / (w2 * w);
}

Vec3 Ecef(double lat_deg, double lon_deg, double h) {
  double X, Y, Z;
  Earth().Forward(lat_deg, lon_deg, h, X, Y, Z);
  return {X, Y, Z};
}

constexpr double kHalfPi = 0.5 * kPi;

// Longest slant range solved as given. No SSR reaches this far (CAT048's
// range field ends at 512 NM, 948 km), and beyond it a garbled value (up to
// DBL_MAX) would overflow ρ² and leave the plot without a position.
constexpr double kMaxSlantRangeM = 2.0e6;

}  // namespace

bool Wgs84Options::Validate(std::string* error) const {
  auto fail = [&](const char* field, double v, const char* rule) {
    if (error != nullptr) {
      std::ostringstream s;
      s << field << " = " << v << ": " << rule;
      *error = s.str();
    }
    return false;
  };
  if (!(std::abs(origin_lat_deg) < 90.0)) return fail("origin_lat_deg", origin_lat_deg, "must be in (-90, 90)");
  if (!(std::abs(origin_lon_deg) <= 180.0)) return fail("origin_lon_deg", origin_lon_deg, "must be in [-180, 180]");
  if (!(std::abs(geoid_undulation_m) <= 200.0))
    return fail("geoid_undulation_m", geoid_undulation_m, "must be in [-200, 200] (the geoid is within ±110 m)");
  if (!(default_height_m >= -1000.0 && default_height_m <= 100000.0))
    return fail("default_height_m", default_height_m, "must be in [-1000, 100000]");
  if (!(height_tolerance_m > 0.0 && height_tolerance_m <= 1e-3))
    return fail("height_tolerance_m", height_tolerance_m, "must be in (0, 1e-3]");
  return true;
}

Wgs84Projection::Wgs84Projection(const std::vector<RadarSite>& radars, const Wgs84Options& options)
    : options_(options), plane_(options.origin_lat_deg, options.origin_lon_deg) {
  std::string error;
  if (!options.Validate(&error)) throw std::invalid_argument("system: " + error);
  sites_.reserve(radars.size());
  for (std::size_t i = 0; i < radars.size(); ++i) {
    const RadarSite& r = radars[i];
    if (!(std::abs(r.lat_deg) <= 90.0) || !std::isfinite(r.lon_deg) || !std::isfinite(r.alt_m))
      throw std::invalid_argument("radars[" + std::to_string(i) + "] (" + r.id +
                                  "): lat_deg, lon_deg and alt_m must be finite for the wgs84 projection");
    Site s;
    s.ecef = Ecef(r.lat_deg, r.lon_deg, r.alt_m);
    const Axes ax = LocalAxes(r.lat_deg, r.lon_deg);
    s.e = ax.e;
    s.n = ax.n;
    s.u = ax.u;
    s.alt_m = r.alt_m;
    Radii(r.lat_deg, &s.M, &s.N);
    s.plane = plane_.Forward(r.lat_deg, r.lon_deg);
    sites_.push_back(s);
  }
}

double Wgs84Projection::EllipsoidHeight(double height_m) const {
  if (std::isnan(height_m)) return options_.default_height_m;
  if (options_.height_input == HeightInput::kPressureAltitude)
    return EllipsoidHeightFromPressureAltitude(height_m, options_.geoid_undulation_m);
  return height_m;
}

Projected Wgs84Projection::Project(RadarIndex radar, double range_m, double azimuth_rad, double height_m) const {
  const SlantSolution s = Solve(radar, range_m, azimuth_rad, height_m);
  return {s.p, s.dp_drange, s.dp_dazimuth, s.reachable};
}

SlantSolution Wgs84Projection::Solve(RadarIndex radar, double range_m, double azimuth_rad, double height_m) const {
  SlantSolution s = SolveEllipsoidal(radar, range_m, azimuth_rad, EllipsoidHeight(height_m));
  s.default_height = std::isnan(height_m);
  return s;
}

SlantSolution Wgs84Projection::SolveEllipsoidal(RadarIndex radar, double rho, double theta, double h) const {
  const Site& S = sites_[radar];
  const double st = std::sin(theta), ct = std::cos(theta);
  SlantSolution out;
  out.height_m = h;

  // (2a) Initial elevation on the sphere of the local radius of curvature in
  // the azimuth direction, R_α = 1/(cos²α/M + sin²α/N):
  //   (R+h)² = (R+h_r)² + ρ² + 2ρ(R+h_r) sin ε.
  const double Ra = 1.0 / (ct * ct / S.M + st * st / S.N);
  double eps = 0.0;
  const bool garbled = rho > kMaxSlantRangeM;  // solved at the limit, along the measured azimuth
  if (garbled) rho = kMaxSlantRangeM;
  bool reachable = rho > 1e-3;
  if (reachable) {
    const double sin_eps = ((h - S.alt_m) * (2.0 * Ra + h + S.alt_m) - rho * rho) / (2.0 * rho * (Ra + S.alt_m));
    eps = std::asin(std::clamp(sin_eps, -1.0, 1.0));
  }

  // (2b) Newton on the ellipsoid height of X(ε) = S + ρ d(ε).
  Vec3 d, d_eps, X;
  double lat = 0.0, lon = 0.0, hx = 0.0;
  Axes ax;
  constexpr int kMaxIterations = 20;
  for (int it = 0;; ++it) {
    const double ce = std::cos(eps), se = std::sin(eps);
    d = ce * st * S.e + ce * ct * S.n + se * S.u;
    d_eps = -se * st * S.e - se * ct * S.n + ce * S.u;
    X = S.ecef + rho * d;
    Earth().Reverse(X.x(), X.y(), X.z(), lat, lon, hx);
    ax = LocalAxes(lat, lon);  // U = ax.u = ∇height at X
    if (!reachable) break;
    const double f = hx - h;
    if (std::abs(f) <= options_.height_tolerance_m || it == kMaxIterations) break;
    // At ε = ±90° and still too low/high: no elevation puts X at height h.
    if ((eps >= kHalfPi && f < 0.0) || (eps <= -kHalfPi && f > 0.0)) {
      reachable = false;
      break;
    }
    const double fp = rho * ax.u.dot(d_eps);
    if (!(std::abs(fp) > 1e-12 * rho)) {
      reachable = false;
      break;
    }
    eps = std::clamp(eps - f / fp, -kHalfPi, kHalfPi);
    ++out.iterations;
  }
  out.reachable = reachable && !garbled;
  out.elevation_rad = eps;
  out.lat_deg = lat;
  out.lon_deg = lon;

  // (3) Plane point and the chain rule (header).
  const PlanePoint pp = plane_.ForwardWithDerivatives(lat, lon);
  out.p = pp.p;
  const double ce = std::cos(eps);
  const Vec3 d_th = ce * ct * S.e - ce * st * S.n;
  Vec3 X_r = d;
  Vec3 X_t = rho * d_th;
  if (reachable) {
    const double u_de = ax.u.dot(d_eps);
    const double eps_r = -ax.u.dot(d) / (rho * u_de);
    const double eps_t = -ax.u.dot(d_th) / u_de;
    X_r += rho * eps_r * d_eps;
    X_t += rho * eps_t * d_eps;
  }
  double M, N;
  Radii(lat, &M, &N);
  const double inv_m = 1.0 / (M + hx);
  const double inv_n = 1.0 / ((N + hx) * std::cos(lat * kDegToRad));
  out.dp_drange = pp.dp_dlat * (ax.n.dot(X_r) * inv_m) + pp.dp_dlon * (ax.e.dot(X_r) * inv_n);
  out.dp_dazimuth = pp.dp_dlat * (ax.n.dot(X_t) * inv_m) + pp.dp_dlon * (ax.e.dot(X_t) * inv_n);
  return out;
}

void Wgs84Projection::Measure(RadarIndex radar, const Vec2& p, double height_m, double* range_m,
                              double* azimuth_rad) const {
  double lat, lon;
  plane_.Reverse(p, &lat, &lon);
  MeasureGeodetic(radar, lat, lon, EllipsoidHeight(height_m), range_m, azimuth_rad);
}

void Wgs84Projection::MeasureGeodetic(RadarIndex radar, double lat_deg, double lon_deg,
                                      double height_above_ellipsoid_m, double* range_m, double* azimuth_rad,
                                      double* elevation_rad) const {
  MeasureEcef(radar, Ecef(lat_deg, lon_deg, height_above_ellipsoid_m), range_m, azimuth_rad, elevation_rad);
}

void Wgs84Projection::MeasureEcef(RadarIndex radar, const Vec3& ecef, double* range_m, double* azimuth_rad,
                                  double* elevation_rad) const {
  const Site& S = sites_[radar];
  const Vec3 delta = ecef - S.ecef;
  const double rho = delta.norm();
  double az = std::atan2(S.e.dot(delta), S.n.dot(delta));
  if (az < 0.0) az += 2.0 * kPi;
  if (az >= 2.0 * kPi) az -= 2.0 * kPi;
  *range_m = rho;
  *azimuth_rad = az;
  if (elevation_rad != nullptr) *elevation_rad = rho > 0.0 ? std::asin(std::clamp(S.u.dot(delta) / rho, -1.0, 1.0)) : 0.0;
}

std::shared_ptr<const PlaneProjection> MakeWgs84Projection(const std::vector<RadarSite>& radars,
                                                           double origin_lat_deg, double origin_lon_deg) {
  Wgs84Options o;
  o.origin_lat_deg = origin_lat_deg;
  o.origin_lon_deg = origin_lon_deg;
  return std::make_shared<const Wgs84Projection>(radars, o);
}

std::shared_ptr<const Wgs84Projection> MakeWgs84Projection(const std::vector<RadarSite>& radars,
                                                           const Wgs84Options& options) {
  return std::make_shared<const Wgs84Projection>(radars, options);
}

Vec2 SitePlanePosition(const RadarSite& site, double origin_lat_deg, double origin_lon_deg) {
  if (!(std::abs(site.lat_deg) <= 90.0) || !std::isfinite(site.lon_deg))
    throw std::invalid_argument("radar " + site.id + ": lat_deg, lon_deg must be finite");
  return ObliqueStereographic(origin_lat_deg, origin_lon_deg).Forward(site.lat_deg, site.lon_deg);
}

void AssignPlanePositions(std::vector<RadarSite>* sites, double origin_lat_deg, double origin_lon_deg) {
  const ObliqueStereographic plane(origin_lat_deg, origin_lon_deg);
  for (RadarSite& s : *sites) {
    if (!(std::abs(s.lat_deg) <= 90.0) || !std::isfinite(s.lon_deg))
      throw std::invalid_argument("radar " + s.id + ": lat_deg, lon_deg must be finite");
    const Vec2 p = plane.Forward(s.lat_deg, s.lon_deg);
    s.x_m = p.x();
    s.y_m = p.y();
  }
}

std::shared_ptr<const PlaneProjection> PrepareWgs84Network(NetworkOptions* network,
                                                           const std::vector<GeodeticSite>& fixed_geodetic,
                                                           const Wgs84Options& options) {
  const double lat0 = options.origin_lat_deg;
  const double lon0 = options.origin_lon_deg;
  AssignPlanePositions(&network->radars, lat0, lon0);  // (1)
  const ObliqueStereographic plane(lat0, lon0);
  auto& fixed = network->fixed_transponders;
  for (std::size_t i = 0; i < fixed.size() && i < fixed_geodetic.size(); ++i) {  // (2)
    const GeodeticSite& g = fixed_geodetic[i];
    if (!(std::abs(g.lat_deg) <= 90.0) || !std::isfinite(g.lon_deg))
      throw std::invalid_argument("fixed transponder " + fixed[i].id + ": lat_deg, lon_deg must be finite");
    const Vec2 p = plane.Forward(g.lat_deg, g.lon_deg);
    fixed[i].x_m = p.x();
    fixed[i].y_m = p.y();
  }
  return MakeWgs84Projection(network->radars, options);  // (3)
}

}  // namespace ssrbias::geo
