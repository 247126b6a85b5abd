// Framings detected from the content, what real streams contain (A/B
// duplicates, interleaved categories, records without position, midnight),
// and malformed frames.
#include "asterix_test_util.hpp"

#include "ssrbias/io/csv_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace ssrbias::io::asterix {
namespace {

using testing::Block;
using testing::Bytes;
using testing::Concat;
using testing::Encode048;
using testing::Plot048;
using testing::ReadBytes;

/// N datagrams, each: a CAT034 sector message, a foreign category, a CAT048
/// block of `per` plots.
std::vector<Bytes> Datagrams(int n, int per, double t0) {
  std::vector<Bytes> out;
  for (int i = 0; i < n; ++i) {
    Bytes plots;
    for (int k = 0; k < per; ++k) {
      const Bytes rec = Encode048(Plot048(std::fmod(t0 + i + 0.01 * k, 86400.0), 0x400000U + k,
                                          50000.0 + 1000.0 * k, 10.0 * k));
      plots.insert(plots.end(), rec.begin(), rec.end());
    }
    // Sector crossing message: 010, 000, 030.
    const auto tod = static_cast<std::uint32_t>(std::fmod(t0 + i, 86400.0) * 128.0);
    Bytes d = Block(34, {0xE0, 0x19, 0x0B, 0x02, static_cast<std::uint8_t>(tod >> 16),
                         static_cast<std::uint8_t>(tod >> 8), static_cast<std::uint8_t>(tod)});
    const Bytes foreign = Block(240, {1, 2, 3, 4, 5});
    d.insert(d.end(), foreign.begin(), foreign.end());
    EXPECT_TRUE(AppendDataBlock(48, plots, &d));
    out.push_back(d);
  }
  return out;
}

Bytes AsPcap(const std::vector<Bytes>& dgrams, double t0, double dt = 1.0) {
  Bytes f;
  AppendPcapHeader(&f);
  for (std::size_t i = 0; i < dgrams.size(); ++i) AppendPcapUdp(t0 + dt * i, dgrams[i], &f);
  return f;
}
Bytes AsPcapng(const std::vector<Bytes>& dgrams, double t0) {
  Bytes f;
  AppendPcapngHeader(&f);
  for (std::size_t i = 0; i < dgrams.size(); ++i) AppendPcapngUdp(t0 + i, dgrams[i], &f);
  return f;
}
Bytes AsFinal(const std::vector<Bytes>& dgrams, double t0) {
  Bytes f;
  for (std::size_t i = 0; i < dgrams.size(); ++i) AppendFinalRecord(t0 + i, dgrams[i], &f);
  return f;
}
Bytes AsRaw(const std::vector<Bytes>& dgrams) { return testing::Join(dgrams); }

TEST(AsterixReader, EveryFramingDetectedAndDecodedAlike) {
  const auto dgrams = Datagrams(5, 4, 36000.0);
  const struct {
    Framing framing;
    Bytes file;
  } cases[] = {{Framing::kRaw, AsRaw(dgrams)},
               {Framing::kFinal, AsFinal(dgrams, 36000.0)},
               {Framing::kPcap, AsPcap(dgrams, 1.7e9)},
               {Framing::kPcapng, AsPcapng(dgrams, 1.7e9)}};
  std::vector<Record> reference;
  for (const auto& c : cases) {
    EXPECT_EQ(DetectFraming(c.file), c.framing);
    const auto all = ReadBytes(c.file);
    EXPECT_EQ(all.framing, c.framing);
    EXPECT_TRUE(all.issues.empty()) << all.issues.front().message;
    EXPECT_EQ(all.unknown_issues.size(), 1U);  // the foreign category, reported once
    EXPECT_EQ(all.decode.total_errors(), 0U);
    ASSERT_EQ(all.records.size(), 5U * 5U) << ToString(c.framing);  // 1 CAT034 + 4 CAT048 each
    EXPECT_EQ(all.decode.blocks_skipped_by_category[240], 5U);
    EXPECT_EQ(all.stats.frames, c.framing == Framing::kRaw ? 1U : 5U);
    if (reference.empty()) {
      reference = all.records;
      continue;
    }
    for (std::size_t i = 0; i < reference.size(); ++i) {
      EXPECT_EQ(all.records[i].category, reference[i].category);
      EXPECT_EQ(all.records[i].cat048.range_m, reference[i].cat048.range_m);
      EXPECT_EQ(all.records[i].cat048.aircraft_address, reference[i].cat048.aircraft_address);
      EXPECT_EQ(all.records[i].cat048.time_of_day_s, reference[i].cat048.time_of_day_s);
    }
  }
  // Frame times: pcap capture time, final recording time of day.
  EXPECT_DOUBLE_EQ(ReadBytes(AsPcap(dgrams, 1.7e9)).records[5].frame_time_s, 1.7e9 + 1.0);
  EXPECT_DOUBLE_EQ(ReadBytes(AsFinal(dgrams, 36000.0)).records[5].frame_time_s, 36001.0);
  EXPECT_TRUE(std::isnan(ReadBytes(AsRaw(dgrams)).records[5].frame_time_s));
}

TEST(AsterixReader, BigEndianAndNanosecondPcap) {
  const auto dgrams = Datagrams(2, 1, 100.0);
  Bytes le = AsPcap(dgrams, 1000.25);
  // Rewrite the little-endian µs file as big-endian ns.
  Bytes be = le;
  auto swap32 = [&be](std::size_t at) {
    std::swap(be[at], be[at + 3]);
    std::swap(be[at + 1], be[at + 2]);
  };
  auto swap16 = [&be](std::size_t at) { std::swap(be[at], be[at + 1]); };
  be[0] = 0xA1; be[1] = 0xB2; be[2] = 0x3C; be[3] = 0x4D;
  swap16(4); swap16(6); swap32(8); swap32(12); swap32(16); swap32(20);
  std::size_t pos = 24;
  while (pos < be.size()) {
    const std::uint32_t incl = le[pos + 8] | (le[pos + 9] << 8) | (le[pos + 10] << 16);
    const std::uint32_t usec = le[pos + 4] | (le[pos + 5] << 8) | (le[pos + 6] << 16) | (le[pos + 7] << 24);
    const std::uint32_t nsec = usec * 1000U;
    swap32(pos);
    be[pos + 4] = static_cast<std::uint8_t>(nsec >> 24);
    be[pos + 5] = static_cast<std::uint8_t>(nsec >> 16);
    be[pos + 6] = static_cast<std::uint8_t>(nsec >> 8);
    be[pos + 7] = static_cast<std::uint8_t>(nsec);
    swap32(pos + 8);
    swap32(pos + 12);
    pos += 16 + incl;
  }
  const auto all = ReadBytes(be);
  EXPECT_EQ(all.framing, Framing::kPcap);
  ASSERT_EQ(all.records.size(), 4U);
  EXPECT_NEAR(all.records[2].frame_time_s, 1001.25, 1e-6);
}

/// The IPv4/UDP part of the frame AppendPcapUdp writes (after Ethernet).
Bytes IpPacket(const Bytes& payload) {
  Bytes one;
  AppendPcapUdp(0.0, payload, &one);
  return Bytes(one.begin() + 16 + 14, one.end());
}

/// A pcap of link type `link` whose frames are `prefix` + the IPv4 packet.
Bytes PcapWithLink(std::uint32_t link, const Bytes& prefix, const std::vector<Bytes>& dgrams) {
  Bytes f;
  AppendPcapHeader(&f);
  f[20] = static_cast<std::uint8_t>(link);
  f[21] = static_cast<std::uint8_t>(link >> 8);
  for (std::size_t i = 0; i < dgrams.size(); ++i) {
    Bytes frame = prefix;
    const Bytes ip = IpPacket(dgrams[i]);
    frame.insert(frame.end(), ip.begin(), ip.end());
    const std::uint32_t n = static_cast<std::uint32_t>(frame.size());
    const std::uint32_t sec = 100 + static_cast<std::uint32_t>(i);
    for (const std::uint32_t v : {sec, 0U, n, n}) {
      for (int k = 0; k < 4; ++k) f.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
    }
    f.insert(f.end(), frame.begin(), frame.end());
  }
  return f;
}

TEST(AsterixReader, LinkLayersVlanCookedRawAndLoopback) {
  const auto dgrams = Datagrams(3, 2, 100.0);
  Bytes eth(12, 0x02);
  Bytes vlan = eth;
  for (const std::uint8_t b : {0x81, 0x00, 0x00, 0x2A, 0x81, 0x00, 0x00, 0x2B, 0x08, 0x00}) vlan.push_back(b);
  Bytes sll(14, 0);
  sll.push_back(0x08);
  sll.push_back(0x00);
  Bytes sll2{0x08, 0x00};
  sll2.resize(20, 0);
  const Bytes null_le{2, 0, 0, 0};
  const struct {
    const char* name;
    std::uint32_t link;
    Bytes prefix;
  } cases[] = {{"ethernet_qinq", 1, vlan}, {"linux_sll", 113, sll}, {"linux_sll2", 276, sll2},
               {"raw_ipv4", 101, {}}, {"bsd_loopback", 0, null_le}};
  for (const auto& c : cases) {
    const auto all = ReadBytes(PcapWithLink(c.link, c.prefix, dgrams));
    EXPECT_EQ(all.records.size(), 3U * 3U) << c.name;
    EXPECT_TRUE(all.issues.empty()) << c.name << ": " << all.issues.front().message;
    EXPECT_EQ(all.stats.frames_not_udp, 0U) << c.name;
  }
  // An unsupported link type ends the read with one located message.
  const auto other = ReadBytes(PcapWithLink(147, {}, dgrams));
  EXPECT_EQ(other.records.size(), 0U);
  ASSERT_EQ(other.issues.size(), 1U);
  EXPECT_NE(other.issues[0].message.find("link type 147 not supported"), std::string::npos);
}

TEST(AsterixReader, PcapngNanosecondResolutionAndSeveralInterfaces) {
  const auto dgrams = Datagrams(2, 1, 100.0);
  Bytes f;
  AppendPcapngHeader(&f);  // interface 0: µs
  // Interface 1: Ethernet with if_tsresol = 9 (ns).
  for (const std::uint32_t v : {1U, 32U}) {
    for (int k = 0; k < 4; ++k) f.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  for (const std::uint8_t b : {1, 0, 0, 0, 0xFF, 0xFF, 0, 0, 9, 0, 1, 0, 9, 0, 0, 0, 0, 0, 0, 0}) f.push_back(b);
  for (int k = 0; k < 4; ++k) f.push_back(static_cast<std::uint8_t>(32U >> (8 * k)));
  // A packet on interface 1: the writer's µs ticks for 5,250,000 s
  // (5.25e12) read as ns ticks are 5250 s.
  Bytes epb;
  AppendPcapngUdp(5250000.0, dgrams[0], &epb);
  epb[8] = 1;  // interface id 1
  f.insert(f.end(), epb.begin(), epb.end());
  AppendPcapngUdp(7.5, dgrams[1], &f);  // interface 0, µs
  const auto all = ReadBytes(f);
  ASSERT_EQ(all.records.size(), 4U);
  EXPECT_TRUE(all.issues.empty()) << all.issues.front().message;
  EXPECT_NEAR(all.records[0].frame_time_s, 5250.0, 1e-6);
  EXPECT_NEAR(all.records[2].frame_time_s, 7.5, 1e-6);
  // A packet on an undeclared interface is reported and skipped.
  Bytes g;
  AppendPcapngHeader(&g);
  Bytes bad;
  AppendPcapngUdp(1.0, dgrams[0], &bad);
  bad[8] = 5;
  g.insert(g.end(), bad.begin(), bad.end());
  AppendPcapngUdp(2.0, dgrams[1], &g);
  const auto some = ReadBytes(g);
  EXPECT_EQ(some.records.size(), 2U);
  EXPECT_EQ(some.decode.count(Error::kFrameCorrupt), 1U);
}

TEST(AsterixReader, UnknownContentIsRefusedAtOpen) {
  const std::string text = "time_s,radar,range_m\n1,R1,1000\n";
  EXPECT_THROW(Reader(Bytes(text.begin(), text.end()), "plots.csv"), IoError);
  EXPECT_THROW(Reader(Bytes{}, "empty"), IoError);
  EXPECT_THROW(Reader("/nonexistent/file.ast"), IoError);
  try {
    Reader r(Bytes(text.begin(), text.end()), "plots.csv");
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("plots.csv: not an ASTERIX recording"), std::string::npos);
  }
}

TEST(AsterixReader, OpensAFileByPath) {
  const auto path = std::filesystem::temp_directory_path() / "ssrbias_asterix_reader_test.pcap";
  const Bytes file = AsPcap(Datagrams(3, 2, 500.0), 10.0);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  Reader reader(path.string());
  Record r;
  int n = 0;
  while (reader.Next(&r)) ++n;
  EXPECT_EQ(n, 9);
  EXPECT_EQ(reader.bytes_consumed(), file.size());
  std::filesystem::remove(path);
}

TEST(AsterixReader, ABDuplicatesWithinTheWindowAreDroppedAndCounted) {
  // Each datagram sent on A and on B 2 ms later; then one repeated 10 s later
  // (outside the window: kept).
  const auto dgrams = Datagrams(4, 3, 1000.0);
  Bytes f;
  AppendPcapHeader(&f);
  for (std::size_t i = 0; i < dgrams.size(); ++i) {
    AppendPcapUdp(100.0 + i, dgrams[i], &f, 8600);
    AppendPcapUdp(100.002 + i, dgrams[i], &f, 8601);
  }
  AppendPcapUdp(114.0, dgrams[0], &f);
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 4U * 4U + 4U);
  EXPECT_EQ(all.stats.duplicates, 4U * 4U);
  // Without the filter everything comes through.
  ReaderOptions keep;
  keep.duplicate_window_s = 0.0;
  EXPECT_EQ(ReadBytes(f, keep).records.size(), 2U * 4U * 4U + 4U);
  // A port filter keeps only the A copies.
  ReaderOptions only_b;
  only_b.udp_port = 8601;
  const auto b = ReadBytes(f, only_b);
  EXPECT_EQ(b.records.size(), 4U * 4U);
  EXPECT_EQ(b.stats.frames_not_udp, 5U);
}

TEST(AsterixReader, DuplicatesInARawFileUseTheRecordTime) {
  const auto dgrams = Datagrams(2, 2, 2000.0);
  const Bytes raw = AsRaw({dgrams[0], dgrams[0], dgrams[1], dgrams[1]});
  const auto all = ReadBytes(raw);
  EXPECT_EQ(all.records.size(), 2U * 3U);
  EXPECT_EQ(all.stats.duplicates, 2U * 3U);
}

TEST(AsterixReader, DuplicateFilterIsBoundedAndForgets) {
  DuplicateFilter filter(1.0, 64);
  const Bytes a{1, 2, 3};
  const Bytes b{1, 2, 4};
  EXPECT_FALSE(filter.Seen(a, 48, 0.0));
  EXPECT_TRUE(filter.Seen(a, 48, 0.5));
  EXPECT_FALSE(filter.Seen(a, 34, 0.5));  // same bytes, other category
  EXPECT_FALSE(filter.Seen(b, 48, 0.5));
  EXPECT_FALSE(filter.Seen(a, 48, 2.0));  // beyond the window: remembered anew
  EXPECT_TRUE(filter.Seen(a, 48, 2.5));
  // Many distinct records through a small table: never a false duplicate.
  for (std::uint32_t i = 0; i < 100000; ++i) {
    const Bytes r{static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), static_cast<std::uint8_t>(i >> 16)};
    ASSERT_FALSE(filter.Seen(r, 48, 10.0 + i * 1e-3));
  }
}

TEST(AsterixReader, MidnightIsUnwrappedToTheSamePlotsShifted) {
  // The same 40 s of plots (four radars' worth of interleaving: times slightly
  // out of order) starting 20 s before midnight and at 10:00.
  auto recording = [](double t0) {
    std::vector<Bytes> dgrams;
    for (int i = 0; i < 40; ++i) {
      Bytes plots;
      for (int k = 0; k < 4; ++k) {
        const double t = std::fmod(t0 + i + 0.3 * k - 0.5 * (k % 2), 86400.0);
        const Bytes rec = Encode048(Plot048(t, 0x100 + k, 60000.0 + 250.0 * i, 3.0 * i));
        plots.insert(plots.end(), rec.begin(), rec.end());
      }
      Bytes block;
      EXPECT_TRUE(AppendDataBlock(48, plots, &block));
      dgrams.push_back(block);
    }
    return AsFinal(dgrams, std::fmod(t0, 86400.0));
  };
  const auto midnight = ReadBytes(recording(86400.0 - 20.0));
  const auto morning = ReadBytes(recording(36000.0));
  ASSERT_EQ(midnight.records.size(), 160U);
  ASSERT_EQ(morning.records.size(), midnight.records.size());
  EXPECT_EQ(midnight.stats.day_wraps, 1U);
  EXPECT_EQ(morning.stats.day_wraps, 0U);
  const double shift = midnight.records[0].time_s - morning.records[0].time_s;
  EXPECT_DOUBLE_EQ(shift, 86400.0 - 20.0 - 36000.0);
  for (std::size_t i = 0; i < morning.records.size(); ++i) {
    const auto& a = midnight.records[i];
    const auto& b = morning.records[i];
    EXPECT_NEAR(a.time_s - b.time_s, shift, 1e-6) << i;
    EXPECT_EQ(a.cat048.range_m, b.cat048.range_m);
    EXPECT_EQ(a.cat048.azimuth_deg, b.cat048.azimuth_deg);
    EXPECT_EQ(a.cat048.aircraft_address, b.cat048.aircraft_address);
    if (i > 0) {
      EXPECT_LT(std::fabs(a.time_s - midnight.records[i - 1].time_s), 5.0) << "continuous clock at " << i;
    }
  }
  EXPECT_GT(midnight.records.back().time_s, 86400.0);
}

TEST(AsterixReader, AGarbledTimeDoesNotMoveTheClockButAGapReanchors) {
  DayUnwrapper clock(300.0, 4);
  EXPECT_DOUBLE_EQ(clock.Unwrap(86390.0), 86390.0);
  EXPECT_DOUBLE_EQ(clock.Unwrap(5.0), 86405.0);       // midnight
  EXPECT_DOUBLE_EQ(clock.Unwrap(40000.0), 40000.0 + 86400.0);  // garbled: 11 h away, nearest day
  EXPECT_DOUBLE_EQ(clock.Unwrap(6.0), 86406.0);       // the clock did not move
  EXPECT_EQ(clock.jumps(), 1U);
  // A real gap of 2 h: after 4 records in a row the clock follows.
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(clock.Unwrap(7200.0 + i), 86400.0 + 7200.0 + i);
  EXPECT_DOUBLE_EQ(clock.Unwrap(7300.0), 86400.0 + 7300.0);
  EXPECT_EQ(clock.jumps(), 5U);
  EXPECT_EQ(clock.wraps(), 1U);
}

TEST(AsterixReader, RecordsWithoutPositionOrAddressAreDecodedAsSuch) {
  Cat048Report no_position = Plot048(10.0, 0x123456, 1000.0, 1.0);
  no_position.range_m.reset();
  no_position.azimuth_deg.reset();
  Cat048Report no_address = Plot048(10.0, 0, 1000.0, 1.0);
  no_address.aircraft_address.reset();
  Cat048Report garbled = Plot048(10.0, 0x654321, 2000.0, 2.0);
  garbled.mode_3a->garbled = true;
  Bytes recs;
  for (const auto& r : {no_position, no_address, garbled}) {
    const Bytes b = Encode048(r);
    recs.insert(recs.end(), b.begin(), b.end());
  }
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(48, recs, &block));
  const auto all = ReadBytes(block);
  ASSERT_EQ(all.records.size(), 3U);
  EXPECT_FALSE(all.records[0].cat048.has_position());
  EXPECT_TRUE(all.records[1].cat048.has_position());
  EXPECT_FALSE(all.records[1].cat048.aircraft_address);
  EXPECT_FALSE(all.records[2].cat048.mode_3a->usable());
}

// ----------------------------------------------------------------- malformed frames

TEST(AsterixReader, PcapRecordCutShortEndsTheReadLocated) {
  const auto dgrams = Datagrams(3, 2, 100.0);
  Bytes f = AsPcap(dgrams, 50.0);
  const std::size_t third = f.size() - (16 + 42 + dgrams[2].size());
  f.resize(f.size() - 10);
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 2U * 3U);
  ASSERT_EQ(all.issues.size(), 1U);
  EXPECT_EQ(all.issues[0].error, Error::kFrameTruncated);
  EXPECT_EQ(all.issues[0].offset, third);
  EXPECT_NE(all.issues[0].message.find("left in the file"), std::string::npos) << all.issues[0].message;
  // Cut inside a record header.
  Bytes g = AsPcap(dgrams, 50.0);
  g.resize(third + 7);
  const auto cut = ReadBytes(g);
  EXPECT_EQ(cut.records.size(), 2U * 3U);
  EXPECT_EQ(cut.decode.count(Error::kFrameTruncated), 1U);
}

TEST(AsterixReader, PcapImpossibleLengthStops) {
  Bytes f = AsPcap(Datagrams(2, 1, 100.0), 50.0);
  f[24 + 8] = 0xFF;  // first record: incl_len 0x....FF
  f[24 + 11] = 0x7F;
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 0U);
  ASSERT_EQ(all.issues.size(), 1U);
  EXPECT_EQ(all.issues[0].error, Error::kFrameCorrupt);
  EXPECT_EQ(all.issues[0].offset, 24U);
}

TEST(AsterixReader, SnaplenTruncatedDatagramSkippedNextOneRead) {
  const auto dgrams = Datagrams(2, 2, 100.0);
  Bytes f;
  AppendPcapHeader(&f);
  Bytes one;
  AppendPcapUdp(1.0, dgrams[0], &one);
  // Keep the record but capture only 60 bytes of the frame (snap length).
  one.resize(16 + 60);
  one[8] = 60; one[9] = 0; one[10] = 0; one[11] = 0;
  f.insert(f.end(), one.begin(), one.end());
  AppendPcapUdp(2.0, dgrams[1], &f);
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 3U);
  EXPECT_EQ(all.decode.count(Error::kFrameTruncated), 1U);
}

TEST(AsterixReader, NonUdpFramesAndFragmentsAreSkipped) {
  const auto dgrams = Datagrams(2, 1, 100.0);
  Bytes f;
  AppendPcapHeader(&f);
  AppendPcapUdp(1.0, dgrams[0], &f);
  // An ARP frame, a TCP segment and a fragment.
  Bytes arp;
  AppendPcapUdp(1.1, dgrams[0], &arp);
  arp[16 + 12] = 0x08;
  arp[16 + 13] = 0x06;
  Bytes tcp;
  AppendPcapUdp(1.2, dgrams[0], &tcp);
  tcp[16 + 14 + 9] = 6;
  Bytes frag;
  AppendPcapUdp(1.3, dgrams[0], &frag);
  frag[16 + 14 + 6] = 0x20;  // more fragments
  for (const Bytes* b : {&arp, &tcp, &frag}) f.insert(f.end(), b->begin(), b->end());
  AppendPcapUdp(2.0, dgrams[1], &f);
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 4U);
  EXPECT_EQ(all.stats.frames_not_udp, 2U);
  EXPECT_EQ(all.stats.fragments, 1U);
  EXPECT_EQ(all.decode.total_errors(), 0U);
}

TEST(AsterixReader, BadLenInsideADatagramSkipsToTheNextDatagram) {
  auto dgrams = Datagrams(3, 2, 100.0);
  dgrams[1][2] = 0xFF;  // first block's LEN low byte: past the datagram
  const auto all = ReadBytes(AsPcap(dgrams, 10.0));
  EXPECT_EQ(all.records.size(), 2U * 3U);
  ASSERT_EQ(all.issues.size(), 1U);
  EXPECT_EQ(all.issues[0].error, Error::kBlockLengthPastEnd);
  // Located in the file: header, first record, second record header + L2-L4.
  const std::uint64_t second_payload = 24 + (16 + 42 + dgrams[0].size()) + 16 + 42;
  EXPECT_EQ(all.issues[0].offset, second_payload);
}

TEST(AsterixReader, FinalRecordWithoutTrailerResynchronises) {
  const auto dgrams = Datagrams(3, 2, 100.0);
  const std::size_t first = 8 + dgrams[0].size() + 4;
  // A good first record, then a broken one: resynchronised after its trailer.
  Bytes g = AsFinal(dgrams, 100.0);
  const std::size_t second = first;
  g[second + 1] = 0x05;  // second record's length too small (5)
  const auto res = ReadBytes(g);
  ASSERT_EQ(res.framing, Framing::kFinal);
  EXPECT_EQ(res.decode.count(Error::kFrameCorrupt), 1U);
  EXPECT_EQ(res.records.size(), 2U * 3U);
  ASSERT_FALSE(res.issues.empty());
  EXPECT_EQ(res.issues[0].offset, second);
  // Final record cut short at the end.
  Bytes h = AsFinal(dgrams, 100.0);
  h.resize(h.size() - 3);
  const auto cut = ReadBytes(h);
  EXPECT_EQ(cut.records.size(), 2U * 3U);
  EXPECT_EQ(cut.decode.count(Error::kFrameTruncated), 1U);
}

TEST(AsterixReader, PcapngCorruptBlockLengthStops) {
  Bytes f = AsPcapng(Datagrams(2, 1, 100.0), 5.0);
  f[28 + 20 + 4] = 0x0D;  // first packet block: length not a multiple of 4
  const auto all = ReadBytes(f);
  EXPECT_EQ(all.records.size(), 0U);
  EXPECT_EQ(all.decode.count(Error::kFrameCorrupt), 1U);
}

}  // namespace
}  // namespace ssrbias::io::asterix
