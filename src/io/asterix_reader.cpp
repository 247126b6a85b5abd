// Reading ASTERIX recordings (see ssrbias/io/asterix_reader.hpp).
#include "ssrbias/io/asterix_reader.hpp"

#include "ssrbias/io/csv_reader.hpp"

#include "asterix_framing.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

namespace ssrbias::io::asterix {
namespace {

/// Larger than any snap length in use: a pcap record claiming more is corrupt.
constexpr std::uint32_t kMaxCaptureBytes = 262144;

using namespace detail;  // the framings' signatures and byte readers

// Where the IP header of a link-layer frame starts (*ip) and the EtherType it
// carries (*ethertype, left 0 when the frame is shorter than its link header);
// false for a link type not read here.
bool LinkHeader(int link_type, std::span<const std::uint8_t> f, std::size_t* ip, std::uint32_t* ethertype) {
  switch (link_type) {
    case 1:  // Ethernet, with up to two 802.1Q / 802.1ad tags
      if (f.size() < 14) return true;
      *ethertype = Be16(f.data() + 12);
      *ip = 14;
      for (int tags = 0; tags < 2 && (*ethertype == 0x8100 || *ethertype == 0x88A8) && f.size() >= *ip + 4; ++tags) {
        *ethertype = Be16(f.data() + *ip + 2);
        *ip += 4;
      }
      return true;
    case 113:  // Linux cooked capture
      if (f.size() < 16) return true;
      *ethertype = Be16(f.data() + 14);
      *ip = 16;
      return true;
    case 276:  // Linux cooked capture v2
      if (f.size() < 20) return true;
      *ethertype = Be16(f.data());
      *ip = 20;
      return true;
    case 0:  // BSD loopback: address family in host byte order
      if (f.size() < 4) return true;
      if (f[0] == 2 || f[3] == 2) *ethertype = 0x0800;
      *ip = 4;
      return true;
    case 12:
    case 101:
    case 228:  // raw IPv4
      *ethertype = 0x0800;
      *ip = 0;
      return true;
    default: return false;
  }
}

}  // namespace

// ------------------------------------------------------------ hashing, duplicates

std::uint64_t HashRecord(std::span<const std::uint8_t> bytes, int category) {
  std::uint64_t h = 0x9E3779B97F4A7C15ULL ^ (bytes.size() * 0xFF51AFD7ED558CCDULL) ^
                    static_cast<std::uint64_t>(category);
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  auto mix = [&h](std::uint64_t v) {
    h ^= v;
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 31;
  };
  while (n >= 8) {
    std::uint64_t v = 0;
    std::memcpy(&v, p, 8);
    mix(v);
    p += 8;
    n -= 8;
  }
  if (n > 0) {
    std::uint64_t v = 0;
    std::memcpy(&v, p, n);
    mix(v);
  }
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDULL;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ULL;
  h ^= h >> 33;
  return h == 0 ? 1 : h;
}

DuplicateFilter::DuplicateFilter(double window_s, std::size_t capacity) : window_s_(window_s) {
  std::size_t sets = 1;
  while (sets * 4 < capacity) sets *= 2;
  set_mask_ = sets - 1;
  slots_.assign(sets * 4, Slot{});
}

bool DuplicateFilter::Seen(std::span<const std::uint8_t> bytes, int category, double now_s) {
  const std::uint64_t h = HashRecord(bytes, category);
  Slot* set = &slots_[(h & set_mask_) * 4];
  for (int way = 0; way < 4; ++way) {
    Slot& s = set[way];
    if (s.hash != h) continue;
    if (std::fabs(now_s - s.time_s) <= window_s_) return true;
    s.time_s = now_s;  // the same record again, long after: remembered anew
    return false;
  }
  Slot* oldest = set;
  // Replace an empty way, else the one seen longest ago.
  for (int way = 0; way < 4; ++way) {
    if (set[way].hash == 0) {
      oldest = &set[way];
      break;
    }
    if (set[way].time_s < oldest->time_s) oldest = &set[way];
  }
  oldest->hash = h;
  oldest->time_s = now_s;
  return false;
}

// ------------------------------------------------------------ clock

double DayUnwrapper::Unwrap(double tod) {
  if (!started_) {
    started_ = true;
    clock_s_ = tod;
    last_day_ = 0.0;
    return tod;
  }
  const double day = std::floor(clock_s_ / kSecondsPerDay);
  double best = tod + day * kSecondsPerDay;
  for (const double k : {-1.0, 1.0}) {
    const double c = tod + (day + k) * kSecondsPerDay;
    if (std::fabs(c - clock_s_) < std::fabs(best - clock_s_)) best = c;
  }
  if (std::fabs(best - clock_s_) <= max_jump_s_) {
    far_run_ = 0;
  } else {
    ++jumps_;
    if (++far_run_ < reanchor_records_) return best;
    far_run_ = 0;
  }
  if (std::floor(best / kSecondsPerDay) > last_day_) {
    last_day_ = std::floor(best / kSecondsPerDay);
    ++wraps_;
  }
  clock_s_ = best;
  return best;
}

// ------------------------------------------------------------ Reader

Reader::Reader(const std::string& path, ReaderOptions options)
    : options_(options),
      decoder_(path),
      duplicates_(options.duplicate_window_s, options.duplicate_capacity),
      clock_(options.max_clock_jump_s, options.clock_reanchor_records) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(path + ": cannot open: not a regular file");
  }
  map_size_ = static_cast<std::size_t>(st.st_size);
  if (map_size_ > 0) {
    map_ = ::mmap(nullptr, map_size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (map_ == MAP_FAILED) {
      map_ = nullptr;
      const int err = errno;
      ::close(fd);
      throw IoError(path + ": cannot map: " + std::strerror(err));
    }
    ::madvise(map_, map_size_, MADV_SEQUENTIAL);
    data_ = {static_cast<const std::uint8_t*>(map_), map_size_};
  }
  ::close(fd);
  Init();
}

Reader::Reader(std::vector<std::uint8_t> bytes, std::string name, ReaderOptions options)
    : options_(options),
      owned_(std::move(bytes)),
      decoder_(std::move(name)),
      duplicates_(options.duplicate_window_s, options.duplicate_capacity),
      clock_(options.max_clock_jump_s, options.clock_reanchor_records) {
  data_ = {owned_.data(), owned_.size()};
  Init();
}

Reader::~Reader() {
  if (map_ != nullptr) ::munmap(map_, map_size_);
}

void Reader::Init() {
  framing_ = DetectFraming(data_, &raw_start_);
  if (framing_ == Framing::kUnknown) {
    if (options_.require_known_framing) {
      if (map_ != nullptr) {
        ::munmap(map_, map_size_);
        map_ = nullptr;
      }
      throw IoError(decoder_.name() + ": not an ASTERIX recording (" + std::to_string(data_.size()) +
                    " bytes; neither pcap, pcapng, final records, nor a run of " + std::to_string(kRunBlocks) +
                    " valid data blocks in its first " + std::to_string(kRunSearchBytes >> 20) + " MiB)");
    }
    framing_ = Framing::kRaw;
  }
  decoder_.SetPassBlocks(options_.pass_blocks);
  if (framing_ == Framing::kPcap) {
    const std::uint32_t m = Le32(data_.data());
    big_endian_ = !(m == kPcapMagicUs || m == kPcapMagicNs);
    const std::uint32_t magic = big_endian_ ? Be32(data_.data()) : m;
    nanoseconds_ = magic == kPcapMagicNs;
    link_type_ = static_cast<int>((big_endian_ ? Be32(data_.data() + 20) : Le32(data_.data() + 20)) & 0xFFFFU);
    pos_ = 24;
  }
  interfaces_.reserve(kMaxInterfaces);
}

void Reader::Stop(Error e, std::uint64_t offset, const std::string& what) {
  decoder_.Report(e, offset, -1, what);
  done_ = true;
  pos_ = data_.size();
}

bool Reader::Next(Record* out) {
  for (;;) {
    if (decoder_.Next(out)) {
      if (out->whole_block) {
        if (PassBlockSeen(*out)) continue;
        return true;
      }
      if (const auto tod = out->time_of_day_s()) out->time_s = clock_.Unwrap(*tod);
      double now = last_now_s_;
      if (std::isfinite(out->frame_time_s)) {
        now = out->frame_time_s;
      } else if (std::isfinite(out->time_s)) {
        now = out->time_s;
      }
      last_now_s_ = now;
      if (options_.duplicate_window_s > 0.0 &&
          duplicates_.Seen(out->bytes, static_cast<int>(out->category), now)) {
        ++stats_.duplicates;
        continue;
      }
      ++stats_.records;
      return true;
    }
    stats_.clock_jumps = clock_.jumps();
    stats_.day_wraps = clock_.wraps();
    if (done_ || !NextFrame()) {
      done_ = true;
      return false;
    }
  }
}

// A whole block: its duplicate key is its bytes and its category (+256, apart
// from any record's), its time the frame's, else the latest record's.
bool Reader::PassBlockSeen(const Record& block) {
  const double now = std::isfinite(block.frame_time_s) ? block.frame_time_s : last_now_s_;
  if (options_.duplicate_window_s > 0.0 &&
      duplicates_.Seen(block.bytes, 256 + static_cast<int>(block.category), now)) {
    ++stats_.duplicate_blocks;
    return true;
  }
  ++stats_.blocks_passed;
  return false;
}

// Raw blocks: the file from its first run on, as one frame; when the decoder
// gives up inside it (a LEN it cannot follow), the rest from the next run.
bool Reader::NextRawFrame() {
  if (data_.empty()) return false;
  std::size_t from = raw_start_;
  if (!raw_started_) {
    raw_started_ = true;
    if (raw_start_ > 0) {  // reported here: the issue callback is set by now
      decoder_.mutable_stats()->bytes_skipped_at_start = raw_start_;
      decoder_.Report(Error::kFrameCorrupt, 0, -1,
                      std::to_string(raw_start_) + " byte(s) before the first run of data blocks (byte " +
                          std::to_string(raw_start_) + ") skipped");
    }
  } else {
    const std::uint64_t stop = decoder_.stopped_at();
    if (stop >= data_.size()) return false;
    from = FirstBlockRun(data_, static_cast<std::size_t>(stop) + 1);
    if (from >= data_.size()) return false;
    decoder_.Report(Error::kFrameCorrupt, stop, -1,
                    "reading resumes at the next run of data blocks (byte " + std::to_string(from) + ")");
  }
  decoder_.Reset(data_.subspan(from), from);
  pos_ = data_.size();
  ++stats_.frames;
  return true;
}

bool Reader::NextFrame() {
  switch (framing_) {
    case Framing::kRaw: return NextRawFrame();
    case Framing::kFinal: return NextFinalFrame();
    case Framing::kPcap: return NextPcapFrame();
    case Framing::kPcapng: return NextPcapngFrame();
    case Framing::kUnknown: break;
  }
  return false;
}

bool Reader::NextFinalFrame() {
  while (pos_ < data_.size()) {
    const std::size_t rem = data_.size() - pos_;
    const std::uint8_t* p = data_.data() + pos_;
    if (rem < kFinalHeader + kFinalTrailer) {
      Stop(Error::kFrameTruncated, pos_,
           "final record header cut short (" + std::to_string(rem) + " bytes left)");
      return false;
    }
    const std::size_t len = Be16(p);
    if (len > rem) {
      Stop(Error::kFrameTruncated, pos_,
           "final record of " + std::to_string(len) + " bytes, " + std::to_string(rem) + " left");
      return false;
    }
    if (len < kFinalHeader + kFinalTrailer || !IsTrailer(p + len - kFinalTrailer)) {
      // Resynchronise after the next trailer.
      std::size_t k = pos_ + kFinalHeader;
      while (k + kFinalTrailer <= data_.size() && !IsTrailer(data_.data() + k)) ++k;
      const std::size_t next = k + kFinalTrailer <= data_.size() ? k + kFinalTrailer : data_.size();
      decoder_.Report(Error::kFrameCorrupt, pos_, -1,
                      "final record of length " + std::to_string(len) + " without its A5A5A5A5 trailer; " +
                          std::to_string(next - pos_) + " bytes skipped to the next trailer");
      pos_ = next;
      continue;
    }
    const double time_s = static_cast<double>((std::uint32_t{p[5]} << 16) | (std::uint32_t{p[6]} << 8) | p[7]) / 100.0;
    decoder_.Reset(data_.subspan(pos_ + kFinalHeader, len - kFinalHeader - kFinalTrailer), pos_ + kFinalHeader,
                   time_s);
    pos_ += len;
    ++stats_.frames;
    return true;
  }
  return false;
}

bool Reader::NextPcapFrame() {
  const auto r32 = [this](const std::uint8_t* p) { return big_endian_ ? Be32(p) : Le32(p); };
  while (pos_ < data_.size()) {
    const std::size_t rem = data_.size() - pos_;
    const std::uint8_t* p = data_.data() + pos_;
    if (rem < 16) {
      Stop(Error::kFrameTruncated, pos_, "pcap record header cut short (" + std::to_string(rem) + " bytes left)");
      return false;
    }
    const std::uint32_t incl = r32(p + 8);
    if (incl > kMaxCaptureBytes) {
      Stop(Error::kFrameCorrupt, pos_, "pcap record claims " + std::to_string(incl) + " captured bytes; reading stops");
      return false;
    }
    if (incl > rem - 16) {
      Stop(Error::kFrameTruncated, pos_,
           "pcap record of " + std::to_string(incl) + " bytes, " + std::to_string(rem - 16) + " left in the file");
      return false;
    }
    const double time_s = r32(p) + r32(p + 4) * (nanoseconds_ ? 1e-9 : 1e-6);
    const std::uint64_t frame_offset = pos_ + 16;
    const auto frame = data_.subspan(pos_ + 16, incl);
    pos_ += 16 + incl;
    ++stats_.frames;
    std::span<const std::uint8_t> payload;
    std::uint64_t payload_offset = 0;
    if (UdpPayload(link_type_, frame, frame_offset, &payload, &payload_offset)) {
      decoder_.Reset(payload, payload_offset, time_s);
      return true;
    }
  }
  return false;
}

// A section header block: its byte-order magic sets the byte order of the
// section, whose interfaces start afresh. false (reading stops) without it.
bool Reader::StartPcapngSection(const std::uint8_t* p) {
  if (Le32(p + 8) == kPcapngByteOrder) {
    big_endian_ = false;
  } else if (Be32(p + 8) == kPcapngByteOrder) {
    big_endian_ = true;
  } else {
    Stop(Error::kFrameCorrupt, pos_, "pcapng section header without its byte-order magic");
    return false;
  }
  interfaces_.clear();
  return true;
}

// An interface description block: the link type and the time-stamp
// resolution (option if_tsresol) of the section's next interface.
void Reader::AddPcapngInterface(std::span<const std::uint8_t> body) {
  const auto r16 = [this](const std::uint8_t* p) { return big_endian_ ? Be16(p) : Le16(p); };
  if (body.size() < 8) return;
  Interface iface;
  iface.link_type = static_cast<int>(r16(body.data()));
  std::size_t o = 8;
  while (o + 4 <= body.size()) {
    const std::uint32_t code = r16(body.data() + o);
    const std::uint32_t len = r16(body.data() + o + 2);
    if (code == 0 || o + 4 + len > body.size()) break;
    if (code == 9 && len >= 1) {  // if_tsresol
      const std::uint8_t v = body[o + 4];
      const int e = v & 0x7F;
      iface.ticks_per_second = (v & 0x80U) ? std::ldexp(1.0, e) : std::pow(10.0, e);
    }
    o += 4 + ((len + 3U) & ~3U);
  }
  if (interfaces_.size() < static_cast<std::size_t>(kMaxInterfaces)) interfaces_.push_back(iface);
}

// The captured frame of an enhanced (type 6) or simple (type 3) packet block,
// its interface and time stamp; false (reported) when the block is unusable.
bool Reader::PcapngPacket(std::uint32_t type, std::span<const std::uint8_t> body, std::size_t block_at,
                          std::uint32_t block_len, PcapngFrame* out) {
  const auto r32 = [this](const std::uint8_t* p) { return big_endian_ ? Be32(p) : Le32(p); };
  if (type == 6) {  // enhanced packet block
    if (body.size() < 20) {
      decoder_.Report(Error::kFrameCorrupt, block_at, -1, "pcapng packet block too short");
      return false;
    }
    out->interface = r32(body.data());
    const std::uint32_t cap = r32(body.data() + 12);
    if (cap > body.size() - 20) {
      decoder_.Report(Error::kFrameTruncated, block_at, -1,
                      "pcapng packet of " + std::to_string(cap) + " bytes in a block of " + std::to_string(block_len));
      return false;
    }
    if (out->interface >= interfaces_.size()) {
      decoder_.Report(Error::kFrameCorrupt, block_at, -1,
                      "pcapng packet on undeclared interface " + std::to_string(out->interface));
      return false;
    }
    const std::uint64_t ticks = (std::uint64_t{r32(body.data() + 4)} << 32) | r32(body.data() + 8);
    out->time_s = static_cast<double>(ticks) / interfaces_[out->interface].ticks_per_second;
    out->frame = body.subspan(20, cap);
    out->offset = block_at + 8 + 20;
    return true;
  }
  // simple packet block: interface 0, no time stamp
  if (body.size() < 4 || interfaces_.empty()) {
    decoder_.Report(Error::kFrameCorrupt, block_at, -1, "pcapng simple packet block without interface");
    return false;
  }
  const std::size_t orig = r32(body.data());
  out->frame = body.subspan(4, std::min(orig, body.size() - 4));
  out->offset = block_at + 8 + 4;
  return true;
}

bool Reader::NextPcapngFrame() {
  const auto r32 = [this](const std::uint8_t* p) { return big_endian_ ? Be32(p) : Le32(p); };
  while (pos_ < data_.size()) {
    const std::size_t rem = data_.size() - pos_;
    const std::uint8_t* p = data_.data() + pos_;
    if (rem < 12) {
      Stop(Error::kFrameTruncated, pos_, "pcapng block cut short (" + std::to_string(rem) + " bytes left)");
      return false;
    }
    if (Le32(p) == kPcapngShb && !StartPcapngSection(p)) return false;
    const std::uint32_t type = r32(p);
    const std::uint32_t block_len = r32(p + 4);
    if (block_len < 12 || block_len % 4 != 0) {
      Stop(Error::kFrameCorrupt, pos_, "pcapng block length " + std::to_string(block_len) + " impossible");
      return false;
    }
    if (block_len > rem) {
      Stop(Error::kFrameTruncated, pos_,
           "pcapng block of " + std::to_string(block_len) + " bytes, " + std::to_string(rem) + " left in the file");
      return false;
    }
    const std::size_t block_at = pos_;
    const auto body = data_.subspan(pos_ + 8, block_len - 12);
    pos_ += block_len;
    if (type == 1) {  // interface description
      AddPcapngInterface(body);
      continue;
    }
    if (type != 6 && type != 3) continue;  // not a packet block
    ++stats_.frames;
    PcapngFrame packet;
    if (!PcapngPacket(type, body, block_at, block_len, &packet)) continue;
    std::span<const std::uint8_t> payload;
    std::uint64_t payload_offset = 0;
    if (UdpPayload(interfaces_[packet.interface].link_type, packet.frame, packet.offset, &payload, &payload_offset)) {
      decoder_.Reset(payload, payload_offset, packet.time_s);
      return true;
    }
  }
  return false;
}

bool Reader::UdpPayload(int link_type, std::span<const std::uint8_t> f, std::uint64_t offset,
                        std::span<const std::uint8_t>* payload, std::uint64_t* payload_offset) {
  std::size_t ip = 0;
  std::uint32_t ethertype = 0;
  if (!LinkHeader(link_type, f, &ip, &ethertype)) {
    decoder_.Report(Error::kFrameCorrupt, offset, -1,
                    "link type " + std::to_string(link_type) + " not supported; reading stops");
    done_ = true;
    pos_ = data_.size();
    return false;
  }
  if (ethertype != 0x0800 || f.size() < ip + 20 || (f[ip] >> 4) != 4) {
    ++stats_.frames_not_udp;
    return false;
  }
  const std::size_t ihl = (f[ip] & 0x0FU) * 4U;
  if (ihl < 20 || f[ip + 9] != 17) {
    ++stats_.frames_not_udp;
    return false;
  }
  const std::uint32_t fragment = Be16(f.data() + ip + 6);
  if ((fragment & 0x2000U) || (fragment & 0x1FFFU)) {
    ++stats_.fragments;
    return false;
  }
  const std::size_t udp = ip + ihl;
  if (f.size() < udp + 8) {
    decoder_.Report(Error::kFrameTruncated, offset, -1, "UDP header cut short in the capture");
    return false;
  }
  if (options_.udp_port != 0 && Be16(f.data() + udp + 2) != options_.udp_port) {
    ++stats_.frames_not_udp;
    return false;
  }
  const std::size_t udp_len = Be16(f.data() + udp + 4);
  if (udp_len < 8) {
    decoder_.Report(Error::kFrameCorrupt, offset + udp, -1, "UDP length " + std::to_string(udp_len) + " < 8");
    return false;
  }
  if (udp + udp_len > f.size()) {
    decoder_.Report(Error::kFrameTruncated, offset + udp, -1,
                    "UDP datagram of " + std::to_string(udp_len) + " bytes, " + std::to_string(f.size() - udp) +
                        " captured; skipped");
    return false;
  }
  *payload = f.subspan(udp + 8, udp_len - 8);
  *payload_offset = offset + udp + 8;
  return true;
}

}  // namespace ssrbias::io::asterix
