// Framing detection of an ASTERIX recording (see ssrbias/io/asterix_reader.hpp):
// pcap / pcapng by their magic, "final" by its records' trailers, raw data
// blocks by the first run of consecutive valid blocks.
#include "ssrbias/io/asterix_reader.hpp"

#include "asterix_framing.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <string>

namespace ssrbias::io::asterix {
namespace {

using namespace detail;  // the framings' signatures and byte readers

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

/// Where the block at b[at] ends (0: no block can start there: CAT 0, LEN < 4
/// or past the end).
std::size_t BlockEnd(std::span<const std::uint8_t> b, std::size_t at) {
  if (b.size() - at < 4 || b[at] == 0) return 0;
  const std::size_t len = Be16(b.data() + at + 1);
  return len < 4 || len > b.size() - at ? 0 : at + len;
}

/// Every record of the block [at, end) of a category decoded here decodes,
/// and they fill it exactly.
bool DecodesWhole(std::span<const std::uint8_t> b, std::size_t at, std::size_t end, Record* scratch) {
  const auto cat = static_cast<Category>(b[at]);
  std::string what;
  for (std::size_t pos = at + 3; pos < end;) {
    std::size_t used = 0;
    Error error = Error::kCount;
    if (!DecodeRecord(cat, b.subspan(pos, end - pos), scratch, &used, &error, &what) || used == 0) return false;
    pos += used;
  }
  return true;
}

}  // namespace

bool BlockRunAt(std::span<const std::uint8_t> b, std::size_t at) {
  // The chain: up to kRunChain blocks, LEN landing on the next block.
  std::array<std::size_t, kRunChain + 1> starts{};
  std::array<int, 256> count{};
  int n = 0;
  std::size_t pos = at;
  while (n < kRunChain && pos < b.size()) {
    const std::size_t end = BlockEnd(b, pos);
    if (end == 0) break;
    starts[static_cast<std::size_t>(n++)] = pos;
    ++count[b[pos]];
    pos = end;
  }
  const bool to_end = pos == b.size();
  const int run = std::min(n, kRunBlocks);
  if (n == 0 || (n < kRunBlocks && !to_end)) return false;  // the chain breaks within the run
  if (at == 0 && to_end && n <= kRunBlocks) return true;     // a small file that chains exactly
  // Strong blocks: a category decoded here whose records fill it exactly, or
  // one not decoded here that recurs in the chain.
  auto scratch = std::make_unique<Record>();
  int strong = 0;
  for (int i = 0; i < run; ++i) {
    const std::size_t s = starts[static_cast<std::size_t>(i)];
    const std::size_t e = i + 1 < n ? starts[static_cast<std::size_t>(i + 1)] : pos;
    const bool ok = KnownCategory(b[s]) ? DecodesWhole(b, s, e, scratch.get()) : count[b[s]] >= 2;
    if (i < 2 && !ok) return false;  // the run starts with two strong blocks
    strong += ok;
  }
  return 2 * strong >= run;
}

std::size_t FirstBlockRun(std::span<const std::uint8_t> b, std::size_t from) {
  const std::size_t last = from + std::min(b.size() - std::min(from, b.size()), kRunSearchBytes);
  for (std::size_t at = from; at < last; ++at) {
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

Framing DetectFraming(std::span<const std::uint8_t> b, std::size_t* raw_start) {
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
  const std::size_t start = FirstBlockRun(b);
  if (start >= b.size()) return Framing::kUnknown;
  if (raw_start != nullptr) *raw_start = start;
  return Framing::kRaw;
}

}  // namespace ssrbias::io::asterix
