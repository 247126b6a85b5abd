// Framing detection of an ASTERIX recording (see ssrbias/io/asterix_reader.hpp):
// pcap / pcapng by their magic, "final" by its records' trailers, raw data
// blocks by the first run of consecutive valid blocks.
#include "ssrbias/io/asterix_reader.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <string>

namespace ssrbias::io::asterix {
namespace {

constexpr std::uint32_t kPcapMagicUs = 0xA1B2C3D4U;
constexpr std::uint32_t kPcapMagicNs = 0xA1B23C4DU;
constexpr std::uint32_t kPcapngShb = 0x0A0D0D0AU;
constexpr std::uint32_t kPcapngByteOrder = 0x1A2B3C4DU;
constexpr std::size_t kFinalHeader = 8;
constexpr std::size_t kFinalTrailer = 4;

std::uint32_t Be16(const std::uint8_t* p) { return (std::uint32_t{p[0]} << 8) | p[1]; }
std::uint32_t Be32(const std::uint8_t* p) { return (Be16(p) << 16) | Be16(p + 2); }
std::uint32_t Le32(const std::uint8_t* p) {
  return (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) | p[0];
}

bool IsTrailer(const std::uint8_t* p) { return p[0] == 0xA5 && p[1] == 0xA5 && p[2] == 0xA5 && p[3] == 0xA5; }

/// Data blocks chain exactly over [p, p+n): 3 <= LEN, never past n.
bool BlocksChain(const std::uint8_t* p, std::size_t n) {
  std::size_t pos = 0;
  while (pos < n) {
    if (n - pos < 3) return false;
    const std::size_t len = Be16(p + pos + 1);
    if (len < 3 || len > n - pos) return false;
    pos += len;
  }
  return true;
}

// The first records carry the final header and trailer around data blocks
// that chain exactly (a later bad record is the reader's business, not the
// detector's). Any category: the trailer is the signature.
bool LooksFinal(std::span<const std::uint8_t> b) {
  std::size_t pos = 0;
  int records = 0;
  while (pos < b.size() && records < 4) {
    if (b.size() - pos < kFinalHeader + kFinalTrailer) break;
    const std::size_t len = Be16(b.data() + pos);
    if (len < kFinalHeader + kFinalTrailer + 3 || len > b.size() - pos) break;
    if (!IsTrailer(b.data() + pos + len - kFinalTrailer)) break;
    if (!BlocksChain(b.data() + pos + kFinalHeader, len - kFinalHeader - kFinalTrailer)) break;
    pos += len;
    ++records;
  }
  return records > 0;
}

/// A data block at b[at] that can belong to a run: CAT ≠ 0, 4 ≤ LEN ≤ what
/// is left; of a category decoded here, its first record decodes.
bool ValidBlock(std::span<const std::uint8_t> b, std::size_t at, Record* scratch, std::size_t* len) {
  if (b.size() - at < 4) return false;
  const int cat = b[at];
  *len = Be16(b.data() + at + 1);
  if (cat == 0 || *len < 4 || *len > b.size() - at) return false;
  if (!KnownCategory(cat)) return true;
  std::size_t used = 0;
  Error error = Error::kCount;
  std::string what;
  return DecodeRecord(static_cast<Category>(cat), b.subspan(at + 3, *len - 3), scratch, &used, &error, &what);
}

}  // namespace

bool BlockRunAt(std::span<const std::uint8_t> b, std::size_t at) {
  auto scratch = std::make_unique<Record>();
  std::array<bool, 256> seen{};
  int blocks = 0, distinct = 0;
  std::size_t pos = at;
  while (blocks < kRunBlocks) {
    if (pos == b.size()) return blocks > 0;  // chains exactly to the end
    std::size_t len = 0;
    if (!ValidBlock(b, pos, scratch.get(), &len)) return false;
    if (!seen[b[pos]]) {
      seen[b[pos]] = true;
      ++distinct;
    }
    ++blocks;
    pos += len;
  }
  return pos == b.size() || 2 * distinct <= kRunBlocks;
}

std::size_t FirstBlockRun(std::span<const std::uint8_t> b) {
  const std::size_t last = std::min(b.size(), kRunSearchBytes);
  for (std::size_t at = 0; at < last; ++at) {
    if (BlockRunAt(b, at)) return at;
  }
  return b.size();
}

const char* ToString(Framing f) {
  switch (f) {
    case Framing::kRaw: return "raw";
    case Framing::kFinal: return "final";
    case Framing::kPcap: return "pcap";
    case Framing::kPcapng: return "pcapng";
    case Framing::kUnknown: break;
  }
  return "unknown";
}

Framing DetectFraming(std::span<const std::uint8_t> b) {
  if (b.size() >= 24) {
    const std::uint32_t m = Le32(b.data());
    if (m == kPcapMagicUs || m == kPcapMagicNs || Be32(b.data()) == kPcapMagicUs ||
        Be32(b.data()) == kPcapMagicNs) {
      return Framing::kPcap;
    }
  }
  if (b.size() >= 12 && Le32(b.data()) == kPcapngShb &&
      (Le32(b.data() + 8) == kPcapngByteOrder || Be32(b.data() + 8) == kPcapngByteOrder)) {
    return Framing::kPcapng;
  }
  // The final trailer is the stronger signature: test it before raw blocks.
  if (LooksFinal(b)) return Framing::kFinal;
  if (FirstBlockRun(b) < b.size()) return Framing::kRaw;
  return Framing::kUnknown;
}

}  // namespace ssrbias::io::asterix
