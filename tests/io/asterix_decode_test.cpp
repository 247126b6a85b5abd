// Known-answer tests of the ASTERIX decoder: records built byte by byte from
// the specifications' field definitions (shared/asterix-specs): LSBs, signs,
// FX chains, repetitive and compound items, SP/RE; and every malformed case.
#include "asterix_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias::io::asterix {
namespace {

using testing::Block;
using testing::Bytes;
using testing::Concat;
using testing::DecodeFrame;

// A CAT048 record with every kind of item: fixed, extended (020), compound
// (130, 120), repetitive (250), repetitive-FX (030), explicit (SP, RE), and a
// second record after it that must start exactly where the first ends.
Bytes Cat048AllKinds() {
  return Block(48, {
      0xFF, 0xB5, 0x45, 0x06,  // FSPEC: FRN1-7 | 8,10,11,13 | 16,20 | 27,28 (SP, RE)
      0x19, 0x0B,              // 010 SAC 25 SIC 11
      0x34, 0xBC, 0x41,        // 140 3456065/128 s
      0xA3, 0x0C,              // 020 TYP 5, RAB, FX | MI, FOE/FRI 2
      0x3C, 0x80, 0x40, 0x00,  // 040 RHO 15488/256 NM, THETA 16384·360/2^16
      0x0F, 0xC1,              // 070 code 7701
      0x7F, 0xFB,              // 090 G, FL −5/4
      0xC0, 0x12, 0x05,        // 130 compound: SRL, SRR
      0x3C, 0x4A, 0x2B,        // 220
      0x02,                    // 250 REP 2
      1, 2, 3, 4, 5, 6, 7, 0x40,
      8, 9, 10, 11, 12, 13, 14, 0x50,
      0xFA, 0xBC,              // 161 (spare bits set) TRN 0xABC
      0x00, 0x80, 0x80, 0x00,  // 200 GSP 128·2^-14 NM/s, HDG 180°
      0x03, 0x40,              // 030 repetitive-FX: two elements
      0xC0, 0x80, 0x05, 0x01, 0, 1, 0, 2, 0, 3,  // 120 compound: CAL, RDS (REP 1 × 6)
      0x04, 0xAA, 0xBB, 0xCC,  // SP, length 4
      0x03, 0x01, 0x02,        // RE, length 3
      // second record: 010, 040
      0x90, 0x19, 0x0C, 0x00, 0x00, 0xFF, 0xFF,
  });
}

TEST(AsterixDecode, Cat048EveryItemKindKnownAnswers) {
  const auto d = DecodeFrame(Cat048AllKinds());
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 2U);
  const Cat048Report& r = d.records[0].cat048;
  EXPECT_EQ(d.records[0].category, Category::kCat048);
  EXPECT_EQ(d.records[0].offset, 3U);
  ASSERT_TRUE(r.source);
  EXPECT_EQ(r.source->sac, 25);
  EXPECT_EQ(r.source->sic, 11);
  EXPECT_DOUBLE_EQ(*r.time_of_day_s, 3456065.0 / 128.0);
  ASSERT_TRUE(r.descriptor);
  EXPECT_EQ(r.descriptor->typ, 5);
  EXPECT_FALSE(r.descriptor->sim);
  EXPECT_TRUE(r.descriptor->rab);
  EXPECT_TRUE(r.field_monitor());
  EXPECT_TRUE(r.descriptor->has_second_octet);
  EXPECT_FALSE(r.descriptor->tst);
  EXPECT_TRUE(r.descriptor->mi);
  EXPECT_EQ(r.descriptor->foefri, 2);
  EXPECT_DOUBLE_EQ(*r.range_m, 15488.0 / 256.0 * 1852.0);
  EXPECT_DOUBLE_EQ(*r.azimuth_deg, 90.0);
  ASSERT_TRUE(r.mode_3a);
  EXPECT_EQ(r.mode_3a->code, 07701);
  EXPECT_TRUE(r.mode_3a->usable());
  EXPECT_DOUBLE_EQ(*r.flight_level, -1.25);
  EXPECT_FALSE(r.flight_level_not_validated);
  EXPECT_TRUE(r.flight_level_garbled);
  EXPECT_EQ(*r.aircraft_address, 0x3C4A2BU);
  EXPECT_EQ(*r.track_number, 0xABC);
  EXPECT_DOUBLE_EQ(*r.ground_speed_mps, 128.0 / 16384.0 * 1852.0);
  EXPECT_DOUBLE_EQ(*r.heading_deg, 180.0);
  // The walker landed exactly on the second record.
  const Cat048Report& s = d.records[1].cat048;
  EXPECT_EQ(s.source->sic, 12);
  EXPECT_DOUBLE_EQ(*s.range_m, 0.0);
  EXPECT_DOUBLE_EQ(*s.azimuth_deg, 65535.0 * 360.0 / 65536.0);
  EXPECT_FALSE(s.time_of_day_s);
  EXPECT_FALSE(s.aircraft_address);
  EXPECT_EQ(d.records[1].bytes.size(), 7U);
  EXPECT_EQ(d.stats.records, 2U);
  EXPECT_EQ(d.stats.blocks, 1U);
}

TEST(AsterixDecode, Cat048SignsAndGarbledMode3A) {
  // FL +1000.75 and the most negative level; Mode 3/A with V and G set.
  const auto d = DecodeFrame(Block(48, {0x0C, 0xCF, 0xA0, 0x0F, 0xA3,   // 070 V G code 07640; 090 +4003/4
                                        0x0C, 0x20, 0x00, 0x20, 0x00}));  // 070 L only; 090 −8192/4
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 2U);
  const auto& a = d.records[0].cat048;
  EXPECT_TRUE(a.mode_3a->not_validated);
  EXPECT_TRUE(a.mode_3a->garbled);
  EXPECT_FALSE(a.mode_3a->usable());
  EXPECT_EQ(a.mode_3a->code, 07640);
  EXPECT_DOUBLE_EQ(*a.flight_level, 4003.0 / 4.0);
  const auto& b = d.records[1].cat048;
  EXPECT_TRUE(b.mode_3a->smoothed);
  EXPECT_TRUE(b.mode_3a->usable());
  EXPECT_DOUBLE_EQ(*b.flight_level, -2048.0);
}

TEST(AsterixDecode, Cat034NorthMarkerKnownAnswers) {
  const auto d = DecodeFrame(Block(34, {
      0xFD, 0x10,              // FSPEC: 010 000 030 020 041 050 | 120
      0x19, 0x0B,              // 010
      0x01,                    // 000 north marker
      0x00, 0x01, 0x00,        // 030 2 s
      0x40,                    // 020 90°
      0x02, 0x00,              // 041 4 s
      0x88, 0x82, 0x40,        // 050: COM (NOGO, TSV), SSR
      0xFF, 0xF6, 0x20, 0x00, 0x00, 0xF0, 0x00, 0x00,  // 120 −10 m, 45°, −22.5°
  }));
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 1U);
  const Cat034Message& m = d.records[0].cat034;
  EXPECT_EQ(m.source->sac, 25);
  EXPECT_EQ(*m.message_type, 1);
  EXPECT_DOUBLE_EQ(*m.time_of_day_s, 2.0);
  EXPECT_DOUBLE_EQ(*m.sector_deg, 90.0);
  EXPECT_DOUBLE_EQ(*m.antenna_period_s, 4.0);
  ASSERT_TRUE(m.status);
  EXPECT_TRUE(m.status->nogo);
  EXPECT_TRUE(m.status->tsv);
  EXPECT_FALSE(m.status->rdpc);
  EXPECT_FALSE(m.status->psr);
  EXPECT_EQ(*m.status->ssr, 0x40);
  EXPECT_DOUBLE_EQ(*m.height_m, -10.0);
  EXPECT_DOUBLE_EQ(*m.lat_deg, 45.0);
  EXPECT_DOUBLE_EQ(*m.lon_deg, -22.5);
  EXPECT_DOUBLE_EQ(*d.records[0].time_of_day_s(), 2.0);
}

TEST(AsterixDecode, Cat062SystemTrackKnownAnswers) {
  const auto d = DecodeFrame(Block(62, {
      0xBF, 0x5D, 0x20,                    // 010 015 070 105 100 185 | 060 380 040 080 | 136
      0x19, 0x64,                          // 010
      0x07,                                // 015
      0x00, 0x00, 0x80,                    // 070 1 s
      0x00, 0x80, 0x00, 0x00, 0xFF, 0xF8, 0x00, 0x00,  // 105 45°, −2.8125°
      0x00, 0x00, 0x64, 0xFF, 0xFF, 0x9C,  // 100 50 m, −50 m
      0x01, 0x00, 0xFF, 0x00,              // 185 64, −64 m/s
      0x22, 0x00,                          // 060 CH, code 1000
      0xC1, 0x80,                          // 380 primary: ADR, ID | TIS
      0xAB, 0xCD, 0xEF,                    //   ADR
      1, 2, 3, 4, 5, 6,                    //   ID
      0x03, 0x00,                          //   TIS (extended, two octets)
      0x12, 0x34,                          // 040
      0x01, 0x01, 0x00,                    // 080 extended, three octets
      0x01, 0x40,                          // 136 FL 80
  }));
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 1U);
  const Cat062Track& t = d.records[0].cat062;
  EXPECT_EQ(t.source->sic, 100);
  EXPECT_EQ(*t.service_id, 7);
  EXPECT_DOUBLE_EQ(*t.time_of_day_s, 1.0);
  EXPECT_DOUBLE_EQ(*t.lat_deg, 45.0);
  EXPECT_DOUBLE_EQ(*t.lon_deg, -2.8125);
  EXPECT_DOUBLE_EQ(*t.x_m, 50.0);
  EXPECT_DOUBLE_EQ(*t.y_m, -50.0);
  EXPECT_DOUBLE_EQ(*t.vx_mps, 64.0);
  EXPECT_DOUBLE_EQ(*t.vy_mps, -64.0);
  EXPECT_TRUE(t.mode_3a->smoothed);
  EXPECT_EQ(t.mode_3a->code, 01000);
  EXPECT_EQ(*t.aircraft_address, 0xABCDEFU);
  EXPECT_EQ(*t.track_number, 0x1234);
  EXPECT_DOUBLE_EQ(*t.flight_level, 80.0);
}

TEST(AsterixDecode, Cat021AdsbKnownAnswers) {
  const auto d = DecodeFrame(Concat({
      Block(21, {
          0xCF, 0x19, 0x6B, 0x28,        // 010 040 071 130 131 | 080 073 | 140 090 070 145 | 155 160
          0x00, 0x01,                    // 010
          0x01, 0x00,                    // 040 extended, two octets
          0x00, 0x02, 0x00,              // 071 4 s
          0x20, 0x00, 0x00, 0xFF, 0x00, 0x00,              // 130 45°, −1.40625°
          0x10, 0x00, 0x00, 0x00, 0xFF, 0x00, 0x00, 0x00,  // 131 45°, −2.8125°
          0x40, 0x12, 0x34,              // 080
          0x00, 0x01, 0x80,              // 073 3 s
          0x00, 0x10,                    // 140 100 ft
          0x4F, 0xF3, 0x32,              // 090 NACv 2 NIC 7 | NICb 1 SIL 3 NACp 9 | SILS 1 SDA 2 GVA 1
          0x0F, 0xFF,                    // 070 7777
          0xFF, 0xFC,                    // 145 −1 FL
          0x7F, 0xC0,                    // 155 −64 × 6.25 ft/min
          0x01, 0x00, 0x20, 0x00,        // 160 256·2^-14 NM/s, 45°
      }),
      Block(21, {0x84, 0x00, 0x02, 0x20, 0x00, 0x00, 0xFF, 0x00, 0x00}),  // 010 130 only
  }));
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 2U);
  const Cat021Report& a = d.records[0].cat021;
  EXPECT_EQ(a.source->sic, 1);
  EXPECT_DOUBLE_EQ(*a.time_of_applicability_position_s, 4.0);
  EXPECT_DOUBLE_EQ(*a.time_of_reception_position_s, 3.0);
  EXPECT_DOUBLE_EQ(*a.position_time_s(), 4.0);
  EXPECT_TRUE(a.high_resolution_position);
  EXPECT_DOUBLE_EQ(*a.lat_deg, 45.0);
  EXPECT_DOUBLE_EQ(*a.lon_deg, -2.8125);
  EXPECT_EQ(*a.target_address, 0x401234U);
  EXPECT_DOUBLE_EQ(*a.geometric_height_m, 30.48);
  ASSERT_TRUE(a.quality);
  EXPECT_EQ(a.quality->nucr_nacv, 2);
  EXPECT_EQ(a.quality->nucp_nic, 7);
  EXPECT_EQ(a.quality->nic_baro, 1);
  EXPECT_EQ(a.quality->sil, 3);
  EXPECT_EQ(a.quality->nacp, 9);
  EXPECT_EQ(a.quality->sil_supplement, 1);
  EXPECT_EQ(a.quality->sda, 2);
  EXPECT_EQ(a.quality->gva, 1);
  EXPECT_EQ(a.mode_3a->code, 07777);
  EXPECT_DOUBLE_EQ(*a.flight_level, -1.0);
  EXPECT_DOUBLE_EQ(*a.barometric_vertical_rate_mps, -400.0 * 0.3048 / 60.0);
  EXPECT_DOUBLE_EQ(*a.ground_speed_mps, 256.0 / 16384.0 * 1852.0);
  EXPECT_DOUBLE_EQ(*a.track_angle_deg, 45.0);
  const Cat021Report& b = d.records[1].cat021;
  EXPECT_FALSE(b.high_resolution_position);
  EXPECT_DOUBLE_EQ(*b.lat_deg, 45.0);
  EXPECT_DOUBLE_EQ(*b.lon_deg, -1.40625);
  EXPECT_FALSE(b.position_time_s());
}

TEST(AsterixDecode, Cat063SensorStatusKnownAnswers) {
  const auto d = DecodeFrame(Block(63, {
      0xB7, 0x80,              // 010 030 050 070 080 | 081
      0x01, 0x02,              // 010
      0x00, 0x00, 0x80,        // 030 1 s
      0x19, 0x0B,              // 050
      0xFF, 0xF6,              // 070 −10 ms
      0x00, 0x64, 0xFF, 0x80,  // 080 SRG 100e-5, SRB −128/128 NM
      0x00, 0xB6,              // 081 182·360/2^16 °
  }));
  ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
  ASSERT_EQ(d.records.size(), 1U);
  const Cat063Status& s = d.records[0].cat063;
  EXPECT_EQ(s.source->sic, 2);
  EXPECT_DOUBLE_EQ(*s.time_of_day_s, 1.0);
  EXPECT_EQ(s.sensor->sac, 25);
  EXPECT_EQ(s.sensor->sic, 11);
  EXPECT_DOUBLE_EQ(*s.time_bias_s, -0.010);
  EXPECT_DOUBLE_EQ(*s.range_gain, 100e-5);
  EXPECT_DOUBLE_EQ(*s.range_bias_m, -1852.0);
  EXPECT_DOUBLE_EQ(*s.azimuth_bias_deg, 182.0 * 360.0 / 65536.0);
}

TEST(AsterixDecode, SeveralBlocksAndInterleavedCategories) {
  const Bytes frame = Concat({
      Block(34, {0xC0, 0x19, 0x0B, 0x02}),                  // sector crossing
      Block(250, {0xDE, 0xAD, 0xBE, 0xEF}),                 // non-standard category
      Block(48, {0x80, 0x19, 0x0B, 0x80, 0x19, 0x0C}),      // two records
      Block(250, {0x00}),
      Block(62, {0x80, 0x19, 0x64}),
  });
  const auto d = DecodeFrame(frame);
  ASSERT_EQ(d.records.size(), 4U);
  EXPECT_EQ(d.records[0].category, Category::kCat034);
  EXPECT_EQ(d.records[1].category, Category::kCat048);
  EXPECT_EQ(d.records[2].cat048.source->sic, 12);
  EXPECT_EQ(d.records[3].category, Category::kCat062);
  EXPECT_EQ(d.stats.blocks_skipped_by_category[250], 2U);
  EXPECT_EQ(d.stats.count(Error::kUnknownCategory), 2U);
  EXPECT_EQ(d.stats.total_errors(), 0U);  // stepping over a foreign category is no error
  ASSERT_EQ(d.issues.size(), 1U);         // reported once per category
  EXPECT_EQ(d.issues[0].offset, 7U);
  EXPECT_NE(d.issues[0].message.find("category 250"), std::string::npos);
}

// ----------------------------------------------------------------- malformed

struct Malformed {
  const char* name;
  Bytes frame;
  Error error;
  std::uint64_t offset;
  const char* text;  // in the message
};

class AsterixMalformed : public ::testing::TestWithParam<Malformed> {};

TEST_P(AsterixMalformed, SkipsToTheNextBlockCountedAndLocated) {
  const Malformed& m = GetParam();
  // The bad block, then a good one: the good record must still come out
  // (except when the bad LEN swallows the frame).
  const Bytes good = Block(48, {0x80, 0x19, 0x0B});
  const Bytes frame = Concat({m.frame, good});
  const auto d = DecodeFrame(frame);
  ASSERT_EQ(d.issues.size(), 1U) << m.name;
  EXPECT_EQ(d.issues[0].error, m.error) << d.issues[0].message;
  EXPECT_EQ(d.issues[0].offset, m.offset) << d.issues[0].message;
  EXPECT_NE(d.issues[0].message.find(m.text), std::string::npos) << d.issues[0].message;
  EXPECT_NE(d.issues[0].message.find("test: byte " + std::to_string(m.offset)), std::string::npos);
  EXPECT_EQ(d.stats.count(m.error), 1U);
  const std::string name = m.name;
  const bool swallows = name == "len_past_end" || name == "len_too_small";
  if (!swallows) {
    ASSERT_EQ(d.records.size(), 1U) << m.name;
    EXPECT_EQ(d.records.back().cat048.source->sic, 11);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, AsterixMalformed,
    ::testing::Values(
        Malformed{"len_past_end", {48, 0x00, 0x40, 0x80, 0x19, 0x0B}, Error::kBlockLengthPastEnd, 0, "LEN 64"},
        Malformed{"len_too_small", {48, 0x00, 0x02}, Error::kBlockLengthTooSmall, 0, "LEN 2"},
        Malformed{"fspec_truncated", Block(48, {0xFF, 0xFF}), Error::kFspecTruncated, 3, "FSPEC runs past"},
        Malformed{"fspec_too_long", Block(48, {0x01, 0x01, 0x01, 0x01, 0x00}), Error::kFspecTooLong, 3,
                  "FSPEC longer"},
        Malformed{"item_truncated", Block(48, {0x90, 0x19, 0x0B, 0x12, 0x34}), Error::kItemTruncated, 3,
                  "I048/040 needs 4 bytes, 2 left"},
        Malformed{"repetitive_truncated", Block(48, {0x01, 0x20, 0x05, 1, 2, 3}), Error::kItemTruncated, 3,
                  "I048/250 needs 41 bytes"},
        Malformed{"extended_truncated", Block(48, {0x20, 0x01, 0x01}), Error::kItemTruncated, 3,
                  "I048/020 needs 3 bytes"},
        Malformed{"compound_truncated", Block(48, {0x02, 0xFE, 0x01}), Error::kItemTruncated, 3,
                  "I048/130 needs 3 bytes, 2 left"},
        Malformed{"explicit_zero", Block(48, {0x01, 0x01, 0x01, 0x04, 0x00}), Error::kBadExplicitLength, 3,
                  "I048/SP has length octet 0"},
        Malformed{"explicit_truncated", Block(48, {0x01, 0x01, 0x01, 0x02, 0x09, 0x00}), Error::kItemTruncated,
                  3, "I048/RE needs 9 bytes"},
        Malformed{"spare_frn", Block(62, {0x40, 0x00}), Error::kUndefinedItem, 3, "undefined FRN 2"},
        Malformed{"compound_undefined_subfield", Block(34, {0x04, 0x40, 0x00}), Error::kUndefinedItem, 3,
                  "I034/050 marks an undefined subfield"},
        Malformed{"empty_fspec", Block(48, {0x00}), Error::kUndefinedItem, 3, "empty FSPEC"},
        Malformed{"empty_block", Block(48, {}), Error::kBlockLengthTooSmall, 0, "holds no record"}),
    [](const ::testing::TestParamInfo<Malformed>& i) { return std::string(i.param.name); });

TEST(AsterixDecode, TrailingBytesTooShortForABlock) {
  const auto d = DecodeFrame(Concat({Block(48, {0x80, 0x19, 0x0B}), Bytes{48, 0x00}}));
  ASSERT_EQ(d.records.size(), 1U);
  ASSERT_EQ(d.issues.size(), 1U);
  EXPECT_EQ(d.issues[0].error, Error::kBlockTooShort);
  EXPECT_EQ(d.issues[0].offset, 6U);
}

TEST(AsterixDecode, SecondRecordOfABlockBadFirstKept) {
  // A good record, then a truncated one: the first is delivered, the rest of
  // the block skipped, located at the second record.
  const auto d = DecodeFrame(Block(48, {0x80, 0x19, 0x0B, 0x90, 0x19, 0x0B, 0x00}));
  ASSERT_EQ(d.records.size(), 1U);
  ASSERT_EQ(d.issues.size(), 1U);
  EXPECT_EQ(d.issues[0].offset, 6U);
  EXPECT_EQ(d.issues[0].error, Error::kItemTruncated);
}

TEST(AsterixDecode, RandomCorruptionNeverCrashesOrOverruns) {
  // Bit flips, truncations and random bytes on a valid frame: the decoder
  // either decodes or reports; record spans stay inside the frame.
  const Bytes base = Concat({Cat048AllKinds(), Block(34, {0xFD, 0x10, 0x19, 0x0B, 0x01, 0, 1, 0, 0x40, 2, 0, 0x88,
                                                          0x82, 0x40, 0xFF, 0xF6, 0x20, 0, 0, 0xF0, 0, 0})});
  std::mt19937 rng(2026);
  std::uint64_t records = 0;
  std::uint64_t issues = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    Bytes f = base;
    const int kind = iter % 3;
    if (kind == 0) {
      for (int k = 0; k < 3; ++k) f[rng() % f.size()] ^= static_cast<std::uint8_t>(1U << (rng() % 8));
    } else if (kind == 1) {
      f.resize(rng() % f.size());
    } else {
      for (auto& b : f) b = static_cast<std::uint8_t>(rng());
    }
    BlockDecoder decoder("fuzz");
    decoder.SetIssueCallback([&issues](const Issue&) { ++issues; });
    decoder.Reset(f, 0);
    Record r;
    int n = 0;
    while (decoder.Next(&r)) {
      ASSERT_GE(r.bytes.data(), f.data());
      ASSERT_LE(r.bytes.data() + r.bytes.size(), f.data() + f.size());
      ASSERT_LT(++n, 1000);
      ++records;
    }
  }
  EXPECT_GT(records, 0U);
  EXPECT_GT(issues, 0U);
}

}  // namespace
}  // namespace ssrbias::io::asterix
