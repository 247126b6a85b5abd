// CAT001 (edition 1.4) plots: known answers of records built byte by byte
// from the specification (shared/asterix-specs/cat001-1.4.ast), the plot/track
// UAP choice by I001/020 TYP, the round trip through the encoder, malformed
// records (counted, never a crash), I001/141's expansion across its 512 s
// wrap and midnight, and the block's pass-through unchanged.
#include "asterix_test_util.hpp"

#include "ssrbias/io/asterix_encode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias::io::asterix {
namespace {

using testing::Block;
using testing::Bytes;
using testing::Concat;
using testing::DecodeFrame;

// A plot with FRN 1-7, 8 (050), 10 (131), 12 (100), 14 (030), 15 (150) and
// 20 (SP), then a second record that must start exactly where it ends.
Bytes PlotAllKinds() {
  return Block(1, {
      0xFF, 0xAB, 0x84,        // FSPEC: FRN1-7 | 8,10,12,14 | 15,20
      0x08, 0x2A,              // 010 SAC 8 SIC 42
      0x35, 0x68,              // 020 plot, SSR+PSR, SPI, FX | DS1/DS2 3, MI
      0x12, 0x34, 0x40, 0x00,  // 040 RHO 0x1234/128 NM, THETA 90°
      0x4F, 0xC1,              // 070 G, code 7701
      0x3F, 0xFB,              // 090 FL −5/4
      0x03, 0x40,              // 130 repetitive-FX: two octets
      0xFF, 0xFF,              // 141 65535/128 s
      0x12, 0x34,              // 050
      0xF6,                    // 131
      0x00, 0x11, 0x22, 0x33,  // 100
      0x05, 0x82,              // 030 repetitive-FX: two octets
      0x80,                    // 150
      0x03, 0xAA, 0xBB,        // SP, length 3
      0x80, 0x08, 0x2B,        // second record: 010 only
  });
}

TEST(AsterixCat001, PlotKnownAnswers) {
  const auto d = DecodeFrame(PlotAllKinds());
  ASSERT_TRUE(d.issues.empty()) << d.issues[0].message;
  ASSERT_EQ(d.records.size(), 2U);
  const Cat001Report& r = d.records[0].cat001;
  EXPECT_EQ(d.records[0].category, Category::kCat001);
  EXPECT_EQ(*r.source, (DataSource{8, 42}));
  ASSERT_TRUE(r.descriptor.has_value());
  EXPECT_FALSE(r.descriptor->track);
  EXPECT_EQ(r.descriptor->ssrpsr, 3);
  EXPECT_TRUE(r.descriptor->spi);
  EXPECT_TRUE(r.descriptor->has_second_octet);
  EXPECT_EQ(r.descriptor->ds1ds2, 3);
  EXPECT_TRUE(r.descriptor->mi);
  EXPECT_FALSE(r.descriptor->tst);
  EXPECT_TRUE(r.descriptor->secondary());
  EXPECT_DOUBLE_EQ(*r.range_m, 0x1234 / 128.0 * 1852.0);
  EXPECT_DOUBLE_EQ(*r.azimuth_deg, 90.0);
  EXPECT_EQ(r.mode_3a->code, 07701);
  EXPECT_TRUE(r.mode_3a->garbled);
  EXPECT_FALSE(r.mode_3a->not_validated);
  EXPECT_DOUBLE_EQ(*r.flight_level, -1.25);
  EXPECT_DOUBLE_EQ(*r.truncated_time_s, 65535.0 / 128.0);
  EXPECT_FALSE(d.records[0].time_of_day_s().has_value());  // truncated: expanded downstream
  EXPECT_EQ(d.records[0].bytes.size(), PlotAllKinds().size() - 3 - 3);
  EXPECT_EQ(d.records[1].cat001.source->sic, 43);
  EXPECT_EQ(d.stats.records_by_category[1], 2U);
}

TEST(AsterixCat001, TrackRecordFollowsTheTrackUap) {
  // The track UAP's FRN 3-5 are 161 (2), 040 (4), 042 (4): 10 bytes where the
  // plot UAP's 040, 070, 090 would take 8, so the next record shows which was used.
  const Bytes frame = Block(1, {
      0xF8, 0x08, 0x2A, 0xA0,  // FSPEC FRN1-5; 010; 020 track, sole SSR
      0x01, 0x23,              // 161
      0x12, 0x34, 0x40, 0x00,  // 040
      0x00, 0x10, 0xFF, 0xF0,  // 042
      0xE0, 0x08, 0x2B, 0x20, 0x00, 0x80, 0x80, 0x00,  // a plot: 010, 020, 040
  });
  const auto d = DecodeFrame(frame);
  ASSERT_TRUE(d.issues.empty()) << d.issues[0].message;
  ASSERT_EQ(d.records.size(), 2U);
  EXPECT_TRUE(d.records[0].cat001.is_track());
  EXPECT_EQ(d.records[0].cat001.descriptor->ssrpsr, 2);
  EXPECT_FALSE(d.records[0].cat001.has_position());  // tracks are stepped over, not decoded
  EXPECT_EQ(d.records[0].bytes.size(), 14U);
  EXPECT_FALSE(d.records[1].cat001.is_track());
  EXPECT_EQ(d.records[1].cat001.source->sic, 43);
  EXPECT_DOUBLE_EQ(*d.records[1].cat001.range_m, 1.0 * 1852.0);
  EXPECT_DOUBLE_EQ(*d.records[1].cat001.azimuth_deg, 180.0);
}

TEST(AsterixCat001, EncodeDecodeRoundTripsEveryField) {
  std::mt19937 rng(1001);
  for (int i = 0; i < 500; ++i) {
    Cat001Report r;
    r.source = DataSource{static_cast<std::uint8_t>(rng()), static_cast<std::uint8_t>(rng())};
    Cat001Descriptor desc;
    desc.sim = rng() & 1U;
    desc.ssrpsr = static_cast<std::uint8_t>(rng() % 4);
    desc.ant2 = rng() & 1U;
    desc.spi = rng() & 1U;
    desc.rab = rng() & 1U;
    desc.has_second_octet = rng() & 1U;
    if (desc.has_second_octet) {
      desc.tst = rng() & 1U;
      desc.ds1ds2 = static_cast<std::uint8_t>(rng() % 4);
      desc.me = rng() & 1U;
      desc.mi = rng() & 1U;
    }
    r.descriptor = desc;
    r.range_m = (rng() % 65536) / 128.0 * 1852.0;
    r.azimuth_deg = (rng() % 65536) * 360.0 / 65536.0;
    r.mode_3a = Mode3A{static_cast<std::uint16_t>(rng() % 4096), (rng() & 1U) != 0, (rng() & 1U) != 0,
                       (rng() & 1U) != 0};
    r.flight_level = (static_cast<int>(rng() % 16384) - 8192) * 0.25;
    r.flight_level_not_validated = rng() & 1U;
    r.flight_level_garbled = rng() & 1U;
    r.truncated_time_s = (rng() % 65536) / 128.0;
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat001(r, &rec, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(1, rec, &block));
    const auto d = DecodeFrame(block);
    ASSERT_EQ(d.records.size(), 1U);
    const Cat001Report& g = d.records[0].cat001;
    EXPECT_EQ(g.source, r.source);
    EXPECT_EQ(g.descriptor, r.descriptor);
    EXPECT_EQ(g.range_m, r.range_m);
    EXPECT_EQ(g.azimuth_deg, r.azimuth_deg);
    EXPECT_EQ(g.mode_3a, r.mode_3a);
    EXPECT_EQ(g.flight_level, r.flight_level);
    EXPECT_EQ(g.flight_level_not_validated, r.flight_level_not_validated);
    EXPECT_EQ(g.flight_level_garbled, r.flight_level_garbled);
    EXPECT_EQ(g.truncated_time_s, r.truncated_time_s);
    EXPECT_EQ(d.records[0].bytes.size(), rec.size());
  }
}

TEST(AsterixCat001, EncoderRefusesWhatDoesNotFit) {
  Bytes out;
  std::string error;
  Cat001Report r;
  r.range_m = 512.0 * 1852.0;  // RHO beyond 512 NM
  r.azimuth_deg = 0.0;
  EXPECT_FALSE(EncodeCat001(r, &out, &error));
  EXPECT_NE(error.find("I001/040: range outside [0, 512) NM"), std::string::npos) << error;
  r = {};
  r.truncated_time_s = 512.0;
  EXPECT_FALSE(EncodeCat001(r, &out, &error));
  EXPECT_NE(error.find("I001/141"), std::string::npos) << error;
  r = {};
  r.descriptor = Cat001Descriptor{};
  r.descriptor->track = true;
  EXPECT_FALSE(EncodeCat001(r, &out, &error));
  EXPECT_TRUE(out.empty());
}

struct Malformed001 {
  const char* name;
  Bytes frame;
  Error error;
  const char* text;
};

class AsterixCat001Malformed : public ::testing::TestWithParam<Malformed001> {};

TEST_P(AsterixCat001Malformed, CountedAndTheNextBlockStillDecodes) {
  const Malformed001& m = GetParam();
  const Bytes good = Block(1, {0x80, 0x08, 0x2B});
  const auto d = DecodeFrame(Concat({m.frame, good}));
  ASSERT_EQ(d.issues.size(), 1U) << m.name;
  EXPECT_EQ(d.issues[0].error, m.error) << d.issues[0].message;
  EXPECT_EQ(d.issues[0].offset, 3U);
  EXPECT_NE(d.issues[0].message.find(m.text), std::string::npos) << d.issues[0].message;
  EXPECT_EQ(d.stats.count(m.error), 1U);
  ASSERT_EQ(d.records.size(), 1U);
  EXPECT_EQ(d.records[0].cat001.source->sic, 43);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, AsterixCat001Malformed,
    ::testing::Values(
        Malformed001{"position_truncated", Block(1, {0xA0, 0x08, 0x2A, 0x12}), Error::kItemTruncated,
                     "CAT001 record: I001/040 needs 4 bytes, 1 left"},
        Malformed001{"descriptor_fx_runs_out", Block(1, {0x40, 0x01, 0x01}), Error::kItemTruncated,
                     "I001/020 needs 3 bytes"},
        Malformed001{"spare_frn_16", Block(1, {0x01, 0x01, 0x40}), Error::kUndefinedItem, "undefined FRN 16"},
        Malformed001{"random_field_sequencing", Block(1, {0x01, 0x01, 0x02}), Error::kUndefinedItem,
                     "undefined FRN 21"},
        Malformed001{"fspec_too_long", Block(1, {0x01, 0x01, 0x01, 0x00}), Error::kFspecTooLong, "FSPEC longer"},
        Malformed001{"track_truncated", Block(1, {0xF0, 0x08, 0x2A, 0x80, 0x01, 0x23, 0x12}),
                     Error::kItemTruncated, "needs 4 bytes, 1 left"}),
    [](const ::testing::TestParamInfo<Malformed001>& i) { return std::string(i.param.name); });

TEST(AsterixCat001, RandomCorruptionNeverCrashesOrOverruns) {
  const Bytes clean = PlotAllKinds();
  std::mt19937 rng(4001);
  for (int i = 0; i < 20000; ++i) {
    Bytes b = clean;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < flips; ++k) b[3 + rng() % (b.size() - 3)] = static_cast<std::uint8_t>(rng());
    b.resize(3 + rng() % (b.size() - 2));
    b[1] = static_cast<std::uint8_t>(b.size() >> 8);
    b[2] = static_cast<std::uint8_t>(b.size());
    const auto d = DecodeFrame(b);
    std::size_t used = 0;
    for (const auto& r : d.records) used += r.bytes.size();
    EXPECT_LE(used, b.size() - 3);
    EXPECT_EQ(d.stats.records + d.stats.total_errors() - d.stats.count(Error::kBlockLengthTooSmall) > 0 ||
                  b.size() == 3,
              true);
  }
}

// --------------------------------------------------------- I001/141 expansion

TEST(AsterixCat001, TruncatedTimeExpandsAcrossItsWrapBothWays) {
  constexpr double kPeriodStart = 70 * 512.0;  // 35840 s
  // Within one period.
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(170.0, 36000.0), kPeriodStart + 170.0);
  // The reference just before the wrap, the plot just after: forward.
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(1.0, kPeriodStart + 511.0), kPeriodStart + 512.0 + 1.0);
  // The reference just after the wrap, the plot just before: backward.
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(511.0, kPeriodStart + 1.0), kPeriodStart - 1.0);
  // Midnight: 86400 s is 168.75 periods, so the day's last period is 384 s.
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(1.0, 86399.0), 1.0);                     // forward into the next day
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(std::fmod(86399.0, 512.0), 1.0), 86399.0);  // backward into the day before
  EXPECT_DOUBLE_EQ(ExpandTruncatedTime(0.0, 86400.0 + 3.0), 0.0);  // a reference past midnight is taken mod a day
}

TEST(AsterixCat001, TruncatedTimeRecoversEveryTimeWithinTheStatedReach) {
  std::mt19937 rng(141);
  std::uniform_real_distribution<double> tod(0.0, 86400.0), gap(-190.0, 190.0);
  for (int i = 0; i < 200000; ++i) {
    const double t = std::nearbyint(tod(rng) * 128.0) / 128.0;
    if (t >= 86400.0) continue;
    double ref = t + gap(rng);
    if (ref < 0) ref += 86400.0;
    if (ref >= 86400.0) ref -= 86400.0;
    ASSERT_DOUBLE_EQ(ExpandTruncatedTime(std::fmod(t, 512.0), ref), t) << "t " << t << " ref " << ref;
  }
}

// ------------------------------------------------------------ pass-through

TEST(AsterixCat001, BlockPassesWholeThenItsRecordsDecode) {
  const Bytes block = PlotAllKinds();
  BlockDecoder d("test");
  d.SetPassBlocks(true);
  d.Reset(block, 0);
  Record r;
  ASSERT_TRUE(d.Next(&r));
  EXPECT_TRUE(r.whole_block);
  EXPECT_EQ(Bytes(r.bytes.begin(), r.bytes.end()), block);
  ASSERT_TRUE(d.Next(&r));
  EXPECT_FALSE(r.whole_block);
  EXPECT_EQ(r.category, Category::kCat001);
  ASSERT_TRUE(d.Next(&r));
  EXPECT_FALSE(d.Next(&r));
}

}  // namespace
}  // namespace ssrbias::io::asterix
