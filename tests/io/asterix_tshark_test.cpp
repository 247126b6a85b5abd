// Independent check against Wireshark's ASTERIX dissector: a pcap written by
// our CAT048, CAT021, CAT063 and CAT001 encoders, and one of CAT062/021/034 records of random
// raw field values, are decoded by `tshark -T fields` and every field compared
// with our decoder's. Skipped where tshark is absent (SSRBIAS_TSHARK empty).
#include "asterix_test_util.hpp"

#include "ssrbias/core/units.hpp"
#include "ssrbias/io/asterix_out.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef SSRBIAS_TSHARK
#define SSRBIAS_TSHARK ""
#endif

namespace ssrbias::io::asterix {
namespace {

using testing::Bytes;

/// Fields per frame; of a field that occurs twice in a frame, the first
/// (occurrence "f") or the last ("l").
std::vector<std::vector<std::string>> RunTshark(const std::string& pcap, const std::vector<std::string>& fields,
                                                const char* occurrence = "f") {
  std::string cmd = std::string(SSRBIAS_TSHARK) + " -n -r '" + pcap + "' -T fields -E separator=/t -E occurrence=" +
                    occurrence;
  for (const auto& f : fields) cmd += " -e " + f;
  cmd += " 2>/dev/null";
  std::vector<std::vector<std::string>> rows;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  if (!pipe) return rows;
  std::string line;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe.get()) != nullptr) {
    line += buf;
    if (line.empty() || line.back() != '\n') continue;
    line.pop_back();
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, '\t')) cols.push_back(c);
    while (cols.size() < fields.size()) cols.emplace_back();
    rows.push_back(cols);
    line.clear();
  }
  return rows;
}

double Num(const std::string& s) { return s.empty() ? std::nan("") : std::strtod(s.c_str(), nullptr); }
long Int(const std::string& s) { return s.empty() ? -1 : std::strtol(s.c_str(), nullptr, 0); }

class AsterixTshark : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(SSRBIAS_TSHARK).empty()) GTEST_SKIP() << "tshark not found at configure time";
    dir_ = std::filesystem::temp_directory_path() / ("ssrbias_tshark_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }
  std::string Write(const std::string& name, const Bytes& bytes) {
    const auto path = dir_ / name;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    return path.string();
  }
  std::filesystem::path dir_;
};

TEST_F(AsterixTshark, Cat048FieldsAgreeWithWireshark) {
  std::mt19937 rng(1148);
  auto u = [&rng](std::uint32_t n) { return static_cast<std::uint32_t>(rng() % n); };
  std::vector<Cat048Report> reports;
  Bytes pcap;
  AppendPcapHeader(&pcap);
  for (int i = 0; i < 200; ++i) {
    Cat048Report r;
    r.source = DataSource{static_cast<std::uint8_t>(u(256)), static_cast<std::uint8_t>(u(256))};
    r.time_of_day_s = u(86400 * 128) / 128.0;
    r.descriptor = Cat048Descriptor{};
    r.descriptor->typ = static_cast<std::uint8_t>(u(8));
    r.descriptor->sim = u(2);
    r.descriptor->rab = u(2);
    r.descriptor->has_second_octet = true;
    r.descriptor->tst = u(2);
    r.range_m = u(65536) * (1852.0 / 256.0);
    r.azimuth_deg = u(65536) * (360.0 / 65536.0);
    r.mode_3a = Mode3A{static_cast<std::uint16_t>(u(4096)), u(2) == 1, u(2) == 1, false};
    r.flight_level = (static_cast<int>(u(16384)) - 8192) * 0.25;
    r.flight_level_not_validated = u(2);
    r.flight_level_garbled = u(2);
    r.aircraft_address = u(1U << 24);
    r.track_number = static_cast<std::uint16_t>(u(4096));
    r.ground_speed_mps = u(65536) * (1852.0 / 16384.0);
    r.heading_deg = u(65536) * (360.0 / 65536.0);
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat048(r, &rec, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(48, rec, &block));
    AppendPcapUdp(1000.0 + i, block, &pcap);
    reports.push_back(r);
  }
  const std::string path = Write("cat048.pcap", pcap);
  const std::vector<std::string> fields = {
      "asterix.048_010_SAC", "asterix.048_010_SIC", "asterix.048_140_VALUE", "asterix.048_020_TYP",
      "asterix.048_020_SIM", "asterix.048_020_RAB", "asterix.048_020_TST", "asterix.048_040_RHO",
      "asterix.048_040_THETA", "asterix.048_070_V", "asterix.048_070_G", "asterix.048_070_MODE3A",
      "asterix.048_090_V", "asterix.048_090_G", "asterix.048_090_FL", "asterix.048_220_VALUE",
      "asterix.048_161_TRN", "asterix.048_200_GSP", "asterix.048_200_HDG"};
  const auto rows = RunTshark(path, fields);
  ASSERT_EQ(rows.size(), reports.size()) << "tshark output";
  // And our own decoder on the same file.
  const auto ours = testing::ReadBytes(pcap);
  ASSERT_EQ(ours.records.size(), reports.size());
  int negative_levels = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& t = rows[i];
    const Cat048Report& r = ours.records[i].cat048;
    SCOPED_TRACE("record " + std::to_string(i));
    EXPECT_EQ(Int(t[0]), r.source->sac);
    EXPECT_EQ(Int(t[1]), r.source->sic);
    EXPECT_NEAR(Num(t[2]), *r.time_of_day_s, 1e-9);
    EXPECT_EQ(Int(t[3]), r.descriptor->typ);
    EXPECT_EQ(Int(t[4]), r.descriptor->sim ? 1 : 0);
    EXPECT_EQ(Int(t[5]), r.descriptor->rab ? 1 : 0);
    EXPECT_EQ(Int(t[6]), r.descriptor->tst ? 1 : 0);
    EXPECT_NEAR(Num(t[7]) * 1852.0, *r.range_m, 1e-6);
    EXPECT_NEAR(Num(t[8]), *r.azimuth_deg, 1e-9);
    EXPECT_EQ(Int(t[9]), r.mode_3a->not_validated ? 1 : 0);
    EXPECT_EQ(Int(t[10]), r.mode_3a->garbled ? 1 : 0);
    EXPECT_EQ(Int(t[11]), r.mode_3a->code) << t[11];
    EXPECT_EQ(Int(t[12]), r.flight_level_not_validated ? 1 : 0);
    EXPECT_EQ(Int(t[13]), r.flight_level_garbled ? 1 : 0);
    // Wireshark 4.0 reads the 14-bit FL as unsigned; the specification
    // (asterix-specs CAT048 1.32, EUROCONTROL's "two's complement") makes it
    // signed, and negative levels exist (aircraft below the 1013.25 hPa level).
    if (*r.flight_level >= 0.0) {
      EXPECT_NEAR(Num(t[14]), *r.flight_level, 1e-9);
    } else {
      EXPECT_NEAR(Num(t[14]), *r.flight_level + 4096.0, 1e-9);
      ++negative_levels;
    }
    EXPECT_EQ(Int(t[15]), static_cast<long>(*r.aircraft_address));
    EXPECT_EQ(Int(t[16]), *r.track_number);
    EXPECT_NEAR(Num(t[17]) * 1852.0, *r.ground_speed_mps, 1e-6);
    EXPECT_NEAR(Num(t[18]), *r.heading_deg, 1e-9);
    // ... and both agree with what was encoded.
    EXPECT_EQ(*r.range_m, *reports[i].range_m);
    EXPECT_EQ(*r.flight_level, *reports[i].flight_level);
  }
  EXPECT_GT(negative_levels, 0);
}

// The corrected time (estimation.time_bias) spliced into I048/140 of the
// output stream's corrected records: Wireshark reads the shifted time of day,
// midnight wraps included, and the rest of the record as it was.
TEST_F(AsterixTshark, CorrectedTimeOfDayAgreesWithWireshark) {
  std::mt19937 rng(1140);
  RadarSite site;
  site.id = "R1";
  site.sac = 25;
  site.sic = 1;
  std::vector<Bytes> out;
  OutputStream stream({site}, DataSource{}, [&out](std::span<const std::uint8_t> b) { out.emplace_back(b.begin(), b.end()); }, 64);
  std::vector<double> expected;
  const int n = 120;
  for (int i = 0; i < n; ++i) {
    Cat048Report r = testing::Plot048(0.0, 0x3C0000U + static_cast<std::uint32_t>(i), 100000.0 + i, 45.0);
    const std::uint32_t count = i < 10 ? static_cast<std::uint32_t>(i) : i < 20 ? 86400U * 128U - 1U - static_cast<std::uint32_t>(i - 10)
                                                                        : static_cast<std::uint32_t>(rng() % (86400U * 128U));
    r.time_of_day_s = count / 128.0;
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat048(r, &rec, &error)) << error;
    const double dt = (static_cast<int>(rng() % 2001) - 1000) * 1e-4;  // ±100 ms
    CorrectedPlot c;
    c.status = PlotStatus::kCorrected;
    c.plot.time_s = 86400.0 * 3 + *r.time_of_day_s;
    c.time_corrected_s = c.plot.time_s - dt;
    c.range_corrected_m = *r.range_m;
    c.azimuth_corrected_rad = *r.azimuth_deg * kDegToRad;
    stream.CorrectedFromRecord(rec, c);
    stream.Flush();
    double q = std::nearbyint(count - dt * 128.0);
    q -= 86400.0 * 128.0 * std::floor(q / (86400.0 * 128.0));
    expected.push_back(q / 128.0);
  }
  ASSERT_EQ(out.size(), static_cast<std::size_t>(n));
  Bytes pcap;
  AppendPcapHeader(&pcap);
  for (int i = 0; i < n; ++i) AppendPcapUdp(3000.0 + i, out[static_cast<std::size_t>(i)], &pcap);
  const std::string path = Write("cat048_time.pcap", pcap);
  const auto rows = RunTshark(path, {"asterix.048_140_VALUE", "asterix.048_220_VALUE", "asterix.048_040_RHO"});
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(n));
  const auto ours = testing::ReadBytes(pcap);
  ASSERT_EQ(ours.records.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE("record " + std::to_string(i));
    const auto& t = rows[static_cast<std::size_t>(i)];
    EXPECT_NEAR(Num(t[0]), expected[static_cast<std::size_t>(i)], 1e-9);
    EXPECT_NEAR(*ours.records[static_cast<std::size_t>(i)].cat048.time_of_day_s, expected[static_cast<std::size_t>(i)], 1e-12);
    EXPECT_EQ(Int(t[1]), 0x3C0000 + i);
    EXPECT_NEAR(Num(t[2]) * 1852.0, 100000.0 + i, 1852.0 / 512.0);
  }
}

TEST_F(AsterixTshark, Cat063FieldsAgreeWithWireshark) {
  std::mt19937 rng(1163);
  auto s16 = [&rng]() { return static_cast<int>(rng() % 65536) - 32768; };
  Bytes pcap;
  AppendPcapHeader(&pcap);
  const int n = 100;
  for (int i = 0; i < n; ++i) {
    Cat063Status s;
    s.source = DataSource{25, 200};
    s.time_of_day_s = (rng() % (86400 * 128)) / 128.0;
    s.sensor = DataSource{static_cast<std::uint8_t>(rng() % 256), static_cast<std::uint8_t>(rng() % 256)};
    s.time_bias_s = s16() * 1e-3;
    s.range_gain = s16() * 1e-5;
    s.range_bias_m = s16() * (1852.0 / 128.0);
    s.azimuth_bias_deg = s16() * (360.0 / 65536.0);
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat063(s, &rec, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(63, rec, &block));
    AppendPcapUdp(2000.0 + i, block, &pcap);
  }
  const std::string path = Write("cat063.pcap", pcap);
  const std::vector<std::string> fields = {
      "asterix.063_010_SAC", "asterix.063_010_SIC", "asterix.063_030_VALUE", "asterix.063_050_SAC",
      "asterix.063_050_SIC", "asterix.063_070_VALUE", "asterix.063_080_SRG",  "asterix.063_080_SRB",
      "asterix.063_081_VALUE"};
  const auto rows = RunTshark(path, fields);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(n));
  const auto ours = testing::ReadBytes(pcap);
  ASSERT_EQ(ours.records.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& t = rows[static_cast<std::size_t>(i)];
    const Cat063Status& s = ours.records[static_cast<std::size_t>(i)].cat063;
    SCOPED_TRACE("record " + std::to_string(i));
    EXPECT_EQ(Int(t[0]), s.source->sac);
    EXPECT_EQ(Int(t[1]), s.source->sic);
    EXPECT_NEAR(Num(t[2]), *s.time_of_day_s, 1e-9);
    EXPECT_EQ(Int(t[3]), s.sensor->sac);
    EXPECT_EQ(Int(t[4]), s.sensor->sic);
    EXPECT_NEAR(Num(t[5]) * 1e-3, *s.time_bias_s, 1e-9);   // Wireshark: ms
    EXPECT_NEAR(Num(t[6]), *s.range_gain, 1e-12);
    EXPECT_NEAR(Num(t[7]) * 1852.0, *s.range_bias_m, 1e-6);  // NM
    EXPECT_NEAR(Num(t[8]), *s.azimuth_bias_deg, 1e-9);
  }
}

TEST_F(AsterixTshark, Cat021EncoderAgreesWithWireshark) {
  // Our CAT021 encoder (what ssrbias-sim writes) read by Wireshark: every item.
  std::mt19937 rng(2127);
  Bytes pcap;
  AppendPcapHeader(&pcap);
  std::vector<Cat021Report> reports;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    Cat021Report r = testing::RandomQuantised021(&rng, 1.0);
    r.descriptor->has_second_octet = true;
    r.quality->has_second_octet = true;
    r.quality->has_third_octet = true;
    Bytes rec;
    std::string error;
    ASSERT_TRUE(EncodeCat021(r, &rec, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(21, rec, &block));
    AppendPcapUdp(4000.0 + i, block, &pcap);
    reports.push_back(r);
  }
  const std::string path = Write("cat021.pcap", pcap);
  const std::vector<std::string> f = {
      "asterix.021_010_SAC", "asterix.021_010_SIC", "asterix.021_040_ATP", "asterix.021_040_ARC",
      "asterix.021_040_RC", "asterix.021_040_RAB", "asterix.021_040_DCR", "asterix.021_040_GBS",
      "asterix.021_040_SIM", "asterix.021_040_TST", "asterix.021_040_SAA", "asterix.021_040_CL",
      "asterix.021_071_VALUE", "asterix.021_131_LAT", "asterix.021_131_LON", "asterix.021_130_LAT",
      "asterix.021_130_LON", "asterix.021_080_VALUE", "asterix.021_073_VALUE", "asterix.021_140_VALUE",
      "asterix.021_090_NUCRNACV", "asterix.021_090_NUCPNIC", "asterix.021_090_NICBARO", "asterix.021_090_SIL",
      "asterix.021_090_NACP", "asterix.021_090_SILS", "asterix.021_090_SDA", "asterix.021_090_GVA",
      "asterix.021_210_VNS", "asterix.021_210_VN", "asterix.021_210_LTT", "asterix.021_070_MODE3A",
      "asterix.021_145_VALUE", "asterix.021_155_BVR", "asterix.021_160_RE", "asterix.021_160_GS",
      "asterix.021_160_TA"};
  const auto rows = RunTshark(path, f);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE("record " + std::to_string(i));
    const auto& t = rows[static_cast<std::size_t>(i)];
    const Cat021Report& r = reports[static_cast<std::size_t>(i)];
    EXPECT_EQ(Int(t[0]), r.source->sac);
    EXPECT_EQ(Int(t[1]), r.source->sic);
    EXPECT_EQ(Int(t[2]), r.descriptor->atp);
    EXPECT_EQ(Int(t[3]), r.descriptor->arc);
    EXPECT_EQ(Int(t[4]), r.descriptor->rc ? 1 : 0);
    EXPECT_EQ(Int(t[5]), r.descriptor->rab ? 1 : 0);
    EXPECT_EQ(Int(t[6]), r.descriptor->dcr ? 1 : 0);
    EXPECT_EQ(Int(t[7]), r.descriptor->gbs ? 1 : 0);
    EXPECT_EQ(Int(t[8]), r.descriptor->sim ? 1 : 0);
    EXPECT_EQ(Int(t[9]), r.descriptor->tst ? 1 : 0);
    EXPECT_EQ(Int(t[10]), r.descriptor->saa ? 1 : 0);
    EXPECT_EQ(Int(t[11]), r.descriptor->cl);
    EXPECT_NEAR(Num(t[12]), *r.time_of_applicability_position_s, 1e-9);
    EXPECT_NEAR(Num(r.high_resolution_position ? t[13] : t[15]), *r.lat_deg, 1e-9);
    EXPECT_NEAR(Num(r.high_resolution_position ? t[14] : t[16]), *r.lon_deg, 1e-9);
    EXPECT_EQ(Int(t[17]), static_cast<long>(*r.target_address));
    EXPECT_NEAR(Num(t[18]), *r.time_of_reception_position_s, 1e-9);
    EXPECT_NEAR(Num(t[19]) * 0.3048, *r.geometric_height_m, 1e-9);
    EXPECT_EQ(Int(t[20]), r.quality->nucr_nacv);
    EXPECT_EQ(Int(t[21]), r.quality->nucp_nic);
    EXPECT_EQ(Int(t[22]), r.quality->nic_baro);
    EXPECT_EQ(Int(t[23]), r.quality->sil);
    EXPECT_EQ(Int(t[24]), r.quality->nacp);
    EXPECT_EQ(Int(t[25]), r.quality->sil_supplement);
    EXPECT_EQ(Int(t[26]), r.quality->sda);
    EXPECT_EQ(Int(t[27]), r.quality->gva);
    EXPECT_EQ(Int(t[28]), r.mops->vns ? 1 : 0);
    EXPECT_EQ(Int(t[29]), r.mops->vn);
    EXPECT_EQ(Int(t[30]), r.mops->ltt);
    EXPECT_EQ(Int(t[31]), r.mode_3a->code);
    EXPECT_NEAR(Num(t[32]), *r.flight_level, 1e-9);
    EXPECT_NEAR(Num(t[33]) * 0.3048 / 60.0, *r.barometric_vertical_rate_mps, 1e-9);
    EXPECT_EQ(Int(t[34]), r.ground_speed_range_exceeded ? 1 : 0);
    EXPECT_NEAR(Num(t[35]) * 1852.0, *r.ground_speed_mps, 1e-6);
    EXPECT_NEAR(Num(t[36]), *r.track_angle_deg, 1e-9);
  }
}

// CAT001 plots from our encoder, one datagram each. Plots only: Wireshark 4.0
// dissects every CAT001 record by the plot UAP, a track record (TYP 1, the
// track UAP) included, which it then reports malformed; the track UAP is
// checked against the specification's bytes (asterix_cat001_test.cpp).
TEST_F(AsterixTshark, Cat001PlotsAgreeWithWireshark) {
  std::mt19937 rng(1001);
  auto u = [&rng](std::uint32_t n) { return static_cast<std::uint32_t>(rng() % n); };
  Bytes pcap;
  AppendPcapHeader(&pcap);
  for (int i = 0; i < 200; ++i) {
    Cat001Report r;
    r.source = DataSource{static_cast<std::uint8_t>(u(256)), static_cast<std::uint8_t>(u(256))};
    r.descriptor = Cat001Descriptor{};
    r.descriptor->sim = u(2);
    r.descriptor->ssrpsr = static_cast<std::uint8_t>(u(4));
    r.descriptor->spi = u(2);
    r.descriptor->has_second_octet = true;
    r.descriptor->tst = u(2);
    r.descriptor->ds1ds2 = static_cast<std::uint8_t>(u(4));
    r.range_m = u(65536) * (1852.0 / 128.0);
    r.azimuth_deg = u(65536) * (360.0 / 65536.0);
    r.mode_3a = Mode3A{static_cast<std::uint16_t>(u(4096)), u(2) == 1, u(2) == 1, u(2) == 1};
    r.flight_level = (static_cast<int>(u(16384)) - 8192) * 0.25;
    r.flight_level_not_validated = u(2);
    r.flight_level_garbled = u(2);
    r.truncated_time_s = u(65536) / 128.0;
    Bytes records;
    std::string error;
    ASSERT_TRUE(EncodeCat001(r, &records, &error)) << error;
    Bytes block;
    ASSERT_TRUE(AppendDataBlock(1, records, &block));
    AppendPcapUdp(1000.0 + i, block, &pcap);
  }
  const std::string path = Write("cat001.pcap", pcap);
  const auto rows = RunTshark(path, {"asterix.001_010_SIC", "asterix.001_020_SSRPSR", "asterix.001_020_DS1DS2",
                                     "asterix.001_040_RHO", "asterix.001_040_THETA", "asterix.001_070_MODE3A",
                                     "asterix.001_070_L", "asterix.001_090_HGT", "asterix.001_141_VALUE",
                                     "asterix.001_020_SPI", "asterix.001_020_TYP"});
  ASSERT_EQ(rows.size(), 200U) << "tshark output";
  const auto ours = testing::ReadBytes(pcap);
  ASSERT_EQ(ours.records.size(), 200U);
  int negative_levels = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& t = rows[i];
    const Cat001Report& r = ours.records[i].cat001;
    SCOPED_TRACE("datagram " + std::to_string(i));
    EXPECT_EQ(Int(t[9]), r.descriptor->spi ? 1 : 0);
    EXPECT_EQ(Int(t[10]), 0);
    EXPECT_EQ(Int(t[0]), r.source->sic);
    EXPECT_EQ(Int(t[1]), r.descriptor->ssrpsr);
    EXPECT_EQ(Int(t[2]), r.descriptor->ds1ds2);
    EXPECT_NEAR(Num(t[3]) * 1852.0, *r.range_m, 1e-6);
    EXPECT_NEAR(Num(t[4]), *r.azimuth_deg, 1e-9);
    EXPECT_EQ(Int(t[5]), r.mode_3a->code) << t[5];
    EXPECT_EQ(Int(t[6]), r.mode_3a->smoothed ? 1 : 0);
    EXPECT_NEAR(Num(t[7]), *r.flight_level, 1e-9);  // signed here, as in the specification
    negative_levels += *r.flight_level < 0.0;
    EXPECT_NEAR(Num(t[8]), *r.truncated_time_s, 1e-9);
  }
  EXPECT_GT(negative_levels, 0);
}

}  // namespace
}  // namespace ssrbias::io::asterix

namespace ssrbias::io::asterix {
namespace {

/// Random raw field values, encoded byte by byte, decoded by both.
class RawRecord {
 public:
  explicit RawRecord(std::mt19937* rng) : rng_(rng) {}
  std::uint32_t Rand(std::uint32_t n) { return static_cast<std::uint32_t>((*rng_)() % n); }
  void Put(std::uint32_t v, int bytes) {
    for (int i = bytes - 1; i >= 0; --i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::uint32_t PutRand(int bytes) {
    const std::uint32_t v = static_cast<std::uint32_t>((*rng_)()) & (bytes == 4 ? 0xFFFFFFFFU : ((1U << (8 * bytes)) - 1U));
    Put(v, bytes);
    return v;
  }
  Bytes b;

 private:
  std::mt19937* rng_;
};

std::int32_t Sx(std::uint32_t v, int bits) {
  const std::uint32_t sign = 1U << (bits - 1);
  const std::uint32_t mask = bits == 32 ? 0xFFFFFFFFU : (1U << bits) - 1U;
  return static_cast<std::int32_t>(((v & mask) ^ sign) - sign);
}

TEST_F(AsterixTshark, Cat062Cat021Cat034DecodingAgreesWithWireshark) {
  std::mt19937 rng(2162);
  Bytes pcap;
  AppendPcapHeader(&pcap);
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    RawRecord r62(&rng);
    r62.Put(0xBF, 1);
    r62.Put(0x59, 1);
    r62.Put(0x20, 1);               // 010 015 070 105 100 185 | 060 380 040 | 136
    r62.PutRand(2);
    r62.PutRand(1);
    r62.Put(r62.Rand(86400 * 128), 3);
    r62.Put(static_cast<std::uint32_t>(Sx(r62.Rand(1U << 25), 25)), 4);  // |lat| < 90°
    r62.Put(static_cast<std::uint32_t>(Sx(r62.Rand(1U << 26), 26)), 4);
    r62.PutRand(3);
    r62.PutRand(3);
    r62.PutRand(2);
    r62.PutRand(2);
    r62.Put(r62.Rand(65536) & 0xEFFFU, 2);  // 060 without the spare bit
    r62.Put(0x80, 1);
    r62.PutRand(3);                          // 380 ADR
    r62.PutRand(2);
    r62.PutRand(2);
    RawRecord r21(&rng);
    const bool high = i % 2 == 0;
    r21.Put(high ? 0x8B : 0x8D, 1);  // 010 071 (131 | 130) FX
    r21.Put(0x19, 1);                // 080 073 FX
    r21.Put(0x6B, 1);                // 140 090 070 145 FX
    r21.Put(0x28, 1);                // 155 160
    r21.PutRand(2);
    r21.Put(r21.Rand(86400 * 128), 3);
    if (high) {
      r21.Put(static_cast<std::uint32_t>(Sx(r21.Rand(1U << 30), 30)), 4);
      r21.Put(static_cast<std::uint32_t>(Sx(r21.Rand(1U << 31), 31)), 4);
    } else {
      r21.Put(static_cast<std::uint32_t>(Sx(r21.Rand(1U << 23), 23)), 3);
      r21.PutRand(3);
    }
    r21.PutRand(3);                                 // 080
    r21.Put(r21.Rand(86400 * 128), 3);              // 073
    r21.PutRand(2);                                 // 140
    r21.Put(r21.Rand(256) | 1U, 1);                 // 090, three octets
    r21.Put(r21.Rand(256) | 1U, 1);
    r21.Put(r21.Rand(256) & 0x3EU, 1);
    r21.Put(r21.Rand(4096), 2);                     // 070
    r21.PutRand(2);                                 // 145
    r21.PutRand(2);                                 // 155
    r21.PutRand(4);                                 // 160
    RawRecord r34(&rng);
    r34.Put(0xFD, 1);
    r34.Put(0x10, 1);
    r34.PutRand(2);
    r34.Put(1 + r34.Rand(3), 1);
    r34.Put(r34.Rand(86400 * 128), 3);
    r34.PutRand(1);
    r34.PutRand(2);
    r34.Put(0x9C, 1);                        // 050: COM PSR SSR MDS
    r34.Put(r34.Rand(256) & 0xFEU, 1);
    r34.Put(r34.Rand(256) & 0xF8U, 1);
    r34.Put(r34.Rand(256) & 0xF8U, 1);
    r34.Put(r34.Rand(65536) & 0xFF80U, 2);
    r34.PutRand(2);                          // 120
    r34.Put(static_cast<std::uint32_t>(Sx(r34.Rand(1U << 23), 23)), 3);
    r34.PutRand(3);
    for (const auto& [cat, rec] : {std::pair<int, const Bytes*>{62, &r62.b}, {21, &r21.b}, {34, &r34.b}}) {
      Bytes block;
      ASSERT_TRUE(AppendDataBlock(cat, *rec, &block));
      AppendPcapUdp(3000.0 + i, block, &pcap);
    }
  }
  const std::string path = Write("other.pcap", pcap);
  const std::vector<std::string> f62 = {
      "asterix.062_010_SAC", "asterix.062_015_VALUE", "asterix.062_070_VALUE", "asterix.062_105_LAT",
      "asterix.062_105_LON", "asterix.062_100_X",     "asterix.062_100_Y",     "asterix.062_185_VX",
      "asterix.062_185_VY",  "asterix.062_060_V",     "asterix.062_060_G",     "asterix.062_060_CH",
      "asterix.062_060_MODE3A", "asterix.062_380_ADR_VALUE", "asterix.062_040_VALUE", "asterix.062_136_VALUE"};
  const std::vector<std::string> f21 = {
      "asterix.021_010_SIC", "asterix.021_071_VALUE", "asterix.021_131_LAT", "asterix.021_131_LON",
      "asterix.021_130_LAT", "asterix.021_130_LON",   "asterix.021_080_VALUE", "asterix.021_073_VALUE",
      "asterix.021_140_VALUE", "asterix.021_090_NUCRNACV", "asterix.021_090_NUCPNIC", "asterix.021_090_NICBARO",
      "asterix.021_090_SIL", "asterix.021_090_NACP", "asterix.021_090_SILS", "asterix.021_090_SDA",
      "asterix.021_090_GVA", "asterix.021_070_MODE3A", "asterix.021_145_VALUE", "asterix.021_155_BVR",
      "asterix.021_160_RE", "asterix.021_160_GS", "asterix.021_160_TA"};
  const std::vector<std::string> f34 = {
      "asterix.034_010_SAC", "asterix.034_000_VALUE", "asterix.034_030_VALUE", "asterix.034_020_VALUE",
      "asterix.034_041_VALUE", "asterix.034_050_COM_NOGO", "asterix.034_050_COM_RDPC", "asterix.034_050_COM_TSV",
      "asterix.034_120_HGT", "asterix.034_120_LAT", "asterix.034_120_LON"};
  const auto t62 = RunTshark(path, f62);
  const auto t21 = RunTshark(path, f21);
  const auto t34 = RunTshark(path, f34);
  ASSERT_EQ(t62.size(), static_cast<std::size_t>(3 * n));
  const auto ours = testing::ReadBytes(pcap);
  ASSERT_TRUE(ours.issues.empty()) << ours.issues.front().message;
  ASSERT_EQ(ours.records.size(), static_cast<std::size_t>(3 * n));
  int negative_heights = 0;
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE("record set " + std::to_string(i));
    const auto& a = t62[static_cast<std::size_t>(3 * i)];
    const Cat062Track& t = ours.records[static_cast<std::size_t>(3 * i)].cat062;
    EXPECT_EQ(Int(a[0]), t.source->sac);
    EXPECT_EQ(Int(a[1]), *t.service_id);
    EXPECT_NEAR(Num(a[2]), *t.time_of_day_s, 1e-9);
    EXPECT_NEAR(Num(a[3]), *t.lat_deg, 1e-9);
    EXPECT_NEAR(Num(a[4]), *t.lon_deg, 1e-9);
    EXPECT_NEAR(Num(a[5]), *t.x_m, 1e-9);
    EXPECT_NEAR(Num(a[6]), *t.y_m, 1e-9);
    EXPECT_NEAR(Num(a[7]), *t.vx_mps, 1e-9);
    EXPECT_NEAR(Num(a[8]), *t.vy_mps, 1e-9);
    EXPECT_EQ(Int(a[9]), t.mode_3a->not_validated ? 1 : 0);
    EXPECT_EQ(Int(a[10]), t.mode_3a->garbled ? 1 : 0);
    EXPECT_EQ(Int(a[11]), t.mode_3a->smoothed ? 1 : 0);
    EXPECT_EQ(Int(a[12]), t.mode_3a->code);
    EXPECT_EQ(Int(a[13]), static_cast<long>(*t.aircraft_address));
    EXPECT_EQ(Int(a[14]), *t.track_number);
    EXPECT_NEAR(Num(a[15]), *t.flight_level, 1e-9);

    const auto& b = t21[static_cast<std::size_t>(3 * i + 1)];
    const Cat021Report& s = ours.records[static_cast<std::size_t>(3 * i + 1)].cat021;
    EXPECT_EQ(Int(b[0]), s.source->sic);
    EXPECT_NEAR(Num(b[1]), *s.time_of_applicability_position_s, 1e-9);
    EXPECT_NEAR(Num(s.high_resolution_position ? b[2] : b[4]), *s.lat_deg, 1e-9);
    EXPECT_NEAR(Num(s.high_resolution_position ? b[3] : b[5]), *s.lon_deg, 1e-9);
    EXPECT_EQ(Int(b[6]), static_cast<long>(*s.target_address));
    EXPECT_NEAR(Num(b[7]), *s.time_of_reception_position_s, 1e-9);
    EXPECT_NEAR(Num(b[8]) * 0.3048, *s.geometric_height_m, 1e-9);  // Wireshark: ft
    EXPECT_EQ(Int(b[9]), s.quality->nucr_nacv);
    EXPECT_EQ(Int(b[10]), s.quality->nucp_nic);
    EXPECT_EQ(Int(b[11]), s.quality->nic_baro);
    EXPECT_EQ(Int(b[12]), s.quality->sil);
    EXPECT_EQ(Int(b[13]), s.quality->nacp);
    EXPECT_EQ(Int(b[14]), s.quality->sil_supplement);
    EXPECT_EQ(Int(b[15]), s.quality->sda);
    EXPECT_EQ(Int(b[16]), s.quality->gva);
    EXPECT_EQ(Int(b[17]), s.mode_3a->code);
    EXPECT_NEAR(Num(b[18]), *s.flight_level, 1e-9);
    EXPECT_NEAR(Num(b[19]) * 0.3048 / 60.0, *s.barometric_vertical_rate_mps, 1e-9);  // ft/min
    EXPECT_EQ(Int(b[20]), s.ground_speed_range_exceeded ? 1 : 0);
    EXPECT_NEAR(Num(b[21]) * 1852.0, *s.ground_speed_mps, 1e-6);  // NM/s
    EXPECT_NEAR(Num(b[22]), *s.track_angle_deg, 1e-9);

    const auto& c = t34[static_cast<std::size_t>(3 * i + 2)];
    const Cat034Message& m = ours.records[static_cast<std::size_t>(3 * i + 2)].cat034;
    EXPECT_EQ(Int(c[0]), m.source->sac);
    EXPECT_EQ(Int(c[1]), *m.message_type);
    EXPECT_NEAR(Num(c[2]), *m.time_of_day_s, 1e-9);
    EXPECT_NEAR(Num(c[3]), *m.sector_deg, 1e-9);
    EXPECT_NEAR(Num(c[4]), *m.antenna_period_s, 1e-9);
    EXPECT_EQ(Int(c[5]), m.status->nogo ? 1 : 0);
    EXPECT_EQ(Int(c[6]), m.status->rdpc ? 1 : 0);
    EXPECT_EQ(Int(c[7]), m.status->tsv ? 1 : 0);
    // I034/120 HGT is signed (asterix-specs CAT034 1.29, fixed upstream in
    // 2023: "I034/120/HGT is signed"); Wireshark 4.0 reads it unsigned.
    if (*m.height_m >= 0.0) {
      EXPECT_NEAR(Num(c[8]), *m.height_m, 1e-9);
    } else {
      EXPECT_NEAR(Num(c[8]), *m.height_m + 65536.0, 1e-9);
      ++negative_heights;
    }
    EXPECT_NEAR(Num(c[9]), *m.lat_deg, 1e-9);
    EXPECT_NEAR(Num(c[10]), *m.lon_deg, 1e-9);
  }
  EXPECT_GT(negative_heights, 0);
}

}  // namespace
}  // namespace ssrbias::io::asterix
