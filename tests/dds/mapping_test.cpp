// Round trips of the DDS mapping (include/ssrbias/dds/mapping.hpp): core →
// wire → core gives the same values (azimuths to the last bit where the wire
// carries the degrees as read, else within 1 ulp of the deg↔rad conversion),
// and every type survives CDR serialisation by the generated PubSubTypes.
#include "ssrbias/dds/mapping.hpp"

#include "cdr_round_trip.hpp"
#include "ssrbias_msgsPubSubTypes.h"

#include "two_radars.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ssrbias::dds {
namespace {

NetworkOptions TwoRadars() { return test::TwoRadarNetwork(); }


TEST(DdsMapping, AdsbReportRoundTripsAndEveryBadSampleIsRefused) {
  const io::GeodeticToPlane plane = [](double lat, double lon, Vec2* p) {
    *p = Vec2(lon * 1e5, lat * 1e5);  // a stand-in projection
    return std::abs(lat) < 89.0;
  };
  io::AdsbRecord r;
  r.report.time_s = 43210.125;
  r.report.address = 0x3C4A5B;
  r.report.nacp = 9;
  r.report.nic = 8;
  r.lat_deg = 40.41;
  r.lon_deg = -3.71;
  r.geo_alt_m = 10668.0;
  r.east_mps = 120.5;
  r.north_mps = kNaN;
  msg::AdsbReport m;
  ASSERT_EQ(ToMsg(r, &m), AdsbEdgeError::kNone);
  m.seq(17);
  const msg::AdsbReport wire = CdrRoundTrip<msg::AdsbReportPubSubType>(m);
  EXPECT_EQ(wire.seq(), 17U);
  AdsbReport back;
  io::AdsbRecord extras;
  ASSERT_EQ(FromMsg(wire, plane, &back, &extras), AdsbEdgeError::kNone);
  EXPECT_EQ(back.time_s, r.report.time_s);
  EXPECT_EQ(back.address, r.report.address);
  EXPECT_EQ(back.nacp, 9);
  EXPECT_EQ(back.nic, 8);
  EXPECT_EQ(back.p, Vec2(-3.71 * 1e5, 40.41 * 1e5));
  EXPECT_EQ(extras.lat_deg, 40.41);
  EXPECT_EQ(extras.geo_alt_m, 10668.0);
  EXPECT_EQ(extras.east_mps, 120.5);
  EXPECT_TRUE(std::isnan(extras.north_mps));
  // A record without a geodetic position cannot be sent.
  io::AdsbRecord plane_only = r;
  plane_only.lat_deg = kNaN;
  EXPECT_EQ(ToMsg(plane_only, &m), AdsbEdgeError::kLatLonRange);
  // Each refusal at the daemon's edge.
  auto refused = [&](auto edit) {
    msg::AdsbReport bad = wire;
    edit(&bad);
    AdsbReport out;
    return FromMsg(bad, plane, &out);
  };
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->time_s(kNaN); }), AdsbEdgeError::kNotFinite);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->lat_deg(kNaN); }), AdsbEdgeError::kNotFinite);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->lon_deg(INFINITY); }), AdsbEdgeError::kNotFinite);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->lat_deg(90.5); }), AdsbEdgeError::kLatLonRange);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->lon_deg(-180.5); }), AdsbEdgeError::kLatLonRange);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->address(0x1000000); }), AdsbEdgeError::kAddress);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->address(0); }), AdsbEdgeError::kAddress);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->nacp(12); }), AdsbEdgeError::kQualityRange);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->nic(-2); }), AdsbEdgeError::kQualityRange);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->geo_alt_m(INFINITY); }), AdsbEdgeError::kExtraNotFinite);
  EXPECT_EQ(refused([](msg::AdsbReport* b) { b->lat_deg(89.5); }), AdsbEdgeError::kNotPlaced);
  AdsbReport out;
  EXPECT_EQ(FromMsg(wire, io::GeodeticToPlane{}, &out), AdsbEdgeError::kNotPlaced);
  for (int e = 0; e < static_cast<int>(AdsbEdgeError::kCount); ++e) {
    EXPECT_STRNE(ToString(static_cast<AdsbEdgeError>(e)), "?");
  }
}

TEST(DdsMapping, PlotRoundTripKeepsEveryField) {
  const NetworkOptions net = TwoRadars();
  AircraftRegistry reg;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> az(0.0, 360.0), range(1000.0, 474000.0);
  for (int i = 0; i < 1000; ++i) {
    Plot p;
    p.time_s = 1000.0 + i * 0.37;
    p.radar = i % 2;
    p.range_m = range(rng);
    const double deg = az(rng);
    p.azimuth_rad = deg * kDegToRad;
    p.flight_level = (i % 3 == 0) ? kNaN : 330.0;
    p.seq = static_cast<std::uint64_t>(i + 1);
    const Identity id{i % 4 == 0 ? "" : std::to_string(1000 + i % 10), "3C4A2" + std::to_string(i % 10), "2101"};
    msg::Plot m;
    ASSERT_EQ(ToMsg(p, net.radars[static_cast<std::size_t>(p.radar)].id, id, &m, deg), EdgeError::kNone);
    const msg::Plot wire = CdrRoundTrip<msg::PlotPubSubType>(m);
    Plot q;
    ASSERT_EQ(FromMsg(wire, p.radar, net, &reg, &q), EdgeError::kNone);
    EXPECT_EQ(q.time_s, p.time_s);
    EXPECT_EQ(q.radar, p.radar);
    EXPECT_EQ(q.range_m, p.range_m);
    EXPECT_EQ(q.azimuth_rad, p.azimuth_rad) << "degrees as read → the reader's radians, bit for bit";
    EXPECT_EQ(std::isnan(q.flight_level), std::isnan(p.flight_level));
    if (!std::isnan(p.flight_level)) {
      EXPECT_EQ(q.flight_level, p.flight_level);
    }
    EXPECT_EQ(q.seq, p.seq);
    EXPECT_EQ(reg.Name(q.aircraft), IdentityString(id));
    // Without the degrees as read, the radians go through one rad→deg→rad trip.
    msg::Plot m2;
    ASSERT_EQ(ToMsg(p, "R1", id, &m2), EdgeError::kNone);
    Plot q2;
    ASSERT_EQ(FromMsg(m2, -1, net, &reg, &q2), EdgeError::kNone);
    EXPECT_NEAR(q2.azimuth_rad, p.azimuth_rad, 4 * std::numeric_limits<double>::epsilon() * 2 * kPi);
    EXPECT_EQ(q2.radar, 0);
  }
}

TEST(DdsMapping, PlotIdentityPrecedenceMatchesTheCore) {
  const NetworkOptions net = TwoRadars();
  AircraftRegistry reg;
  msg::Plot m;
  m.radar("R2");
  m.mode_s("3c4a21");
  m.mode_3a("2101");
  Plot q;
  ASSERT_EQ(FromMsg(m, 1, net, &reg, &q), EdgeError::kNone);
  EXPECT_EQ(reg.Name(q.aircraft), AircraftIdentity("", "3c4a21", "2101"));
  // The identity check's columns: the address, the code and which one is the identity.
  EXPECT_EQ(q.mode_s, 0x3C4A21u);
  EXPECT_EQ(q.mode_3a, 02101);
  EXPECT_EQ(q.identity_kind, IdentityKind::kModeS);
  m.track_id("5001");
  ASSERT_EQ(FromMsg(m, 1, net, &reg, &q), EdgeError::kNone);
  EXPECT_EQ(q.identity_kind, IdentityKind::kTrack);
  EXPECT_EQ(q.mode_s, 0x3C4A21u);
  m.track_id("");
  m.mode_s("");
  ASSERT_EQ(FromMsg(m, 1, net, &reg, &q), EdgeError::kNone);
  EXPECT_EQ(q.identity_kind, IdentityKind::kMode3A);
  m.mode_3a("9999");  // not octal: no code (the identity string is still interned as given)
  ASSERT_EQ(FromMsg(m, 1, net, &reg, &q), EdgeError::kNone);
  EXPECT_EQ(q.mode_3a, kNoMode3A);
  m.mode_3a("");
  ASSERT_EQ(FromMsg(m, 1, net, &reg, &q), EdgeError::kNone);
  EXPECT_EQ(q.aircraft, kNoAircraft);
  EXPECT_EQ(q.identity_kind, IdentityKind::kNone);
}

TEST(DdsMapping, PlotEdgeErrors) {
  const NetworkOptions net = TwoRadars();
  AircraftRegistry reg;
  msg::Plot m;
  Plot q;
  m.radar("R2");
  EXPECT_EQ(FromMsg(m, 0, net, &reg, &q), EdgeError::kRadarMismatch);
  m.radar("");
  EXPECT_EQ(FromMsg(m, 0, net, &reg, &q), EdgeError::kNone) << "empty radar = the topic's";
  EXPECT_EQ(q.radar, 0);
  m.radar("R9");
  EXPECT_EQ(FromMsg(m, -1, net, &reg, &q), EdgeError::kUnknownRadar);
  // Too long for the IDL bound: refused on the sending side, not truncated.
  Plot p;
  EXPECT_EQ(ToMsg(p, std::string(33, 'R'), {}, &m), EdgeError::kFieldTooLong);
  EXPECT_EQ(ToMsg(p, "R1", {std::string(17, '1'), "", ""}, &m), EdgeError::kFieldTooLong);
  EXPECT_EQ(ToMsg(p, "R1", {std::string(16, '1'), "", ""}, &m), EdgeError::kNone);
}

TEST(DdsMapping, TrackRoundTrip) {
  AircraftRegistry reg;
  TrackState t;
  t.time_s = 12.5;
  t.vx_mps = -123.25;
  t.vy_mps = 200.5;
  msg::TrackState m;
  ASSERT_EQ(ToMsg(t, {"1001", "3C4A21", ""}, &m, 1.0, 2.0), EdgeError::kNone);
  const msg::TrackState wire = CdrRoundTrip<msg::TrackStatePubSubType>(m);
  EXPECT_EQ(wire.x_m(), 1.0);
  EXPECT_EQ(wire.y_m(), 2.0);
  TrackState u;
  FromMsg(wire, &reg, &u);
  EXPECT_EQ(u.time_s, t.time_s);
  EXPECT_EQ(u.vx_mps, t.vx_mps);
  EXPECT_EQ(u.vy_mps, t.vy_mps);
  EXPECT_EQ(reg.Name(u.aircraft), "track:1001");
  // The address and code the tracker gives the track: its link to plots.
  EXPECT_EQ(u.mode_s, 0x3C4A21U);
  EXPECT_EQ(u.mode_3a, kNoMode3A);
  ASSERT_EQ(ToMsg(t, {"", "", "7421"}, &m, 1.0, 2.0), EdgeError::kNone);
  FromMsg(m, &reg, &u);
  EXPECT_EQ(reg.Name(u.aircraft), "mode_3a:7421");
  EXPECT_EQ(u.mode_s, 0U);
  EXPECT_EQ(u.mode_3a, 07421);
}

TEST(DdsMapping, CorrectedPlotRoundTrip) {
  const NetworkOptions net = TwoRadars();
  AircraftRegistry reg;
  CorrectedPlot c;
  c.plot.time_s = 99.0;
  c.plot.radar = 1;
  c.plot.range_m = 250000.0;
  c.plot.azimuth_rad = 1.25;
  c.range_corrected_m = 249900.5;
  c.azimuth_corrected_rad = 1.2493;
  c.transponder_bias_m = 48.7;
  c.x_m = -1234.5;
  c.y_m = 6789.25;
  c.height_source = HeightSource::kLastModeC;
  c.time_corrected_s = 99.0 - 0.0371;  // estimation.time_bias: t = t_m − Δt
  msg::Plot input;
  ASSERT_EQ(ToMsg(c.plot, "R2", {"1001", "", ""}, &input), EdgeError::kNone);
  input.seq(42);
  input.stream(7);
  msg::CorrectedPlot m;
  ToMsg(c, input, &m);
  const msg::CorrectedPlot wire = CdrRoundTrip<msg::CorrectedPlotPubSubType>(m);
  EXPECT_EQ(wire.input().seq(), 42u);
  EXPECT_EQ(wire.input().stream(), 7u);
  CorrectedPlot d;
  ASSERT_EQ(FromMsg(wire, net, &reg, &d), EdgeError::kNone);
  EXPECT_EQ(d.plot.radar, 1);
  EXPECT_EQ(d.plot.range_m, c.plot.range_m);
  EXPECT_EQ(d.range_corrected_m, c.range_corrected_m);
  EXPECT_NEAR(d.azimuth_corrected_rad, c.azimuth_corrected_rad, 1e-15);
  EXPECT_EQ(d.transponder_bias_m, c.transponder_bias_m);
  EXPECT_EQ(d.x_m, c.x_m);
  EXPECT_EQ(d.y_m, c.y_m);
  EXPECT_EQ(d.height_source, HeightSource::kLastModeC);
  EXPECT_EQ(wire.time_corrected_s(), c.time_corrected_s);
  EXPECT_EQ(d.time_corrected_s, c.time_corrected_s);
  EXPECT_EQ(d.plot.time_s, c.plot.time_s);
  // In a batch (tracker/corrected_plot_batches) the same, plot by plot.
  msg::CorrectedPlotBatch batch;
  batch.plots().push_back(m);
  ToMsg(c, input, &m);
  m.time_corrected_s(c.plot.time_s);  // time_bias off: = time_s
  batch.plots().push_back(m);
  const msg::CorrectedPlotBatch bw = CdrRoundTrip<msg::CorrectedPlotBatchPubSubType>(batch);
  ASSERT_EQ(bw.plots().size(), 2u);
  ASSERT_EQ(FromMsg(bw.plots()[0], net, &reg, &d), EdgeError::kNone);
  EXPECT_EQ(d.time_corrected_s, 99.0 - 0.0371);
  ASSERT_EQ(FromMsg(bw.plots()[1], net, &reg, &d), EdgeError::kNone);
  EXPECT_EQ(d.time_corrected_s, 99.0);
}

TEST(DdsMapping, BiasEstimateRoundTripWithCovarianceInDegrees) {
  RadarEstimate e;
  e.bias = {99.2, 3.1e-4, 0.0398 * kDegToRad};
  Mat3 a;
  a << 35.0, 1e-4, 2e-5, 0.0, 8e-10, 1e-9, 0.0, 0.0, 7e-10;
  e.covariance = a.transpose() * a;  // symmetric positive definite
  e.status = EstimateStatus::kStale;
  e.pairs_in_block = 150;
  e.blocks_without_data = 3;
  msg::BiasEstimate m;
  ToMsg(e, "R1", 9, 600.0, &m);
  EXPECT_EQ(m.radar(), std::string("R1"));
  EXPECT_TRUE(m.valid());
  EXPECT_EQ(m.status(), msg::ESTIMATE_STALE);
  EXPECT_NEAR(m.azimuth_bias_deg(), 0.0398, 1e-15);
  // σ of Δθ on the wire is in degrees: sqrt(C22_wire) = sqrt(C22)·180/π.
  EXPECT_NEAR(std::sqrt(m.covariance()[8]), std::sqrt(e.covariance(2, 2)) * kRadToDeg, 1e-15);
  EXPECT_EQ(m.covariance()[1], m.covariance()[3]);
  const msg::BiasEstimate wire = CdrRoundTrip<msg::BiasEstimatePubSubType>(m);
  std::int64_t block = -1;
  TimeS t = 0;
  const RadarEstimate f = FromMsg(wire, &block, &t);
  EXPECT_EQ(block, 9);
  EXPECT_EQ(t, 600.0);
  EXPECT_EQ(f.bias.range_bias_m, e.bias.range_bias_m);
  EXPECT_EQ(f.bias.range_gain, e.bias.range_gain);
  EXPECT_NEAR(f.bias.azimuth_bias_rad, e.bias.azimuth_bias_rad, 1e-18);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(f.covariance(i, j), e.covariance(i, j), 1e-15 * std::abs(e.covariance(i, j)) + 1e-300);
    }
  }
  EXPECT_EQ(f.status, e.status);
  EXPECT_EQ(f.pairs_in_block, 150);
  EXPECT_EQ(f.blocks_without_data, 3);
  // Every status survives.
  for (auto s : {EstimateStatus::kNoEstimate, EstimateStatus::kValid, EstimateStatus::kUnobservable,
                 EstimateStatus::kStale}) {
    EXPECT_EQ(FromMsg(ToMsg(s)), s);
  }
  RadarEstimate none;
  ToMsg(none, "R2", 0, 0.0, &m);
  EXPECT_FALSE(m.valid());
}

// The time-stamp bias and its three σ (the estimate's, the relative part's,
// the common part's) come back as sent, so the DDS replay's summary says
// what the offline one says of Δt and whether its parts are observable.
TEST(DdsMapping, BiasEstimateTimeBiasRoundTrip) {
  RadarEstimate e;
  e.has_time_bias = true;
  e.time_bias_s = 0.0371;
  e.time_bias_var = 0.012 * 0.012;
  e.relative_time_bias_var = 0.004 * 0.004;
  e.common_time_bias_var = 0.0113 * 0.0113;
  msg::BiasEstimate m;
  ToMsg(e, "R1", 3, 180.0, &m);
  const RadarEstimate f = FromMsg(CdrRoundTrip<msg::BiasEstimatePubSubType>(m), nullptr, nullptr);
  EXPECT_TRUE(f.has_time_bias);
  EXPECT_EQ(f.time_bias_s, 0.0371);
  EXPECT_NEAR(f.time_bias_var, e.time_bias_var, 1e-18);
  EXPECT_NEAR(f.relative_time_bias_var, e.relative_time_bias_var, 1e-18);
  EXPECT_NEAR(f.common_time_bias_var, e.common_time_bias_var, 1e-18);
  RadarEstimate off;  // estimation.time_bias off: nothing sent, nothing read
  ToMsg(off, "R1", 3, 180.0, &m);
  EXPECT_FALSE(m.time_bias_estimated());
  EXPECT_EQ(m.sigma_common_time_bias_s(), 0.0);
  EXPECT_FALSE(FromMsg(m, nullptr, nullptr).has_time_bias);
}

TEST(DdsMapping, BiasEstimateIsKeyedByRadar) {
  msg::BiasEstimatePubSubType type;
  msg::BiasEstimate a, b;
  a.radar("R1");
  b.radar("R2");
  eprosima::fastrtps::rtps::InstanceHandle_t ha, hb, ha2;
  ASSERT_TRUE(type.getKey(&a, &ha));
  ASSERT_TRUE(type.getKey(&b, &hb));
  a.block(5);
  a.range_bias_m(1.0);
  ASSERT_TRUE(type.getKey(&a, &ha2));
  EXPECT_NE(ha, hb);
  EXPECT_EQ(ha, ha2) << "the key is the radar only";
}

TEST(DdsMapping, ServiceStatusSequencesRoundTrip) {
  msg::ServiceStatus s;
  s.stream(0xdeadbeef);
  s.end_of_stream(true);
  s.rejected({0, 1, 2, 3, 4, 5, 6});
  msg::TransponderEntry t;
  t.aircraft("track:1001");
  t.bias_m(48.7);
  t.updates(12);
  s.transponders().push_back(t);
  msg::BiasEstimate e;
  e.radar("R1");
  s.radars().push_back(e);
  s.radar_plots_served_by_track({1496, 0});
  s.radar_last_bias_jump_s({1260.0, std::numeric_limits<double>::quiet_NaN()});
  const msg::ServiceStatus w = CdrRoundTrip<msg::ServiceStatusPubSubType>(s);
  ASSERT_EQ(w.radar_last_bias_jump_s().size(), 2u);
  EXPECT_EQ(w.radar_last_bias_jump_s()[0], 1260.0);
  EXPECT_TRUE(std::isnan(w.radar_last_bias_jump_s()[1])) << "no jump: NaN, as the summary's null";
  EXPECT_EQ(w.stream(), 0xdeadbeefu);
  EXPECT_EQ(w.radar_plots_served_by_track(), (std::vector<std::int64_t>{1496, 0}));
  EXPECT_TRUE(w.end_of_stream());
  ASSERT_EQ(w.rejected().size(), 7u);
  EXPECT_EQ(w.rejected()[6], 6);
  ASSERT_EQ(w.transponders().size(), 1u);
  EXPECT_EQ(w.transponders()[0].aircraft(), std::string("track:1001"));
  EXPECT_EQ(w.transponders()[0].bias_m(), 48.7);
  ASSERT_EQ(w.radars().size(), 1u);
  EXPECT_EQ(w.radars()[0].radar(), std::string("R1"));
}

// The ADS-B section: counters and, per radar, the ADS-B reference
// estimate (covariance in BiasEstimate's wire units, Δθ in degrees) come back
// as sent; what replay --dds --summary writes as the "adsb" block.
TEST(DdsMapping, ServiceStatusAdsbSectionRoundTrip) {
  AdsbRadarEstimate a;
  a.observable = true;
  a.plots = 1358;
  a.aircraft = 17;
  a.bias = {12.25, -3.5e-5, 0.021 * kDegToRad};
  Mat3 l;
  l << 9.0, 0.0, 0.0, 2e-5, 3e-5, 0.0, 1e-5, 4e-7, 5e-6;
  a.covariance = l * l.transpose();
  msg::ServiceStatus s;
  s.adsb_reports(5000);
  s.adsb_reports_refused(3);
  s.adsb_plots_matched(2990);
  s.adsb_plots_unmatched(12);
  s.adsb_aircraft_excluded(1);
  s.adsb_plots_excluded(88);
  s.adsb_in_filter(true);
  s.adsb_members(1358);
  s.adsb_members_gated(4);
  s.adsb_probation(150);
  s.adsb_excluded(40);
  msg::AdsbRadarStatus m;
  ToMsg(a, &m);
  EXPECT_NEAR(m.azimuth_bias_deg(), 0.021, 1e-15);
  EXPECT_NEAR(std::sqrt(m.covariance()[8]), std::sqrt(a.covariance(2, 2)) * kRadToDeg, 1e-15);
  s.adsb_radars().push_back(m);
  s.adsb_radars().push_back(msg::AdsbRadarStatus{});  // a radar ADS-B does not observe
  const msg::ServiceStatus w = CdrRoundTrip<msg::ServiceStatusPubSubType>(s);
  EXPECT_EQ(w.adsb_reports(), 5000);
  EXPECT_EQ(w.adsb_reports_refused(), 3);
  EXPECT_EQ(w.adsb_plots_matched(), 2990);
  EXPECT_EQ(w.adsb_plots_unmatched(), 12);
  EXPECT_EQ(w.adsb_aircraft_excluded(), 1);
  EXPECT_EQ(w.adsb_plots_excluded(), 88);
  EXPECT_TRUE(w.adsb_in_filter());
  EXPECT_EQ(w.adsb_members(), 1358);
  EXPECT_EQ(w.adsb_members_gated(), 4);
  EXPECT_EQ(w.adsb_probation(), 150);
  EXPECT_EQ(w.adsb_excluded(), 40);
  ASSERT_EQ(w.adsb_radars().size(), 2u);
  const AdsbRadarEstimate b = FromMsg(w.adsb_radars()[0]);
  EXPECT_TRUE(b.observable);
  EXPECT_EQ(b.plots, 1358);
  EXPECT_EQ(b.aircraft, 17);
  EXPECT_EQ(b.bias.range_bias_m, a.bias.range_bias_m);
  EXPECT_EQ(b.bias.range_gain, a.bias.range_gain);
  EXPECT_NEAR(b.bias.azimuth_bias_rad, a.bias.azimuth_bias_rad, 1e-18);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(b.covariance(i, j), a.covariance(i, j), 1e-14 * std::abs(a.covariance(i, j)));
  }
  const AdsbRadarEstimate none = FromMsg(w.adsb_radars()[1]);
  EXPECT_FALSE(none.observable);
  EXPECT_EQ(none.plots, 0);
  EXPECT_TRUE(none.covariance.isZero());
}

}  // namespace
}  // namespace ssrbias::dds
