// A decoded recording as pipeline inputs: the same PlotRecord/TrackRecord the
// CSV readers give for the same plots, SAC/SIC → configured radar, and every
// record that is not a plot counted by reason.
#include "asterix_test_util.hpp"

#include "ssrbias/io/asterix_delay.hpp"
#include "ssrbias/io/asterix_feed.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ssrbias::io {
namespace {

using asterix::Cat048Report;
using asterix::DataSource;
using asterix::testing::Bytes;
using asterix::testing::Encode048;
using asterix::testing::Plot048;

NetworkOptions Network() {
  NetworkOptions n;
  RadarSite r1;
  r1.id = "R1";
  r1.sac = 25;
  r1.sic = 11;
  RadarSite r2 = r1;
  r2.id = "R2";
  r2.sic = 12;
  r2.x_m = 200000.0;
  n.radars = {r1, r2};
  return n;
}

struct Recording {
  Bytes pcap;
  int plots = 0;
};

Recording MakeRecording() {
  std::vector<Cat048Report> recs;
  auto add = [&recs](Cat048Report r) { recs.push_back(r); };
  add(Plot048(100.0, 0x400001, 90000.0, 45.0));                     // 0 R1, address
  Cat048Report r = Plot048(100.5, 0x400002, 120000.0, 300.0);        // 1 R2, garbled Mode 3/A
  r.source->sic = 12;
  r.mode_3a->garbled = true;
  add(r);
  r = Plot048(101.0, 0, 50000.0, 10.0);                              // 2 no address, valid Mode 3/A
  r.aircraft_address.reset();
  add(r);
  r = Plot048(101.5, 0, 50000.0, 10.0);                              // 3 no address, Mode 3/A not validated
  r.aircraft_address.reset();
  r.mode_3a->not_validated = true;
  add(r);
  r = Plot048(102.0, 0x400003, 60000.0, 20.0);                       // 4, 5 unconfigured source
  r.source->sic = 99;
  add(r);
  r.time_of_day_s = 102.5;
  add(r);
  r = Plot048(103.0, 0x400004, 60000.0, 20.0);                       // 6 no position
  r.range_m.reset();
  r.azimuth_deg.reset();
  add(r);
  r = Plot048(103.5, 0x400005, 60000.0, 20.0);                       // 7 primary only
  r.descriptor->typ = 1;
  add(r);
  r = Plot048(104.0, 0x400006, 60000.0, 20.0);                       // 8 simulated
  r.descriptor->sim = true;
  add(r);
  r = Plot048(104.5, 0x400007, 70000.0, 30.0);                       // 9 field monitor, FL garbled
  r.descriptor->rab = true;
  r.flight_level_garbled = true;
  add(r);
  r = Plot048(105.0, 0x400008, 80000.0, 359.999);                    // 10 test target, negative FL
  r.descriptor->has_second_octet = true;
  r.descriptor->tst = true;
  r.flight_level = -3.25;
  add(r);

  Recording out;
  asterix::AppendPcapHeader(&out.pcap);
  double t = 1000.0;
  for (const auto& rec : recs) {
    Bytes block;
    EXPECT_TRUE(asterix::AppendDataBlock(48, Encode048(rec), &block));
    asterix::AppendPcapUdp(t += 0.1, block, &out.pcap);
  }
  // CAT062: track of 0x400001 with velocity; one without velocity; one with a
  // track number only. CAT034 and CAT021 on the side.
  const Bytes tracks = asterix::testing::Block(62, {
      0x93, 0x10,                    // 010 070 185 | 380
      0x19, 0x64, 0x00, 0x32, 0x40,  // 010, 070 = 100.5 s
      0x01, 0x00, 0xFF, 0x00,        // 185: 64, −64 m/s
      0x80, 0x40, 0x00, 0x01,        // 380 ADR 0x400001
      0x90, 0x19, 0x64, 0x00, 0x32, 0x80,  // 010 070 only
      0x93, 0x08,                    // 010 070 185 | 040
      0x19, 0x64, 0x00, 0x33, 0x00, 0x00, 0x10, 0x00, 0x20, 0x12, 0x34});
  asterix::AppendPcapUdp(t += 0.1, tracks, &out.pcap);
  const Bytes sector = asterix::testing::Block(34, {0xE0, 0x19, 0x0B, 0x02, 0x00, 0x33, 0x00});
  asterix::AppendPcapUdp(t += 0.1, sector, &out.pcap);
  const Bytes adsb = asterix::testing::Block(21, {0x8D, 0x10, 0x00, 0x01, 0x00, 0x33, 0x00, 0x20, 0x00, 0x00, 0xFF,
                                                  0x00, 0x00, 0x40, 0x00, 0x01,  // 010 071 130 080
                                                  0x8C, 0x00, 0x01, 0x00, 0x33, 0x00, 0x20, 0x00, 0x00, 0xFF,
                                                  0x00, 0x00});  // 010 071 130, no address
  asterix::AppendPcapUdp(t += 0.1, adsb, &out.pcap);
  return out;
}

TEST(AsterixFeed, PlotsTracksAndEverySkipCounted) {
  const Recording rec = MakeRecording();
  asterix::Reader reader(rec.pcap, "rec.pcap");
  AircraftRegistry aircraft;
  AsterixFeed feed(&reader, Network(), &aircraft);
  feed.SetAdsbGeodeticOnly(true);
  std::vector<LineIssue> issues;
  feed.SetIssueCallback([&issues](const LineIssue& i) { issues.push_back(i); });
  std::vector<AsterixPlot> plots;
  std::vector<AsterixTrack> tracks;
  int adsb = 0;
  for (auto kind = feed.Next(); kind != AsterixFeed::Kind::kEnd; kind = feed.Next()) {
    if (kind == AsterixFeed::Kind::kPlot) plots.push_back(feed.plot());
    if (kind == AsterixFeed::Kind::kTrack) tracks.push_back(feed.track());
    if (kind == AsterixFeed::Kind::kAdsb) {
      ++adsb;
      EXPECT_DOUBLE_EQ(feed.record().time_s, 102.0);
      EXPECT_DOUBLE_EQ(*feed.record().cat021.lat_deg, 45.0);
      EXPECT_DOUBLE_EQ(feed.adsb().report.time_s, 102.0);
      EXPECT_EQ(feed.adsb().report.address, 0x400001U);
      EXPECT_DOUBLE_EQ(feed.adsb().lat_deg, 45.0);
      EXPECT_TRUE(std::isnan(feed.adsb().report.p.x()));  // geodetic only
      EXPECT_EQ(feed.adsb().report.nacp, -1);              // no I021/090
    }
  }
  const AsterixFeedStats& s = feed.stats();
  ASSERT_EQ(plots.size(), 7U);
  EXPECT_EQ(s.plots, 7U);
  EXPECT_EQ(s.count(AsterixSkip::kUnconfiguredSource), 2U);
  EXPECT_EQ(s.unconfigured_sources.at(25 * 256 + 99), 2U);
  EXPECT_EQ(s.count(AsterixSkip::kNoPosition), 1U);
  EXPECT_EQ(s.count(AsterixSkip::kPrimaryOnly), 1U);
  EXPECT_EQ(s.count(AsterixSkip::kNoVelocity), 1U);
  EXPECT_EQ(s.without_address, 2U);
  EXPECT_EQ(s.mode_3a_not_used, 2U);
  EXPECT_EQ(s.flight_level_not_used, 1U);
  EXPECT_EQ(s.simulated_or_test, 2U);
  EXPECT_EQ(s.field_monitor, 1U);
  EXPECT_EQ(s.service_messages, 1U);
  EXPECT_EQ(adsb, 1);
  EXPECT_EQ(s.adsb, 1U);
  EXPECT_EQ(s.cat021, 2U);
  EXPECT_EQ(s.count(AsterixSkip::kAdsbNoAddress), 1U);
  ASSERT_EQ(issues.size(), 1U);  // one per unconfigured source
  EXPECT_NE(issues[0].message.find("rec.pcap: byte "), std::string::npos);
  EXPECT_NE(issues[0].message.find("SAC 25 SIC 99"), std::string::npos);

  // Radars, identities, flags.
  EXPECT_EQ(plots[0].record.plot.radar, 0);
  EXPECT_EQ(aircraft.Name(plots[0].record.plot.aircraft), "mode_s:400001");
  EXPECT_EQ(plots[1].record.plot.radar, 1);
  EXPECT_EQ(aircraft.Name(plots[1].record.plot.aircraft), "mode_s:400002");
  EXPECT_EQ(aircraft.Name(plots[2].record.plot.aircraft), "mode_3a:1234");
  EXPECT_EQ(plots[3].record.plot.aircraft, kNoAircraft);  // Mode 3/A not validated: no identity
  // The identity check's columns: I048/220 and a usable I048/070 beside the identity.
  EXPECT_EQ(plots[0].record.plot.identity_kind, IdentityKind::kModeS);
  EXPECT_EQ(plots[0].record.plot.mode_s, 0x400001u);
  EXPECT_EQ(plots[0].record.plot.mode_3a, 01234);
  EXPECT_EQ(plots[1].record.plot.mode_3a, kNoMode3A);  // garbled: not used
  EXPECT_EQ(plots[2].record.plot.identity_kind, IdentityKind::kMode3A);
  EXPECT_EQ(plots[2].record.plot.mode_s, 0u);
  EXPECT_EQ(plots[2].record.plot.mode_3a, 01234);
  EXPECT_EQ(plots[3].record.plot.identity_kind, IdentityKind::kNone);
  EXPECT_FALSE(plots[4].use_for_estimation);              // SIM
  EXPECT_TRUE(plots[5].field_monitor);
  EXPECT_TRUE(std::isnan(plots[5].record.plot.flight_level));  // garbled FL not used
  EXPECT_FALSE(plots[6].use_for_estimation);              // TST
  EXPECT_DOUBLE_EQ(plots[6].record.plot.flight_level, -3.25);
  EXPECT_TRUE(plots[0].use_for_estimation);
  EXPECT_LT(plots[6].record.plot.azimuth_rad, 2.0 * kPi);
  for (std::size_t i = 0; i < plots.size(); ++i) EXPECT_EQ(plots[i].record.plot.seq, i);

  // Tracks: a track without a number is interned under its address, the
  // identity of its aircraft's plots; the address rides along for the link
  // (core/track_links.hpp); a numbered track is interned under its number.
  ASSERT_EQ(tracks.size(), 2U);
  EXPECT_EQ(tracks[0].record.track.aircraft, plots[0].record.plot.aircraft);
  EXPECT_EQ(tracks[0].record.track.mode_s, 0x400001U);
  EXPECT_EQ(tracks[1].record.track.mode_s, 0U);
  EXPECT_EQ(tracks[1].record.track.mode_3a, kNoMode3A);
  EXPECT_DOUBLE_EQ(tracks[0].record.track.time_s, 100.5);
  EXPECT_DOUBLE_EQ(tracks[0].record.track.vx_mps, 64.0);
  EXPECT_DOUBLE_EQ(tracks[0].record.track.vy_mps, -64.0);
  EXPECT_EQ(aircraft.Name(tracks[1].record.track.aircraft), "track:4660");
}

TEST(AsterixFeed, PlotsEqualTheCsvReadersPlotsOfTheSameValues) {
  // The text columns written as a plot CSV and read back by PlotCsvReader give
  // the very same Plot values and identities.
  const Recording rec = MakeRecording();
  asterix::Reader reader(rec.pcap, "rec.pcap");
  AircraftRegistry aircraft;
  const NetworkOptions network = Network();
  AsterixFeed feed(&reader, network, &aircraft);
  std::vector<Plot> plots;
  std::string csv = "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level\n";
  for (auto kind = feed.Next(); kind != AsterixFeed::Kind::kEnd; kind = feed.Next()) {
    if (kind != AsterixFeed::Kind::kPlot) continue;
    const auto& r = feed.plot().record;
    plots.push_back(r.plot);
    for (int c = 0; c < kPlotColumnCount; ++c) {
      csv += std::string(r.text[static_cast<std::size_t>(c)]);
      csv += c + 1 < kPlotColumnCount ? ',' : '\n';
    }
  }
  AircraftRegistry csv_aircraft;
  PlotCsvReader csv_reader(CsvLineSource::FromText(csv, "plots.csv"), network, &csv_aircraft);
  PlotRecord c;
  std::size_t i = 0;
  while (csv_reader.Next(&c)) {
    ASSERT_LT(i, plots.size());
    const Plot& a = plots[i];
    EXPECT_EQ(c.plot.time_s, a.time_s) << i;
    EXPECT_EQ(c.plot.radar, a.radar) << i;
    EXPECT_EQ(c.plot.range_m, a.range_m) << i;
    EXPECT_EQ(c.plot.azimuth_rad, a.azimuth_rad) << i;
    EXPECT_TRUE(c.plot.flight_level == a.flight_level || (std::isnan(c.plot.flight_level) && std::isnan(a.flight_level)))
        << i;
    if (a.aircraft == kNoAircraft) {
      EXPECT_EQ(c.plot.aircraft, kNoAircraft);
    } else {
      EXPECT_EQ(csv_aircraft.Name(c.plot.aircraft), aircraft.Name(a.aircraft)) << i;
    }
    ++i;
  }
  EXPECT_EQ(i, plots.size());
  EXPECT_EQ(csv_reader.stats().total_skipped(), 0U);
}

}  // namespace
}  // namespace ssrbias::io

namespace ssrbias::io {
namespace {

TEST(AsterixFeed, UnusableRecordsCanBeForwardedForTheInLineOutput) {
  const Recording rec = MakeRecording();
  asterix::Reader reader(rec.pcap, "rec.pcap");
  AircraftRegistry aircraft;
  AsterixFeed feed(&reader, Network(), &aircraft);
  feed.SetForwardUnusable(true);
  std::vector<AsterixSkip> forwarded;
  int plots = 0;
  for (auto kind = feed.Next(); kind != AsterixFeed::Kind::kEnd; kind = feed.Next()) {
    if (kind == AsterixFeed::Kind::kPlot) ++plots;
    if (kind == AsterixFeed::Kind::kForward) {
      forwarded.push_back(feed.forward_reason());
      EXPECT_EQ(feed.record().category, asterix::Category::kCat048);
    }
  }
  EXPECT_EQ(plots, 7);
  const std::vector<AsterixSkip> expected = {AsterixSkip::kUnconfiguredSource, AsterixSkip::kUnconfiguredSource,
                                             AsterixSkip::kNoPosition, AsterixSkip::kPrimaryOnly};
  EXPECT_EQ(forwarded, expected);
  EXPECT_EQ(feed.stats().count(AsterixSkip::kUnconfiguredSource), 2U);  // still counted
}

// ------------------------------------------------------------------ CAT021

asterix::Record Adsb021(std::uint32_t address, double tod, double lat, double lon) {
  asterix::Record rec;
  rec.category = asterix::Category::kCat021;
  asterix::Cat021Report& r = rec.cat021;
  r.source = DataSource{25, 50};
  r.target_address = address;
  r.time_of_applicability_position_s = tod;
  r.lat_deg = lat;
  r.lon_deg = lon;
  r.high_resolution_position = true;
  r.mops = asterix::Cat021Mops{false, 2, 2};
  r.quality = asterix::Cat021Quality{};
  r.quality->nucp_nic = 8;
  r.quality->has_second_octet = true;
  r.quality->nacp = 9;
  r.geometric_height_m = 10668.0;
  r.ground_speed_mps = 200.0;
  r.track_angle_deg = 90.0;
  rec.time_s = tod;
  return rec;
}

TEST(AsterixFeed, Cat021QualityFollowsTheMopsVersion) {
  asterix::Cat021Report r;
  EXPECT_EQ(Cat021Nacp(r), -1);  // no I021/090
  EXPECT_EQ(Cat021Nic(r), -1);
  r.quality = asterix::Cat021Quality{};
  r.quality->nucp_nic = 7;
  // Primary subfield only and no version: NUCp or NIC? Neither is taken.
  EXPECT_EQ(Cat021Nacp(r), -1);
  EXPECT_EQ(Cat021Nic(r), -1);
  // Version 2: NIC in the primary subfield, NACp in the first extension.
  r.mops = asterix::Cat021Mops{false, 2, 2};
  EXPECT_EQ(Cat021Nic(r), 7);
  EXPECT_EQ(Cat021Nacp(r), -1);  // no extension: no NACp
  r.quality->has_second_octet = true;
  r.quality->nacp = 10;
  EXPECT_EQ(Cat021Nacp(r), 10);
  r.quality->nacp = 12;  // reserved values: none
  EXPECT_EQ(Cat021Nacp(r), -1);
  r.quality->nacp = 10;
  // No version, but the extension: version ≥ 1 semantics.
  r.mops.reset();
  EXPECT_EQ(Cat021Nacp(r), 10);
  EXPECT_EQ(Cat021Nic(r), 7);
  // Version 0 (DO-260): the primary subfield is NUCp, mapped to the category
  // of equal-or-wider bound (NUCp 7: μ < 0.05 NM → NACp 8, HPL < 0.1 NM → NIC 8).
  r.mops = asterix::Cat021Mops{false, 0, 2};
  const int nacp_of_nucp[10] = {-1, 1, 1, 4, 5, 6, 7, 8, 10, 11};
  for (int nucp = 0; nucp <= 9; ++nucp) {
    r.quality->nucp_nic = static_cast<std::uint8_t>(nucp);
    EXPECT_EQ(Cat021Nacp(r), nacp_of_nucp[nucp]) << nucp;
    EXPECT_EQ(Cat021Nic(r), nacp_of_nucp[nucp]) << nucp;  // the NIC table coincides
    // Never tighter than the NUCp's own 95 % bound: the NACp's σ ≥ μ/2.448.
    const double mu_m[10] = {NAN, 18520, 9260, 1852, 926, 463, 185.2, 92.6, 10, 3};
    if (nucp > 0) EXPECT_GE(NacpSigmaM(nacp_of_nucp[nucp]) * 2.448, mu_m[nucp] * (1 - 1e-3)) << nucp;
  }
  r.quality->nucp_nic = 12;  // not a NUCp
  EXPECT_EQ(Cat021Nacp(r), -1);
}

TEST(AsterixFeed, Cat021ToAdsbPlacesTheReportAndSaysWhyNot) {
  const GeodeticToPlane plane = [](double lat, double lon, Vec2* p) {
    *p = Vec2(lon * 1000.0, lat * 1000.0);  // a stand-in projection
    return std::abs(lat) < 80.0;
  };
  AdsbRecord out;
  AsterixSkip why = AsterixSkip::kCount;
  asterix::Record rec = Adsb021(0x3C4A5B, 1000.25, 40.5, -3.25);
  ASSERT_TRUE(Cat021ToAdsb(rec, plane, &out, &why));
  EXPECT_EQ(out.report.address, 0x3C4A5BU);
  EXPECT_DOUBLE_EQ(out.report.time_s, 1000.25);
  EXPECT_DOUBLE_EQ(out.report.p.x(), -3250.0);
  EXPECT_DOUBLE_EQ(out.report.p.y(), 40500.0);
  EXPECT_EQ(out.report.nacp, 9);
  EXPECT_EQ(out.report.nic, 8);
  EXPECT_DOUBLE_EQ(out.lat_deg, 40.5);
  EXPECT_DOUBLE_EQ(out.geo_alt_m, 10668.0);
  EXPECT_NEAR(out.east_mps, 200.0, 1e-12);  // track 90°: due east
  EXPECT_NEAR(out.north_mps, 0.0, 1e-12);
  // The time of applicability is preferred; the time of reception stands in.
  rec.cat021.time_of_applicability_position_s.reset();
  rec.cat021.time_of_reception_position_s = 1000.5;
  EXPECT_EQ(*rec.time_of_day_s(), 1000.5);
  ASSERT_TRUE(Cat021ToAdsb(rec, plane, &out, &why));
  // Each refusal, with its reason.
  auto refused = [&](asterix::Record r) {
    why = AsterixSkip::kCount;
    EXPECT_FALSE(Cat021ToAdsb(r, plane, &out, &why));
    return why;
  };
  asterix::Record r = Adsb021(0x3C4A5B, 10.0, 40.5, -3.25);
  r.cat021.target_address.reset();
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbNoAddress);
  r = Adsb021(0x3C4A5B, 10.0, 40.5, -3.25);
  r.cat021.descriptor = asterix::Cat021Descriptor{};
  r.cat021.descriptor->atp = 3;  // anonymous address: not the aircraft's Mode S address
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbNoAddress);
  r.cat021.descriptor->atp = 0;
  r.cat021.descriptor->has_second_octet = true;
  r.cat021.descriptor->sim = true;
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbSimulated);
  r = Adsb021(0x3C4A5B, 10.0, 40.5, -3.25);
  r.cat021.lon_deg.reset();
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbNoPosition);
  r = Adsb021(0x3C4A5B, 10.0, 40.5, -3.25);
  r.cat021.time_of_applicability_position_s.reset();
  EXPECT_EQ(refused(r), AsterixSkip::kNoTime);
  r = Adsb021(0x3C4A5B, 10.0, 40.5, -3.25);
  r.time_s = NAN;  // not unwrapped
  EXPECT_EQ(refused(r), AsterixSkip::kNoTime);
  r = Adsb021(0x3C4A5B, 10.0, 85.0, -3.25);  // the projection refuses it
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbNotPlaced);
  r = Adsb021(0x3C4A5B, 10.0, 91.0, -3.25);
  EXPECT_EQ(refused(r), AsterixSkip::kAdsbNotPlaced);
}

TEST(AsterixFeed, Cat021WithoutAPlaneIsSkippedAndSaysWhyOnce) {
  AircraftRegistry aircraft;
  AsterixFeed feed("live", Network(), &aircraft);
  feed.SetAdsbUnplacedReason("system.projection flat without system.origin");
  std::vector<LineIssue> issues;
  feed.SetIssueCallback([&issues](const LineIssue& i) { issues.push_back(i); });
  for (int i = 0; i < 3; ++i) EXPECT_EQ(feed.Take(Adsb021(0x3C4A5B, 10.0 + i, 40.5, -3.25)), AsterixFeed::Kind::kEnd);
  EXPECT_EQ(feed.stats().count(AsterixSkip::kAdsbNotPlaced), 3U);
  EXPECT_EQ(feed.stats().cat021, 3U);
  ASSERT_EQ(issues.size(), 1U);
  EXPECT_NE(issues[0].message.find("system.origin"), std::string::npos) << issues[0].message;
  feed.SetGeodeticToPlane([](double lat, double lon, Vec2* p) {
    *p = Vec2(lon, lat);
    return true;
  });
  EXPECT_EQ(feed.Take(Adsb021(0x3C4A5B, 20.0, 40.5, -3.25)), AsterixFeed::Kind::kAdsb);
  EXPECT_DOUBLE_EQ(feed.adsb().report.p.y(), 40.5);
  EXPECT_EQ(feed.stats().adsb, 1U);
}

// The delay line of a recording with CAT021 (offline --asterix, and the DDS
// replay's publishing order): FIFO, each item held until the stream is the lag
// past it, and a held plot's text views still read its own text after the
// ring grows (a moved short string keeps its characters in the new slot: the
// views must follow; a sanitizer build sees a stale view as use-after-free).
TEST(AsterixDelay, HoldsForTheLagInOrderAndTheTextSurvivesGrowth) {
  AsterixDelay delay(3.0);
  EXPECT_FALSE(delay.on());
  delay.TurnOn();
  const int n = 500;  // several growths (64, 128, 256, 512) with items held
  for (int i = 0; i < n; ++i) {
    AsterixDelay::Held* h = delay.Push(0.01 * i);
    h->kind = AsterixFeed::Kind::kPlot;
    h->plot.line = static_cast<std::uint64_t>(i);
    for (std::size_t c = 0; c < h->text.size(); ++c) {
      h->text[c] = std::to_string(i) + "/" + std::to_string(c);  // short: inside the string object
      h->plot.text[c] = h->text[c];
    }
  }
  EXPECT_EQ(delay.Ready(3.0, false), nullptr);  // the first (t = 0) is not 3 s behind yet
  int popped = 0;
  for (AsterixDelay::Held* h; (h = delay.Ready(3.0 + 0.01 * 250 + 1e-9, false)) != nullptr; delay.Pop()) {
    ASSERT_EQ(h->plot.line, static_cast<std::uint64_t>(popped));
    for (std::size_t c = 0; c < h->text.size(); ++c) {
      ASSERT_EQ(std::string(h->plot.text[c]), std::to_string(popped) + "/" + std::to_string(c));
    }
    ++popped;
  }
  EXPECT_EQ(popped, 251);  // t <= 2.50 are 3 s behind 5.50
  for (AsterixDelay::Held* h; (h = delay.Ready(0.0, true)) != nullptr; delay.Pop()) {
    ASSERT_EQ(h->plot.line, static_cast<std::uint64_t>(popped));
    ASSERT_EQ(std::string(h->plot.text[0]), std::to_string(popped) + "/0");
    ++popped;
  }
  EXPECT_EQ(popped, n);
  EXPECT_TRUE(delay.empty());
}

}  // namespace
}  // namespace ssrbias::io
