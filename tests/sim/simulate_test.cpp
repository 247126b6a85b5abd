// Tests of the scenario generator (src/sim): reproducibility, the measurement
// model of the paper's eqs (1)–(2) re-derived independently of the generator,
// antenna timing, the track feed, identities.
#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

#include <chrono>
#include <cmath>
#include <cstring>
#include <map>

namespace ssrbias::sim {
namespace {

SimRadar MakeRadar(const std::string& id, double x, double y, double period, RadarBias b) {
  SimRadar r;
  r.site.id = id;
  r.site.x_m = x;
  r.site.y_m = y;
  r.site.sigma_range_m = 30.0;
  r.site.sigma_azimuth_rad = 0.05 * kDegToRad;
  r.site.max_range_m = 474000.0;
  r.site.scan_period_s = period;
  r.bias = b;
  return r;
}

// Two radars 200 km apart (paper §8 biases on R1), explicit aircraft incl. a
// turning one and a delayed one, plus random manoeuvring traffic.
Scenario TestScenario() {
  Scenario sc;
  sc.radars.push_back(MakeRadar("R1", -100000, 0, 4.0, {100.0, 150.0 / 474000.0, 0.04 * kDegToRad}));
  sc.radars.push_back(MakeRadar("R2", 100000, 0, 4.5, {-60.0, 2e-4, -0.03 * kDegToRad}));
  AircraftSpec a;
  a.track_id = "1001";
  a.mode_s = "3c4a21";  // lower case on purpose: identities upper-case it
  a.mode_3a = "2101";
  a.start_m = Vec2(0, -60000);
  a.heading_rad = 0.0;
  a.speed_mps = 200;
  a.transponder_bias_m = 50;
  sc.aircraft.push_back(a);
  AircraftSpec b = a;
  b.track_id = "1002";
  b.mode_s = "3C4A22";
  b.mode_3a = "2102";
  b.start_m = Vec2(150000, 150000);
  b.heading_rad = 200 * kDegToRad;
  b.transponder_bias_m = -20;
  b.legs = {{120, 0.0}, {60, 3 * kDegToRad}, {100, 0.0}, {45, -2 * kDegToRad}};
  sc.aircraft.push_back(b);
  sc.random_aircraft.count = 30;
  sc.random_aircraft.transponder_sigma_m = 5.0;
  sc.duration_s = 900;
  sc.start_time_s = 36000;
  return sc;
}

bool SamePlot(const Plot& x, const Plot& y) {
  return std::memcmp(&x.time_s, &y.time_s, sizeof(double)) == 0 && x.radar == y.radar &&
         std::memcmp(&x.range_m, &y.range_m, sizeof(double)) == 0 &&
         std::memcmp(&x.azimuth_rad, &y.azimuth_rad, sizeof(double)) == 0 &&
         x.aircraft == y.aircraft && x.seq == y.seq;
}

TEST(Simulate, SameSeedGivesIdenticalOutput) {
  const Scenario sc = TestScenario();
  const SimOutput a = Simulate(sc, 42);
  const SimOutput b = Simulate(sc, 42);
  ASSERT_GT(a.plots.size(), 10000u);
  ASSERT_EQ(a.plots.size(), b.plots.size());
  for (std::size_t i = 0; i < a.plots.size(); ++i) ASSERT_TRUE(SamePlot(a.plots[i], b.plots[i])) << i;
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    ASSERT_EQ(a.tracks[i].time_s, b.tracks[i].time_s);
    ASSERT_EQ(a.tracks[i].vx_mps, b.tracks[i].vx_mps);
    ASSERT_EQ(a.tracks[i].vy_mps, b.tracks[i].vy_mps);
  }
  EXPECT_EQ(a.aircraft_ids, b.aircraft_ids);
  EXPECT_EQ(a.transponder_bias_m, b.transponder_bias_m);
}

TEST(Simulate, OtherSeedGivesOtherNoise) {
  const Scenario sc = TestScenario();
  const SimOutput a = Simulate(sc, 1);
  const SimOutput b = Simulate(sc, 2);
  std::size_t n = std::min(a.plots.size(), b.plots.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i) same += a.plots[i].range_m == b.plots[i].range_m;
  EXPECT_LT(same, n / 100);
}

TEST(Simulate, FixedTrafficSeedKeepsLayoutAcrossRunSeeds) {
  Scenario sc = TestScenario();
  sc.random_aircraft.seed = 77;
  const SimOutput a = Simulate(sc, 1);
  const SimOutput b = Simulate(sc, 2);
  ASSERT_EQ(a.aircraft.size(), b.aircraft.size());
  for (std::size_t i = 0; i < a.aircraft.size(); ++i) {
    EXPECT_EQ(a.aircraft[i].spec.start_m, b.aircraft[i].spec.start_m);
    EXPECT_EQ(a.aircraft[i].identity, b.aircraft[i].identity);
  }
}

// R_m − (1+K)·R − ΔR − b and θ_m − θ − Δθ, with R, θ recomputed from the
// trajectory at the plot time through the core's FlatProjection: sample mean
// ≈ 0 and std ≈ σ (fixed seed; tolerances ≈ 4–5 standard errors).
TEST(Simulate, PlotsFollowTheMeasurementModel) {
  const Scenario sc = TestScenario();
  const SimOutput out = Simulate(sc, 7);
  std::vector<RadarSite> sites;
  for (const SimRadar& r : sc.radars) sites.push_back(r.site);
  const FlatProjection proj(sites);
  std::vector<Trajectory> paths;
  for (const SimAircraft& a : out.aircraft) paths.emplace_back(a.spec);

  for (RadarIndex r = 0; r < 2; ++r) {
    const RadarBias& b = sc.radars[r].bias;
    double s1r = 0, s2r = 0, s1t = 0, s2t = 0;
    int n = 0;
    for (std::size_t i = 0; i < out.plots.size(); ++i) {
      const Plot& p = out.plots[i];
      if (p.radar != r) continue;
      const KinematicState st = paths[p.aircraft].At(p.time_s - sc.start_time_s);
      ASSERT_LT((st.p - out.plot_truth[i].p).norm(), 1e-6);
      double R = 0, theta = 0;
      proj.Measure(r, st.p, kNaN, &R, &theta);
      const double er = p.range_m - (1 + b.range_gain) * R - b.range_bias_m -
                        out.transponder_bias_m[p.aircraft];
      double et = p.azimuth_rad - theta - b.azimuth_bias_rad;
      et = std::remainder(et, 2 * kPi);
      s1r += er, s2r += er * er, s1t += et, s2t += et * et;
      ++n;
    }
    ASSERT_GT(n, 5000);
    const double mr = s1r / n, sr = std::sqrt(s2r / n - mr * mr);
    const double mt = s1t / n, st = std::sqrt(s2t / n - mt * mt);
    const double sigma_r = sc.radars[r].site.sigma_range_m;
    const double sigma_t = sc.radars[r].site.sigma_azimuth_rad;
    EXPECT_LT(std::abs(mr), 4.5 * sigma_r / std::sqrt(n)) << "radar " << r;
    EXPECT_NEAR(sr / sigma_r, 1.0, 5.0 / std::sqrt(2.0 * n)) << "radar " << r;
    EXPECT_LT(std::abs(mt), 4.5 * sigma_t / std::sqrt(n)) << "radar " << r;
    EXPECT_NEAR(st / sigma_t, 1.0, 5.0 / std::sqrt(2.0 * n)) << "radar " << r;
  }
}

TEST(Simulate, NoiselessPlotsAreExactlyEqs1And2) {
  Scenario sc = TestScenario();
  for (SimRadar& r : sc.radars) {
    r.noise_sigma_range_m = 0.0;
    r.noise_sigma_azimuth_rad = 0.0;
  }
  const SimOutput out = Simulate(sc, 3);
  EXPECT_GT(out.options.network.radars[0].sigma_range_m, 0.0);  // the service's σ stays
  for (std::size_t i = 0; i < out.plots.size(); ++i) {
    const Plot& p = out.plots[i];
    const PlotTruth& t = out.plot_truth[i];
    const RadarBias& b = sc.radars[p.radar].bias;
    ASSERT_NEAR(p.range_m, (1 + b.range_gain) * t.range_m + b.range_bias_m + out.transponder_bias_m[p.aircraft],
                1e-7);
    ASSERT_NEAR(std::remainder(p.azimuth_rad - t.azimuth_rad - b.azimuth_bias_rad, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(Simulate, PlotsAreOrderedInRangeAndInCoverage) {
  const Scenario sc = TestScenario();
  const SimOutput out = Simulate(sc, 11);
  std::vector<double> last(sc.radars.size(), -1e300);
  for (std::size_t i = 0; i < out.plots.size(); ++i) {
    const Plot& p = out.plots[i];
    ASSERT_EQ(p.seq, i);
    ASSERT_GE(p.azimuth_rad, 0.0);
    ASSERT_LT(p.azimuth_rad, 2 * kPi);
    ASSERT_GE(p.time_s, sc.start_time_s);
    ASSERT_LT(p.time_s, sc.start_time_s + sc.duration_s);
    ASSERT_GE(p.time_s, last[p.radar]) << "radar times go backwards at plot " << i;
    last[p.radar] = p.time_s;
    if (i > 0) {
      ASSERT_GE(p.time_s, out.plots[i - 1].time_s);
    }
    ASSERT_LE(p.range_m, sc.radars[p.radar].site.max_range_m);
    ASSERT_LE(out.plot_truth[i].range_m, sc.radars[p.radar].site.max_range_m);
    ASSERT_GE(p.aircraft, 0);
    ASSERT_LT(p.aircraft, static_cast<AircraftIndex>(out.aircraft_ids.size()));
  }
}

// A plot is stamped when the antenna points at the aircraft: (t/P − θ/2π) mod 1
// is the radar's constant antenna phase; consecutive plots of one aircraft are
// one scan apart; the two radars are not synchronised.
TEST(Simulate, PlotTimesFollowTheRotatingAntenna) {
  const Scenario sc = TestScenario();
  const SimOutput out = Simulate(sc, 5);
  std::vector<double> phase(sc.radars.size(), kNaN);
  std::map<std::pair<int, int>, double> last;
  for (std::size_t i = 0; i < out.plots.size(); ++i) {
    const Plot& p = out.plots[i];
    const double P = sc.radars[p.radar].site.scan_period_s;
    const double t = p.time_s - sc.start_time_s;
    double f = t / P - out.plot_truth[i].azimuth_rad / (2 * kPi);
    f -= std::floor(f);
    if (std::isnan(phase[p.radar])) phase[p.radar] = f;
    double d = std::abs(f - phase[p.radar]);
    d = std::min(d, 1.0 - d);
    ASSERT_LT(d, 1e-4) << "plot " << i;  // ≤ 0.04° of antenna rotation
    const auto key = std::make_pair(p.radar, p.aircraft);
    if (auto it = last.find(key); it != last.end()) {
      const double gap = t - it->second;
      const double scans = std::round(gap / P);
      ASSERT_GE(scans, 1.0);
      ASSERT_NEAR(gap, scans * P, 0.02 * P);  // the aircraft's own azimuth drift
    }
    last[key] = t;
  }
  // Simultaneous-plot check: how far apart in time R1 and R2 see aircraft 0.
  EXPECT_GT(std::abs(phase[0] - phase[1]), 1e-3);
}

TEST(Simulate, TrackVelocitiesAreTheTruePathPlusNoise) {
  Scenario sc = TestScenario();
  sc.track_velocity_sigma_mps = 1.5;
  const SimOutput out = Simulate(sc, 9);
  std::vector<Trajectory> paths;
  for (const SimAircraft& a : out.aircraft) paths.emplace_back(a.spec);
  double s1 = 0, s2 = 0;
  int n = 0;
  double last_t = -1e300;
  for (std::size_t i = 0; i < out.tracks.size(); ++i) {
    const TrackState& tr = out.tracks[i];
    ASSERT_GE(tr.time_s, last_t);
    last_t = tr.time_s;
    const double t = tr.time_s - sc.start_time_s;
    const double h = 0.01;
    const Vec2 fd = (paths[tr.aircraft].At(t + h).p - paths[tr.aircraft].At(t - h).p) / (2 * h);
    if (t < h) continue;  // At() clamps before the start
    const Vec2 e = Vec2(tr.vx_mps, tr.vy_mps) - fd;
    s1 += e.x() + e.y();
    s2 += e.squaredNorm();
    n += 2;
    ASSERT_LT((out.track_positions[i] - paths[tr.aircraft].At(t).p).norm(), 1e-6);
  }
  ASSERT_GT(n, 10000);
  const double m = s1 / n, s = std::sqrt(s2 / n - m * m);
  EXPECT_LT(std::abs(m), 4.5 * 1.5 / std::sqrt(n));
  EXPECT_NEAR(s / 1.5, 1.0, 5.0 / std::sqrt(2.0 * n));
  // One state per aircraft per second while in coverage (all are, here).
  EXPECT_EQ(out.tracks.size(), out.aircraft.size() * 900u);
}

// Correlated track errors: same marginal σ_v, lag-1 correlation exp(−Δt/τ).
TEST(Simulate, CorrelatedTrackVelocityError) {
  Scenario sc = TestScenario();
  sc.track_velocity_sigma_mps = 2.0;
  sc.track_velocity_correlation_s = 10.0;
  const SimOutput out = Simulate(sc, 21);
  std::vector<Trajectory> paths;
  for (const SimAircraft& a : out.aircraft) paths.emplace_back(a.spec);
  std::vector<double> last(out.aircraft.size(), kNaN);
  double s2 = 0, s11 = 0;
  int n = 0, n1 = 0;
  for (const TrackState& tr : out.tracks) {
    const double e = tr.vx_mps - paths[tr.aircraft].At(tr.time_s - sc.start_time_s).v.x();
    s2 += e * e;
    ++n;
    if (!std::isnan(last[tr.aircraft])) s11 += e * last[tr.aircraft], ++n1;
    last[tr.aircraft] = e;
  }
  const double var = s2 / n;
  EXPECT_NEAR(std::sqrt(var) / 2.0, 1.0, 0.06);
  EXPECT_NEAR(s11 / n1 / var, std::exp(-0.1), 0.03);
}

TEST(Simulate, IdentitiesMatchTheCoreRegistry) {
  Scenario sc = TestScenario();
  const SimOutput out = Simulate(sc, 1);
  AircraftRegistry reg;
  for (std::size_t i = 0; i < out.aircraft.size(); ++i) {
    const AircraftSpec& s = out.aircraft[i].spec;
    EXPECT_EQ(out.aircraft_ids[i], AircraftIdentity(s.track_id, s.mode_s, s.mode_3a));
    EXPECT_EQ(reg.Intern(out.aircraft_ids[i]), static_cast<AircraftIndex>(i));
  }
  EXPECT_EQ(out.aircraft_ids[0], "track:1001");
  EXPECT_EQ(out.aircraft[0].spec.mode_s, "3C4A21");

  // Mode S only: identities fall back to the address, as the service does.
  sc.columns.track_id = false;
  const SimOutput ms = Simulate(sc, 1);
  EXPECT_EQ(ms.aircraft_ids[0], "mode_s:3C4A21");
  EXPECT_TRUE(ms.aircraft[0].spec.track_id.empty());
  for (std::size_t i = 0; i < ms.aircraft.size(); ++i) {
    const AircraftSpec& s = ms.aircraft[i].spec;
    EXPECT_EQ(ms.aircraft_ids[i], AircraftIdentity(s.track_id, s.mode_s, s.mode_3a));
  }
}

TEST(Simulate, TruthAndOptionsComeFromTheScenario) {
  Scenario sc = TestScenario();
  sc.estimation.block_period_s = 30;
  sc.estimation.estimator = Estimator::kEkf;
  sc.transponder.enabled = false;
  const SimOutput out = Simulate(sc, 1);
  ASSERT_EQ(out.radar_biases.size(), 2u);
  EXPECT_EQ(out.radar_biases[1].range_bias_m, -60.0);
  EXPECT_EQ(out.transponder_bias_m[0], 50.0);
  EXPECT_EQ(out.transponder_bias_m[1], -20.0);
  EXPECT_EQ(out.options.estimation.block_period_s, 30.0);
  EXPECT_EQ(out.options.estimation.estimator, Estimator::kEkf);
  EXPECT_FALSE(out.options.transponder.enabled);
  ASSERT_EQ(out.options.network.radars.size(), 2u);
  EXPECT_EQ(out.options.network.radars[1].scan_period_s, 4.5);
  std::string error;
  EXPECT_TRUE(out.options.Validate(&error)) << error;
  std::int64_t total = 0;
  for (const SimAircraft& a : out.aircraft) total += a.plots;
  EXPECT_EQ(total, static_cast<std::int64_t>(out.plots.size()));
}

TEST(Simulate, DetectionProbabilityAndOutages) {
  Scenario sc = TestScenario();
  const std::size_t full = Simulate(sc, 4).plots.size();
  sc.radars[0].detection_probability = 0.7;
  sc.radars[1].outages = {{300.0, 480.0}};
  const SimOutput out = Simulate(sc, 4);
  std::size_t n0 = 0, n1 = 0;
  for (const Plot& p : out.plots) {
    const double t = p.time_s - sc.start_time_s;
    if (p.radar == 1) {
      ++n1;
      EXPECT_FALSE(t >= 300.0 && t < 480.0);
    } else {
      ++n0;
    }
  }
  const SimOutput ref = Simulate(TestScenario(), 4);
  std::size_t r0 = 0, r1 = 0;
  for (const Plot& p : ref.plots) (p.radar == 0 ? r0 : r1)++;
  EXPECT_EQ(r0 + r1, full);
  EXPECT_NEAR(static_cast<double>(n0) / r0, 0.7, 0.02);
  EXPECT_NEAR(static_cast<double>(n1) / r1, 1.0 - 180.0 / 900.0, 0.01);
}

TEST(Simulate, RandomTrafficStaysNearItsArea) {
  Scenario sc;
  sc.radars.push_back(MakeRadar("R1", 0, 0, 4.0, {}));
  sc.random_aircraft.count = 50;
  sc.duration_s = 3600;
  sc.generate_tracks = false;
  const SimOutput out = Simulate(sc, 3);
  for (const PlotTruth& t : out.plot_truth) {
    ASSERT_LT(std::abs(t.p.x()), 200000.0 + 120000.0);
    ASSERT_LT(std::abs(t.p.y()), 200000.0 + 120000.0);
  }
  for (const SimAircraft& a : out.aircraft) {
    EXPECT_GE(a.spec.speed_mps, 100.0);
    EXPECT_LE(a.spec.speed_mps, 260.0);
    EXPECT_GT(a.plots, 800);  // in coverage nearly all the hour
  }
  EXPECT_TRUE(out.tracks.empty());
}

TEST(Simulate, InvalidScenarioThrows) {
  Scenario sc = TestScenario();
  sc.radars[1].site.scan_period_s = -1;
  EXPECT_THROW((void)Simulate(sc, 1), std::invalid_argument);
}

TEST(Simulate, PaperSizedScenarioIsFast) {
  Scenario sc = TestScenario();
  sc.random_aircraft.count = 8;
  sc.duration_s = 600;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t plots = 0;
  for (int i = 0; i < 20; ++i) plots += Simulate(sc, static_cast<std::uint64_t>(i)).plots.size();
  const double per_run =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 20;
  std::printf("Simulate: %.2f ms per 10-aircraft 10-min run (%zu plots)\n", per_run * 1e3, plots / 20);
  EXPECT_LT(per_run, 0.1);
}

// ---- Trajectory

TEST(Trajectory, FullTurnReturnsToStartAndLegsJoin) {
  AircraftSpec a;
  a.start_m = Vec2(1000, 2000);
  a.heading_rad = 30 * kDegToRad;
  a.speed_mps = 150;
  a.legs = {{120, 3 * kDegToRad}, {60, 0.0}, {45, -2 * kDegToRad}};
  const Trajectory tr(a);
  const KinematicState s = tr.At(120);
  EXPECT_LT((s.p - a.start_m).norm(), 1e-6);
  EXPECT_NEAR(s.heading_rad, 30 * kDegToRad, 1e-12);
  for (double tb : {120.0, 180.0, 225.0}) {
    EXPECT_LT((tr.At(tb - 1e-7).p - tr.At(tb + 1e-7).p).norm(), 1e-3);
  }
  EXPECT_NEAR(tr.At(225).heading_rad, (30 - 90) * kDegToRad + 2 * kPi, 1e-9);
  EXPECT_NEAR(tr.At(500).v.norm(), 150, 1e-9);
  // Straight after the last leg.
  const Vec2 d = tr.At(400).p - tr.At(300).p;
  EXPECT_NEAR(d.norm(), 150 * 100, 1e-6);
  // Turn radius V/ω.
  const Vec2 c = a.start_m + (150 / (3 * kDegToRad)) * Vec2(std::cos(a.heading_rad), -std::sin(a.heading_rad));
  for (double t : {10.0, 50.0, 90.0}) EXPECT_NEAR((tr.At(t).p - c).norm(), 150 / (3 * kDegToRad), 1e-6);
}

// Accelerating legs (straight and turning) against a fine numerical
// integration of ẋ = V(t)·sin h(t), ẏ = V(t)·cos h(t); the speed and the
// climb follow; the legs join.
TEST(Trajectory, AcceleratingTurnsMatchNumericalIntegration) {
  AircraftSpec a;
  a.start_m = Vec2(-3000, 500);
  a.heading_rad = 80 * kDegToRad;
  a.speed_mps = 80;
  a.flight_level = 5;
  a.legs = {{40, 0.0, 1.5, 10.0}, {45, 3 * kDegToRad, 0.8, 10.0}, {30, -3 * kDegToRad, -0.5, -5.0},
            {1e-3, 1e-5, 2.0, 0.0}};
  const Trajectory tr(a);
  Vec2 p = a.start_m;
  double v = a.speed_mps, h = a.heading_rad, t = 0.0;
  const double dt = 1e-3;
  for (const Leg& l : a.legs) {
    const auto n = static_cast<int>(std::llround(l.duration_s / dt));
    const double step = l.duration_s / std::max(n, 1);
    for (int k = 0; k < std::max(n, 1); ++k) {
      // midpoint rule
      const double vm = v + 0.5 * l.acceleration_mps2 * step, hm = h + 0.5 * l.turn_rate_rad_s * step;
      p += vm * step * Vec2(std::sin(hm), std::cos(hm));
      v += l.acceleration_mps2 * step;
      h += l.turn_rate_rad_s * step;
      t += step;
    }
    const KinematicState s = tr.At(t);
    EXPECT_LT((s.p - p).norm(), 1e-3) << "t = " << t;
    EXPECT_NEAR(s.speed_mps, v, 1e-9);
    EXPECT_NEAR(s.v.norm(), v, 1e-9);
  }
  // Climb: 40 s + 45 s at 10 m/s = 850 m = 27.89 FL, then −5 m/s for 30 s
  // (150 m): in 0.25 FL steps.
  EXPECT_NEAR(tr.At(85).flight_level, 5 + 850 / 30.48, 0.25);
  EXPECT_NEAR(tr.At(115).flight_level, 5 + 700 / 30.48, 0.375);
  for (double tt : {20.0, 85.0, 100.0, 115.0})
    EXPECT_EQ(4 * tr.At(tt).flight_level, std::round(4 * tr.At(tt).flight_level)) << tt;
  EXPECT_DOUBLE_EQ(tr.At(500).flight_level, tr.At(116).flight_level);  // level after the last leg
  for (double tb : {40.0, 85.0, 115.0})
    EXPECT_LT((tr.At(tb - 1e-7).p - tr.At(tb + 1e-7).p).norm(), 1e-3);
}

// Terminal-area traffic: departures accelerate within the configured range
// and turn at standard rate, arrivals end at the threshold at 70 m/s,
// holding aircraft stay near the fix; the plots' Mode C follows the climb.
TEST(Simulate, TerminalAreaTrafficIsWhatItSays) {
  Scenario sc;
  sc.radars.push_back(MakeRadar("R1", -20000, 0, 4.0, {}));
  sc.terminal_area.departures = 4;
  sc.terminal_area.arrivals = 4;
  sc.terminal_area.holding = 2;
  sc.terminal_area.runway_heading_rad = 80 * kDegToRad;
  sc.terminal_area.seed = 3;
  sc.duration_s = 900;
  sc.generate_tracks = false;
  std::string error;
  ASSERT_TRUE(sc.Validate(&error)) << error;
  const SimOutput out = Simulate(sc, 1);
  ASSERT_EQ(out.aircraft.size(), 10u);
  const TerminalArea& ta = sc.terminal_area;
  for (std::size_t i = 0; i < out.aircraft.size(); ++i) {
    const AircraftSpec& s = out.aircraft[i].spec;
    const Trajectory tr(s);
    bool accel = false, turn = false;
    for (const Leg& l : s.legs) {
      if (i < 4 && l.turn_rate_rad_s == 0.0 && l.acceleration_mps2 >= 1.0) {
        EXPECT_LE(l.acceleration_mps2, 2.0);
        accel = true;
      }
      if (l.turn_rate_rad_s != 0.0) {
        EXPECT_NEAR(std::abs(l.turn_rate_rad_s), 3 * kDegToRad, 1e-12);
        turn = true;
      }
    }
    EXPECT_TRUE(turn) << i;
    if (i < 4) {
      EXPECT_TRUE(accel) << i;
      EXPECT_EQ(tr.At(s.start_s).speed_mps, 80.0);
      EXPECT_GT(tr.At(s.start_s + 300).flight_level, 50.0);  // climbing
    } else if (i < 8) {
      ASSERT_TRUE(std::isfinite(s.end_s));
      const KinematicState end = tr.At(s.end_s);
      // At the threshold along the runway (the turn onto the final leaves
      // it on a parallel final within a few km).
      const Vec2 u(std::sin(ta.runway_heading_rad), std::cos(ta.runway_heading_rad));
      EXPECT_LT(std::abs((end.p - ta.runway_m).dot(u)), 1.0) << i;
      EXPECT_LT((end.p - ta.runway_m).norm(), 6000.0) << i;
      EXPECT_NEAR(end.speed_mps, 70.0, 1e-6);
      EXPECT_NEAR(end.heading_rad, ta.runway_heading_rad, 1e-6);
    } else {
      for (double t = 0; t < sc.duration_s; t += 30) EXPECT_LT((tr.At(t).p - ta.hold_fix_m).norm(), 12000.0);
    }
  }
  // Plots carry the climbing Mode C.
  double fl_min = 1e9, fl_max = -1e9;
  for (const Plot& p : out.plots)
    if (p.aircraft == 0) fl_min = std::min(fl_min, p.flight_level), fl_max = std::max(fl_max, p.flight_level);
  EXPECT_LT(fl_min, 20.0);
  EXPECT_GT(fl_max, 100.0);
}

TEST(Trajectory, LeavesRangeAtIsWhenItLeavesForGood) {
  AircraftSpec a;
  a.start_m = Vec2(0, -100000);
  a.heading_rad = 0.0;  // north, over the site at (0, 0)
  a.speed_mps = 200;
  a.legs = {{100, 0.0}};
  const Trajectory tr(a);
  // Straight line through the site: leaves 50 km north of it at t = 750 s.
  EXPECT_NEAR(tr.LeavesRangeAt(Vec2(0, 0), 50000), 750.0, 1e-9);
  // Misses a circle 60 km east with radius 50 km: never in range on the last leg.
  EXPECT_EQ(tr.LeavesRangeAt(Vec2(60000, 0), 50000), 100.0);
  // Already past and flying away from a site to the south.
  EXPECT_EQ(tr.LeavesRangeAt(Vec2(0, -200000), 50000), 100.0);
  for (double t = 751; t < 5000; t += 50) EXPECT_GT(tr.At(t).p.norm(), 50000);
}

// Cutting the scans after the traffic leaves coverage changes nothing: the
// output of a long run equals that of a run without the cut (checked through
// a scenario whose aircraft come back: a full circle).
TEST(Simulate, LongRunOfDepartingTrafficIsCheapAndExact) {
  Scenario sc;
  sc.radars.push_back(MakeRadar("R1", 0, 0, 4.0, {}));
  AircraftSpec a;
  a.track_id = "1";
  a.start_m = Vec2(0, 0);
  a.speed_mps = 250;
  a.heading_rad = 1.0;
  sc.aircraft.push_back(a);
  sc.duration_s = 1e7;  // flies 474 km in 1900 s; 1e7 s would be 2.5 M scans
  sc.generate_tracks = false;
  const auto t0 = std::chrono::steady_clock::now();
  const SimOutput out = Simulate(sc, 1);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
  EXPECT_NEAR(static_cast<double>(out.plots.size()), 474000.0 / 250 / 4, 3);
  sc.duration_s = 2000;
  const SimOutput ref = Simulate(sc, 1);
  ASSERT_EQ(ref.plots.size(), out.plots.size());
  for (std::size_t i = 0; i < out.plots.size(); ++i) ASSERT_TRUE(SamePlot(ref.plots[i], out.plots[i]));
}

// ---- Scenario::Validate

TEST(ScenarioValidate, NamesFieldAndRule) {
  std::string e;
  Scenario sc = TestScenario();
  EXPECT_TRUE(sc.Validate(&e)) << e;
  sc.radars[1].site.scan_period_s = 0;
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("radars[1].scan_period_s"), std::string::npos) << e;
  sc = TestScenario();
  sc.aircraft[1].mode_3a = "8000";
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("aircraft[1].mode_3a = 8000: must be 4 octal digits"), std::string::npos) << e;
  sc = TestScenario();
  sc.aircraft[1].track_id = "1001";
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("duplicate aircraft identity"), std::string::npos) << e;
  sc = TestScenario();
  sc.radars[0].site.sigma_range_m = 0;
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("noise.sigma_range_m"), std::string::npos) << e;
  sc = TestScenario();
  sc.estimation.block_period_s = -1;
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("block_period_s"), std::string::npos) << e;
  sc = TestScenario();
  sc.radars[0].time_bias_s = 11.0;
  EXPECT_FALSE(sc.Validate(&e));
  EXPECT_NE(e.find("radars[0].time_bias_s = 11: must be within ±10 s"), std::string::npos) << e;
}

// radars[].time_bias_s: the radar's plots are those of the unbiased run,
// stamped t + Δt (same measurements, same order per radar); the truth has it.
TEST(Simulate, TimeBiasStampsPlotsLater) {
  const Scenario sc = TestScenario();
  Scenario biased = sc;
  biased.radars[1].time_bias_s = 0.040;
  const SimOutput a = Simulate(sc, 5), b = Simulate(biased, 5);
  ASSERT_EQ(a.plots.size(), b.plots.size());
  ASSERT_EQ(b.radar_time_biases_s.size(), sc.radars.size());
  EXPECT_EQ(b.radar_time_biases_s[1], 0.040);
  std::vector<const Plot*> pa, pb;
  for (const Plot& p : a.plots) pa.push_back(&p);
  for (const Plot& p : b.plots) pb.push_back(&p);
  auto key = [](const Plot* p) { return std::make_tuple(p->radar, p->aircraft, p->range_m); };
  std::sort(pa.begin(), pa.end(), [&](auto x, auto y) { return key(x) < key(y); });
  std::sort(pb.begin(), pb.end(), [&](auto x, auto y) { return key(x) < key(y); });
  int shifted = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa[i]->range_m, pb[i]->range_m);
    ASSERT_EQ(pa[i]->azimuth_rad, pb[i]->azimuth_rad);
    const double expect = pa[i]->radar == 1 ? 0.040 : 0.0;
    ASSERT_NEAR(pb[i]->time_s - pa[i]->time_s, expect, 1e-9);
    shifted += pa[i]->radar == 1 ? 1 : 0;
  }
  EXPECT_GT(shifted, 0);
}

}  // namespace
}  // namespace ssrbias::sim

namespace ssrbias::sim {
namespace {

// Fault injection: each kind at its rate (binomial 5σ bounds),
// each faulty plot flagged in its truth and faulty as its kind says, every
// other plot exactly the clean run's; a bias step enters the plots at its
// time and TrueRadarBias.
TEST(Simulate, FaultsAtTheirRatesAndCleanPlotsUntouched) {
  const Scenario clean = TestScenario();
  Scenario sc = clean;
  sc.faults.reflection_rate = 0.02;
  sc.faults.misassociation_rate = 0.03;
  sc.faults.range_garble_rate = 0.01;
  sc.faults.split_rate = 0.015;
  std::string error;
  ASSERT_TRUE(sc.Validate(&error)) << error;
  const SimOutput c = Simulate(clean, 5);
  const SimOutput f = Simulate(sc, 5);
  const double n = static_cast<double>(c.plots.size());
  const double rates[5] = {0, 0.02, 0.03, 0.01, 0.015};
  for (int k = 1; k <= 4; ++k) {
    const double expect = rates[k] * n, sd = std::sqrt(expect);
    EXPECT_NEAR(static_cast<double>(f.faults[k]), expect, 5.0 * sd + 2.0) << "fault kind " << k;
  }
  EXPECT_EQ(f.plots.size(), c.plots.size() + f.faults[1] + f.faults[4]);  // reflections and splits are extra plots
  // Every unflagged plot is a clean plot, in order.
  std::size_t j = 0;
  int n_kind[5] = {0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < f.plots.size(); ++i) {
    const PlotTruth& t = f.plot_truth[i];
    const Plot& p = f.plots[i];
    n_kind[static_cast<int>(t.fault)]++;
    const double modelled = (1.0 + sc.radars[p.radar].bias.range_gain) * t.range_m + sc.radars[p.radar].bias.range_bias_m;
    switch (t.fault) {
      case PlotFault::kNone: {
        while (j < c.plots.size() && !(c.plots[j].time_s == p.time_s && c.plots[j].radar == p.radar &&
                                       c.plots[j].aircraft == p.aircraft))
          ++j;
        ASSERT_LT(j, c.plots.size()) << "plot " << i << " is not a clean plot";
        EXPECT_EQ(c.plots[j].range_m, p.range_m);
        EXPECT_EQ(c.plots[j].azimuth_rad, p.azimuth_rad);
        break;
      }
      case PlotFault::kRangeGarble: {
        const double off = std::abs(p.range_m - modelled - f.transponder_bias_m[p.aircraft] - t.noise_range_m);
        EXPECT_GE(off, 2000.0 - 1e-6);
        EXPECT_LE(off, 8000.0 + 1e-6);
        break;
      }
      case PlotFault::kReflection: {
        const double daz = std::abs(std::remainder(p.azimuth_rad - t.azimuth_rad, 2.0 * kPi)) * kRadToDeg;
        EXPECT_GE(daz, 5.0 - 0.5);
        EXPECT_LE(daz, 40.0 + 0.5);
        break;
      }
      case PlotFault::kMisassociation:
      case PlotFault::kIdentitySwap:
      case PlotFault::kDuplicateSquawk: break;
      case PlotFault::kSplit: {
        const double off = std::abs(p.range_m - modelled - f.transponder_bias_m[p.aircraft] - t.noise_range_m);
        EXPECT_GE(off, 200.0 - 1e-6);
        EXPECT_LE(off, 1000.0 + 1e-6);
        break;
      }
    }
  }
  for (int k = 1; k <= 4; ++k) EXPECT_EQ(n_kind[k], f.faults[k]);

  Scenario st = clean;
  st.radars[0].bias_steps.push_back({450.0, RadarBias{60.0, 0.0, 0.0}});
  const SimOutput s = Simulate(st, 5);
  EXPECT_EQ(TrueRadarBias(s, st, 0, st.start_time_s + 449.0).range_bias_m, 100.0);
  EXPECT_EQ(TrueRadarBias(s, st, 0, st.start_time_s + 451.0).range_bias_m, 160.0);
  ASSERT_EQ(s.plots.size(), c.plots.size());
  for (std::size_t i = 0; i < s.plots.size(); ++i) {
    const double d = s.plots[i].range_m - c.plots[i].range_m;
    const bool after = s.plots[i].radar == 0 && s.plots[i].time_s - st.start_time_s >= 450.0;
    EXPECT_NEAR(d, after ? 60.0 : 0.0, 1e-6) << i;
  }
  st.radars[0].bias_steps[0].delta.range_bias_m = 20000.0;
  EXPECT_FALSE(st.Validate(&error));
  EXPECT_EQ(error, "radars[0].bias_steps[0].range_bias_m = 20000: must be within ±10000");
  sc.faults.misassociation_rate = 0.7;
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "faults.misassociation_rate = 0.7: must be in [0, 0.5]");
}

// Identity faults: a swapped plot keeps its own Mode S address
// and code under another aircraft's track number, at its rate; a Mode
// A/C-only aircraft (no address, no track number) that squawks another's
// code carries that one's identity; with the rates 0 every other plot is
// the run's without them; each key is validated.
TEST(Simulate, IdentityFaults) {
  Scenario clean = TestScenario();
  clean.random_aircraft.mode_ac_fraction = 0.4;
  const SimOutput c = Simulate(clean, 9);
  int mode_ac = 0;
  for (const SimAircraft& a : c.aircraft) {
    if (!a.mode_ac_only) continue;
    ++mode_ac;
    EXPECT_TRUE(a.spec.mode_s.empty() && a.spec.track_id.empty()) << a.identity;
    EXPECT_EQ(a.identity.rfind("mode_3a:", 0), 0u) << a.identity;
  }
  EXPECT_GT(mode_ac, 5);
  EXPECT_LT(mode_ac, 22);
  // Every plot carries its aircraft's columns and says which is its identity.
  for (const Plot& p : c.plots) {
    const AircraftSpec& s = c.aircraft[static_cast<std::size_t>(p.aircraft)].spec;
    EXPECT_EQ(p.mode_s, ParseModeS(s.mode_s));
    EXPECT_EQ(p.mode_3a, std::stoul(s.mode_3a, nullptr, 8));
    EXPECT_EQ(p.identity_kind, s.track_id.empty() ? IdentityKind::kMode3A : IdentityKind::kTrack);
  }
  Scenario sc = clean;
  sc.faults.identity_swap_rate = 0.03;
  sc.faults.duplicate_squawk_rate = 0.3;
  const SimOutput f = Simulate(sc, 9);
  ASSERT_EQ(f.plots.size(), c.plots.size());  // identity faults add no plot
  std::int64_t track_plots = 0;
  for (const Plot& p : c.plots) track_plots += p.identity_kind == IdentityKind::kTrack ? 1 : 0;
  const double expect = 0.03 * static_cast<double>(track_plots);
  const auto swaps = f.faults[static_cast<int>(PlotFault::kIdentitySwap)];
  EXPECT_NEAR(static_cast<double>(swaps), expect, 5.0 * std::sqrt(expect));
  std::int64_t n_swap = 0, n_dup = 0, n_code = 0;
  for (std::size_t i = 0; i < f.plots.size(); ++i) {
    const Plot& p = f.plots[i];
    const Plot& q = c.plots[i];  // the same plot without identity faults (same order: same times, radars)
    ASSERT_EQ(p.time_s, q.time_s);
    ASSERT_EQ(p.range_m, q.range_m);
    EXPECT_EQ(p.mode_s, q.mode_s);  // the plot's own transponder
    switch (f.plot_truth[i].fault) {
      case PlotFault::kIdentitySwap:
        ++n_swap;
        EXPECT_NE(p.aircraft, q.aircraft);
        EXPECT_EQ(p.identity_kind, IdentityKind::kTrack);
        EXPECT_FALSE(c.aircraft[static_cast<std::size_t>(p.aircraft)].spec.track_id.empty());
        break;
      case PlotFault::kDuplicateSquawk:
        ++n_dup;
        EXPECT_EQ(p.identity_kind, IdentityKind::kMode3A);
        EXPECT_EQ(p.mode_3a, std::stoul(c.aircraft[static_cast<std::size_t>(p.aircraft)].spec.mode_3a, nullptr, 8));
        EXPECT_NE(p.aircraft, q.aircraft);
        break;
      default:
        EXPECT_EQ(p.aircraft, q.aircraft);
        n_code += p.mode_3a != q.mode_3a ? 1 : 0;  // an addressed aircraft squawking another code
        break;
    }
  }
  EXPECT_EQ(n_swap, swaps);
  EXPECT_EQ(n_dup, f.faults[static_cast<int>(PlotFault::kDuplicateSquawk)]);
  EXPECT_GT(n_dup + n_code, 0);

  std::string error;
  sc.faults.identity_swap_rate = 0.6;
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "faults.identity_swap_rate = 0.6: must be in [0, 0.5]");
  sc.faults.identity_swap_rate = 0.0;
  sc.faults.duplicate_squawk_rate = -0.1;
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "faults.duplicate_squawk_rate = -0.1: must be in [0, 0.5]");
  sc.faults.duplicate_squawk_rate = 0.0;
  sc.random_aircraft.mode_ac_fraction = 1.5;
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "random_aircraft.mode_ac_fraction = 1.5: must be in [0, 1]");
}

}  // namespace
}  // namespace ssrbias::sim
