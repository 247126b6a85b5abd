// Mode C flight level → aircraft height above the WGS-84 ellipsoid.
//
// Mode C reports pressure altitude in flight levels (FL, hundreds of feet):
// H_p = FL · 100 ft = FL · 30.48 m, the altitude at which the ICAO Standard
// Atmosphere (ISA, ICAO Doc 7488; US Standard Atmosphere 1976 below 86 km)
// has the measured static pressure. The ISA is tabulated against geopotential
// altitude, so in a standard atmosphere pressure altitude IS geopotential
// altitude H above mean sea level, exactly. Geometric altitude follows from
//     z = r0·H / (r0 − H),   r0 = 6 356 766 m   (the ISA's earth radius)
// (z − H = 4.9 m at FL 200, 23.4 m at FL 400, 52.7 m at FL 600), and the
// height above the ellipsoid is h = z + N with N the geoid undulation.
//
// Approximated / not modelled (say so wherever the height is used):
//   - the real atmosphere is not the ISA: true altitude differs from pressure
//     altitude by the QNH offset (≈ 8.3 m per hPa from 1013.25 hPa near the
//     ground) and by the temperature deviation (≈ 0.4 % of the height above
//     the pressure datum per °C of ISA deviation: ≈ 470 m at FL 390 on an
//     ISA+10 day); neither is modelled — a meteo-corrected height would go
//     in here;
//   - the geoid undulation N is one configured constant for the whole
//     coverage (≈ +50 m over central Spain in EGM2008, varying a few metres
//     across a 500 km region), not a geoid model;
//   - Mode C is quantised to 100 ft (Mode S: 25 ft); the quantisation error
//     (±15 m) is a height error like the others.
// A height error δh moves the projected plot by ≈ δh·tan ε radially (ε the
// elevation), i.e. up to a few metres at short range: see README "WGS-84".
#pragma once

namespace ssrbias::geo {

constexpr double kFeetToMetres = 0.3048;
/// Flight level unit (100 ft) in metres.
constexpr double kFlightLevelMetres = 100.0 * kFeetToMetres;
/// Earth radius of the ISA geopotential ↔ geometric conversion (US SA 1976).
constexpr double kIsaEarthRadiusM = 6356766.0;

/// Pressure altitude (m) of a flight level: FL · 30.48.
[[nodiscard]] constexpr double PressureAltitudeFromFlightLevel(double flight_level) {
  return flight_level * kFlightLevelMetres;
}
/// Geometric altitude above MSL of a geopotential altitude H (m).
[[nodiscard]] double GeometricFromGeopotential(double geopotential_m);
/// Inverse of GeometricFromGeopotential.
[[nodiscard]] double GeopotentialFromGeometric(double geometric_m);

/// Height above the ellipsoid of a pressure altitude (m), standard atmosphere,
/// constant geoid undulation N.
[[nodiscard]] double EllipsoidHeightFromPressureAltitude(double pressure_altitude_m, double geoid_undulation_m);
/// Height above the ellipsoid of a Mode C flight level.
[[nodiscard]] double EllipsoidHeightFromFlightLevel(double flight_level, double geoid_undulation_m);
/// Inverse (for the simulator): the flight level an aircraft at ellipsoid
/// height h reports in a standard atmosphere (not quantised).
[[nodiscard]] double FlightLevelFromEllipsoidHeight(double height_m, double geoid_undulation_m);

}  // namespace ssrbias::geo
