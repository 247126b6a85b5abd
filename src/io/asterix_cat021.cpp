// CAT021 ADS-B target reports (see ssrbias/io/asterix.hpp for the edition).
#include "asterix_fields.hpp"
#include "asterix_uap.hpp"

namespace ssrbias::io::asterix::detail {
namespace {

Cat021Descriptor Descriptor021(const std::uint8_t* q, std::size_t len) {  // I021/040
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
  return d;
}

Cat021Quality Quality021(const std::uint8_t* q, std::size_t len) {  // I021/090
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
  return k;
}

void Item021(int frn, const std::uint8_t* q, std::size_t len, Cat021Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;                          // I021/010
    case 2: r->descriptor = Descriptor021(q, len); break;                       // I021/040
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
    case 17: r->quality = Quality021(q, len); break;                            // I021/090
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

}  // namespace

bool DecodeCat021(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat021Report* out) {
  return DecodeWith<Item021>(uap, p, n, used, fault, out);
}

}  // namespace ssrbias::io::asterix::detail
