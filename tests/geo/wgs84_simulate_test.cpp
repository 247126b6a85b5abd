// Tests of the simulator's wgs84 mode: scenario files, the exact forward
// model (noise-free plots project back onto the truth to millimetres),
// vertical profiles, Mode C fallback, radio horizon, the ssrbias-sim run.
#include "ssrbias/sim/wgs84_scenario_yaml.hpp"
#include "ssrbias/sim/wgs84_simulate.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/geo/mode_c_height.hpp"
#include "ssrbias/io/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>
#include <sstream>

namespace ssrbias::sim {
namespace {

const std::string kPaper = SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar_wgs84.yaml";
const std::string kRegional = SSRBIAS_SOURCE_DIR "/config/scenarios/regional_4radar_wgs84.yaml";

Wgs84Scenario Noiseless(Wgs84Scenario s) {
  for (auto& r : s.base.radars) {
    r.noise_sigma_range_m = 0.0;
    r.noise_sigma_azimuth_rad = 0.0;
  }
  s.wgs84.mode_c_resolution_fl = 0.0;
  return s;
}

TEST(Wgs84Scenario, ShippedFilesLoad) {
  for (const std::string& path : {kPaper, kRegional}) {
    EXPECT_TRUE(IsWgs84ScenarioFile(path)) << path;
    const Wgs84ScenarioFile f = LoadWgs84ScenarioFile(path);
    EXPECT_EQ(f.service.system.projection, io::Projection::kWgs84);
    for (const auto& r : f.scenario.base.radars) {
      const Vec2 p = geo::SitePlanePosition(r.site, 40.0, -3.5);
      EXPECT_NEAR(r.site.x_m, p.x(), 1e-6);
      EXPECT_NEAR(r.site.y_m, p.y(), 1e-6);
      EXPECT_TRUE(std::isfinite(r.site.alt_m));
    }
  }
  EXPECT_FALSE(IsWgs84ScenarioFile(SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar.yaml"));
  const Wgs84ScenarioFile f = LoadWgs84ScenarioFile(kPaper);
  // The paper's geometry: radars at x = ∓100 km on the plane.
  EXPECT_NEAR(f.scenario.base.radars[0].site.x_m, -100e3, 5.0);
  EXPECT_NEAR(f.scenario.base.radars[1].site.x_m, 100e3, 5.0);
  EXPECT_NEAR(f.scenario.base.radars[0].site.y_m, 0.0, 5.0);
}

TEST(Wgs84Scenario, ClimbingAndDescendingBetweenFl50And400) {
  for (const std::string& path : {kPaper, kRegional}) {
    const Wgs84SimOutput w = SimulateWgs84(LoadWgs84ScenarioFile(path).scenario, 3);
    double lo = 1e9, hi = -1e9;
    int climbing = 0, descending = 0;
    for (std::size_t a = 0; a < w.profiles.size(); ++a) {
      lo = std::min(lo, w.profiles[a].MinFlightLevel());
      hi = std::max(hi, w.profiles[a].MaxFlightLevel());
      bool c = false, d = false;
      for (double t = 0; t < 600; t += 10) {
        c = c || w.profiles[a].RateAt(t) > 0;
        d = d || w.profiles[a].RateAt(t) < 0;
      }
      climbing += c;
      descending += d;
    }
    EXPECT_GE(lo, 50.0 - 1e-9) << path;
    EXPECT_LE(hi, 400.0 + 1e-9) << path;
    EXPECT_GE(climbing, 2) << path;
    EXPECT_GE(descending, 2) << path;
    std::set<double> levels;
    for (const Plot& p : w.sim.plots) levels.insert(p.flight_level);
    EXPECT_GT(levels.size(), 100u) << "Mode C must follow the climbs, plot by plot";
  }
}

// The exact forward model: a noise-free plot, corrected with the true biases,
// projects (with the service's projection and its Mode C) onto the simulated
// plane position to millimetres. Delays are zero here: docs/design.md's forward model
// (1+K)R + ΔR + b and the correction's inverse differ by K·b (≈ 1 cm, see
// ApplyBias in measurement_model.cpp), which is not a geometry question.
TEST(Wgs84Simulate, NoiselessPlotsProjectOntoTheTruth) {
  Wgs84Scenario sc = Noiseless(LoadWgs84ScenarioFile(kRegional).scenario);
  sc.base.random_aircraft.transponder_sigma_m = 0.0;
  const Wgs84SimOutput w = SimulateWgs84(sc, 5);
  const auto proj = ServiceProjection(sc);
  ASSERT_GT(w.sim.plots.size(), 5000u);
  double worst = 0.0;
  for (std::size_t i = 0; i < w.sim.plots.size(); ++i) {
    const Plot& p = w.sim.plots[i];
    double rc, tc;
    CorrectMeasurement(p.range_m, p.azimuth_rad, w.sim.radar_biases[p.radar], w.sim.transponder_bias_m[p.aircraft],
                       &rc, &tc);
    const Projected P = proj->Project(p.radar, rc, tc, p.flight_level * 30.48);
    worst = std::max(worst, (P.p - w.sim.plot_truth[i].p).norm());
    EXPECT_NEAR(rc, w.sim.plot_truth[i].range_m, 1e-6);
  }
  std::printf("[ metrics ] %zu noiseless plots: |projected - truth| <= %.2e m\n", w.sim.plots.size(), worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(Wgs84Simulate, SlantRangeExceedsGroundRangeByTheHeight) {
  const Wgs84Scenario sc = Noiseless(LoadWgs84ScenarioFile(kPaper).scenario);
  const Wgs84SimOutput w = SimulateWgs84(sc, 5);
  for (std::size_t i = 0; i < w.sim.plots.size(); i += 97) {
    const PlotTruth& t = w.sim.plot_truth[i];
    const RadarSite& s = w.sim.options.network.radars[w.sim.plots[i].radar];
    const double ground = (t.p - Vec2(s.x_m, s.y_m)).norm();
    EXPECT_GT(t.range_m, ground * 0.999);
    EXPECT_GT(w.truth3d[i].height_m, 1400.0);
  }
}

TEST(Wgs84Simulate, ModeCAbsentGivesNanAndTheDefaultHeight) {
  Wgs84Scenario sc = Noiseless(LoadWgs84ScenarioFile(kPaper).scenario);
  sc.mode_c.assign(sc.base.aircraft.size(), true);
  sc.mode_c[3] = false;  // 1004, FL 310
  const Wgs84SimOutput w = SimulateWgs84(sc, 5);
  const auto proj = ServiceProjection(sc);
  int absent = 0;
  for (std::size_t i = 0; i < w.sim.plots.size(); ++i) {
    const Plot& p = w.sim.plots[i];
    if (p.aircraft != 3) {
      EXPECT_TRUE(std::isfinite(p.flight_level));
      continue;
    }
    ++absent;
    EXPECT_TRUE(std::isnan(p.flight_level));
    const geo::SlantSolution s = proj->Solve(p.radar, w.sim.plot_truth[i].range_m, w.sim.plot_truth[i].azimuth_rad,
                                             p.flight_level * 30.48);
    EXPECT_TRUE(s.default_height);
    EXPECT_DOUBLE_EQ(s.height_m, 6000.0);
  }
  EXPECT_GT(absent, 100);
  EXPECT_TRUE(std::isnan(w.sim.aircraft[3].spec.flight_level));
}

TEST(Wgs84Simulate, RadioHorizonHidesLowFarAircraft) {
  Wgs84Scenario sc = LoadWgs84ScenarioFile(kPaper).scenario;
  sc.base.aircraft.resize(1);
  sc.vertical.clear();
  sc.base.aircraft[0].flight_level = 50;
  sc.base.aircraft[0].start_m = Vec2(-100e3, 380e3);  // 380 km north of R1
  sc.base.aircraft[0].heading_rad = 0.0;
  sc.base.aircraft[0].speed_mps = 100.0;
  EXPECT_EQ(SimulateWgs84(sc, 1).sim.plots.size(), 0u);
  sc.wgs84.radar_horizon_k = 0.0;
  EXPECT_GT(SimulateWgs84(sc, 1).sim.plots.size(), 100u);
}

TEST(Wgs84Simulate, DeterministicBySeed) {
  const Wgs84Scenario sc = LoadWgs84ScenarioFile(kRegional).scenario;
  const Wgs84SimOutput a = SimulateWgs84(sc, 9), b = SimulateWgs84(sc, 9), c = SimulateWgs84(sc, 10);
  ASSERT_EQ(a.sim.plots.size(), b.sim.plots.size());
  for (std::size_t i = 0; i < a.sim.plots.size(); ++i) {
    EXPECT_EQ(a.sim.plots[i].range_m, b.sim.plots[i].range_m);
    EXPECT_EQ(a.sim.plots[i].time_s, b.sim.plots[i].time_s);
  }
  EXPECT_NE(a.sim.plots.size(), c.sim.plots.size());
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Wgs84Scenario, RefusesBadFilesWithTheKey) {
  const std::string good = Read(kPaper);
  auto refuse = [&](const std::string& from, const std::string& to, const std::string& expect) {
    std::string text = good;
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      (void)ParseWgs84ScenarioFile(text, "s.yaml");
      ADD_FAILURE() << "accepted: " << to;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  };
  refuse("origin: {lat_deg: 40.0, lon_deg: -3.5}", "origin: {lat_deg: 40.0}", "system.origin.lon_deg");
  refuse("origin: {lat_deg: 40.0, lon_deg: -3.5}", "origin: {lat_deg: 95, lon_deg: -3.5}", "system.origin.lat_deg = 95");
  refuse("{lat_deg: 39.99408, lon_deg: -4.67095, alt_m: 1150}", "{x_m: 0, y_m: 0}", "radars[0].position.x_m");
  refuse("{lat_deg: 39.99408, lon_deg: -4.67095, alt_m: 1150}", "{lat_deg: 39.99408, lon_deg: -4.67095}",
         "radars[0].position.alt_m");
  refuse("{to_flight_level: 390, rate_fpm: 2500}", "{to_flight_level: 390, rate_fpm: -2500}",
         "aircraft[2].vertical[0].to_flight_level");
  refuse("{to_flight_level: 390, rate_fpm: 2500}", "{to_flight_level: 390, rate_fpn: 2500}",
         "aircraft[2].vertical[0].rate_fpn");
  refuse("mode_c_resolution_fl: 0.25", "mode_c_resolution_fl: -1", "system.mode_c_resolution_fl = -1");
  refuse("  projection: wgs84\n", "  projection: flat\n", "system.projection");
  // The flat parser still checks everything else.
  refuse("scan_period_s: 4\n", "scan_period_s: -4\n", "scan_period_s");
}

TEST(Wgs84Scenario, GeodeticAircraftStart) {
  std::string text = Read(kPaper);
  const std::string from = "start: {x_m: 0, y_m: -60000}";
  text.replace(text.find(from), from.size(), "start: {lat_deg: 39.5, lon_deg: -3.5}");
  const Wgs84ScenarioFile f = ParseWgs84ScenarioFile(text, "s.yaml");
  EXPECT_NEAR(f.scenario.base.aircraft[0].start_m.x(), 0.0, 1e-6);
  EXPECT_NEAR(f.scenario.base.aircraft[0].start_m.y(), -55.5e3, 0.5e3);
}

TEST(Wgs84Simulator, RunWritesTheFilesOfDesign) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("ssrbias_geo_sim_" + std::to_string(::getpid()));
  std::ostringstream log, err;
  ASSERT_EQ(RunWgs84Simulator(kPaper, dir.string(), 77, log, err), 0) << err.str();
  EXPECT_NE(log.str().find("wgs84"), std::string::npos);
  for (const char* f : {"config.yaml", "plots.csv", "tracks.csv", "truth.json"}) EXPECT_TRUE(fs::exists(dir / f)) << f;
  const io::ServiceConfig c = io::LoadConfig((dir / "config.yaml").string());
  EXPECT_EQ(c.system.projection, io::Projection::kWgs84);
  EXPECT_DOUBLE_EQ(c.system.origin_lat_deg, 40.0);
  ASSERT_EQ(c.pipeline.network.radars.size(), 2u);
  EXPECT_DOUBLE_EQ(c.pipeline.network.radars[0].alt_m, 1150.0);
  // plots.csv: slant range and each plot's own Mode C.
  std::ifstream in(dir / "plots.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level");
  std::set<std::string> fls;
  while (std::getline(in, line)) fls.insert(line.substr(line.rfind(',') + 1));
  EXPECT_GT(fls.size(), 100u);
  std::ostringstream log2, err2;
  EXPECT_EQ(RunWgs84Simulator(kPaper + ".missing", dir.string(), {}, log2, err2), 2);
  EXPECT_NE(err2.str().find("cannot open"), std::string::npos);
  fs::remove_all(dir);
}

// The WGS-84 run forms its plots with the flat simulator's plot model
// (sim/plot_generation.hpp): a time-stamp bias stamps the same measurements
// later, and fault injection adds or alters plots from its own streams while
// the clean plots stay those of the clean run, each with its 3-D truth.
TEST(Wgs84Simulate, SharesTheFlatPlotModel) {
  const Wgs84Scenario sc = LoadWgs84ScenarioFile(kPaper).scenario;
  const Wgs84SimOutput clean = SimulateWgs84(sc, 7);
  ASSERT_GT(clean.sim.plots.size(), 1000u);
  using Key = std::tuple<RadarIndex, AircraftIndex, double, double>;  // radar, aircraft, range, azimuth
  auto keyed = [](const Wgs84SimOutput& w, bool clean_only) {
    std::map<Key, double> m;  // → time
    for (std::size_t i = 0; i < w.sim.plots.size(); ++i) {
      const Plot& p = w.sim.plots[i];
      if (!clean_only || w.sim.plot_truth[i].fault == PlotFault::kNone)
        m[Key{p.radar, p.aircraft, p.range_m, p.azimuth_rad}] = p.time_s;
    }
    return m;
  };
  const std::map<Key, double> ref = keyed(clean, false);

  Wgs84Scenario biased = sc;
  biased.base.radars[1].time_bias_s = 0.25;
  const Wgs84SimOutput b = SimulateWgs84(biased, 7);
  ASSERT_EQ(b.sim.plots.size(), clean.sim.plots.size());
  int shifted = 0;
  for (const auto& [key, time] : keyed(b, false)) {
    ASSERT_EQ(ref.count(key), 1u);
    const double expect = std::get<0>(key) == 1 ? 0.25 : 0.0;
    ASSERT_NEAR(time - ref.at(key), expect, 1e-9);
    shifted += std::get<0>(key) == 1 ? 1 : 0;
  }
  EXPECT_GT(shifted, 0);

  Wgs84Scenario faulty = sc;
  faulty.base.faults.reflection_rate = 0.1;
  faulty.base.faults.range_garble_rate = 0.1;
  const Wgs84SimOutput f = SimulateWgs84(faulty, 7);
  const auto& n = f.sim.faults;
  EXPECT_GT(n[static_cast<int>(PlotFault::kReflection)], 0);
  EXPECT_GT(n[static_cast<int>(PlotFault::kRangeGarble)], 0);
  EXPECT_EQ(f.sim.plots.size(), clean.sim.plots.size() + static_cast<std::size_t>(n[static_cast<int>(PlotFault::kReflection)]));
  ASSERT_EQ(f.truth3d.size(), f.sim.plots.size());
  const std::map<Key, double> unfaulted = keyed(f, true);
  EXPECT_EQ(unfaulted.size() + static_cast<std::size_t>(n[static_cast<int>(PlotFault::kReflection)] +
                                                        n[static_cast<int>(PlotFault::kRangeGarble)]),
            f.sim.plots.size());
  for (const auto& [key, time] : unfaulted) {
    ASSERT_EQ(ref.count(key), 1u);
    EXPECT_EQ(ref.at(key), time);
  }
}

}  // namespace
}  // namespace ssrbias::sim
