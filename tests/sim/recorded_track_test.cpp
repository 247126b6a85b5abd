// Recorded trajectories flown again as the simulator's legs
// (sim/recorded_track.hpp): exact on what the legs can fly, smoothing on
// noise, robust to a track's jumps; the track splitter; CAT062 recordings
// read back; the aircraft list round-trips through the scenario reader.
#include "ssrbias/io/asterix_encode.hpp"
#include "ssrbias/sim/recorded_track.hpp"
#include "ssrbias/sim/recorded_track_io.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace ssrbias::sim {
namespace {

// A departure: accelerating on the runway heading, a 3°/s climbing turn
// while accelerating, a straight climb, a descending turn the other way.
AircraftSpec Departure() {
  AircraftSpec a;
  a.track_id = "4711";
  a.mode_s = "4CA123";
  a.mode_3a = "2417";
  a.start_m = Vec2(-20000.0, 5000.0);
  a.heading_rad = 80.0 * kDegToRad;
  a.speed_mps = 90.0;
  a.flight_level = 20.0;
  a.start_s = 10.0;
  a.end_s = 610.0;
  a.legs = {{60.0, 0.0, 1.5, 10.0},
            {60.0, 3.0 * kDegToRad, 0.5, 12.0},
            {120.0, 0.0, 0.3, 8.0},
            {90.0, -1.5 * kDegToRad, 0.0, -5.0},
            {270.0, 0.0, 0.0, 0.0}};
  return a;
}

RecordedTrack Record(const AircraftSpec& a, double period_s, double sigma_m, std::uint64_t seed) {
  const Trajectory truth(a);
  std::mt19937_64 g(seed);
  std::normal_distribution<double> n(0.0, sigma_m);
  RecordedTrack t{a.track_id, a.mode_s, a.mode_3a, {}};
  for (double s = a.start_s; s <= a.end_s; s += period_s) {
    const KinematicState k = truth.At(s);
    t.samples.push_back({s, k.p + (sigma_m > 0.0 ? Vec2(n(g), n(g)) : Vec2::Zero()), k.flight_level});
  }
  return t;
}

// RMS and max distance between the flown aircraft and the truth, every second.
std::pair<double, double> ErrorToTruth(const AircraftSpec& flown, const AircraftSpec& truth) {
  const Trajectory f(flown), t(truth);
  double sum2 = 0.0, worst = 0.0;
  int n = 0;
  for (double s = truth.start_s; s <= truth.end_s - 4.0; s += 1.0, ++n) {
    const double e = (f.At(s).p - t.At(s).p).norm();
    sum2 += e * e;
    worst = std::max(worst, e);
  }
  return {std::sqrt(sum2 / n), worst};
}

// The truth's turn rate steps from 0 to 3°/s at once (real aircraft roll in
// over seconds): the flown trajectory overshoots there by a few tens of
// metres for a few seconds, below a terminal radar's plot noise, and is
// within metres elsewhere.
TEST(RecordedTrack, NoiselessRecordingIsFlownToWithinMetres) {
  const AircraftSpec truth = Departure();
  const TrackFit fit = FitTrack(Record(truth, 4.0, 0.0, 1), TrackFitOptions{});
  const auto [rms, worst] = ErrorToTruth(fit.aircraft, truth);
  EXPECT_LT(rms, 10.0);
  EXPECT_LT(worst, 50.0);
  EXPECT_LT(fit.rms_fit_m, 10.0);
  EXPECT_EQ(fit.aircraft.track_id, "4711");
  EXPECT_EQ(fit.aircraft.mode_s, "4CA123");
  EXPECT_EQ(fit.aircraft.mode_3a, "2417");
  EXPECT_DOUBLE_EQ(fit.aircraft.start_s, 10.0);
  // The climb is flown: the flight level at the top of the straight climb.
  const double fl_truth = Trajectory(truth).At(250.0).flight_level;
  EXPECT_NEAR(Trajectory(fit.aircraft).At(250.0).flight_level, fl_truth, 1.0);
}

// On white noise the flown trajectory is closer to the truth than the
// recording itself, over 20 seeds.
TEST(RecordedTrack, NoisyRecordingIsSmoothed) {
  const AircraftSpec truth = Departure();
  double rms_sum = 0.0;
  const int runs = 20;
  for (int run = 0; run < runs; ++run) {
    const TrackFit fit = FitTrack(Record(truth, 4.0, 30.0, 100 + run), TrackFitOptions{});
    rms_sum += ErrorToTruth(fit.aircraft, truth).first;
    EXPECT_GT(fit.rms_error_m, 15.0) << "the error to the recording includes its noise";
  }
  // The recording's own error is 30·√2 = 42.4 m RMS.
  EXPECT_LT(rms_sum / runs, 0.6 * 30.0 * std::sqrt(2.0)) << "flown vs truth, mean RMS over the seeds";
}

TEST(RecordedTrack, JumpsOfTheRecordingAreNotFlown) {
  const AircraftSpec truth = Departure();
  RecordedTrack rec = Record(truth, 4.0, 0.0, 1);
  rec.samples[40].position_m += Vec2(1500.0, -800.0);  // a track swap for one update
  rec.samples[90].position_m += Vec2(-1200.0, 0.0);
  const TrackFit fit = FitTrack(rec, TrackFitOptions{});
  const auto [rms, worst] = ErrorToTruth(fit.aircraft, truth);
  EXPECT_LT(worst, 60.0);
  EXPECT_LT(rms, 10.0);
  EXPECT_GT(fit.max_error_m, 1000.0) << "the recorded jump stays visible in the error to the recording";
}

TEST(RecordedTrack, LegsStayWithinTheirLimits) {
  RecordedTrack rec = Record(Departure(), 4.0, 0.0, 1);
  for (std::size_t k = 50; k < 60; ++k) rec.samples[k].position_m += Vec2(0.0, 3000.0 * ((k % 2) ? 1 : -1));
  TrackFitOptions o;
  const TrackFit fit = FitTrack(rec, o);
  for (const Leg& l : fit.aircraft.legs) {
    EXPECT_LE(std::abs(l.turn_rate_rad_s), o.max_turn_rate_deg_s * kDegToRad + 1e-15);
    EXPECT_LE(std::abs(l.acceleration_mps2), o.max_acceleration_mps2 + 1e-15);
    EXPECT_LE(std::abs(l.climb_rate_mps), o.max_climb_rate_mps + 1e-15);
    EXPECT_GT(l.duration_s, 0.0);
  }
}

TEST(RecordedTrack, SplitAtGapsDropsShortSlowAndRepeatedSamples) {
  TrackFitOptions o;
  o.max_gap_s = 30.0;
  o.min_duration_s = 120.0;
  o.min_speed_mps = 40.0;
  RecordedTrack t{"7", "", "", {}};
  auto add = [&](double t0, double t1, double speed) {
    for (double s = t0; s <= t1; s += 5.0) t.samples.push_back({s, Vec2(speed * s, 0.0), kNaN});
  };
  add(0.0, 300.0, 200.0);     // kept
  add(340.0, 400.0, 200.0);   // after a 40 s gap, only 60 s long: dropped
  add(450.0, 900.0, 200.0);   // kept
  add(1000.0, 1300.0, 10.0);  // a ground movement: dropped
  t.samples.push_back(t.samples[3]);  // a repeated sample, out of order
  const std::vector<RecordedTrack> pieces = SplitTrack(t, o);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_DOUBLE_EQ(pieces[0].samples.front().time_s, 0.0);
  EXPECT_DOUBLE_EQ(pieces[0].samples.back().time_s, 300.0);
  EXPECT_EQ(pieces[0].samples.size(), 61u);
  EXPECT_DOUBLE_EQ(pieces[1].samples.front().time_s, 450.0);
  EXPECT_EQ(pieces[1].track_id, "7");
}

TEST(RecordedTrack, IdentitiesAreMadeUnique) {
  std::vector<AircraftSpec> a(5);
  a[0].track_id = "12", a[0].mode_s = "3C4A5B";
  a[1].track_id = "12", a[1].mode_s = "3C4A5B";  // the same track after a gap
  a[2].track_id = "12", a[2].mode_s = "";         // its number reused by another
  a[3].track_id = "13", a[3].mode_s = "F00000";   // a real address in the block
  a[4].track_id = "14", a[4].mode_s = "";
  MakeIdentitiesUnique(&a);
  EXPECT_EQ(a[0].track_id, "12");
  EXPECT_EQ(a[1].track_id, "100012");
  EXPECT_EQ(a[2].track_id, "200012");
  EXPECT_EQ(a[0].mode_s, "3C4A5B");
  EXPECT_EQ(a[1].mode_s, "F00001") << "the block skips the recorded addresses";
  EXPECT_EQ(a[2].mode_s, "F00002");
  EXPECT_EQ(a[3].mode_s, "F00000") << "a unique recorded address is kept, even in the block";
  EXPECT_EQ(a[4].mode_s, "F00003");
}

// The aircraft list reads back through the scenario reader as it was
// written: every number shortest round-trip, the angles through degrees.
TEST(RecordedTrack, AircraftYamlRoundTripsThroughTheScenarioReader) {
  std::vector<AircraftSpec> aircraft = {FitTrack(Record(Departure(), 4.0, 30.0, 7), TrackFitOptions{}).aircraft,
                                        Departure()};
  aircraft[1].flight_level = kNaN;
  aircraft[1].mode_s = "";
  aircraft[1].track_id = "4712";
  aircraft[1].mode_3a = "2420";
  aircraft[1].transponder_bias_m = 12.5;
  std::ostringstream yaml;
  yaml << "duration_s: 900\nradars:\n  - {id: A, position: {x_m: 0, y_m: 0}}\n";
  WriteAircraftYaml(yaml, aircraft);
  const Scenario sc = ParseScenario(yaml.str());
  ASSERT_EQ(sc.aircraft.size(), aircraft.size());
  for (std::size_t i = 0; i < aircraft.size(); ++i) {
    const AircraftSpec& a = aircraft[i];
    const AircraftSpec& b = sc.aircraft[i];
    EXPECT_EQ(b.track_id, a.track_id);
    EXPECT_EQ(b.mode_s, a.mode_s);
    EXPECT_EQ(b.mode_3a, a.mode_3a);
    EXPECT_EQ(std::isnan(b.flight_level), std::isnan(a.flight_level));
    if (!std::isnan(a.flight_level)) {
      EXPECT_EQ(b.flight_level, a.flight_level);
    }
    EXPECT_EQ(b.start_m, a.start_m);
    EXPECT_NEAR(b.heading_rad, a.heading_rad, 1e-15 * (1.0 + std::abs(a.heading_rad)));
    EXPECT_EQ(b.speed_mps, a.speed_mps);
    EXPECT_EQ(b.transponder_bias_m, a.transponder_bias_m);
    EXPECT_EQ(b.start_s, a.start_s);
    EXPECT_EQ(b.end_s, a.end_s);
    ASSERT_EQ(b.legs.size(), a.legs.size());
    for (std::size_t k = 0; k < a.legs.size(); ++k) {
      EXPECT_EQ(b.legs[k].duration_s, a.legs[k].duration_s);
      EXPECT_NEAR(b.legs[k].turn_rate_rad_s, a.legs[k].turn_rate_rad_s, 1e-18 + 1e-15 * std::abs(a.legs[k].turn_rate_rad_s));
      EXPECT_EQ(b.legs[k].acceleration_mps2, a.legs[k].acceleration_mps2);
      EXPECT_EQ(b.legs[k].climb_rate_mps, a.legs[k].climb_rate_mps);
    }
  }
}

// A CAT062 recording written with the project's encoder reads back as its
// tracks: grouped by SDPS and track number, identities carried, time from
// the first record, positions through the caller's projection.
TEST(RecordedTrack, Cat062RecordingReadsBackAsTracks) {
  std::vector<std::uint8_t> file;
  std::string error;
  auto add = [&](std::uint16_t number, double tod, double lat, double lon, std::optional<std::uint32_t> address) {
    io::asterix::Cat062Track c;
    c.source = io::asterix::DataSource{25, 7};
    c.time_of_day_s = tod;
    c.track_number = number;
    c.lat_deg = lat;
    c.lon_deg = lon;
    c.flight_level = 120.0;
    c.aircraft_address = address;
    c.mode_3a = io::asterix::Mode3A{01234};
    std::vector<std::uint8_t> rec;
    ASSERT_TRUE(io::asterix::EncodeCat062(c, &rec, &error)) << error;
    ASSERT_TRUE(io::asterix::AppendDataBlock(62, rec, &file));
  };
  for (int k = 0; k < 10; ++k) {
    add(12, 36000.0 + 5.0 * k, 41.0 + 0.01 * k, 2.0, 0x3C4A5B);
    add(13, 36002.5 + 5.0 * k, 41.5, 2.0 + 0.01 * k, std::nullopt);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "ssrbias_recorded_track_test.ast").string();
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  }
  const RecordingTracks mean_only = ReadCat062Tracks(path, TrackPosition::kGeodetic, {});
  EXPECT_TRUE(mean_only.tracks.empty());
  EXPECT_NEAR(mean_only.mean_lat_deg, (41.045 + 41.5) / 2.0, 1e-6);
  const RecordingTracks r = ReadCat062Tracks(path, TrackPosition::kGeodetic, [](double lat, double lon, Vec2* p) {
    *p = Vec2(lon * 1000.0, lat * 1000.0);
    return true;
  });
  const RecordingTracks none = ReadCat062Tracks(path, TrackPosition::kCartesian, {});
  std::filesystem::remove(path);
  EXPECT_EQ(none.records_without_position, 20u) << "no I062/100 in these records";
  EXPECT_TRUE(none.tracks.empty());
  EXPECT_EQ(r.records, 20u);
  EXPECT_EQ(r.records_without_position, 0u);
  EXPECT_DOUBLE_EQ(r.first_time_s, 36000.0);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].track_id, "12");
  EXPECT_EQ(r.tracks[0].mode_s, "3C4A5B");
  EXPECT_EQ(r.tracks[0].mode_3a, "1234");
  EXPECT_EQ(r.tracks[1].mode_s, "");
  ASSERT_EQ(r.tracks[1].samples.size(), 10u);
  EXPECT_NEAR(r.tracks[1].samples[3].time_s, 17.5, 1.0 / 128.0);
  EXPECT_NEAR(r.tracks[1].samples[3].position_m.x(), 2030.0, 0.0054);  // I062/105 LSB 180/2^25 ° (×1000 here)
  EXPECT_NEAR(r.tracks[0].samples[9].position_m.y(), 41090.0, 0.0054);
  EXPECT_DOUBLE_EQ(r.tracks[0].samples[0].flight_level, 120.0);
}

// A position list reads as the same tracks: grouped by track_id in the
// file's order, time 0 at the earliest line wherever it stands, the
// optional columns carried, every bad line counted and reported with its
// line number, and a missing column refused with what the list must have.
TEST(RecordedTrack, PositionListReadsBackAsTracks) {
  const std::string path = (std::filesystem::temp_directory_path() / "ssrbias_recorded_track_test.csv").string();
  {
    std::ofstream f(path);
    f << "# a comment\n"
         "time_s,track_id,lat_deg,lon_deg,flight_level,mode_s,mode_3a\n"
         "100.5,AB1,41.0,2.0,120,3C4A5B,1234\n"
         "98.5,XY2,41.5,2.5,,,\n"
         "104.5,AB1,41.01,2.0,121,3C4A5B,1234\n"
         "105,AB1,not-a-number,2.0,121,,\n"
         "106,AB1,41.02,2.0,121,3C4A5G,\n"
         "102.5,XY2,41.5,2.51,,,7777\n"
         "107,AB1,41.03\n";
  }
  std::vector<std::string> issues;
  const auto on_issue = [&issues](const io::LineIssue& i) { issues.push_back(i.message); };
  const RecordingTracks mean_only = ReadPositionCsv(path, TrackPosition::kGeodetic, {}, on_issue);
  EXPECT_NEAR(mean_only.mean_lat_deg, (41.0 + 41.5 + 41.01 + 41.5) / 4.0, 1e-12);
  issues.clear();
  const RecordingTracks r =
      ReadPositionCsv(path, TrackPosition::kGeodetic, [](double lat, double lon, Vec2* p) {
        *p = Vec2(lon * 1000.0, lat * 1000.0);
        return lat < 41.4 || lon < 2.505;  // the plane refuses one point
      }, on_issue);
  EXPECT_EQ(r.records, 7u);
  EXPECT_EQ(r.records_without_position, 4u);
  ASSERT_EQ(issues.size(), 4u);
  EXPECT_NE(issues[0].find(":6:"), std::string::npos) << issues[0];
  EXPECT_NE(issues[1].find(":7:"), std::string::npos) << issues[1];
  EXPECT_NE(issues[2].find(":8:"), std::string::npos) << issues[2];
  EXPECT_NE(issues[2].find("outside the system plane"), std::string::npos) << issues[2];
  EXPECT_NE(issues[3].find(":9:"), std::string::npos) << issues[3];
  EXPECT_DOUBLE_EQ(r.first_time_s, 98.5);
  ASSERT_EQ(r.tracks.size(), 2u);
  EXPECT_EQ(r.tracks[0].track_id, "AB1");
  EXPECT_EQ(r.tracks[0].mode_s, "3C4A5B");
  EXPECT_EQ(r.tracks[0].mode_3a, "1234");
  ASSERT_EQ(r.tracks[0].samples.size(), 2u);
  EXPECT_DOUBLE_EQ(r.tracks[0].samples[0].time_s, 2.0);
  EXPECT_DOUBLE_EQ(r.tracks[0].samples[1].time_s, 6.0);
  EXPECT_DOUBLE_EQ(r.tracks[0].samples[1].position_m.y(), 41010.0);
  EXPECT_DOUBLE_EQ(r.tracks[0].samples[1].flight_level, 121.0);
  EXPECT_EQ(r.tracks[1].track_id, "XY2");
  EXPECT_EQ(r.tracks[1].mode_s, "");
  ASSERT_EQ(r.tracks[1].samples.size(), 1u);
  EXPECT_DOUBLE_EQ(r.tracks[1].samples[0].time_s, 0.0);
  EXPECT_TRUE(std::isnan(r.tracks[1].samples[0].flight_level));
  try {
    (void)ReadPositionCsv(path, TrackPosition::kCartesian, {}, on_issue);
    ADD_FAILURE() << "a list without x_m, y_m read as a cartesian one";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing required column \"x_m\""), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ssrbias::sim
