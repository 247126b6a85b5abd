// CAT063 of an estimate and CAT048 of a corrected plot, through the bytes.
#include "asterix_test_util.hpp"

#include "ssrbias/io/asterix_output.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ssrbias::io::asterix {
namespace {

using testing::Bytes;
using testing::DecodeFrame;

TEST(AsterixOutput, SensorStatusCarriesTheEstimateThroughTheBytes) {
  RadarSite site;
  site.id = "R1";
  site.sac = 25;
  site.sic = 11;
  RadarEstimate e;
  e.bias = RadarBias{108.4, 3.14e-4, 0.03711 * kDegToRad};
  e.status = EstimateStatus::kValid;
  Cat063Status s;
  std::string error;
  ASSERT_TRUE(SensorStatusOf(site, e, 86400.0 + 3600.25, DataSource{25, 200}, -0.012, &s, &error)) << error;
  Bytes rec;
  ASSERT_TRUE(EncodeCat063(s, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(63, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U);
  const Cat063Status& q = d.records[0].cat063;
  EXPECT_EQ(q.source, (DataSource{25, 200}));
  EXPECT_EQ(q.sensor, (DataSource{25, 11}));
  EXPECT_DOUBLE_EQ(*q.time_of_day_s, 3600.25);  // the day is not in CAT063
  EXPECT_NEAR(*q.range_bias_m, 108.4, 1852.0 / 128.0 / 2.0);
  EXPECT_NEAR(*q.range_gain, 3.14e-4, 0.5e-5);
  EXPECT_NEAR(*q.azimuth_bias_deg, 0.03711, 360.0 / 65536.0 / 2.0);
  EXPECT_DOUBLE_EQ(*q.time_bias_s, -0.012);
  // No time bias estimated: no I063/070.
  ASSERT_TRUE(SensorStatusOf(site, e, 10.0, DataSource{25, 200}, std::nan(""), &s, &error));
  EXPECT_FALSE(s.time_bias_s);
  // A radar without sac/sic has no CAT063.
  site.sac = -1;
  EXPECT_FALSE(SensorStatusOf(site, e, 10.0, DataSource{25, 200}, 0.0, &s, &error));
  EXPECT_NE(error.find("R1 has no sac/sic"), std::string::npos);
}

TEST(AsterixOutput, CorrectedPlotKeepsEverythingButThePosition) {
  const Cat048Report in = testing::Plot048(500.0, 0x3C4A2B, 150000.0, 359.99);
  CorrectedPlot c;
  c.range_corrected_m = 149890.0;
  c.azimuth_corrected_rad = (359.99 + 0.04 - 360.0) * kDegToRad + 2.0 * kPi;  // wraps past north
  const Cat048Report out = CorrectedReport(in, c);
  EXPECT_DOUBLE_EQ(*out.range_m, 149890.0);
  EXPECT_NEAR(*out.azimuth_deg, 0.03, 1e-9);
  EXPECT_EQ(out.aircraft_address, in.aircraft_address);
  EXPECT_EQ(out.time_of_day_s, in.time_of_day_s);
  EXPECT_EQ(out.mode_3a, in.mode_3a);
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat048(out, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(48, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1U);
  EXPECT_NEAR(*d.records[0].cat048.range_m, 149890.0, 1852.0 / 256.0 / 2.0);
  EXPECT_NEAR(*d.records[0].cat048.azimuth_deg, 0.03, 360.0 / 65536.0 / 2.0);
}

}  // namespace
}  // namespace ssrbias::io::asterix
