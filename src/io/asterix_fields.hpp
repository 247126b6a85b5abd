// The field encodings the ASTERIX decoder and encoder share (internal to the
// io layer): big-endian field readers and the LSBs of the items ssrbias uses,
// written once so that a decoded value and its encoding cannot disagree.
#pragma once

#include "ssrbias/io/asterix.hpp"

#include <cstdint>

namespace ssrbias::io::asterix::detail {

inline constexpr double kTodLsb = 1.0 / 128.0;                    // s
inline constexpr double kRhoLsb = kMetresPerNm / 256.0;           // m (1/256 NM)
inline constexpr double kRho128Lsb = kMetresPerNm / 128.0;        // m (1/128 NM, I001/040)
inline constexpr double kAngle16Lsb = 360.0 / 65536.0;            // deg
inline constexpr double kSpeedLsb = kMetresPerNm / 16384.0;       // m/s (2^-14 NM/s)
inline constexpr double kLat23Lsb = 180.0 / 8388608.0;            // deg (180/2^23)
inline constexpr double kLat25Lsb = 180.0 / 33554432.0;           // deg (180/2^25)
inline constexpr double kLat30Lsb = 180.0 / 1073741824.0;         // deg (180/2^30)

inline std::uint32_t U16(const std::uint8_t* p) { return (std::uint32_t{p[0]} << 8) | p[1]; }
inline std::uint32_t U24(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
}
inline std::uint32_t U32(const std::uint8_t* p) { return (U16(p) << 16) | U16(p + 2); }
/// Two's complement of the low `bits` bits of v.
inline std::int32_t Signed(std::uint32_t v, int bits) {
  const std::uint32_t mask = bits == 32 ? 0xFFFFFFFFU : ((1U << bits) - 1U);
  const std::uint32_t sign = 1U << (bits - 1);
  return static_cast<std::int32_t>(((v & mask) ^ sign) - sign);
}

/// A Mode 3/A item with its V, G and L (CAT062: CH) bits (I048/070, I062/060).
inline Mode3A Mode3AWithBits(const std::uint8_t* q) {
  Mode3A m;
  m.code = static_cast<std::uint16_t>(U16(q) & 0x0FFFU);
  m.not_validated = (q[0] & 0x80U) != 0;
  m.garbled = (q[0] & 0x40U) != 0;
  m.smoothed = (q[0] & 0x20U) != 0;
  return m;
}

/// A polar position item (I048/040, I001/040): RHO of `rho_lsb`, THETA.
template <class Report>
void ReadPolar(const std::uint8_t* q, double rho_lsb, Report* r) {
  r->range_m = U16(q) * rho_lsb;
  r->azimuth_deg = U16(q + 2) * kAngle16Lsb;
}

inline constexpr double kFlightLevelLsb = 0.25;  // FL (Mode C, 14 signed bits)

/// A Mode C item (I048/090, I001/090): V, G and the flight level.
template <class Report>
void ReadModeC(const std::uint8_t* q, Report* r) {
  r->flight_level = Signed(U16(q), 14) * kFlightLevelLsb;
  r->flight_level_not_validated = (q[0] & 0x80U) != 0;
  r->flight_level_garbled = (q[0] & 0x40U) != 0;
}

/// The two octets of a Mode 3/A item from its code and bits (the inverse of
/// Mode3AWithBits).
inline std::uint32_t Mode3ABits(const Mode3A& m) {
  return (m.not_validated ? 0x8000U : 0U) | (m.garbled ? 0x4000U : 0U) | (m.smoothed ? 0x2000U : 0U) |
         (m.code & 0x0FFFU);
}

}  // namespace ssrbias::io::asterix::detail
