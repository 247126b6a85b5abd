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

}  // namespace ssrbias::io::asterix::testing
