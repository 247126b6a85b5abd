// The plane projection a config asks for (system.projection), shared by
// ssrbiasd and ssrbias-replay so that both prepare it the same way (their
// estimates must agree). The WGS-84 set-up itself is geo::PrepareWgs84Network.
#pragma once

#include "ssrbias/core/projection.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/adsb_csv.hpp"
#ifdef SSRBIAS_HAVE_GEO
#include "ssrbias/geo/oblique_stereographic.hpp"
#include "ssrbias/geo/wgs84_projection.hpp"
#endif

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

namespace ssrbias::apps {

/// null for system.projection flat (the core's flat projection). For wgs84:
/// fills the sites' plane positions in *config and returns the projection.
/// Throws io::ConfigError naming the file (a site the projection refuses, or
/// a build without the geo layer).
inline std::shared_ptr<const PlaneProjection> MakePlaneProjection(io::ServiceConfig* config) {
  if (config->system.projection != io::Projection::kWgs84) return nullptr;
#ifdef SSRBIAS_HAVE_GEO
  std::vector<geo::GeodeticSite> fixed;
  for (const io::GeodeticPoint& g : config->fixed_transponder_geodetic) fixed.push_back({g.lat_deg, g.lon_deg});
  geo::Wgs84Options w;
  w.origin_lat_deg = config->system.origin_lat_deg;
  w.origin_lon_deg = config->system.origin_lon_deg;
  w.default_height_m = config->system.default_height_m;
  try {
    return geo::PrepareWgs84Network(&config->pipeline.network, fixed, w);
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError(config->path + ": " + e.what());
  }
#else
  throw io::ConfigError(config->path + ": system.projection = wgs84: this build has no geo layer");
#endif
}

/// Geodetic (ADS-B: CAT021, lat_deg/lon_deg files, the DDS topic) → system
/// plane: the oblique stereographic plane tangent at system.origin, for
/// wgs84 and for flat when the file gives system.origin (the plane's
/// geodetic anchor). Empty for flat without an origin, or without the geo layer.
inline io::GeodeticToPlane MakeGeodeticToPlane(const io::ServiceConfig& config) {
#ifdef SSRBIAS_HAVE_GEO
  if (config.system.projection == io::Projection::kWgs84 || config.system.origin_given) {
    const geo::ObliqueStereographic plane(config.system.origin_lat_deg, config.system.origin_lon_deg);
    return [plane](double lat, double lon, Vec2* p) {
      *p = plane.Forward(lat, lon);
      return p->allFinite();
    };
  }
#else
  (void)config;
#endif
  return {};
}

/// The inverse: system plane → geodetic (a plane-only ADS-B file published on
/// the geodetic DDS topic). Empty when MakeGeodeticToPlane is.
inline std::function<bool(const Vec2&, double*, double*)> MakePlaneToGeodetic(const io::ServiceConfig& config) {
#ifdef SSRBIAS_HAVE_GEO
  if (config.system.projection == io::Projection::kWgs84 || config.system.origin_given) {
    const geo::ObliqueStereographic plane(config.system.origin_lat_deg, config.system.origin_lon_deg);
    return [plane](const Vec2& p, double* lat, double* lon) {
      plane.Reverse(p, lat, lon);
      return std::isfinite(*lat) && std::isfinite(*lon);
    };
  }
#else
  (void)config;
#endif
  return {};
}

}  // namespace ssrbias::apps
