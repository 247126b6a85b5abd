// The ASTERIX output stream (io/asterix_out.hpp), the CAT062 encoder, the
// feed's Take() for records decoded elsewhere, and UDP over loopback.
#include "asterix_test_util.hpp"

#include "ssrbias/core/units.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/udp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ssrbias::io::asterix {
namespace {

using testing::Bytes;
using testing::DecodeFrame;

constexpr double kRho = kMetresPerNm / 256.0;
constexpr double kTheta = 360.0 / 65536.0;

Cat048Report FullReport() {
  Cat048Report r = testing::Plot048(3600.5, 0x3C4D5E, 150000.0, 123.4);
  r.mode_3a = Mode3A{01234};
  r.flight_level = 350.0;
  r.track_number = 0x123;
  r.ground_speed_mps = 230.0;
  r.heading_deg = 87.0;
  Cat048Descriptor d;
  d.typ = 5;
  d.has_second_octet = true;
  d.foefri = 1;
  r.descriptor = d;
  return r;
}

RadarSite Site(const char* id, int sac, int sic) {
  RadarSite s;
  s.id = id;
  s.sac = sac;
  s.sic = sic;
  return s;
}

TEST(AsterixOut, SpliceReplacesOnlyTheFourBytesOfI048_040) {
  Bytes in;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error)) << error;
  Bytes out;
  ASSERT_TRUE(SpliceCat048Position(in, 149000.0, 123.0, &out, &error)) << error;
  ASSERT_EQ(out.size(), in.size());
  int changed = 0;
  for (std::size_t i = 0; i < in.size(); ++i) changed += in[i] != out[i];
  EXPECT_GT(changed, 0);
  EXPECT_LE(changed, 4);
  const auto d = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(out.size() + 3)}, out}));
  ASSERT_EQ(d.records.size(), 1u);
  const Cat048Report& r = d.records[0].cat048;
  EXPECT_NEAR(*r.range_m, 149000.0, kRho / 2);
  EXPECT_NEAR(*r.azimuth_deg, 123.0, kTheta / 2);
  // Everything else decodes as before.
  EXPECT_EQ(r.aircraft_address, 0x3C4D5Eu);
  EXPECT_EQ(r.mode_3a->code, 01234);
  EXPECT_DOUBLE_EQ(*r.flight_level, 350.0);
  EXPECT_EQ(r.track_number, 0x123);
  EXPECT_EQ(r.descriptor->foefri, 1);
}

TEST(AsterixOut, SpliceRefusesWhatItCannotWrite) {
  Bytes in;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error));
  Bytes out;
  EXPECT_FALSE(SpliceCat048Position(in, 256.0 * kMetresPerNm, 10.0, &out, &error));
  EXPECT_NE(error.find("256"), std::string::npos) << error;
  EXPECT_FALSE(SpliceCat048Position(in, kNaN, 10.0, &out, &error));
  EXPECT_FALSE(SpliceCat048Position(Bytes(in.begin(), in.begin() + 4), 1000.0, 10.0, &out, &error));
  Cat048Report no_position = FullReport();
  no_position.range_m.reset();
  no_position.azimuth_deg.reset();
  Bytes np;
  ASSERT_TRUE(EncodeCat048(no_position, &np, &error));
  EXPECT_FALSE(SpliceCat048Position(np, 1000.0, 10.0, &out, &error));
  EXPECT_NE(error.find("without I048/040"), std::string::npos) << error;
  EXPECT_TRUE(out.empty());  // nothing appended on failure
}

TEST(AsterixOut, AzimuthWrapsIntoOneTurn) {
  Bytes in, out;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error));
  ASSERT_TRUE(SpliceCat048Position(in, 1000.0, -0.5 * kTheta * 0.9, &out, &error));  // rounds to 0
  const auto d = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(out.size() + 3)}, out}));
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.azimuth_deg, 0.0);
  out.clear();
  ASSERT_TRUE(SpliceCat048Position(in, 1000.0, 359.999, &out, &error));
  const auto e = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(out.size() + 3)}, out}));
  EXPECT_DOUBLE_EQ(*e.records[0].cat048.azimuth_deg, 0.0);
}

TEST(AsterixOut, StreamPacksBlocksAndWritesCat063PerRadarPerBlock) {
  std::vector<Bytes> blocks;
  OutputStream s({Site("R1", 25, 1), Site("R2", 25, 2), Site("R3", -1, -1)}, DataSource{7, 9},
                 [&blocks](std::span<const std::uint8_t> b) { blocks.emplace_back(b.begin(), b.end()); }, 200);
  Bytes in;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error));
  CorrectedPlot c;
  c.range_corrected_m = 149000.0;
  c.azimuth_corrected_rad = 123.0 * kDegToRad;
  for (int i = 0; i < 10; ++i) s.CorrectedFromRecord(in, c);
  BlockReport report;
  report.time_s = 86400.0 + 60.0;  // the day after: time of day 60 s
  report.radars.resize(3);
  report.radars[0].bias = RadarBias{100.0, 3e-4, 0.04 * kDegToRad};
  report.radars[1].bias = RadarBias{-50.0, -2e-4, -0.03 * kDegToRad};
  report.radars[1].has_time_bias = true;  // estimation.time_bias: I063/070
  report.radars[1].time_bias_s = -0.0254;
  s.Block(report);
  s.Flush();
  // Blocks never exceed the limit; CAT048 and CAT063 never share one.
  Bytes all;
  for (const Bytes& b : blocks) {
    EXPECT_LE(b.size(), 200u);
    all.insert(all.end(), b.begin(), b.end());
  }
  const auto d = DecodeFrame(all);
  EXPECT_EQ(d.stats.total_errors(), 0u);
  ASSERT_EQ(d.records.size(), 12u);  // 10 plots, 2 radars with sac/sic
  EXPECT_EQ(s.stats().cat048, 10u);
  EXPECT_EQ(s.stats().cat063, 2u);
  const Cat063Status& r1 = d.records[10].cat063;
  EXPECT_EQ(r1.source, (DataSource{7, 9}));
  EXPECT_EQ(r1.sensor, (DataSource{25, 1}));
  EXPECT_NEAR(*r1.time_of_day_s, 60.0, 1e-9);
  EXPECT_NEAR(*r1.range_bias_m, 100.0, kMetresPerNm / 256.0);
  EXPECT_NEAR(*r1.range_gain, 3e-4, 0.5e-5);
  EXPECT_NEAR(*r1.azimuth_bias_deg, 0.04, kTheta / 2);
  EXPECT_FALSE(r1.time_bias_s.has_value());  // Δt is not estimated
  EXPECT_NEAR(*d.records[11].cat063.range_bias_m, -50.0, kMetresPerNm / 256.0);
  EXPECT_NEAR(*d.records[11].cat063.range_gain, -2e-4, 0.5e-5);
  ASSERT_TRUE(d.records[11].cat063.time_bias_s.has_value());
  EXPECT_NEAR(*d.records[11].cat063.time_bias_s, -0.0254, 0.5e-3);  // LSB 1 ms
}

TEST(AsterixOut, ForwardedAsMeasuredLeavesTheInputUnchanged) {
  Bytes got;
  OutputStream s({Site("R1", 25, 1)}, DataSource{}, [&got](std::span<const std::uint8_t> b) {
    got.assign(b.begin() + 3, b.end());
  });
  Bytes in;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error));
  CorrectedPlot c;
  c.status = PlotStatus::kBeyondMaxRange;
  c.range_corrected_m = 1.0;
  s.CorrectedFromRecord(in, c);
  s.Flush();
  EXPECT_EQ(got, in);
  // A correction that does not fit: still forwarded (as measured), counted.
  c.status = PlotStatus::kCorrected;
  c.range_corrected_m = 300.0 * kMetresPerNm;
  s.CorrectedFromRecord(in, c);
  s.Flush();
  EXPECT_EQ(got, in);
  EXPECT_EQ(s.stats().unencodable, 1u);
}

TEST(AsterixOut, CsvPlotIsEncodedFully) {
  Bytes got;
  OutputStream s({Site("R1", 25, 1)}, DataSource{}, [&got](std::span<const std::uint8_t> b) {
    got.assign(b.begin(), b.end());
  });
  std::array<std::string_view, kPlotColumnCount> text{};
  text[static_cast<int>(PlotColumn::kModeS)] = "3c4d5e";
  text[static_cast<int>(PlotColumn::kMode3A)] = "7500";
  CorrectedPlot c;
  c.plot.time_s = 86400.0 * 2 + 100.25;
  c.plot.radar = 0;
  c.plot.flight_level = 120.0;
  c.range_corrected_m = 50000.0;
  c.azimuth_corrected_rad = -10.0 * kDegToRad;  // wraps to 350°
  s.CorrectedFromCsv(text, c);
  s.Flush();
  const auto d = DecodeFrame(got);
  ASSERT_EQ(d.records.size(), 1u);
  const Cat048Report& r = d.records[0].cat048;
  EXPECT_EQ(r.source, (DataSource{25, 1}));
  EXPECT_DOUBLE_EQ(*r.time_of_day_s, 100.25);
  EXPECT_EQ(r.descriptor->typ, 5);
  EXPECT_NEAR(*r.range_m, 50000.0, kRho / 2);
  EXPECT_NEAR(*r.azimuth_deg, 350.0, kTheta / 2);
  EXPECT_EQ(r.aircraft_address, 0x3C4D5Eu);
  EXPECT_EQ(r.mode_3a->code, 07500);
  EXPECT_DOUBLE_EQ(*r.flight_level, 120.0);
  // Without a Mode S address: an SSR report, no I048/220.
  text[static_cast<int>(PlotColumn::kModeS)] = "";
  s.CorrectedFromCsv(text, c);
  s.Flush();
  const auto e = DecodeFrame(got);
  EXPECT_EQ(e.records[0].cat048.descriptor->typ, 2);
  EXPECT_FALSE(e.records[0].cat048.aircraft_address.has_value());
}

// estimation.time_bias: a corrected plot's I048/140 carries t = t_m − Δt
// (CorrectedPlot::time_corrected_s) to the item's 1/128 s; with Δt = 0 (the
// option off) the record is the position splice's, byte for byte; a plot
// forwarded as measured keeps its measured time.
TEST(AsterixOut, CorrectedTimeGoesIntoI048_140) {
  Bytes got;
  OutputStream s({Site("R1", 25, 1)}, DataSource{}, [&got](std::span<const std::uint8_t> b) {
    got.assign(b.begin() + 3, b.end());
  });
  Bytes in;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &in, &error));  // time of day 3600.5 s
  CorrectedPlot c;
  c.status = PlotStatus::kCorrected;
  c.plot.time_s = 86400.0 + 3600.5;  // unwrapped: the second day
  c.range_corrected_m = 149000.0;
  c.azimuth_corrected_rad = 123.0 * kDegToRad;
  c.time_corrected_s = c.plot.time_s;  // time_bias off
  s.CorrectedFromRecord(in, c);
  s.Flush();
  Bytes splice;
  ASSERT_TRUE(SpliceCat048Position(in, 149000.0, 123.0, &splice, &error));
  EXPECT_EQ(got, splice);
  // Δt = +40 ms: 3600.5 − 0.040 = 3600.46, to 1/128 s 3600.4609375 (exactly 5.12 LSB off: rounded to 5).
  c.time_corrected_s = c.plot.time_s - 0.040;
  s.CorrectedFromRecord(in, c);
  s.Flush();
  int changed = 0;
  for (std::size_t i = 0; i < got.size(); ++i) changed += got[i] != splice[i];
  EXPECT_GE(changed, 1);
  EXPECT_LE(changed, 3);  // only I048/140's three octets
  auto d = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(got.size() + 3)}, got}));
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 3600.5 - 5.0 / 128.0);
  EXPECT_NEAR(*d.records[0].cat048.time_of_day_s, 3600.46, 0.5 / 128.0);
  EXPECT_NEAR(*d.records[0].cat048.range_m, 149000.0, kRho / 2);
  // Δt = −25 ms: later.
  c.time_corrected_s = c.plot.time_s + 0.025;
  s.CorrectedFromRecord(in, c);
  s.Flush();
  d = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(got.size() + 3)}, got}));
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 3600.5 + 3.0 / 128.0);
  // Forwarded as measured: the input record, measured time.
  c.status = PlotStatus::kNotFinite;
  s.CorrectedFromRecord(in, c);
  s.Flush();
  EXPECT_EQ(got, in);
  // Across midnight, both ways.
  Cat048Report early = FullReport();
  early.time_of_day_s = 0.0078125;  // 1 LSB after midnight
  Bytes rec;
  ASSERT_TRUE(EncodeCat048(early, &rec, &error));
  Bytes moved = rec;
  ASSERT_TRUE(ShiftCat048Time(moved, 0.040, &error)) << error;
  d = DecodeFrame(testing::Concat({Bytes{48, 0, static_cast<std::uint8_t>(moved.size() + 3)}, moved}));
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 86400.0 - 4.0 / 128.0);
  ASSERT_TRUE(ShiftCat048Time(moved, -0.040, &error)) << error;
  EXPECT_EQ(moved, rec);
  // A record without I048/140 is refused (and left as it was).
  Cat048Report untimed = FullReport();
  untimed.time_of_day_s.reset();
  rec.clear();
  ASSERT_TRUE(EncodeCat048(untimed, &rec, &error));
  moved = rec;
  EXPECT_FALSE(ShiftCat048Time(moved, 0.040, &error));
  EXPECT_NE(error.find("I048/140"), std::string::npos) << error;
  EXPECT_EQ(moved, rec);
}

// From a CSV plot: I048/140 is the corrected time of day when it differs
// from time_s (time_bias on), the measured one otherwise.
TEST(AsterixOut, CsvPlotCarriesTheCorrectedTime) {
  Bytes got;
  OutputStream s({Site("R1", 25, 1)}, DataSource{}, [&got](std::span<const std::uint8_t> b) {
    got.assign(b.begin(), b.end());
  });
  std::array<std::string_view, kPlotColumnCount> text{};
  CorrectedPlot c;
  c.plot.time_s = 86400.0 * 2 + 100.25;
  c.plot.radar = 0;
  c.range_corrected_m = 50000.0;
  c.azimuth_corrected_rad = 10.0 * kDegToRad;
  c.time_corrected_s = c.plot.time_s - 0.0390625;  // 5 LSB
  s.CorrectedFromCsv(text, c);
  s.Flush();
  auto d = DecodeFrame(got);
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 100.25 - 0.0390625);
  c.time_corrected_s = c.plot.time_s;
  s.CorrectedFromCsv(text, c);
  s.Flush();
  d = DecodeFrame(got);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 100.25);
  // As measured: the measured time whatever time_corrected_s holds.
  c.status = PlotStatus::kNegativeRange;
  c.time_corrected_s = c.plot.time_s - 1.0;
  s.CorrectedFromCsv(text, c);
  s.Flush();
  d = DecodeFrame(got);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 100.25);
  // Just before midnight, moved across it: 0 s, not an unencodable 86400.
  c.status = PlotStatus::kCorrected;
  c.plot.time_s = 86400.0 - 0.001;
  c.time_corrected_s = 86400.0 - 0.002;
  s.CorrectedFromCsv(text, c);
  s.Flush();
  d = DecodeFrame(got);
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_DOUBLE_EQ(*d.records[0].cat048.time_of_day_s, 0.0);
  EXPECT_EQ(s.stats().unencodable, 0u);
}

TEST(AsterixOut, ParseDataSource) {
  DataSource d;
  EXPECT_TRUE(ParseDataSource("25/200", &d));
  EXPECT_EQ(d, (DataSource{25, 200}));
  for (const char* bad : {"", "25", "25/", "/3", "256/1", "1/256", "a/b", "1/2/3", "-1/2"}) {
    EXPECT_FALSE(ParseDataSource(bad, &d)) << bad;
  }
}

TEST(AsterixOut, Cat062RoundTrip) {
  Cat062Track t;
  t.source = DataSource{25, 100};
  t.service_id = 3;
  t.time_of_day_s = 4000.0;
  t.x_m = -12345.5;
  t.y_m = 67890.0;
  t.vx_mps = -201.25;
  t.vy_mps = 15.5;
  t.mode_3a = Mode3A{01234};
  t.aircraft_address = 0xABCDEF;
  t.track_number = 1001;
  t.flight_level = 330.25;
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat062(t, &rec, &error)) << error;
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(62, rec, &block));
  const auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_EQ(d.stats.total_errors(), 0u);
  const Cat062Track& r = d.records[0].cat062;
  EXPECT_EQ(r.source, t.source);
  EXPECT_EQ(r.service_id, t.service_id);
  EXPECT_DOUBLE_EQ(*r.time_of_day_s, 4000.0);
  EXPECT_DOUBLE_EQ(*r.x_m, -12345.5);
  EXPECT_DOUBLE_EQ(*r.y_m, 67890.0);
  EXPECT_DOUBLE_EQ(*r.vx_mps, -201.25);
  EXPECT_DOUBLE_EQ(*r.vy_mps, 15.5);
  EXPECT_EQ(r.mode_3a->code, 01234);
  EXPECT_EQ(r.aircraft_address, 0xABCDEFu);
  EXPECT_EQ(r.track_number, 1001);
  EXPECT_DOUBLE_EQ(*r.flight_level, 330.25);
  t.vy_mps.reset();
  EXPECT_FALSE(EncodeCat062(t, &rec, &error));
  EXPECT_NE(error.find("I062/185"), std::string::npos);
}

TEST(AsterixOut, FeedTakesRecordsDecodedElsewhere) {
  NetworkOptions network;
  network.radars = {Site("R1", 25, 11)};
  AircraftRegistry aircraft;
  AsterixFeed feed("udp", network, &aircraft);
  Bytes rec;
  std::string error;
  ASSERT_TRUE(EncodeCat048(FullReport(), &rec, &error));
  Bytes block;
  ASSERT_TRUE(AppendDataBlock(48, rec, &block));
  auto d = DecodeFrame(block);
  ASSERT_EQ(d.records.size(), 1u);
  EXPECT_EQ(feed.Take(d.records[0]), AsterixFeed::Kind::kEnd);  // no unwrapped time yet
  EXPECT_EQ(feed.stats().count(AsterixSkip::kNoTime), 1u);
  d.records[0].time_s = 3600.5;
  ASSERT_EQ(feed.Take(d.records[0]), AsterixFeed::Kind::kPlot);
  EXPECT_EQ(feed.plot().record.plot.radar, 0);
  EXPECT_DOUBLE_EQ(feed.plot().record.plot.time_s, 3600.5);
  EXPECT_EQ(aircraft.Name(feed.plot().record.plot.aircraft), "mode_s:3C4D5E");
  EXPECT_EQ(feed.Next(), AsterixFeed::Kind::kEnd);  // no reader
}

TEST(Udp, LoopbackDatagramsArriveWhole) {
  UdpEndpoint e;
  std::string error;
  EXPECT_FALSE(ParseUdpEndpoint("127.0.0.1:0", &e, &error));  // port 0 refused
  ASSERT_FALSE(ParseUdpEndpoint("localhost:8600", &e, &error));
  // Find a free port by binding, then use it.
  for (int port = 47000; port < 47100; ++port) {
    try {
      UdpReceiver rx({UdpEndpoint{"127.0.0.1", port}});
      UdpSender tx(UdpEndpoint{"127.0.0.1", port});
      const Bytes a = {48, 0, 3}, b(1400, 0x55);
      ASSERT_TRUE(tx.Send(a));
      ASSERT_TRUE(tx.Send(b));
      Bytes got;
      got.reserve(65536);
      std::size_t which = 9;
      bool truncated = true;
      ASSERT_TRUE(rx.Receive(std::chrono::milliseconds{1000}, &got, &which, &truncated));
      EXPECT_EQ(got, a);
      EXPECT_EQ(which, 0u);
      EXPECT_FALSE(truncated);
      ASSERT_TRUE(rx.Receive(std::chrono::milliseconds{1000}, &got, &which, &truncated));
      EXPECT_EQ(got, b);
      EXPECT_FALSE(rx.Receive(std::chrono::milliseconds{20}, &got, &which, &truncated));  // nothing more
      return;
    } catch (const IoError&) {
      continue;  // port in use
    }
  }
  FAIL() << "no free loopback port in 47000..47099";
}

}  // namespace
}  // namespace ssrbias::io::asterix
