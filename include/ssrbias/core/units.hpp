// Unit conversions at the core's edge, one home each.
#pragma once

#include "ssrbias/core/types.hpp"

#include <cmath>

namespace ssrbias {

/// One flight level: 100 ft of ISA pressure altitude, in metres.
constexpr double kFlightLevelMetres = 30.48;

/// Mode C pressure altitude (m) of a flight level; NaN when there is no Mode C.
/// This is the height the core passes to a plane projection
/// (projection.hpp: the WGS-84 one turns it into a geometric height).
inline double FlightLevelToMetres(double flight_level) {
  return std::isfinite(flight_level) ? flight_level * kFlightLevelMetres : kNaN;
}

}  // namespace ssrbias
