// Encode → decode round trips of every CAT048, CAT021 and CAT063 field, bytes →
// decode → encode identity, every refusal of the encoders, and CAT063's sign
// conventions against docs/design.md's measurement model.
#include "asterix_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias::io::asterix {
namespace {

using testing::Block;
using testing::Bytes;
using testing::DecodeFrame;

constexpr double kRho = 1852.0 / 256.0;
constexpr double kAngle = 360.0 / 65536.0;
constexpr double kSpeed = 1852.0 / 16384.0;

Cat048Report RandomQuantised048(std::mt19937* rng) {
  auto u = [rng](std::uint32_t n) { return static_cast<std::uint32_t>((*rng)() % n); };
  Cat048Report r;
  // Each item present with probability 3/4, values on their LSB grid.
  if (u(4)) r.source = DataSource{static_cast<std::uint8_t>(u(256)), static_cast<std::uint8_t>(u(256))};
  if (u(4)) r.time_of_day_s = u(86400 * 128) / 128.0;
  if (u(4)) {
    Cat048Descriptor d;
    d.typ = static_cast<std::uint8_t>(u(8));
    d.sim = u(2);
    d.rdp = u(2);
    d.spi = u(2);
    d.rab = u(2);
    d.has_second_octet = u(2);
    if (d.has_second_octet) {
      d.tst = u(2);
      d.err = u(2);
      d.xpp = u(2);
      d.me = u(2);
      d.mi = u(2);
      d.foefri = static_cast<std::uint8_t>(u(4));
    }
    r.descriptor = d;
  }
  if (u(4)) {
    r.range_m = u(65536) * kRho;
    r.azimuth_deg = u(65536) * kAngle;
  }
  if (u(4)) r.mode_3a = Mode3A{static_cast<std::uint16_t>(u(4096)), u(2) == 1, u(2) == 1, u(2) == 1};
  if (u(4)) {
    r.flight_level = (static_cast<int>(u(16384)) - 8192) * 0.25;
    r.flight_level_not_validated = u(2);
    r.flight_level_garbled = u(2);
  }
  if (u(4)) r.aircraft_address = u(1U << 24);
  if (u(4)) r.track_number = static_cast<std::uint16_t>(u(4096));
  if (u(4)) {
    r.ground_speed_mps = u(65536) * kSpeed;
    r.heading_deg = u(65536) * kAngle;
  }
  return r;
}

void Expect048Equal(const Cat048Report& a, const Cat048Report& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.time_of_day_s, b.time_of_day_s);
  EXPECT_EQ(a.descriptor, b.descriptor);
  EXPECT_EQ(a.range_m, b.range_m);
  EXPECT_EQ(a.azimuth_deg, b.azimuth_deg);
  EXPECT_EQ(a.mode_3a, b.mode_3a);
  EXPECT_EQ(a.flight_level, b.flight_level);
  if (a.flight_level) {
    EXPECT_EQ(a.flight_level_not_validated, b.flight_level_not_validated);
    EXPECT_EQ(a.flight_level_garbled, b.flight_level_garbled);
  }
  EXPECT_EQ(a.aircraft_address, b.aircraft_address);
  EXPECT_EQ(a.track_number, b.track_number);
  EXPECT_EQ(a.ground_speed_mps, b.ground_speed_mps);
  EXPECT_EQ(a.heading_deg, b.heading_deg);
}

TEST(AsterixEncode, Cat048EveryFieldRoundTrips) {
  std::mt19937 rng(48);
  for (int i = 0; i < 5000; ++i) {
    const Cat048Report in = RandomQuantised048(&rng);
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat048(in, &rec, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(48, rec, &block));
    const auto d = DecodeFrame(block);
    if (!in.source && !in.time_of_day_s && !in.descriptor && !in.range_m && !in.mode_3a && !in.flight_level &&
        !in.aircraft_address && !in.track_number && !in.ground_speed_mps) {
      ASSERT_EQ(d.records.size(), 0U);  // an empty record is refused by the decoder
      continue;
    }
    ASSERT_EQ(d.records.size(), 1U) << (d.issues.empty() ? "" : d.issues[0].message);
    Expect048Equal(in, d.records[0].cat048);
    // Decoded → encoded gives the same bytes.
    Bytes again;
    ASSERT_TRUE(EncodeCat048(d.records[0].cat048, &again, &error)) << error;
    EXPECT_EQ(again, rec);
  }
}

TEST(AsterixEncode, Cat048EachFieldAlone) {
  // One item at a time: only its FSPEC bit, only its field back.
  const Cat048Report full = testing::Plot048(1234.5, 0xABCDEF, 120000.0, 45.0);
  std::vector<Cat048Report> singles(9);
  singles[0].source = full.source;
  singles[1].time_of_day_s = full.time_of_day_s;
  singles[2].descriptor = full.descriptor;
  singles[3].range_m = full.range_m;
  singles[3].azimuth_deg = full.azimuth_deg;
  singles[4].mode_3a = full.mode_3a;
  singles[5].flight_level = full.flight_level;
  singles[6].aircraft_address = full.aircraft_address;
  singles[7].track_number = full.track_number;
  singles[8].ground_speed_mps = full.ground_speed_mps;
  singles[8].heading_deg = full.heading_deg;
  const std::uint8_t fspec[9][2] = {{0x80, 0}, {0x40, 0}, {0x20, 0}, {0x10, 0}, {0x08, 0},
                                    {0x04, 0}, {0x01, 0x80}, {0x01, 0x10}, {0x01, 0x04}};
  for (std::size_t i = 0; i < singles.size(); ++i) {
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat048(singles[i], &rec, &error)) << error;
    EXPECT_EQ(rec[0], fspec[i][0]) << i;
    if (fspec[i][1] != 0) {
      EXPECT_EQ(rec[1], fspec[i][1]) << i;
    }
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(48, rec, &block));
    const auto d = DecodeFrame(block);
    ASSERT_EQ(d.records.size(), 1U);
    const Cat048Report& r = d.records[0].cat048;
    EXPECT_EQ(r.source.has_value(), i == 0);
    EXPECT_EQ(r.aircraft_address.has_value(), i == 6);
    EXPECT_EQ(r.range_m.has_value(), i == 3);
  }
}

TEST(AsterixEncode, Cat048RoundsToTheNearestLsbAndWrapsAngles) {
  Cat048Report r;
  r.range_m = 100000.0;   // 100000/kRho = 13822.9 → 13823
  r.azimuth_deg = -0.01;  // wraps to 360 − 0.01 → 65534
  r.time_of_day_s = 86399.995;  // rounds to 86399.9921875 (raw 11059199)
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat048(r, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(48, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.range_m, 13823 * kRho);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.azimuth_deg, 65534 * kAngle);
  EXPECT_LE(std::fabs(*d.records[0].cat048.range_m - 100000.0), kRho / 2);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 11059199 / 128.0);
}

TEST(AsterixEncode, Cat048RefusesWhatDoesNotFit) {
  struct Case {
    const char* item;
    Cat048Report r;
  };
  std::vector<Case> cases;
  auto add = [&cases](const char* item, auto set) {
    Cat048Report r;
    set(&r);
    cases.push_back({item, r});
  };
  add("I048/140", [](Cat048Report* r) { r->time_of_day_s = 86400.0; });
  add("I048/140", [](Cat048Report* r) { r->time_of_day_s = -1.0; });
  add("I048/140", [](Cat048Report* r) { r->time_of_day_s = std::nan(""); });
  add("I048/020", [](Cat048Report* r) { r->descriptor = Cat048Descriptor{}; r->descriptor->typ = 8; });
  add("I048/040", [](Cat048Report* r) { r->range_m = 256.0 * 1852.0; r->azimuth_deg = 0.0; });
  add("I048/040", [](Cat048Report* r) { r->range_m = -10.0; r->azimuth_deg = 0.0; });
  add("I048/040", [](Cat048Report* r) { r->range_m = 1000.0; });
  add("I048/040", [](Cat048Report* r) { r->range_m = 1000.0; r->azimuth_deg = INFINITY; });
  add("I048/070", [](Cat048Report* r) { r->mode_3a = Mode3A{010000, false, false, false}; });
  add("I048/090", [](Cat048Report* r) { r->flight_level = 2048.0; });
  add("I048/090", [](Cat048Report* r) { r->flight_level = -2048.25; });
  add("I048/220", [](Cat048Report* r) { r->aircraft_address = 0x1000000; });
  add("I048/161", [](Cat048Report* r) { r->track_number = 4096; });
  add("I048/200", [](Cat048Report* r) { r->ground_speed_mps = 4.0 * 1852.0; r->heading_deg = 0.0; });
  add("I048/200", [](Cat048Report* r) { r->heading_deg = 10.0; });
  for (const auto& c : cases) {
    Bytes out{0xEE};
    std::string error;
    EXPECT_FALSE(EncodeCat048(c.r, &out, &error)) << c.item;
    EXPECT_NE(error.find(c.item), std::string::npos) << error;
    EXPECT_EQ(out, Bytes{0xEE}) << "nothing appended on refusal";
  }
}

Cat063Status Status063() {
  Cat063Status s;
  s.source = DataSource{25, 200};
  s.service_id = 3;
  s.time_of_day_s = 43200.5;
  s.sensor = DataSource{25, 11};
  s.config = Cat063Config{};
  s.config->con = 1;
  s.config->ssr = true;
  s.config->has_second_octet = true;
  s.config->tsv = true;
  s.time_bias_s = 0.021;
  s.range_gain = 3.1e-4;
  s.range_bias_m = 99.2;
  s.azimuth_bias_deg = 0.0398;
  return s;
}

TEST(AsterixEncode, Cat063RoundTripsEveryFieldToItsLsb) {
  const Cat063Status in = Status063();
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat063(in, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(63, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U) << (d.issues.empty() ? "" : d.issues[0].message);
  const Cat063Status& s = d.records[0].cat063;
  EXPECT_EQ(s.source, in.source);
  EXPECT_EQ(s.service_id, in.service_id);
  EXPECT_DOUBLE_EQ(*s.time_of_day_s, 43200.5);
  EXPECT_EQ(s.sensor, in.sensor);
  EXPECT_EQ(s.config, in.config);
  EXPECT_DOUBLE_EQ(*s.time_bias_s, 0.021);
  EXPECT_NEAR(*s.range_gain, 3.1e-4, 0.5e-5);
  EXPECT_DOUBLE_EQ(*s.range_gain, 31 * 1e-5);
  EXPECT_NEAR(*s.range_bias_m, 99.2, 1852.0 / 128.0 / 2.0);
  EXPECT_NEAR(*s.azimuth_bias_deg, 0.0398, 360.0 / 65536.0 / 2.0);
  Bytes again;
  ASSERT_TRUE(EncodeCat063(s, &again, &error)) << error;
  EXPECT_EQ(again, rec);
}

TEST(AsterixEncode, Cat063SignConventionsAreTheMeasurementModel) {
  // docs/design.md: R_m = (1 + K)·R + ΔR, θ_m = θ + Δθ, t_m = t + Δt. CAT063 corrects
  // with ρ = (ρ_m − SRB)/(1 + SRG), θ = θ_m − bias: positive biases encode as
  // positive two's complement values, negative as negative.
  Cat063Status s;
  s.range_gain = -2e-4;   // → −20
  s.range_bias_m = -185.2;  // → −12.8 → −13 (1/128 NM = 14.47 m)
  s.azimuth_bias_deg = 0.5;  // → +91.02 → 91
  s.time_bias_s = -0.5;   // → −500 ms
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat063(s, &rec, &error)) << error;
  // FSPEC: 070 (FRN6 0x04), 080 (FRN7 0x02), FX | 081 (FRN8 0x80).
  ASSERT_EQ(rec.size(), 2U + 2U + 4U + 2U);
  EXPECT_EQ(rec[0], 0x07);
  EXPECT_EQ(rec[1], 0x80);
  EXPECT_EQ((rec[2] << 8) | rec[3], 0x10000 - 500);
  EXPECT_EQ((rec[4] << 8) | rec[5], 0x10000 - 20);
  EXPECT_EQ((rec[6] << 8) | rec[7], 0x10000 - 13);
  EXPECT_EQ((rec[8] << 8) | rec[9], 91);
  // Correcting a measurement made with these biases by CAT063's formula
  // recovers the true range to the quantisation of SRB and SRG.
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(63, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U);
  const Cat063Status& q = d.records[0].cat063;
  const double R = 150000.0;
  const double Rm = (1.0 + s.range_gain.value()) * R + s.range_bias_m.value();  // true biases
  const double R_corrected = (Rm - *q.range_bias_m) / (1.0 + *q.range_gain);    // CAT063's formula
  EXPECT_NEAR(R_corrected, R, 1852.0 / 128.0 / 2.0 + R * 0.5e-5);
  const double theta = 10.0;
  const double theta_m = theta + s.azimuth_bias_deg.value();
  EXPECT_NEAR(theta_m - *q.azimuth_bias_deg, theta, 360.0 / 65536.0 / 2.0);
  EXPECT_DOUBLE_EQ(*q.time_bias_s, -0.5);
}

TEST(AsterixEncode, Cat063RefusesWhatDoesNotFit) {
  auto refuse = [](auto set, const char* item) {
    Cat063Status s;
    set(&s);
    Bytes out;
    std::string error;
    EXPECT_FALSE(EncodeCat063(s, &out, &error)) << item;
    EXPECT_NE(error.find(item), std::string::npos) << error;
    EXPECT_TRUE(out.empty());
  };
  refuse([](Cat063Status* s) { s->range_gain = 0.33; s->range_bias_m = 0.0; }, "I063/080");
  refuse([](Cat063Status* s) { s->range_gain = 0.0; s->range_bias_m = 257.0 * 1852.0; }, "I063/080");
  refuse([](Cat063Status* s) { s->range_gain = 0.0; }, "I063/080");
  refuse([](Cat063Status* s) { s->azimuth_bias_deg = 180.0; }, "I063/081");
  refuse([](Cat063Status* s) { s->time_bias_s = 33.0; }, "I063/070");
  refuse([](Cat063Status* s) { s->time_of_day_s = std::nan(""); }, "I063/030");
  refuse([](Cat063Status* s) { s->config = Cat063Config{}; s->config->con = 4; }, "I063/060");
}

// ------------------------------------------------------------------ CAT021

void Expect021Equal(const Cat021Report& a, const Cat021Report& b) {
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.descriptor, b.descriptor);
  EXPECT_EQ(a.time_of_applicability_position_s, b.time_of_applicability_position_s);
  EXPECT_EQ(a.lat_deg, b.lat_deg);
  EXPECT_EQ(a.lon_deg, b.lon_deg);
  if (a.lat_deg) EXPECT_EQ(a.high_resolution_position, b.high_resolution_position);
  EXPECT_EQ(a.target_address, b.target_address);
  EXPECT_EQ(a.time_of_reception_position_s, b.time_of_reception_position_s);
  EXPECT_EQ(a.geometric_height_m.has_value(), b.geometric_height_m.has_value());
  if (a.geometric_height_m) EXPECT_NEAR(*a.geometric_height_m, *b.geometric_height_m, 1e-9);
  ASSERT_EQ(a.quality.has_value(), b.quality.has_value());
  if (a.quality) {
    const Cat021Quality& x = *a.quality;
    const Cat021Quality& y = *b.quality;
    EXPECT_EQ(x.nucr_nacv, y.nucr_nacv);
    EXPECT_EQ(x.nucp_nic, y.nucp_nic);
    EXPECT_EQ(x.has_second_octet, y.has_second_octet);
    EXPECT_EQ(x.nic_baro, y.nic_baro);
    EXPECT_EQ(x.sil, y.sil);
    EXPECT_EQ(x.nacp, y.nacp);
    EXPECT_EQ(x.has_third_octet, y.has_third_octet);
    EXPECT_EQ(x.sil_supplement, y.sil_supplement);
    EXPECT_EQ(x.sda, y.sda);
    EXPECT_EQ(x.gva, y.gva);
  }
  EXPECT_EQ(a.mops, b.mops);
  EXPECT_EQ(a.mode_3a, b.mode_3a);
  EXPECT_EQ(a.flight_level, b.flight_level);
  EXPECT_EQ(a.barometric_vertical_rate_mps.has_value(), b.barometric_vertical_rate_mps.has_value());
  if (a.barometric_vertical_rate_mps) {
    EXPECT_NEAR(*a.barometric_vertical_rate_mps, *b.barometric_vertical_rate_mps, 1e-9);
  }
  EXPECT_EQ(a.ground_speed_mps.has_value(), b.ground_speed_mps.has_value());
  if (a.ground_speed_mps) {
    EXPECT_NEAR(*a.ground_speed_mps, *b.ground_speed_mps, 1e-9);
    EXPECT_EQ(a.ground_speed_range_exceeded, b.ground_speed_range_exceeded);
  }
  EXPECT_EQ(a.track_angle_deg, b.track_angle_deg);
}

TEST(AsterixEncode, Cat021EveryFieldRoundTrips) {
  // Values on their LSB grid: encode → decode is exact, and bytes → decode →
  // encode gives the same bytes.
  std::mt19937 rng(2121);
  for (int i = 0; i < 500; ++i) {
    SCOPED_TRACE("report " + std::to_string(i));
    const Cat021Report r = testing::RandomQuantised021(&rng, i < 50 ? 1.0 : 0.75);
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat021(r, &rec, &error)) << error;
    if (rec.size() == 1) continue;  // nothing present: an empty FSPEC is no record
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(21, rec, &block));
    const auto d = DecodeFrame(block);
    ASSERT_TRUE(d.issues.empty()) << d.issues.front().message;
    ASSERT_EQ(d.records.size(), 1U);
    Expect021Equal(d.records[0].cat021, r);
    Bytes again;
    ASSERT_TRUE(EncodeCat021(d.records[0].cat021, &again, &error)) << error;
    EXPECT_EQ(again, rec);
  }
}

TEST(AsterixEncode, Cat021RoundsToTheNearestLsb) {
  Cat021Report r;
  r.time_of_applicability_position_s = 43200.0 + 0.3 / 128.0;   // 0.3 LSB above
  r.lat_deg = 40.4 + 0.4 * 180.0 / 1073741824.0;                   // 131: 180/2^30 °
  r.lon_deg = -3.7 - 0.45 * 180.0 / 1073741824.0;
  r.high_resolution_position = true;
  r.target_address = 0x3C4A5B;
  r.geometric_height_m = 10000.0;  // 6.25 ft = 1.905 m LSB
  r.ground_speed_mps = 231.0;
  r.track_angle_deg = 359.999;     // rounds to 360° = 0
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat021(r, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(21, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U);
  const Cat021Report& b = d.records[0].cat021;
  EXPECT_DOUBLE_EQ(*b.time_of_applicability_position_s, 43200.0);
  EXPECT_NEAR(*b.lat_deg, *r.lat_deg, 0.5 * 180.0 / 1073741824.0);
  EXPECT_NEAR(*b.lon_deg, *r.lon_deg, 0.5 * 180.0 / 1073741824.0);
  EXPECT_TRUE(b.high_resolution_position);
  EXPECT_NEAR(*b.geometric_height_m, 10000.0, 0.5 * 1.905);
  EXPECT_NEAR(*b.ground_speed_mps, 231.0, 0.5 * kSpeed);
  EXPECT_DOUBLE_EQ(*b.track_angle_deg, 0.0);
  // Low resolution (I021/130) of the same position: within half its LSB.
  r.high_resolution_position = false;
  rec.clear();
  ASSERT_TRUE(EncodeCat021(r, &rec, &error)) << error;
  block.clear();
  ASSERT_TRUE(AppendDataBlock(21, rec, &block));
  const auto d2 = DecodeFrame(block);
  ASSERT_EQ(d2.records.size(), 1U);
  EXPECT_FALSE(d2.records[0].cat021.high_resolution_position);
  EXPECT_NEAR(*d2.records[0].cat021.lat_deg, *r.lat_deg, 0.5 * 180.0 / 8388608.0 + 1e-12);
  EXPECT_NEAR(*d2.records[0].cat021.lon_deg, *r.lon_deg, 0.5 * 180.0 / 8388608.0 + 1e-12);
  // A longitude that rounds to +180° is written as −180° (the item's range is [−180, 180)).
  r.lon_deg = 180.0 - 0.2 * 180.0 / 8388608.0;
  rec.clear();
  ASSERT_TRUE(EncodeCat021(r, &rec, &error)) << error;
  block.clear();
  ASSERT_TRUE(AppendDataBlock(21, rec, &block));
  EXPECT_DOUBLE_EQ(*DecodeFrame(block).records[0].cat021.lon_deg, -180.0);
}

TEST(AsterixEncode, Cat021RefusesWhatDoesNotFit) {
  struct Case {
    const char* item;
    Cat021Report r;
  };
  std::vector<Case> cases;
  auto add = [&cases](const char* item, auto set) {
    Cat021Report r;
    set(&r);
    cases.push_back({item, r});
  };
  add("I021/071", [](Cat021Report* r) { r->time_of_applicability_position_s = 86400.0; });
  add("I021/071", [](Cat021Report* r) { r->time_of_applicability_position_s = std::nan(""); });
  add("I021/073", [](Cat021Report* r) { r->time_of_reception_position_s = -0.5; });
  add("I021/040", [](Cat021Report* r) { r->descriptor = Cat021Descriptor{}; r->descriptor->atp = 8; });
  add("I021/130", [](Cat021Report* r) { r->lat_deg = 40.0; });
  add("I021/130", [](Cat021Report* r) { r->lat_deg = 90.5; r->lon_deg = 0.0; });
  add("I021/130", [](Cat021Report* r) { r->lat_deg = 0.0; r->lon_deg = 180.0; });
  add("I021/130", [](Cat021Report* r) { r->lat_deg = std::nan(""); r->lon_deg = 0.0; });
  add("I021/080", [](Cat021Report* r) { r->target_address = 0x1000000; });
  add("I021/140", [](Cat021Report* r) { r->geometric_height_m = 70000.0; });
  add("I021/090", [](Cat021Report* r) { r->quality = Cat021Quality{}; r->quality->nacp = 16; });
  add("I021/090", [](Cat021Report* r) {
    r->quality = Cat021Quality{};
    r->quality->has_third_octet = true;  // without the second
  });
  add("I021/210", [](Cat021Report* r) { r->mops = Cat021Mops{false, 8, 2}; });
  add("I021/070", [](Cat021Report* r) { r->mode_3a = Mode3A{010000, false, false, false}; });
  add("I021/145", [](Cat021Report* r) { r->flight_level = 9000.0; });
  add("I021/155", [](Cat021Report* r) { r->barometric_vertical_rate_mps = 600.0; });
  add("I021/160", [](Cat021Report* r) { r->ground_speed_mps = 2.0 * 1852.0; r->track_angle_deg = 0.0; });
  add("I021/160", [](Cat021Report* r) { r->ground_speed_mps = 200.0; });
  add("I021/160", [](Cat021Report* r) { r->ground_speed_mps = 200.0; r->track_angle_deg = INFINITY; });
  for (const auto& c : cases) {
    Bytes out{0xEE};
    std::string error;
    EXPECT_FALSE(EncodeCat021(c.r, &out, &error)) << c.item;
    EXPECT_NE(error.find(c.item), std::string::npos) << error;
    EXPECT_EQ(out, Bytes{0xEE}) << "nothing appended on refusal";
  }
}

TEST(AsterixEncode, DataBlockRefusesMoreThan65535Bytes) {
  Bytes big(65533, 0);
  Bytes out;
  EXPECT_FALSE(AppendDataBlock(48, big, &out));
  big.resize(65532);
  EXPECT_TRUE(AppendDataBlock(48, big, &out));
  EXPECT_EQ(out.size(), 65535U);
}

}  // namespace
}  // namespace ssrbias::io::asterix
