// The tracker's records: CAT062 system tracks and CAT063 sensor status
// (see ssrbias/io/asterix.hpp for the editions).
#include "asterix_fields.hpp"
#include "asterix_uap.hpp"

namespace ssrbias::io::asterix::detail {
namespace {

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

Cat063Config Config063(const std::uint8_t* q, std::size_t len) {  // I063/060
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
  return c;
}

void Item063(int frn, const std::uint8_t* q, std::size_t len, Cat063Status* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;         // I063/010
    case 2: r->service_id = q[0]; break;                       // I063/015
    case 3: r->time_of_day_s = U24(q) * kTodLsb; break;        // I063/030
    case 4: r->sensor = DataSource{q[0], q[1]}; break;         // I063/050
    case 5: r->config = Config063(q, len); break;              // I063/060
    case 6: r->time_bias_s = Signed(U16(q), 16) * 1e-3; break;                       // I063/070
    case 7:                                                                          // I063/080
      r->range_gain = Signed(U16(q), 16) * 1e-5;
      r->range_bias_m = Signed(U16(q + 2), 16) * (kMetresPerNm / 128.0);
      break;
    case 8: r->azimuth_bias_deg = Signed(U16(q), 16) * kAngle16Lsb; break;           // I063/081
    default: break;
  }
}

}  // namespace

bool DecodeCat062(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat062Track* out) {
  return DecodeWith<Item062>(uap, p, n, used, fault, out);
}

bool DecodeCat063(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat063Status* out) {
  return DecodeWith<Item063>(uap, p, n, used, fault, out);
}

}  // namespace ssrbias::io::asterix::detail
