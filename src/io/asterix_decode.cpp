// ASTERIX data-block and record decoding (see ssrbias/io/asterix.hpp).
#include "ssrbias/io/asterix.hpp"

#include "asterix_uap.hpp"

#include <string>

namespace ssrbias::io::asterix {
namespace detail {

#include "asterix_uap_tables.inc"

namespace {
constexpr Uap kUap021{21, kCat021Uap, static_cast<int>(std::size(kCat021Uap))};
constexpr Uap kUap034{34, kCat034Uap, static_cast<int>(std::size(kCat034Uap))};
constexpr Uap kUap048{48, kCat048Uap, static_cast<int>(std::size(kCat048Uap))};
constexpr Uap kUap062{62, kCat062Uap, static_cast<int>(std::size(kCat062Uap))};
constexpr Uap kUap063{63, kCat063Uap, static_cast<int>(std::size(kCat063Uap))};
}  // namespace

const Uap* UapOf(int category) {
  switch (category) {
    case 21: return &kUap021;
    case 34: return &kUap034;
    case 48: return &kUap048;
    case 62: return &kUap062;
    case 63: return &kUap063;
    default: return nullptr;
  }
}

namespace {
// Bytes of an FX chain of `first`-byte then `next`-byte parts starting at p;
// 0 when it runs past n (then *need is what the next part needed).
std::size_t FxChain(const std::uint8_t* p, std::size_t n, std::size_t first, std::size_t next,
                    std::size_t* need) {
  std::size_t len = first;
  if (len > n) {
    *need = len;
    return 0;
  }
  while (p[len - 1] & 1U) {
    len += next;
    if (len > n) {
      *need = len;
      return 0;
    }
  }
  return len;
}
}  // namespace

std::size_t ItemLength(const ItemRule& rule, const std::uint8_t* p, std::size_t n, Error* error,
                       std::size_t* need) {
  *need = 0;
  switch (rule.rule) {
    case Rule::kAbsent:
      *error = Error::kUndefinedItem;
      return 0;
    case Rule::kFixed:
      if (rule.size > n) {
        *error = Error::kItemTruncated;
        *need = rule.size;
        return 0;
      }
      return rule.size;
    case Rule::kExtended: {
      const std::size_t len = FxChain(p, n, rule.size, rule.next, need);
      if (len == 0) *error = Error::kItemTruncated;
      return len;
    }
    case Rule::kRepetitive: {
      if (n < 1) {
        *error = Error::kItemTruncated;
        *need = 1;
        return 0;
      }
      const std::size_t len = 1 + static_cast<std::size_t>(p[0]) * rule.size;
      if (len > n) {
        *error = Error::kItemTruncated;
        *need = len;
        return 0;
      }
      return len;
    }
    case Rule::kRepetitiveFx: {
      const std::size_t len = FxChain(p, n, rule.size, rule.size, need);
      if (len == 0) *error = Error::kItemTruncated;
      return len;
    }
    case Rule::kExplicit: {
      if (n < 1) {
        *error = Error::kItemTruncated;
        *need = 1;
        return 0;
      }
      const std::size_t len = p[0];
      if (len == 0) {
        *error = Error::kBadExplicitLength;
        return 0;
      }
      if (len > n) {
        *error = Error::kItemTruncated;
        *need = len;
        return 0;
      }
      return len;
    }
    case Rule::kCompound: {
      // Primary subfield: 7 presence bits per octet, FX in the LSB.
      const std::size_t max_primary = (rule.subfields + 6U) / 7U;
      std::size_t primary = 0;
      for (;;) {
        if (primary >= n) {
          *error = Error::kItemTruncated;
          *need = primary + 1;
          return 0;
        }
        if (!(p[primary++] & 1U)) break;
        if (primary >= max_primary) {
          *error = Error::kUndefinedItem;
          return 0;
        }
      }
      std::size_t len = primary;
      for (std::size_t i = 0; i < primary; ++i) {
        for (int bit = 0; bit < 7; ++bit) {
          if (!(p[i] & (0x80U >> bit))) continue;
          const std::size_t sub = i * 7 + static_cast<std::size_t>(bit);
          if (sub >= rule.subfields) {
            *error = Error::kUndefinedItem;
            return 0;
          }
          std::size_t sub_need = 0;
          const std::size_t sub_len = ItemLength(rule.sub[sub], p + len, n - len, error, &sub_need);
          if (sub_len == 0) {
            *need = len + sub_need;
            return 0;
          }
          len += sub_len;
        }
      }
      return len;
    }
  }
  *error = Error::kUndefinedItem;
  return 0;
}

}  // namespace detail

namespace {

using detail::ItemRule;
using detail::Rule;
using detail::Uap;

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

constexpr double kTodLsb = 1.0 / 128.0;                    // s
constexpr double kRhoLsb = kMetresPerNm / 256.0;           // m (1/256 NM)
constexpr double kAngle16Lsb = 360.0 / 65536.0;            // deg
constexpr double kSpeedLsb = kMetresPerNm / 16384.0;       // m/s (2^-14 NM/s)
constexpr double kLat23Lsb = 180.0 / 8388608.0;            // deg (180/2^23)
constexpr double kLat25Lsb = 180.0 / 33554432.0;           // deg (180/2^25)
constexpr double kLat30Lsb = 180.0 / 1073741824.0;         // deg (180/2^30)

Mode3A Mode3AWithBits(const std::uint8_t* q) {
  Mode3A m;
  m.code = static_cast<std::uint16_t>(U16(q) & 0x0FFFU);
  m.not_validated = (q[0] & 0x80U) != 0;
  m.garbled = (q[0] & 0x40U) != 0;
  m.smoothed = (q[0] & 0x20U) != 0;
  return m;
}

// ----------------------------------------------------------- per category

void Item048(int frn, const std::uint8_t* q, std::size_t len, Cat048Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;                  // I048/010
    case 2: r->time_of_day_s = U24(q) * kTodLsb; break;                 // I048/140
    case 3: {                                                           // I048/020
      Cat048Descriptor d;
      d.typ = static_cast<std::uint8_t>(q[0] >> 5);
      d.sim = (q[0] & 0x10U) != 0;
      d.rdp = (q[0] & 0x08U) != 0;
      d.spi = (q[0] & 0x04U) != 0;
      d.rab = (q[0] & 0x02U) != 0;
      if (len >= 2) {
        d.has_second_octet = true;
        d.tst = (q[1] & 0x80U) != 0;
        d.err = (q[1] & 0x40U) != 0;
        d.xpp = (q[1] & 0x20U) != 0;
        d.me = (q[1] & 0x10U) != 0;
        d.mi = (q[1] & 0x08U) != 0;
        d.foefri = static_cast<std::uint8_t>((q[1] >> 1) & 3U);
      }
      r->descriptor = d;
      break;
    }
    case 4:                                                             // I048/040
      r->range_m = U16(q) * kRhoLsb;
      r->azimuth_deg = U16(q + 2) * kAngle16Lsb;
      break;
    case 5: r->mode_3a = Mode3AWithBits(q); break;                      // I048/070
    case 6:                                                             // I048/090
      r->flight_level = Signed(U16(q), 14) * 0.25;
      r->flight_level_not_validated = (q[0] & 0x80U) != 0;
      r->flight_level_garbled = (q[0] & 0x40U) != 0;
      break;
    case 8: r->aircraft_address = U24(q); break;                        // I048/220
    case 11: r->track_number = static_cast<std::uint16_t>(U16(q) & 0x0FFFU); break;  // I048/161
    case 13:                                                            // I048/200
      r->ground_speed_mps = U16(q) * kSpeedLsb;
      r->heading_deg = U16(q + 2) * kAngle16Lsb;
      break;
    default: break;
  }
}

void Item034(int frn, const std::uint8_t* q, std::size_t /*len*/, Cat034Message* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;       // I034/010
    case 2: r->message_type = q[0]; break;                   // I034/000
    case 3: r->time_of_day_s = U24(q) * kTodLsb; break;      // I034/030
    case 4: r->sector_deg = q[0] * (360.0 / 256.0); break;   // I034/020
    case 5: r->antenna_period_s = U16(q) * kTodLsb; break;   // I034/041
    case 6: {                                                // I034/050 (length already checked)
      Cat034Status s;
      const std::uint8_t presence = q[0];
      std::size_t pos = 1;
      if (presence & 0x80U) {
        const std::uint8_t c = q[pos++];
        s.nogo = (c & 0x80U) != 0;
        s.rdpc = (c & 0x40U) != 0;
        s.rdpr = (c & 0x20U) != 0;
        s.ovl_rdp = (c & 0x10U) != 0;
        s.ovl_xmt = (c & 0x08U) != 0;
        s.msc = (c & 0x04U) != 0;
        s.tsv = (c & 0x02U) != 0;
      }
      if (presence & 0x10U) s.psr = q[pos++];
      if (presence & 0x08U) s.ssr = q[pos++];
      if (presence & 0x04U) s.mds = static_cast<std::uint16_t>(U16(q + pos));
      r->status = s;
      break;
    }
    case 11:                                                 // I034/120
      r->height_m = Signed(U16(q), 16);
      r->lat_deg = Signed(U24(q + 2), 24) * kLat23Lsb;
      r->lon_deg = Signed(U24(q + 5), 24) * kLat23Lsb;
      break;
    default: break;
  }
}

void Item062(int frn, const std::uint8_t* q, std::size_t /*len*/, Cat062Track* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;           // I062/010
    case 3: r->service_id = q[0]; break;                         // I062/015
    case 4: r->time_of_day_s = U24(q) * kTodLsb; break;          // I062/070
    case 5:                                                      // I062/105
      r->lat_deg = Signed(U32(q), 32) * kLat25Lsb;
      r->lon_deg = Signed(U32(q + 4), 32) * kLat25Lsb;
      break;
    case 6:                                                      // I062/100
      r->x_m = Signed(U24(q), 24) * 0.5;
      r->y_m = Signed(U24(q + 3), 24) * 0.5;
      break;
    case 7:                                                      // I062/185
      r->vx_mps = Signed(U16(q), 16) * 0.25;
      r->vy_mps = Signed(U16(q + 2), 16) * 0.25;
      break;
    case 9: r->mode_3a = Mode3AWithBits(q); break;               // I062/060 (bit 6 = CH)
    case 11: {                                                   // I062/380, subfield ADR first
      if (q[0] & 0x80U) {
        std::size_t primary = 1;
        while (q[primary - 1] & 1U) ++primary;  // length already checked
        r->aircraft_address = U24(q + primary);
      }
      break;
    }
    case 12: r->track_number = static_cast<std::uint16_t>(U16(q)); break;  // I062/040
    case 17: r->flight_level = Signed(U16(q), 16) * 0.25; break;           // I062/136
    default: break;
  }
}

void Item021(int frn, const std::uint8_t* q, std::size_t len, Cat021Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;                          // I021/010
    case 2: {                                                                   // I021/040
      Cat021Descriptor d;
      d.atp = static_cast<std::uint8_t>(q[0] >> 5);
      d.arc = static_cast<std::uint8_t>((q[0] >> 3) & 3U);
      d.rc = (q[0] & 0x04U) != 0;
      d.rab = (q[0] & 0x02U) != 0;
      if (len >= 2) {
        d.has_second_octet = true;
        d.dcr = (q[1] & 0x80U) != 0;
        d.gbs = (q[1] & 0x40U) != 0;
        d.sim = (q[1] & 0x20U) != 0;
        d.tst = (q[1] & 0x10U) != 0;
        d.saa = (q[1] & 0x08U) != 0;
        d.cl = static_cast<std::uint8_t>((q[1] >> 1) & 3U);
      }
      r->descriptor = d;
      break;
    }
    case 5: r->time_of_applicability_position_s = U24(q) * kTodLsb; break;     // I021/071
    case 6:                                                                     // I021/130
      if (!r->high_resolution_position) {
        r->lat_deg = Signed(U24(q), 24) * kLat23Lsb;
        r->lon_deg = Signed(U24(q + 3), 24) * kLat23Lsb;
      }
      break;
    case 7:                                                                     // I021/131
      r->lat_deg = Signed(U32(q), 32) * kLat30Lsb;
      r->lon_deg = Signed(U32(q + 4), 32) * kLat30Lsb;
      r->high_resolution_position = true;
      break;
    case 11: r->target_address = U24(q); break;                                 // I021/080
    case 12: r->time_of_reception_position_s = U24(q) * kTodLsb; break;        // I021/073
    case 16: r->geometric_height_m = Signed(U16(q), 16) * 6.25 * kMetresPerFoot; break;  // I021/140
    case 17: {                                                                  // I021/090
      Cat021Quality k;
      k.nucr_nacv = static_cast<std::uint8_t>(q[0] >> 5);
      k.nucp_nic = static_cast<std::uint8_t>((q[0] >> 1) & 0x0FU);
      if (len >= 2) {
        k.has_second_octet = true;
        k.nic_baro = static_cast<std::uint8_t>(q[1] >> 7);
        k.sil = static_cast<std::uint8_t>((q[1] >> 5) & 3U);
        k.nacp = static_cast<std::uint8_t>((q[1] >> 1) & 0x0FU);
      }
      if (len >= 3) {
        k.has_third_octet = true;
        k.sil_supplement = static_cast<std::uint8_t>((q[2] >> 5) & 1U);
        k.sda = static_cast<std::uint8_t>((q[2] >> 3) & 3U);
        k.gva = static_cast<std::uint8_t>((q[2] >> 1) & 3U);
      }
      r->quality = k;
      break;
    }
    case 18:                                                                    // I021/210
      r->mops = Cat021Mops{(q[0] & 0x40U) != 0, static_cast<std::uint8_t>((q[0] >> 3) & 7U),
                           static_cast<std::uint8_t>(q[0] & 7U)};
      break;
    case 19: r->mode_3a = Mode3A{static_cast<std::uint16_t>(U16(q) & 0x0FFFU), false, false, false}; break;  // I021/070
    case 21: r->flight_level = Signed(U16(q), 16) * 0.25; break;                // I021/145
    case 24:                                                                    // I021/155
      r->barometric_vertical_rate_mps = Signed(U16(q), 15) * 6.25 * kMetresPerFoot / 60.0;
      break;
    case 26:                                                                    // I021/160
      r->ground_speed_range_exceeded = (q[0] & 0x80U) != 0;
      r->ground_speed_mps = (U16(q) & 0x7FFFU) * kSpeedLsb;
      r->track_angle_deg = U16(q + 2) * kAngle16Lsb;
      break;
    default: break;
  }
}

void Item063(int frn, const std::uint8_t* q, std::size_t len, Cat063Status* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;         // I063/010
    case 2: r->service_id = q[0]; break;                       // I063/015
    case 3: r->time_of_day_s = U24(q) * kTodLsb; break;        // I063/030
    case 4: r->sensor = DataSource{q[0], q[1]}; break;         // I063/050
    case 5: {                                                  // I063/060
      Cat063Config c;
      c.con = static_cast<std::uint8_t>(q[0] >> 6);
      c.psr = (q[0] & 0x20U) != 0;
      c.ssr = (q[0] & 0x10U) != 0;
      c.mds = (q[0] & 0x08U) != 0;
      c.ads = (q[0] & 0x04U) != 0;
      c.mlt = (q[0] & 0x02U) != 0;
      if (len >= 2) {
        c.has_second_octet = true;
        c.ops = (q[1] & 0x80U) != 0;
        c.odp = (q[1] & 0x40U) != 0;
        c.oxt = (q[1] & 0x20U) != 0;
        c.msc = (q[1] & 0x10U) != 0;
        c.tsv = (q[1] & 0x08U) != 0;
        c.npw = (q[1] & 0x04U) != 0;
      }
      r->config = c;
      break;
    }
    case 6: r->time_bias_s = Signed(U16(q), 16) * 1e-3; break;                       // I063/070
    case 7:                                                                          // I063/080
      r->range_gain = Signed(U16(q), 16) * 1e-5;
      r->range_bias_m = Signed(U16(q + 2), 16) * (kMetresPerNm / 128.0);
      break;
    case 8: r->azimuth_bias_deg = Signed(U16(q), 16) * kAngle16Lsb; break;           // I063/081
    default: break;
  }
}

std::string ItemName(const Uap& uap, int frn) {
  std::string s = "I0" + std::to_string(uap.category) + "/";
  if (frn >= 1 && frn <= uap.frns && uap.entries[frn - 1].name[0] != '\0') {
    s += uap.entries[frn - 1].name;
  } else {
    s += "FRN" + std::to_string(frn);
  }
  return s;
}

/// Where a record went wrong; the message is composed off the hot path.
struct Fault {
  Error error = Error::kCount;
  int frn = 0;
  std::size_t need = 0;
  std::size_t left = 0;
  bool absent = false;  // the FRN itself is undefined (not a subfield)
};

[[gnu::cold]] [[gnu::noinline]] std::string Describe(const Uap& uap, const Fault& f) {
  switch (f.error) {
    case Error::kFspecTruncated: return "FSPEC runs past the block (" + std::to_string(f.left) + " bytes left)";
    case Error::kFspecTooLong:
      return "FSPEC longer than the UAP (" + std::to_string((uap.frns + 6) / 7) + " octets)";
    case Error::kItemTruncated:
      return ItemName(uap, f.frn) + " needs " + std::to_string(f.need) + " bytes, " + std::to_string(f.left) +
             " left";
    case Error::kBadExplicitLength: return ItemName(uap, f.frn) + " has length octet 0";
    case Error::kUndefinedItem:
      if (f.frn == 0) return "empty FSPEC (no item)";
      if (f.frn > uap.frns) return "FSPEC bit of FRN " + std::to_string(f.frn) + " beyond the UAP";
      return f.absent ? "FSPEC bit of undefined FRN " + std::to_string(f.frn)
                      : ItemName(uap, f.frn) + " marks an undefined subfield";
    default: break;
  }
  return ToString(f.error);
}

/// Walks the FSPEC and the items of one record, calling on_item(frn, ptr, len)
/// for every present item. Returns false on a malformed record (*fault set).
template <class OnItem>
bool WalkRecord(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                OnItem&& on_item) {
  const std::size_t max_fspec = (static_cast<std::size_t>(uap.frns) + 6U) / 7U;
  std::size_t fspec = 0;
  for (;;) {
    if (fspec >= n) [[unlikely]] {
      fault->error = Error::kFspecTruncated;
      fault->left = n;
      return false;
    }
    if (!(p[fspec++] & 1U)) break;
    if (fspec >= max_fspec) [[unlikely]] {
      fault->error = Error::kFspecTooLong;
      return false;
    }
  }
  if (fspec == 1 && p[0] == 0) [[unlikely]] {
    fault->error = Error::kUndefinedItem;
    fault->frn = 0;
    return false;
  }
  std::size_t pos = fspec;
  for (std::size_t i = 0; i < fspec; ++i) {
    unsigned bits = p[i] & 0xFEU;
    while (bits != 0) {
      const int bit = __builtin_clz(bits) - 24;  // 0 = most significant
      bits &= ~(0x80U >> bit);
      const int frn = static_cast<int>(i) * 7 + bit + 1;
      if (frn > uap.frns) [[unlikely]] {
        fault->error = Error::kUndefinedItem;
        fault->frn = frn;
        return false;
      }
      const ItemRule& rule = uap.entries[frn - 1].rule;
      std::size_t len;
      if (rule.rule == Rule::kFixed) [[likely]] {
        len = rule.size;
        if (len > n - pos) [[unlikely]] {
          fault->error = Error::kItemTruncated;
          fault->frn = frn;
          fault->need = len;
          fault->left = n - pos;
          return false;
        }
      } else {
        std::size_t need = 0;
        len = detail::ItemLength(rule, p + pos, n - pos, &fault->error, &need);
        if (len == 0) [[unlikely]] {
          fault->frn = frn;
          fault->need = need;
          fault->left = n - pos;
          fault->absent = rule.rule == Rule::kAbsent;
          return false;
        }
      }
      on_item(frn, p + pos, len);
      pos += len;
    }
  }
  *used = pos;
  return true;
}

const char* CategoryName(int cat) {
  switch (cat) {
    case 21: return "CAT021";
    case 34: return "CAT034";
    case 48: return "CAT048";
    case 62: return "CAT062";
    case 63: return "CAT063";
    default: return "CAT";
  }
}

}  // namespace

bool KnownCategory(int cat) { return detail::UapOf(cat) != nullptr; }

bool DecodeRecord(Category category, std::span<const std::uint8_t> bytes, Record* out,
                  std::size_t* used, Error* error, std::string* what) {
  const int cat = static_cast<int>(category);
  const Uap* uap = detail::UapOf(cat);
  if (uap == nullptr) {
    *error = Error::kUnknownCategory;
    *what = "no UAP for category " + std::to_string(cat);
    return false;
  }
  out->category = category;
  const std::uint8_t* p = bytes.data();
  const std::size_t n = bytes.size();
  Fault fault;
  bool ok = false;
  switch (category) {
    case Category::kCat048:
      out->cat048 = Cat048Report{};
      ok = WalkRecord(*uap, p, n, used, &fault,
                      [out](int frn, const std::uint8_t* q, std::size_t len) { Item048(frn, q, len, &out->cat048); });
      break;
    case Category::kCat034:
      out->cat034 = Cat034Message{};
      ok = WalkRecord(*uap, p, n, used, &fault,
                      [out](int frn, const std::uint8_t* q, std::size_t len) { Item034(frn, q, len, &out->cat034); });
      break;
    case Category::kCat062:
      out->cat062 = Cat062Track{};
      ok = WalkRecord(*uap, p, n, used, &fault,
                      [out](int frn, const std::uint8_t* q, std::size_t len) { Item062(frn, q, len, &out->cat062); });
      break;
    case Category::kCat021:
      out->cat021 = Cat021Report{};
      ok = WalkRecord(*uap, p, n, used, &fault,
                      [out](int frn, const std::uint8_t* q, std::size_t len) { Item021(frn, q, len, &out->cat021); });
      break;
    case Category::kCat063:
      out->cat063 = Cat063Status{};
      ok = WalkRecord(*uap, p, n, used, &fault,
                      [out](int frn, const std::uint8_t* q, std::size_t len) { Item063(frn, q, len, &out->cat063); });
      break;
  }
  if (ok) [[likely]] return true;
  *error = fault.error;
  *what = Describe(*uap, fault);
  return false;
}

std::optional<double> Record::time_of_day_s() const {
  switch (category) {
    case Category::kCat048: return cat048.time_of_day_s;
    case Category::kCat034: return cat034.time_of_day_s;
    case Category::kCat062: return cat062.time_of_day_s;
    case Category::kCat021: return cat021.position_time_s();
    case Category::kCat063: return cat063.time_of_day_s;
  }
  return std::nullopt;
}

const char* ToString(Error e) {
  switch (e) {
    case Error::kBlockTooShort: return "block_too_short";
    case Error::kBlockLengthTooSmall: return "block_length_too_small";
    case Error::kBlockLengthPastEnd: return "block_length_past_end";
    case Error::kUnknownCategory: return "unknown_category";
    case Error::kFspecTruncated: return "fspec_truncated";
    case Error::kFspecTooLong: return "fspec_too_long";
    case Error::kUndefinedItem: return "undefined_item";
    case Error::kItemTruncated: return "item_truncated";
    case Error::kBadExplicitLength: return "bad_explicit_length";
    case Error::kFrameTruncated: return "frame_truncated";
    case Error::kFrameCorrupt: return "frame_corrupt";
    case Error::kCount: break;
  }
  return "unknown";
}

std::uint64_t DecodeStats::total_errors() const {
  std::uint64_t n = 0;
  for (int i = 0; i < static_cast<int>(Error::kCount); ++i) {
    if (i != static_cast<int>(Error::kUnknownCategory)) n += errors[static_cast<std::size_t>(i)];
  }
  return n;
}

// ------------------------------------------------------------ BlockDecoder

BlockDecoder::BlockDecoder(std::string name) : name_(std::move(name)) {}

void BlockDecoder::Reset(std::span<const std::uint8_t> bytes, std::uint64_t offset, double frame_time_s) {
  frame_ = bytes;
  frame_offset_ = offset;
  frame_time_s_ = frame_time_s;
  pos_ = 0;
  block_end_ = 0;
  rec_pos_ = 0;
  category_ = -1;
}

void BlockDecoder::Report(Error e, std::uint64_t offset, int category, const std::string& what) {
  ++stats_.errors[static_cast<std::size_t>(e)];
  if (!on_issue_) return;
  Issue issue;
  issue.error = e;
  issue.offset = offset;
  issue.category = category;
  issue.message = name_ + ": byte " + std::to_string(offset) + ": " + what;
  on_issue_(issue);
}

// Starts the block at pos_. false when the frame holds no further block;
// true otherwise (block_end_ == 0 when the block was stepped over).
bool BlockDecoder::StartBlock() {
  block_end_ = 0;
  if (pos_ >= frame_.size()) return false;
  const std::size_t remaining = frame_.size() - pos_;
  const std::uint64_t at = frame_offset_ + pos_;
  if (remaining < 3) {
    Report(Error::kBlockTooShort, at, -1,
           std::to_string(remaining) + " trailing byte(s) cannot hold a data block; skipped");
    pos_ = frame_.size();
    return false;
  }
  const int cat = frame_[pos_];
  const std::size_t len = U16(frame_.data() + pos_ + 1);
  if (len < 3) {
    Report(Error::kBlockLengthTooSmall, at, cat,
           "data block CAT " + std::to_string(cat) + " with LEN " + std::to_string(len) +
               " (< 3); rest of the frame (" + std::to_string(remaining) + " bytes) skipped");
    pos_ = frame_.size();
    return false;
  }
  if (len > remaining) {
    Report(Error::kBlockLengthPastEnd, at, cat,
           "data block CAT " + std::to_string(cat) + " LEN " + std::to_string(len) + " runs past the end (" +
               std::to_string(remaining) + " bytes left); skipped");
    pos_ = frame_.size();
    return false;
  }
  ++stats_.blocks;
  if (!KnownCategory(cat)) {
    ++stats_.blocks_skipped_by_category[static_cast<std::size_t>(cat)];
    ++stats_.errors[static_cast<std::size_t>(Error::kUnknownCategory)];
    if (!unknown_reported_[static_cast<std::size_t>(cat)]) {
      unknown_reported_[static_cast<std::size_t>(cat)] = true;
      if (on_issue_) {
        Issue issue;
        issue.error = Error::kUnknownCategory;
        issue.offset = at;
        issue.category = cat;
        issue.message = name_ + ": byte " + std::to_string(at) + ": data block of category " +
                        std::to_string(cat) + " not decoded here; its blocks are skipped by LEN (reported once)";
        on_issue_(issue);
      }
    }
    pos_ += len;
    return true;
  }
  if (len == 3) {
    Report(Error::kBlockLengthTooSmall, at, cat, std::string(CategoryName(cat)) + " data block holds no record");
    pos_ += len;
    return true;
  }
  category_ = cat;
  rec_pos_ = pos_ + 3;
  block_end_ = pos_ + len;
  pos_ += len;
  return true;
}

bool BlockDecoder::Next(Record* out) {
  for (;;) {
    if (block_end_ == 0 || rec_pos_ >= block_end_) {
      if (!StartBlock()) return false;
      continue;
    }
    std::size_t used = 0;
    Error error = Error::kCount;
    std::string what;
    const auto bytes = frame_.subspan(rec_pos_, block_end_ - rec_pos_);
    if (!DecodeRecord(static_cast<Category>(category_), bytes, out, &used, &error, &what)) {
      Report(error, frame_offset_ + rec_pos_, category_,
             std::string(CategoryName(category_)) + " record: " + what + "; rest of the block (" +
                 std::to_string(block_end_ - rec_pos_) + " bytes) skipped");
      rec_pos_ = block_end_;
      continue;
    }
    out->offset = frame_offset_ + rec_pos_;
    out->bytes = bytes.first(used);
    out->frame_time_s = frame_time_s_;
    out->time_s = std::numeric_limits<double>::quiet_NaN();
    rec_pos_ += used;
    ++stats_.records;
    ++stats_.records_by_category[static_cast<std::size_t>(category_)];
    return true;
  }
}

}  // namespace ssrbias::io::asterix
