// Reading an ASTERIX recording: framing detected from the content, records
// decoded, A/B duplicates dropped, time of day unwrapped to one clock.
//
// Framings (DetectFraming):
//  - raw: data blocks concatenated (CAT, LEN, records; LEN chains to the end),
//    read from the first run of valid blocks (FirstBlockRun): bytes before
//    it are skipped, counted and reported with their offset; a block header
//    the decoder cannot step over further on (a bad LEN) is resynchronised
//    the same way, from the next run;
//  - "final": per-record 8-byte header (length incl. header and trailer,
//    board, line, recording day, time of day in 1/100 s) + data blocks +
//    A5A5A5A5 trailer;
//  - pcap (µs or ns, either byte order) and pcapng of UDP datagrams over
//    Ethernet (with 802.1Q tags), Linux cooked (SLL, SLL2), raw IPv4 or BSD
//    loopback; several data blocks per datagram. Non-UDP frames and IPv4
//    fragments are counted and skipped.
//
// What real streams hold:
//  - the same record twice (A/B redundant multicast): a record whose bytes
//    equal one seen within `duplicate_window_s` (capture time when the framing
//    has one, else the records' unwrapped time) is dropped and counted;
//  - time of day wrapping at midnight: unwrapped to one continuous clock
//    starting on the first record's day (day 0), the nearest day to the
//    current clock. A record more than `max_clock_jump_s` away from it is
//    unwrapped but does not move the clock (a garbled time), unless
//    `clock_reanchor_records` such records come in a row (a recording gap).
//
// Malformed input never crashes or hangs: it is counted (DecodeStats) and
// reported with its byte offset; decoding resumes at the next block or frame.
// A pcap record header that cannot be trusted (cut short, impossible length)
// ends the read, counted and reported. Memory: the file is mapped read-only;
// the duplicate table is allocated once.
#pragma once

#include "ssrbias/io/asterix.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ssrbias::io::asterix {

enum class Framing { kRaw, kFinal, kPcap, kPcapng, kUnknown };
const char* ToString(Framing f);

/// Framing of a recording from its content (the first frames): pcap and
/// pcapng by their magic, "final" by its first records' trailers, raw when
/// FirstBlockRun finds a run.
/// With kRaw, *raw_start (when given) is where that run starts.
[[nodiscard]] Framing DetectFraming(std::span<const std::uint8_t> bytes, std::size_t* raw_start = nullptr);

/// A run of data blocks (raw framing) starting at an offset: the chain from
/// there (CAT ≠ 0, 4 ≤ LEN, each LEN landing on the next block, never past
/// the end) holds kRunBlocks blocks — or fewer ending exactly at the end of
/// the file — and of those, the first two and at least half are strong: of
/// a category decoded here, its records fill it exactly; of any other
/// category, that category recurs among the chain's first kRunChain blocks.
/// (A chain begun inside a block soon lands on a true block boundary and
/// follows the true chain from there: its first blocks are what tell it
/// apart.) At offset 0, a chain of at most kRunBlocks blocks that ends
/// exactly at the end of the file is a run as it is (a short file).
inline constexpr int kRunBlocks = 16;
inline constexpr int kRunChain = 256;
/// FirstBlockRun looks for the start of a run in the first this many bytes.
inline constexpr std::size_t kRunSearchBytes = std::size_t{4} << 20;
/// Whether a run starts at bytes[at].
[[nodiscard]] bool BlockRunAt(std::span<const std::uint8_t> bytes, std::size_t at);
/// Offset of the first run at or after `from` (resynchronisation after a
/// damaged start — foreign bytes in front, a bad first LEN — or a bad LEN
/// further on); bytes.size() when there is none within kRunSearchBytes of `from`.
[[nodiscard]] std::size_t FirstBlockRun(std::span<const std::uint8_t> bytes, std::size_t from = 0);

struct ReaderOptions {
  /// Identical records within this many seconds are one (A/B). 0: keep all.
  double duplicate_window_s = 1.0;
  /// Records the duplicate table remembers (4-way sets; allocated once).
  /// 16384 covers a window of 1 s at 16,000 records/s.
  std::size_t duplicate_capacity = 16384;
  /// A time of day further than this from the clock does not move it.
  double max_clock_jump_s = 300.0;
  /// ... unless this many such records come in a row.
  int clock_reanchor_records = 16;
  /// Only UDP datagrams to this port (pcap/pcapng); 0 = any port.
  std::uint16_t udp_port = 0;
  /// Refuse the file when its framing is not recognised (else: read as raw).
  bool require_known_framing = true;
  /// Hand every data block of a category other than CAT048 over whole
  /// (Record::whole_block) before its records: the in-line output passes it
  /// through. A/B duplicates among them: a block byte-identical to one seen
  /// within duplicate_window_s is dropped (counted in duplicate_blocks).
  bool pass_blocks = false;
};

struct ReaderStats {
  std::uint64_t frames = 0;           ///< datagrams / final records / raw file (1)
  std::uint64_t frames_not_udp = 0;   ///< pcap frames that are not IPv4/UDP (or other ports): skipped
  std::uint64_t fragments = 0;        ///< IPv4 fragments: skipped (not reassembled)
  std::uint64_t duplicates = 0;       ///< records dropped as A/B duplicates
  std::uint64_t clock_jumps = 0;      ///< records whose time did not move the clock
  std::uint64_t day_wraps = 0;        ///< midnight crossings of the unwrapped clock
  std::uint64_t records = 0;          ///< records delivered
  std::uint64_t blocks_passed = 0;    ///< whole blocks delivered (pass_blocks)
  std::uint64_t duplicate_blocks = 0; ///< whole blocks dropped as A/B duplicates (pass_blocks)
};

/// 64-bit hash of a record's bytes (duplicate detection).
[[nodiscard]] std::uint64_t HashRecord(std::span<const std::uint8_t> bytes, int category);

/// A/B duplicate filter: a fixed 4-way set-associative table of record
/// hashes with the time each was seen.
class DuplicateFilter {
 public:
  explicit DuplicateFilter(double window_s, std::size_t capacity = 16384);
  /// true when the same record was seen within the window of `now_s`; else
  /// remembers it and returns false.
  [[nodiscard]] bool Seen(std::span<const std::uint8_t> bytes, int category, double now_s);

 private:
  struct Slot {
    std::uint64_t hash = 0;
    double time_s = 0.0;
  };
  double window_s_;
  std::size_t set_mask_;
  std::vector<Slot> slots_;
};

/// Time of day → one continuous clock (see above).
class DayUnwrapper {
 public:
  DayUnwrapper(double max_jump_s, int reanchor_records)
      : max_jump_s_(max_jump_s), reanchor_records_(reanchor_records) {}
  /// Continuous time of a time of day in [0, 86400).
  [[nodiscard]] double Unwrap(double time_of_day_s);
  [[nodiscard]] std::uint64_t jumps() const { return jumps_; }
  [[nodiscard]] std::uint64_t wraps() const { return wraps_; }

 private:
  double max_jump_s_;
  int reanchor_records_;
  bool started_ = false;
  double clock_s_ = 0.0;
  double last_day_ = 0.0;  // latest day the clock reached
  int far_run_ = 0;
  std::uint64_t jumps_ = 0;
  std::uint64_t wraps_ = 0;
};

class Reader {
 public:
  /// Maps the file. Throws IoError (ssrbias/io/csv_reader.hpp) when it cannot
  /// be read or (require_known_framing) its framing is not recognised.
  explicit Reader(const std::string& path, ReaderOptions options = {});
  /// In-memory recording (tests); `name` is used in messages.
  Reader(std::vector<std::uint8_t> bytes, std::string name, ReaderOptions options = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void SetIssueCallback(IssueCallback callback) { decoder_.SetIssueCallback(std::move(callback)); }

  /// Next record (duplicates dropped, time unwrapped); false at the end.
  [[nodiscard]] bool Next(Record* out);

  [[nodiscard]] Framing framing() const { return framing_; }
  [[nodiscard]] const DecodeStats& decode_stats() const { return decoder_.stats(); }
  [[nodiscard]] const ReaderStats& stats() const { return stats_; }
  [[nodiscard]] const std::string& name() const { return decoder_.name(); }
  [[nodiscard]] std::uint64_t size_bytes() const { return data_.size(); }
  [[nodiscard]] std::uint64_t bytes_consumed() const { return pos_; }

 private:
  void Init();
  bool PassBlockSeen(const Record& block);
  bool NextRawFrame();
  bool NextFrame();
  bool NextFinalFrame();
  bool NextPcapFrame();
  bool NextPcapngFrame();
  /// pcapng: the captured frame of a packet block, where it starts, its
  /// interface and time stamp (NaN in a simple packet block).
  struct PcapngFrame {
    std::span<const std::uint8_t> frame;
    std::uint64_t offset = 0;
    std::size_t interface = 0;
    double time_s = std::numeric_limits<double>::quiet_NaN();
  };
  bool StartPcapngSection(const std::uint8_t* block);
  void AddPcapngInterface(std::span<const std::uint8_t> body);
  bool PcapngPacket(std::uint32_t type, std::span<const std::uint8_t> body, std::size_t block_at,
                    std::uint32_t block_len, PcapngFrame* out);
  /// Link-layer frame → UDP payload; false (counted) when it is not one.
  bool UdpPayload(int link_type, std::span<const std::uint8_t> frame, std::uint64_t offset,
                  std::span<const std::uint8_t>* payload, std::uint64_t* payload_offset);
  void Stop(Error e, std::uint64_t offset, const std::string& what);

  ReaderOptions options_;
  std::vector<std::uint8_t> owned_;
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::span<const std::uint8_t> data_;
  Framing framing_ = Framing::kUnknown;
  std::size_t pos_ = 0;
  std::size_t raw_start_ = 0;  // raw: where the first run of blocks starts
  bool raw_started_ = false;
  bool done_ = false;
  // pcap / pcapng state
  bool big_endian_ = false;
  bool nanoseconds_ = false;
  int link_type_ = 1;
  static constexpr int kMaxInterfaces = 64;
  struct Interface {
    int link_type = 1;
    double ticks_per_second = 1e6;
  };
  std::vector<Interface> interfaces_;
  BlockDecoder decoder_;
  DuplicateFilter duplicates_;
  DayUnwrapper clock_;
  double last_now_s_ = 0.0;
  ReaderStats stats_;
};

}  // namespace ssrbias::io::asterix
