// Helpers shared by the ASTERIX tests: byte-level construction of blocks and
// a decoder run that collects records and issues.
#pragma once

#include "ssrbias/io/asterix.hpp"
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

namespace ssrbias::io::asterix::testing {

using Bytes = std::vector<std::uint8_t>;

/// CAT, LEN (computed), then the record bytes as given.
inline Bytes Block(int cat, std::initializer_list<std::uint8_t> records) {
  Bytes out;
  const std::size_t len = records.size() + 3;
  out.push_back(static_cast<std::uint8_t>(cat));
  out.push_back(static_cast<std::uint8_t>(len >> 8));
  out.push_back(static_cast<std::uint8_t>(len));
  out.insert(out.end(), records.begin(), records.end());
  return out;
}

inline Bytes Concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// Blocks (or datagrams) one after the other: a raw recording.
inline Bytes Join(const std::vector<Bytes>& parts) {
  Bytes out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

struct Decoded {
  std::vector<Record> records;
  std::vector<Issue> issues;
  DecodeStats stats;
};

/// Decodes one frame with a BlockDecoder.
inline Decoded DecodeFrame(const Bytes& frame) {
  Decoded d;
  BlockDecoder decoder("test");
  decoder.SetIssueCallback([&d](const Issue& i) { d.issues.push_back(i); });
  decoder.Reset(frame, 0);
  Record r;
  while (decoder.Next(&r)) d.records.push_back(r);
  d.stats = decoder.stats();
  return d;
}

struct ReadAll {
  std::vector<Record> records;
  std::vector<Issue> issues;          ///< everything but foreign categories
  std::vector<Issue> unknown_issues;  ///< kUnknownCategory (reported once per category)
  DecodeStats decode;
  ReaderStats stats;
  Framing framing = Framing::kUnknown;
};

inline ReadAll ReadBytes(Bytes bytes, ReaderOptions options = {}) {
  ReadAll a;
  Reader reader(std::move(bytes), "test", options);
  reader.SetIssueCallback([&a](const Issue& i) {
    (i.error == Error::kUnknownCategory ? a.unknown_issues : a.issues).push_back(i);
  });
  Record r;
  while (reader.Next(&r)) {
    a.records.push_back(r);
    a.records.back().bytes = {};  // the span points into the reader's buffer
  }
  a.decode = reader.decode_stats();
  a.stats = reader.stats();
  a.framing = reader.framing();
  return a;
}

/// A plausible CAT048 plot.
inline Cat048Report Plot048(double tod, std::uint32_t address, double range_m, double azimuth_deg) {
  Cat048Report r;
  r.source = DataSource{25, 11};
  r.time_of_day_s = tod;
  r.descriptor = Cat048Descriptor{};
  r.descriptor->typ = 5;
  r.range_m = range_m;
  r.azimuth_deg = azimuth_deg;
  r.mode_3a = Mode3A{01234, false, false, false};
  r.flight_level = 350.0;
  r.aircraft_address = address;
  r.track_number = 42;
  r.ground_speed_mps = 231.5;
  r.heading_deg = 87.0;
  return r;
}

inline Bytes Encode048(const Cat048Report& r) {
  Bytes out;
  std::string error;
  if (!EncodeCat048(r, &out, &error)) return {};
  return out;
}

/// A CAT021 report with every item the encoder writes, each present with
/// probability `p_present`, values on their LSB grid (random raw values).
template <class Rng>
Cat021Report RandomQuantised021(Rng* rng, double p_present = 0.75) {
  auto u = [rng](std::uint32_t n) { return static_cast<std::uint32_t>((*rng)() % n); };
  auto present = [&u, p_present] { return u(1000) < static_cast<std::uint32_t>(p_present * 1000.0); };
  auto sx = [](std::uint32_t v, int bits) {
    const std::uint32_t sign = 1U << (bits - 1);
    const std::uint32_t mask = bits == 32 ? 0xFFFFFFFFU : (1U << bits) - 1U;
    return static_cast<std::int32_t>(((v & mask) ^ sign) - sign);
  };
  Cat021Report r;
  if (present()) r.source = DataSource{static_cast<std::uint8_t>(u(256)), static_cast<std::uint8_t>(u(256))};
  if (present()) {
    Cat021Descriptor d;
    d.atp = static_cast<std::uint8_t>(u(8));
    d.arc = static_cast<std::uint8_t>(u(4));
    d.rc = u(2);
    d.rab = u(2);
    d.has_second_octet = u(2);
    if (d.has_second_octet) {
      d.dcr = u(2);
      d.gbs = u(2);
      d.sim = u(2);
      d.tst = u(2);
      d.saa = u(2);
      d.cl = static_cast<std::uint8_t>(u(4));
    }
    r.descriptor = d;
  }
  if (present()) r.time_of_applicability_position_s = u(86400 * 128) / 128.0;
  if (present()) {
    r.high_resolution_position = u(2);
    if (r.high_resolution_position) {
      r.lat_deg = sx(u(1U << 30), 30) * (180.0 / 1073741824.0);  // |lat| < 90°
      r.lon_deg = sx(static_cast<std::uint32_t>((*rng)()) & 0x7FFFFFFFU, 31) * (180.0 / 1073741824.0);
    } else {
      r.lat_deg = sx(u(1U << 23), 23) * (180.0 / 8388608.0);
      r.lon_deg = sx(u(1U << 24), 24) * (180.0 / 8388608.0);
    }
  }
  if (present()) r.target_address = u(1U << 24);
  if (present()) r.time_of_reception_position_s = u(86400 * 128) / 128.0;
  if (present()) r.geometric_height_m = sx(u(65536), 16) * 6.25 * 0.3048;
  if (present()) {
    Cat021Quality k;
    k.nucr_nacv = static_cast<std::uint8_t>(u(8));
    k.nucp_nic = static_cast<std::uint8_t>(u(16));
    k.has_second_octet = u(4) != 0;
    if (k.has_second_octet) {
      k.nic_baro = static_cast<std::uint8_t>(u(2));
      k.sil = static_cast<std::uint8_t>(u(4));
      k.nacp = static_cast<std::uint8_t>(u(16));
      k.has_third_octet = u(2);
      if (k.has_third_octet) {
        k.sil_supplement = static_cast<std::uint8_t>(u(2));
        k.sda = static_cast<std::uint8_t>(u(4));
        k.gva = static_cast<std::uint8_t>(u(4));
      }
    }
    r.quality = k;
  }
  if (present()) r.mops = Cat021Mops{u(2) == 1, static_cast<std::uint8_t>(u(8)), static_cast<std::uint8_t>(u(8))};
  if (present()) r.mode_3a = Mode3A{static_cast<std::uint16_t>(u(4096)), false, false, false};
  if (present()) r.flight_level = sx(u(65536), 16) * 0.25;
  if (present()) r.barometric_vertical_rate_mps = sx(u(32768), 15) * 6.25 * 0.3048 / 60.0;
  if (present()) {
    r.ground_speed_range_exceeded = u(2);
    r.ground_speed_mps = u(32768) * (1852.0 / 16384.0);
    r.track_angle_deg = u(65536) * (360.0 / 65536.0);
  }
  return r;
}

inline Bytes Encode021(const Cat021Report& r) {
  Bytes out;
  std::string error;
  if (!EncodeCat021(r, &out, &error)) return {};
  return out;
}

}  // namespace ssrbias::io::asterix::testing
