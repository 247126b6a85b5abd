// The record builder the ASTERIX encoders share (internal to the io layer):
// FSPEC and items in FRN order, the quantisation to an item's LSB, and the
// items CAT048 and CAT001 encode alike (polar position, Mode C).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "asterix_fields.hpp"

namespace ssrbias::io::asterix::detail {

/// FSPEC and items of one record under construction.
class RecordBuilder {
 public:
  /// Starts item `frn`; items must be started in increasing FRN order.
  void Item(int frn) { fspec_bits_[static_cast<std::size_t>(frn - 1)] = true; }
  void Byte(std::uint32_t v) { items_.push_back(static_cast<std::uint8_t>(v & 0xFFU)); }
  void U16(std::uint32_t v) { Byte(v >> 8); Byte(v); }
  void U24(std::uint32_t v) { Byte(v >> 16); Byte(v >> 8); Byte(v); }

  void AppendTo(std::vector<std::uint8_t>* out) const {
    int last = -1;
    for (int i = 0; i < kMaxFrn; ++i) {
      if (fspec_bits_[static_cast<std::size_t>(i)]) last = i;
    }
    const int octets = last < 0 ? 1 : last / 7 + 1;
    for (int o = 0; o < octets; ++o) {
      std::uint8_t b = 0;
      for (int bit = 0; bit < 7; ++bit) {
        if (fspec_bits_[static_cast<std::size_t>(o * 7 + bit)]) b = static_cast<std::uint8_t>(b | (0x80U >> bit));
      }
      if (o + 1 < octets) b |= 1U;
      out->push_back(b);
    }
    out->insert(out->end(), items_.begin(), items_.end());
  }

 private:
  static constexpr int kMaxFrn = 35;
  std::array<bool, kMaxFrn> fspec_bits_{};
  std::vector<std::uint8_t> items_;
};

/// Nearest integer of value/lsb when it lies in [lo, hi]; false otherwise.
inline bool Quantise(double value, double lsb, std::int64_t lo, std::int64_t hi, std::int64_t* raw) {
  if (!std::isfinite(value)) return false;
  const double q = std::nearbyint(value / lsb);
  if (q < static_cast<double>(lo) || q > static_cast<double>(hi)) return false;
  *raw = static_cast<std::int64_t>(q);
  return true;
}

/// An angle in degrees as a 16-bit fraction of a turn (wrapped into [0, 360)).
inline bool Angle16(double deg, std::uint32_t* raw) {
  if (!std::isfinite(deg)) return false;
  const double q = std::nearbyint(deg / kAngle16Lsb);
  const double wrapped = q - 65536.0 * std::floor(q / 65536.0);
  *raw = static_cast<std::uint32_t>(wrapped) & 0xFFFFU;
  return true;
}

inline bool Fail(std::string* error, const std::string& what) {
  if (error != nullptr) *error = what;
  return false;
}

/// A polar position item `frn` (`item` names it): RHO (16 bits, unsigned, of
/// `rho_lsb`) then THETA (16 bits of a turn). Both or neither.
inline bool PutPolar(RecordBuilder* b, int frn, const std::optional<double>& range_m,
                     const std::optional<double>& azimuth_deg, double rho_lsb, const std::string& item,
                     std::string* error) {
  if (!range_m || !azimuth_deg) return Fail(error, item + ": range and azimuth go together");
  std::int64_t rho = 0;
  std::uint32_t theta = 0;
  if (!Quantise(*range_m, rho_lsb, 0, 65535, &rho)) {
    const long max_nm = std::lround(65536.0 * rho_lsb / kMetresPerNm);
    return Fail(error, item + ": range outside [0, " + std::to_string(max_nm) + ") NM");
  }
  if (!Angle16(*azimuth_deg, &theta)) return Fail(error, item + ": azimuth not finite");
  b->Item(frn);
  b->U16(static_cast<std::uint32_t>(rho));
  b->U16(theta);
  return true;
}

/// A Mode C item `frn`: V, G, then the flight level in 14 signed bits of 1/4 FL.
inline bool PutModeC(RecordBuilder* b, int frn, double flight_level, bool not_validated, bool garbled,
                     const std::string& item, std::string* error) {
  std::int64_t fl = 0;
  if (!Quantise(flight_level, kFlightLevelLsb, -8192, 8191, &fl)) {
    return Fail(error, item + ": flight level outside [-2048, 2048)");
  }
  b->Item(frn);
  b->U16((not_validated ? 0x8000U : 0U) | (garbled ? 0x4000U : 0U) | (static_cast<std::uint32_t>(fl) & 0x3FFFU));
  return true;
}

}  // namespace ssrbias::io::asterix::detail
