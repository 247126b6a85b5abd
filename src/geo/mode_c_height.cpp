// Mode C flight level → ellipsoid height (ISA); see the header for what is approximated.
#include "ssrbias/geo/mode_c_height.hpp"

namespace ssrbias::geo {

double GeometricFromGeopotential(double geopotential_m) {
  return kIsaEarthRadiusM * geopotential_m / (kIsaEarthRadiusM - geopotential_m);
}

double GeopotentialFromGeometric(double geometric_m) {
  return kIsaEarthRadiusM * geometric_m / (kIsaEarthRadiusM + geometric_m);
}

double EllipsoidHeightFromPressureAltitude(double pressure_altitude_m, double geoid_undulation_m) {
  // ISA: pressure altitude = geopotential altitude above MSL; h = z + N.
  return GeometricFromGeopotential(pressure_altitude_m) + geoid_undulation_m;
}

double EllipsoidHeightFromFlightLevel(double flight_level, double geoid_undulation_m) {
  return EllipsoidHeightFromPressureAltitude(PressureAltitudeFromFlightLevel(flight_level), geoid_undulation_m);
}

double FlightLevelFromEllipsoidHeight(double height_m, double geoid_undulation_m) {
  return GeopotentialFromGeometric(height_m - geoid_undulation_m) / kFlightLevelMetres;
}

}  // namespace ssrbias::geo
