// The radar's records: CAT048 monoradar target reports and CAT034 monoradar
// service messages (see ssrbias/io/asterix.hpp for the editions).
#include "asterix_fields.hpp"
#include "asterix_uap.hpp"

namespace ssrbias::io::asterix::detail {
namespace {

Cat048Descriptor Descriptor048(const std::uint8_t* q, std::size_t len) {  // I048/020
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
  return d;
}

void Item048(int frn, const std::uint8_t* q, std::size_t len, Cat048Report* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;                  // I048/010
    case 2: r->time_of_day_s = U24(q) * kTodLsb; break;                 // I048/140
    case 3: r->descriptor = Descriptor048(q, len); break;               // I048/020
    case 4: ReadPolar(q, kRhoLsb, r); break;                          // I048/040
    case 5: r->mode_3a = Mode3AWithBits(q); break;                      // I048/070
    case 6: ReadModeC(q, r); break;                                   // I048/090
    case 8: r->aircraft_address = U24(q); break;                        // I048/220
    case 11: r->track_number = static_cast<std::uint16_t>(U16(q) & 0x0FFFU); break;  // I048/161
    case 13:                                                            // I048/200
      r->ground_speed_mps = U16(q) * kSpeedLsb;
      r->heading_deg = U16(q + 2) * kAngle16Lsb;
      break;
    default: break;
  }
}

Cat034Status Status034(const std::uint8_t* q) {  // I034/050 (length already checked)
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
  return s;
}

void Item034(int frn, const std::uint8_t* q, std::size_t /*len*/, Cat034Message* r) {
  switch (frn) {
    case 1: r->source = DataSource{q[0], q[1]}; break;       // I034/010
    case 2: r->message_type = q[0]; break;                   // I034/000
    case 3: r->time_of_day_s = U24(q) * kTodLsb; break;      // I034/030
    case 4: r->sector_deg = q[0] * (360.0 / 256.0); break;   // I034/020
    case 5: r->antenna_period_s = U16(q) * kTodLsb; break;   // I034/041
    case 6: r->status = Status034(q); break;                 // I034/050
    case 11:                                                 // I034/120
      r->height_m = Signed(U16(q), 16);
      r->lat_deg = Signed(U24(q + 2), 24) * kLat23Lsb;
      r->lon_deg = Signed(U24(q + 5), 24) * kLat23Lsb;
      break;
    default: break;
  }
}

}  // namespace

bool DecodeCat048(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat048Report* out) {
  return DecodeWith<Item048>(uap, p, n, used, fault, out);
}

bool DecodeCat034(const Uap& uap, const std::uint8_t* p, std::size_t n, std::size_t* used, Fault* fault,
                  Cat034Message* out) {
  return DecodeWith<Item034>(uap, p, n, used, fault, out);
}

}  // namespace ssrbias::io::asterix::detail
