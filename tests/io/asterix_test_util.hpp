// Helpers shared by the ASTERIX tests: byte-level construction of blocks and
// a decoder run that collects records and issues.
#pragma once

#include "ssrbias/io/asterix.hpp"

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

}  // namespace ssrbias::io::asterix::testing
