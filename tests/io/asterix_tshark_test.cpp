// Independent check of the CAT048 and CAT063 encoders and decoder against
// Wireshark's ASTERIX dissector: a pcap written by the encoder is decoded by
// `tshark -T fields` and every field compared with ours. Skipped where tshark
// is absent (SSRBIAS_TSHARK empty).
#include "asterix_test_util.hpp"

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

std::vector<std::vector<std::string>> RunTshark(const std::string& pcap, const std::vector<std::string>& fields) {
  std::string cmd = std::string(SSRBIAS_TSHARK) + " -n -r '" + pcap + "' -T fields -E separator=/t -E occurrence=f";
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

}  // namespace
}  // namespace ssrbias::io::asterix
