// ASTERIX encoders (see ssrbias/io/asterix_encode.hpp).
#include "ssrbias/io/asterix_encode.hpp"

#include "asterix_fields.hpp"
#include "asterix_record_builder.hpp"

#include <array>
#include <cmath>

namespace ssrbias::io::asterix {
namespace {

using detail::kAngle16Lsb;
using detail::kLat23Lsb;
using detail::kLat25Lsb;
using detail::kLat30Lsb;
using detail::kRhoLsb;
using detail::kSpeedLsb;
using detail::kTodLsb;
using detail::Angle16;
using detail::Fail;
using detail::Mode3ABits;
using detail::PutModeC;
using detail::PutPolar;
using detail::Quantise;
using detail::RecordBuilder;

/// A signed 16-bit item `frn`: value/lsb, nearest, in [-32768, 32767];
/// `fault` is the error otherwise.
bool PutSigned16(RecordBuilder* b, int frn, double value, double lsb, std::string* error, const char* fault) {
  std::int64_t raw = 0;
  if (!Quantise(value, lsb, -32768, 32767, &raw)) return Fail(error, fault);
  b->Item(frn);
  b->U16(static_cast<std::uint32_t>(raw) & 0xFFFFU);
  return true;
}

bool TimeOfDay(double t, std::uint32_t* raw) {
  std::int64_t v = 0;
  if (!Quantise(t, kTodLsb, 0, static_cast<std::int64_t>(kSecondsPerDay * 128.0) - 1, &v)) return false;
  *raw = static_cast<std::uint32_t>(v);
  return true;
}

void PutU16(std::uint32_t v, std::vector<std::uint8_t>* out) {
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}
void PutLe16(std::uint32_t v, std::vector<std::uint8_t>* out) {
  out->push_back(static_cast<std::uint8_t>(v));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
}
void PutLe32(std::uint32_t v, std::vector<std::uint8_t>* out) {
  PutLe16(v & 0xFFFFU, out);
  PutLe16(v >> 16, out);
}

/// Ethernet + IPv4 + UDP headers and payload, 127.0.0.1 → 127.0.0.1:port.
std::vector<std::uint8_t> UdpFrame(std::span<const std::uint8_t> payload, std::uint16_t port) {
  std::vector<std::uint8_t> f(42 + payload.size(), 0);
  auto put16 = [&f](std::size_t at, std::uint32_t v) {
    f[at] = static_cast<std::uint8_t>(v >> 8);
    f[at + 1] = static_cast<std::uint8_t>(v);
  };
  f[0] = 0x02;  // locally administered MAC addresses
  f[5] = 0x01;
  f[6] = 0x02;
  f[11] = 0x02;
  put16(12, 0x0800);  // IPv4
  constexpr std::size_t ip = 14;
  f[ip] = 0x45;
  put16(ip + 2, static_cast<std::uint32_t>(20 + 8 + payload.size()));
  put16(ip + 6, 0x4000);  // don't fragment
  f[ip + 8] = 64;         // TTL
  f[ip + 9] = 17;         // UDP
  put16(ip + 12, 0x7F00);
  put16(ip + 14, 0x0001);  // 127.0.0.1
  put16(ip + 16, 0x7F00);
  put16(ip + 18, 0x0001);
  std::uint32_t sum = 0;
  for (std::size_t i = ip; i < ip + 20; i += 2) sum += (std::uint32_t{f[i]} << 8) | f[i + 1];
  while (sum >> 16) sum = (sum & 0xFFFFU) + (sum >> 16);
  put16(ip + 10, ~sum & 0xFFFFU);
  constexpr std::size_t udp = ip + 20;
  put16(udp, port);
  put16(udp + 2, port);
  put16(udp + 4, static_cast<std::uint32_t>(8 + payload.size()));
  // UDP checksum 0: optional over IPv4.
  for (std::size_t i = 0; i < payload.size(); ++i) f[udp + 8 + i] = payload[i];
  return f;
}

}  // namespace

bool EncodeCat048(const Cat048Report& r, std::vector<std::uint8_t>* out, std::string* error) {
  RecordBuilder b;
  if (r.source) {  // I048/010
    b.Item(1);
    b.Byte(r.source->sac);
    b.Byte(r.source->sic);
  }
  if (r.time_of_day_s) {  // I048/140
    std::uint32_t raw = 0;
    if (!TimeOfDay(*r.time_of_day_s, &raw)) return Fail(error, "I048/140: time of day outside [0, 86400) s");
    b.Item(2);
    b.U24(raw);
  }
  if (r.descriptor) {  // I048/020
    const Cat048Descriptor& d = *r.descriptor;
    if (d.typ > 7 || d.foefri > 3) return Fail(error, "I048/020: TYP > 7 or FOE/FRI > 3");
    b.Item(3);
    b.Byte((std::uint32_t{d.typ} << 5) | (d.sim ? 0x10U : 0U) | (d.rdp ? 0x08U : 0U) | (d.spi ? 0x04U : 0U) |
           (d.rab ? 0x02U : 0U) | (d.has_second_octet ? 1U : 0U));
    if (d.has_second_octet) {
      b.Byte((d.tst ? 0x80U : 0U) | (d.err ? 0x40U : 0U) | (d.xpp ? 0x20U : 0U) | (d.me ? 0x10U : 0U) |
             (d.mi ? 0x08U : 0U) | (std::uint32_t{d.foefri} << 1));
    }
  }
  if ((r.range_m || r.azimuth_deg) && !PutPolar(&b, 4, r.range_m, r.azimuth_deg, kRhoLsb, "I048/040", error)) {
    return false;
  }
  if (r.mode_3a) {  // I048/070
    if (r.mode_3a->code > 07777) return Fail(error, "I048/070: Mode 3/A code beyond 7777 octal");
    b.Item(5);
    b.U16(Mode3ABits(*r.mode_3a));
  }
  if (r.flight_level &&
      !PutModeC(&b, 6, *r.flight_level, r.flight_level_not_validated, r.flight_level_garbled, "I048/090", error)) {
    return false;
  }
  if (r.aircraft_address) {  // I048/220
    if (*r.aircraft_address > 0xFFFFFFU) return Fail(error, "I048/220: address beyond 24 bits");
    b.Item(8);
    b.U24(*r.aircraft_address);
  }
  if (r.track_number) {  // I048/161
    if (*r.track_number > 0x0FFFU) return Fail(error, "I048/161: track number beyond 12 bits");
    b.Item(11);
    b.U16(*r.track_number);
  }
  if (r.ground_speed_mps || r.heading_deg) {  // I048/200
    if (!r.ground_speed_mps || !r.heading_deg) return Fail(error, "I048/200: speed and heading go together");
    std::int64_t gs = 0;
    std::uint32_t hdg = 0;
    if (!Quantise(*r.ground_speed_mps, kSpeedLsb, 0, 65535, &gs)) {
      return Fail(error, "I048/200: ground speed outside [0, 4) NM/s");
    }
    if (!Angle16(*r.heading_deg, &hdg)) return Fail(error, "I048/200: heading not finite");
    b.Item(13);
    b.U16(static_cast<std::uint32_t>(gs));
    b.U16(hdg);
  }
  b.AppendTo(out);
  return true;
}

bool EncodeCat062(const Cat062Track& t, std::vector<std::uint8_t>* out, std::string* error) {
  RecordBuilder b;
  if (t.source) {  // I062/010
    b.Item(1);
    b.Byte(t.source->sac);
    b.Byte(t.source->sic);
  }
  if (t.service_id) {  // I062/015
    b.Item(3);
    b.Byte(*t.service_id);
  }
  if (t.time_of_day_s) {  // I062/070
    std::uint32_t raw = 0;
    if (!TimeOfDay(*t.time_of_day_s, &raw)) return Fail(error, "I062/070: time of day outside [0, 86400) s");
    b.Item(4);
    b.U24(raw);
  }
  if (t.lat_deg || t.lon_deg) {  // I062/105, 180/2^25 °
    if (!t.lat_deg || !t.lon_deg) return Fail(error, "I062/105: latitude and longitude go together");
    std::int64_t lat = 0, lon = 0;
    if (!Quantise(*t.lat_deg, kLat25Lsb, -(std::int64_t{1} << 31), (std::int64_t{1} << 31) - 1, &lat) ||
        !Quantise(*t.lon_deg, kLat25Lsb, -(std::int64_t{1} << 31), (std::int64_t{1} << 31) - 1, &lon)) {
      return Fail(error, "I062/105: position not finite");
    }
    b.Item(5);
    const auto la = static_cast<std::uint32_t>(lat), lo = static_cast<std::uint32_t>(lon);
    b.U16(la >> 16); b.U16(la);
    b.U16(lo >> 16); b.U16(lo);
  }
  if (t.x_m || t.y_m) {  // I062/100, 0.5 m
    if (!t.x_m || !t.y_m) return Fail(error, "I062/100: x and y go together");
    std::int64_t x = 0, y = 0;
    if (!Quantise(*t.x_m, 0.5, -(1 << 23), (1 << 23) - 1, &x) || !Quantise(*t.y_m, 0.5, -(1 << 23), (1 << 23) - 1, &y)) {
      return Fail(error, "I062/100: position outside ±4194 km");
    }
    b.Item(6);
    b.U24(static_cast<std::uint32_t>(x) & 0xFFFFFFU);
    b.U24(static_cast<std::uint32_t>(y) & 0xFFFFFFU);
  }
  if (t.vx_mps || t.vy_mps) {  // I062/185, 0.25 m/s
    if (!t.vx_mps || !t.vy_mps) return Fail(error, "I062/185: vx and vy go together");
    std::int64_t vx = 0, vy = 0;
    if (!Quantise(*t.vx_mps, 0.25, -32768, 32767, &vx) || !Quantise(*t.vy_mps, 0.25, -32768, 32767, &vy)) {
      return Fail(error, "I062/185: velocity outside ±8192 m/s");
    }
    b.Item(7);
    b.U16(static_cast<std::uint32_t>(vx) & 0xFFFFU);
    b.U16(static_cast<std::uint32_t>(vy) & 0xFFFFU);
  }
  if (t.mode_3a) {  // I062/060
    if (t.mode_3a->code > 07777) return Fail(error, "I062/060: Mode 3/A code beyond 7777 octal");
    b.Item(9);
    b.U16(Mode3ABits(*t.mode_3a));
  }
  if (t.aircraft_address) {  // I062/380: primary subfield with ADR only
    if (*t.aircraft_address > 0xFFFFFFU) return Fail(error, "I062/380: address beyond 24 bits");
    b.Item(11);
    b.Byte(0x80U);
    b.U24(*t.aircraft_address);
  }
  if (t.track_number) {  // I062/040
    b.Item(12);
    b.U16(*t.track_number);
  }
  b.Item(13);  // I062/080: confirmed, multisensor, no extension
  b.Byte(0x00U);
  if (t.flight_level && !PutSigned16(&b, 17, *t.flight_level, 0.25, error, "I062/136: flight level out of range")) {
    return false;
  }
  b.AppendTo(out);
  return true;
}

namespace {

void PutDescriptor021(const Cat021Descriptor& d, RecordBuilder* b) {  // I021/040
  b->Item(2);
  b->Byte((std::uint32_t{d.atp} << 5) | (std::uint32_t{d.arc} << 3) | (d.rc ? 0x04U : 0U) | (d.rab ? 0x02U : 0U) |
          (d.has_second_octet ? 1U : 0U));
  if (d.has_second_octet) {
    b->Byte((d.dcr ? 0x80U : 0U) | (d.gbs ? 0x40U : 0U) | (d.sim ? 0x20U : 0U) | (d.tst ? 0x10U : 0U) |
            (d.saa ? 0x08U : 0U) | (std::uint32_t{d.cl} << 1));
  }
}

/// I021/131 (180/2^30 °) or, without high_resolution_position, I021/130
/// (180/2^23 °).
bool PutPosition021(const Cat021Report& r, RecordBuilder* b, std::string* error) {
  if (!r.lat_deg || !r.lon_deg) return Fail(error, "I021/130: latitude and longitude go together");
  if (!(std::abs(*r.lat_deg) <= 90.0) || !(*r.lon_deg >= -180.0 && *r.lon_deg < 180.0)) {
    return Fail(error, "I021/130: latitude outside [-90, 90] or longitude outside [-180, 180)");
  }
  const int bits = r.high_resolution_position ? 32 : 24;
  const double lsb = r.high_resolution_position ? kLat30Lsb : kLat23Lsb;
  const std::int64_t lo = -(std::int64_t{1} << (bits - 1)), hi = (std::int64_t{1} << (bits - 1)) - 1;
  std::int64_t lat = 0, lon = 0;
  // A longitude just below 180° that rounds to +180° is written as −180°.
  const double lon_deg = std::nearbyint(*r.lon_deg / lsb) > static_cast<double>(hi) ? *r.lon_deg - 360.0 : *r.lon_deg;
  if (!Quantise(*r.lat_deg, lsb, lo, hi, &lat) || !Quantise(lon_deg, lsb, lo, hi, &lon)) {
    return Fail(error, "I021/130: position does not fit");
  }
  const auto la = static_cast<std::uint32_t>(lat), ln = static_cast<std::uint32_t>(lon);
  if (r.high_resolution_position) {
    b->Item(7);
    b->U16(la >> 16); b->U16(la);
    b->U16(ln >> 16); b->U16(ln);
  } else {
    b->Item(6);
    b->U24(la & 0xFFFFFFU);
    b->U24(ln & 0xFFFFFFU);
  }
  return true;
}

bool PutQuality021(const Cat021Quality& k, RecordBuilder* b, std::string* error) {  // I021/090
  if (k.nucr_nacv > 7 || k.nucp_nic > 15 || k.nic_baro > 1 || k.sil > 3 || k.nacp > 15 || k.sil_supplement > 1 ||
      k.sda > 3 || k.gva > 3 || (k.has_third_octet && !k.has_second_octet)) {
    return Fail(error, "I021/090: a quality indicator beyond its bits (or a third octet without the second)");
  }
  b->Item(17);
  b->Byte((std::uint32_t{k.nucr_nacv} << 5) | (std::uint32_t{k.nucp_nic} << 1) | (k.has_second_octet ? 1U : 0U));
  if (k.has_second_octet) {
    b->Byte((std::uint32_t{k.nic_baro} << 7) | (std::uint32_t{k.sil} << 5) | (std::uint32_t{k.nacp} << 1) |
            (k.has_third_octet ? 1U : 0U));
  }
  if (k.has_third_octet) {
    b->Byte((std::uint32_t{k.sil_supplement} << 5) | (std::uint32_t{k.sda} << 3) | (std::uint32_t{k.gva} << 1));
  }
  return true;
}

bool PutGroundVector021(const Cat021Report& r, RecordBuilder* b, std::string* error) {  // I021/160
  if (!r.ground_speed_mps || !r.track_angle_deg) return Fail(error, "I021/160: speed and track angle go together");
  std::int64_t gs = 0;
  std::uint32_t ta = 0;
  if (!Quantise(*r.ground_speed_mps, kSpeedLsb, 0, 32767, &gs)) {
    return Fail(error, "I021/160: ground speed outside [0, 2) NM/s");
  }
  if (!Angle16(*r.track_angle_deg, &ta)) return Fail(error, "I021/160: track angle not finite");
  b->Item(26);
  b->U16((r.ground_speed_range_exceeded ? 0x8000U : 0U) | static_cast<std::uint32_t>(gs));
  b->U16(ta);
  return true;
}

}  // namespace

bool EncodeCat021(const Cat021Report& r, std::vector<std::uint8_t>* out, std::string* error) {
  RecordBuilder b;
  if (r.source) {  // I021/010
    b.Item(1);
    b.Byte(r.source->sac);
    b.Byte(r.source->sic);
  }
  if (r.descriptor) {  // I021/040
    const Cat021Descriptor& d = *r.descriptor;
    if (d.atp > 7 || d.arc > 3 || d.cl > 3) return Fail(error, "I021/040: ATP > 7, ARC > 3 or CL > 3");
    PutDescriptor021(d, &b);
  }
  if (r.time_of_applicability_position_s) {  // I021/071
    std::uint32_t raw = 0;
    if (!TimeOfDay(*r.time_of_applicability_position_s, &raw)) {
      return Fail(error, "I021/071: time of day outside [0, 86400) s");
    }
    b.Item(5);
    b.U24(raw);
  }
  if ((r.lat_deg || r.lon_deg) && !PutPosition021(r, &b, error)) return false;  // I021/130, /131
  if (r.target_address) {  // I021/080
    if (*r.target_address > 0xFFFFFFU) return Fail(error, "I021/080: address beyond 24 bits");
    b.Item(11);
    b.U24(*r.target_address);
  }
  if (r.time_of_reception_position_s) {  // I021/073
    std::uint32_t raw = 0;
    if (!TimeOfDay(*r.time_of_reception_position_s, &raw)) {
      return Fail(error, "I021/073: time of day outside [0, 86400) s");
    }
    b.Item(12);
    b.U24(raw);
  }
  if (r.geometric_height_m && !PutSigned16(&b, 16, *r.geometric_height_m, 6.25 * kMetresPerFoot, error,
                                           "I021/140: geometric height outside ±204800 ft")) {  // 6.25 ft
    return false;
  }
  if (r.quality && !PutQuality021(*r.quality, &b, error)) return false;  // I021/090
  if (r.mops) {  // I021/210
    if (r.mops->vn > 7 || r.mops->ltt > 7) return Fail(error, "I021/210: VN or LTT > 7");
    b.Item(18);
    b.Byte((r.mops->vns ? 0x40U : 0U) | (std::uint32_t{r.mops->vn} << 3) | r.mops->ltt);
  }
  if (r.mode_3a) {  // I021/070 (no validity bits in CAT021)
    if (r.mode_3a->code > 07777) return Fail(error, "I021/070: Mode 3/A code beyond 7777 octal");
    b.Item(19);
    b.U16(r.mode_3a->code);
  }
  if (r.flight_level && !PutSigned16(&b, 21, *r.flight_level, 0.25, error, "I021/145: flight level out of range")) {
    return false;
  }
  if (r.barometric_vertical_rate_mps) {  // I021/155, 6.25 ft/min, 15-bit signed
    std::int64_t v = 0;
    if (!Quantise(*r.barometric_vertical_rate_mps, 6.25 * kMetresPerFoot / 60.0, -16384, 16383, &v)) {
      return Fail(error, "I021/155: vertical rate outside ±102400 ft/min");
    }
    b.Item(24);
    b.U16(static_cast<std::uint32_t>(v) & 0x7FFFU);
  }
  if ((r.ground_speed_mps || r.track_angle_deg) && !PutGroundVector021(r, &b, error)) return false;  // I021/160
  b.AppendTo(out);
  return true;
}

bool EncodeCat063(const Cat063Status& s, std::vector<std::uint8_t>* out, std::string* error) {
  RecordBuilder b;
  if (s.source) {  // I063/010
    b.Item(1);
    b.Byte(s.source->sac);
    b.Byte(s.source->sic);
  }
  if (s.service_id) {  // I063/015
    b.Item(2);
    b.Byte(*s.service_id);
  }
  if (s.time_of_day_s) {  // I063/030
    std::uint32_t raw = 0;
    if (!TimeOfDay(*s.time_of_day_s, &raw)) return Fail(error, "I063/030: time of day outside [0, 86400) s");
    b.Item(3);
    b.U24(raw);
  }
  if (s.sensor) {  // I063/050
    b.Item(4);
    b.Byte(s.sensor->sac);
    b.Byte(s.sensor->sic);
  }
  if (s.config) {  // I063/060
    const Cat063Config& c = *s.config;
    if (c.con > 3) return Fail(error, "I063/060: CON > 3");
    b.Item(5);
    b.Byte((std::uint32_t{c.con} << 6) | (c.psr ? 0x20U : 0U) | (c.ssr ? 0x10U : 0U) | (c.mds ? 0x08U : 0U) |
           (c.ads ? 0x04U : 0U) | (c.mlt ? 0x02U : 0U) | (c.has_second_octet ? 1U : 0U));
    if (c.has_second_octet) {
      b.Byte((c.ops ? 0x80U : 0U) | (c.odp ? 0x40U : 0U) | (c.oxt ? 0x20U : 0U) | (c.msc ? 0x10U : 0U) |
             (c.tsv ? 0x08U : 0U) | (c.npw ? 0x04U : 0U));
    }
  }
  if (s.time_bias_s && !PutSigned16(&b, 6, *s.time_bias_s, 1e-3, error,
                                    "I063/070: time stamping bias outside ±32.767 s")) {  // t_m = t + Δt, ms
    return false;
  }
  if (s.range_gain || s.range_bias_m) {  // I063/080: R_m = (1 + SRG)·R + SRB
    if (!s.range_gain || !s.range_bias_m) return Fail(error, "I063/080: range gain and range bias go together");
    std::int64_t srg = 0;
    std::int64_t srb = 0;
    if (!Quantise(*s.range_gain, 1e-5, -32768, 32767, &srg)) {
      return Fail(error, "I063/080: range gain outside ±0.32767");
    }
    if (!Quantise(*s.range_bias_m, kMetresPerNm / 128.0, -32768, 32767, &srb)) {
      return Fail(error, "I063/080: range bias outside ±256 NM");
    }
    b.Item(7);
    b.U16(static_cast<std::uint32_t>(srg) & 0xFFFFU);
    b.U16(static_cast<std::uint32_t>(srb) & 0xFFFFU);
  }
  if (s.azimuth_bias_deg && !PutSigned16(&b, 8, *s.azimuth_bias_deg, kAngle16Lsb, error,
                                         "I063/081: azimuth bias outside ±180°")) {  // θ_m = θ + Δθ
    return false;
  }
  b.AppendTo(out);
  return true;
}

bool AppendDataBlock(int category, std::span<const std::uint8_t> records, std::vector<std::uint8_t>* out) {
  const std::size_t len = records.size() + 3;
  if (len > 0xFFFFU || category < 0 || category > 255) return false;
  out->push_back(static_cast<std::uint8_t>(category));
  PutU16(static_cast<std::uint32_t>(len), out);
  out->insert(out->end(), records.begin(), records.end());
  return true;
}

void AppendPcapHeader(std::vector<std::uint8_t>* out) {
  PutLe32(0xA1B2C3D4U, out);
  PutLe16(2, out);
  PutLe16(4, out);
  PutLe32(0, out);       // thiszone
  PutLe32(0, out);       // sigfigs
  PutLe32(65535, out);   // snaplen
  PutLe32(1, out);       // LINKTYPE_ETHERNET
}

void AppendPcapUdp(double time_s, std::span<const std::uint8_t> payload, std::vector<std::uint8_t>* out,
                   std::uint16_t port) {
  const std::vector<std::uint8_t> frame = UdpFrame(payload, port);
  const double whole = std::floor(time_s);
  auto usec = static_cast<std::uint32_t>(std::nearbyint((time_s - whole) * 1e6));
  auto sec = static_cast<std::uint32_t>(whole);
  if (usec >= 1000000U) {
    usec -= 1000000U;
    ++sec;
  }
  PutLe32(sec, out);
  PutLe32(usec, out);
  PutLe32(static_cast<std::uint32_t>(frame.size()), out);
  PutLe32(static_cast<std::uint32_t>(frame.size()), out);
  out->insert(out->end(), frame.begin(), frame.end());
}

void AppendPcapngHeader(std::vector<std::uint8_t>* out) {
  // Section header block.
  PutLe32(0x0A0D0D0AU, out);
  PutLe32(28, out);
  PutLe32(0x1A2B3C4DU, out);
  PutLe16(1, out);
  PutLe16(0, out);
  PutLe32(0xFFFFFFFFU, out);  // section length unknown
  PutLe32(0xFFFFFFFFU, out);
  PutLe32(28, out);
  // Interface description block: Ethernet, snaplen 65535, default µs resolution.
  PutLe32(1, out);
  PutLe32(20, out);
  PutLe16(1, out);
  PutLe16(0, out);
  PutLe32(65535, out);
  PutLe32(20, out);
}

void AppendPcapngUdp(double time_s, std::span<const std::uint8_t> payload, std::vector<std::uint8_t>* out,
                     std::uint16_t port) {
  const std::vector<std::uint8_t> frame = UdpFrame(payload, port);
  const std::size_t padded = (frame.size() + 3U) & ~std::size_t{3};
  const auto total = static_cast<std::uint32_t>(32 + padded);
  const auto ticks = static_cast<std::uint64_t>(std::nearbyint(time_s * 1e6));
  PutLe32(6, out);
  PutLe32(total, out);
  PutLe32(0, out);  // interface 0
  PutLe32(static_cast<std::uint32_t>(ticks >> 32), out);
  PutLe32(static_cast<std::uint32_t>(ticks & 0xFFFFFFFFU), out);
  PutLe32(static_cast<std::uint32_t>(frame.size()), out);
  PutLe32(static_cast<std::uint32_t>(frame.size()), out);
  out->insert(out->end(), frame.begin(), frame.end());
  out->insert(out->end(), padded - frame.size(), 0);
  PutLe32(total, out);
}

void AppendFinalRecord(double time_of_day_s, std::span<const std::uint8_t> blocks, std::vector<std::uint8_t>* out) {
  const auto len = static_cast<std::uint32_t>(8 + blocks.size() + 4);
  PutU16(len, out);
  out->push_back(0);  // board
  out->push_back(0);  // line
  out->push_back(0);  // recording day
  const auto hundredths = static_cast<std::uint32_t>(std::nearbyint(time_of_day_s * 100.0)) & 0xFFFFFFU;
  out->push_back(static_cast<std::uint8_t>(hundredths >> 16));
  out->push_back(static_cast<std::uint8_t>(hundredths >> 8));
  out->push_back(static_cast<std::uint8_t>(hundredths));
  out->insert(out->end(), blocks.begin(), blocks.end());
  for (int i = 0; i < 4; ++i) out->push_back(0xA5);
}

}  // namespace ssrbias::io::asterix
