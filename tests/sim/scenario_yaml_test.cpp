// Tests of the scenario file reader and the run's output files.
#include "ssrbias/io/config.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"
#include "ssrbias/sim/writers.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#ifndef SSRBIAS_SOURCE_DIR
#error "SSRBIAS_SOURCE_DIR must point at the source tree"
#endif

namespace ssrbias::sim {
namespace {

const std::string kPaper = std::string(SSRBIAS_SOURCE_DIR) + "/config/scenarios/paper_2radar.yaml";

constexpr const char* kMinimal = R"(
duration_s: 60
radars:
  - id: A
    position: {x_m: 0, y_m: 0}
aircraft:
  - start: {x_m: 50000, y_m: 0}
    heading_deg: 0
    speed_mps: 200
)";

TEST(ScenarioYaml, PaperScenarioIsThePapers) {
  const ScenarioFile f = LoadScenarioFile(kPaper);
  const Scenario& sc = f.scenario;
  ASSERT_EQ(sc.radars.size(), 2u);
  EXPECT_DOUBLE_EQ((sc.radars[1].site.x_m - sc.radars[0].site.x_m), 200000.0);  // 200 km apart
  for (const SimRadar& r : sc.radars) EXPECT_EQ(r.site.scan_period_s, 4.0);
  EXPECT_EQ(sc.radars[0].bias.range_bias_m, 100.0);
  EXPECT_NEAR(sc.radars[0].bias.range_gain, 150.0 / sc.radars[0].site.max_range_m, 1e-15);
  EXPECT_NEAR(sc.radars[0].bias.azimuth_bias_rad, 0.04 * kDegToRad, 1e-15);
  EXPECT_EQ(sc.aircraft.size(), 10u);
  EXPECT_EQ(sc.random_aircraft.count, 0);
  int delayed = 0;
  for (const AircraftSpec& a : sc.aircraft) {
    if (a.transponder_bias_m != 0.0) {
      ++delayed;
      EXPECT_EQ(a.transponder_bias_m, 50.0);
      // Crosses the baseline (y = 0) between the radars during the run.
      const double t_cross = -a.start_m.y() / (a.speed_mps * std::cos(a.heading_rad));
      EXPECT_GT(t_cross, 0.0);
      EXPECT_LT(t_cross, sc.duration_s);
      const double x_cross = a.start_m.x() + a.speed_mps * std::sin(a.heading_rad) * t_cross;
      EXPECT_GT(x_cross, sc.radars[0].site.x_m);
      EXPECT_LT(x_cross, sc.radars[1].site.x_m);
    }
  }
  EXPECT_EQ(delayed, 1);
  EXPECT_EQ(sc.duration_s, 600.0);
  EXPECT_EQ(sc.estimation.block_period_s, 60.0);
  EXPECT_EQ(sc.estimation.estimator, Estimator::kMse);
  // σ_v of the service = the feed's σ_v unless the file sets it.
  EXPECT_EQ(sc.estimation.track_velocity_sigma_mps, sc.track_velocity_sigma_mps);

  // Every aircraft in both radars' coverage for the whole run.
  const SimOutput out = Simulate(sc, sc.seed);
  for (const SimAircraft& a : out.aircraft) {
    EXPECT_GE(a.plots, 2 * 150 - 3) << a.identity;
  }
}

TEST(ScenarioYaml, DefaultsOfAMinimalFile) {
  const Scenario sc = ParseScenario(kMinimal);
  ASSERT_EQ(sc.aircraft.size(), 1u);
  EXPECT_EQ(sc.aircraft[0].track_id, "1001");
  EXPECT_EQ(sc.aircraft[0].mode_s.size(), 6u);
  EXPECT_EQ(sc.aircraft[0].mode_3a.size(), 4u);
  EXPECT_EQ(sc.radars[0].site.sigma_range_m, 30.0);
  EXPECT_EQ(sc.radars[0].bias.range_bias_m, 0.0);
  EXPECT_EQ(sc.duration_s, 60.0);
}

TEST(ScenarioYaml, ExplicitNullDropsAColumnAndTurnDegGivesDuration) {
  const Scenario sc = ParseScenario(R"(
radars: [{id: A, position: {x_m: 0, y_m: 0}, noise: {sigma_range_m: 0}}]
aircraft:
  - {track_id: null, mode_s: abcdef, mode_3a: "", flight_level: null,
     start: {x_m: 1e5, y_m: 0}, heading_deg: 0, speed_mps: 200,
     legs: [{turn_deg: -90, turn_rate_deg_s: -3}]}
)");
  const AircraftSpec& a = sc.aircraft[0];
  EXPECT_TRUE(a.track_id.empty());
  EXPECT_TRUE(a.mode_3a.empty());
  EXPECT_TRUE(std::isnan(a.flight_level));
  ASSERT_EQ(a.legs.size(), 1u);
  EXPECT_DOUBLE_EQ(a.legs[0].duration_s, 30.0);
  EXPECT_EQ(*sc.radars[0].noise_sigma_range_m, 0.0);
  EXPECT_EQ(Simulate(sc, 1).aircraft_ids[0], "mode_s:ABCDEF");
}

struct BadCase {
  const char* yaml;      // replaces/extends the minimal file
  const char* expected;  // substring of the one-line message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << "expects \"" << c.expected << "\""; }

class ScenarioYamlRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioYamlRejects, WithOneLineNamingKeyValueRule) {
  const BadCase& c = GetParam();
  try {
    (void)ParseScenario(c.yaml, "bad.yaml");
    FAIL() << "accepted: " << c.yaml;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind("bad.yaml", 0), 0u) << what;
  }
}

const std::string kRadar = "radars: [{id: A, position: {x_m: 0, y_m: 0}}]\n";
const std::string kPlane = "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200}]\n";
const std::string k1 = kRadar + kPlane + "duration_s: -5\n";
const std::string k2 = kPlane + "radars: [{id: A, position: {x_m: 0, y_m: 0}, sigma_rnge_m: 3}]\n";
const std::string k3 = kPlane + "radars: [{id: A, position: {x_m: 0, y_m: 0}, sigma_range_m: abc}]\n";
const std::string k4 = kPlane + "radars: [{id: A, position: {x_m: 0}}]\n";
const std::string k5 = kRadar + "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200, mode_s: 12345}]\n";
const std::string k6 = kRadar + kPlane + "service: {estimation: {estimator: kalman}}\n";
const std::string k7 = kRadar + kPlane + "service: {estimation: {scheme: 5}}\n";
const std::string k8 = kPlane + "radars: [{id: A, position: {x_m: 0, y_m: 0}}, {id: A, position: {x_m: 1, y_m: 0}}]\n";
const std::string k9 = kRadar + "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200, legs: [{turn_rate_deg_s: 3}]}]\n";
const std::string k10 = kRadar + kPlane + "random_aircraft: {count: 3, speed_mps: [300, 200]}\n";
const std::string k11 = kRadar + kPlane + "radars_extra: 1\n";
const std::string k12 = kRadar + kPlane + "seed: -3\n";
const std::string k13 = kPlane;
const std::string k14 = kRadar + kPlane + "service: {estimation: {block_period_s: 0}}\n";
const std::string k15 = kPlane + "radars: [{id: A, sac: 1, position: {x_m: 0, y_m: 0}}]\n";
const std::string k16 = kRadar + kPlane + "duration_s: [1, 2\n";
const std::string k18 = kRadar + kPlane + "service: {estimation: {gate_chi3: 1}}\n";
const std::string k19 = kRadar + kPlane + "service: {radars: {a: 1}}\n";
const std::string k20 = kRadar + "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200, legs: [{to_speed_mps: 100, acceleration_mps2: 1}]}]\n";
const std::string k21 = kRadar + "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200, legs: [{duration_s: 100, acceleration_mps2: -3}]}]\n";
const std::string k22 = kRadar + "aircraft: [{start: {x_m: 5e4, y_m: 0}, heading_deg: 0, speed_mps: 200, legs: [{duration_s: 10, climb_rate_mps: 200}]}]\n";
const std::string k23 = kRadar + kPlane + "terminal_area: {departures: 2, acceleration_mps2: [2, 1]}\n";
const std::string k24 = kRadar + kPlane + "terminal_area: {arrivals: 2, turn_rate_deg_s: 0}\n";
const std::string k25 = kRadar + kPlane + "terminal_area: {holding: 1, runway: {x_m: 0, y_m: 0, hdg: 3}}\n";
const std::string k26 = kRadar + kPlane + "terminal_area: {departures: -1}\n";
const std::string k27 = kRadar + kPlane + "terminal_area: {arrivals: 1, arrival_radius_m: 1000}\n";
const std::string k28 = kRadar + kPlane + "terminal_area: {departures: 1, interval_s: 0}\n";
const std::string k17 = kPlane + "radars: [{id: A, position: {x_m: 0, y_m: 0}, bias: {range_gain: 0.5}}]\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioYamlRejects,
    ::testing::Values(BadCase{k1.c_str(), "duration_s = -5: must be > 0"},
                      BadCase{k2.c_str(), "radars[0].sigma_rnge_m = '3': unknown key"},
                      BadCase{k3.c_str(), "radars[0].sigma_range_m = 'abc': must be a number"},
                      BadCase{k4.c_str(), "radars[0].position.y_m = <missing>: required"},
                      BadCase{k5.c_str(), "aircraft[0].mode_s = 12345: must be 6 hex digits"},
                      BadCase{k6.c_str(), "service.estimation.estimator = kalman: must be one of lse|mse|ekf"},
                      BadCase{k7.c_str(), "service.estimation.scheme = 5"},
                      BadCase{k8.c_str(), "radars[1].id = A: duplicate radar id"},
                      BadCase{k9.c_str(), "give exactly one of duration_s, turn_deg or to_speed_mps"},
                      BadCase{k10.c_str(), "random_aircraft.speed_mps[1] = 200: must be in [speed_mps[0], 1000]"},
                      BadCase{k11.c_str(), "radars_extra = '1': unknown key"},
                      BadCase{k12.c_str(), "seed = '-3': must be a non-negative integer"},
                      BadCase{k13.c_str(), "radars = <missing>: required"},
                      BadCase{k14.c_str(), "service.estimation.block_period_s = 0"},
                      BadCase{k15.c_str(), "radars[0].sic = <missing>: sac and sic go together"},
                      BadCase{k16.c_str(), "YAML syntax"},
                      BadCase{k17.c_str(), "radars[0].bias.range_gain = 0.5: must be within ±0.01"},
                      BadCase{k18.c_str(), "service.estimation.gate_chi3: unknown key"},
                      BadCase{k19.c_str(), "service.radars = {...}: unknown key"},
                      BadCase{k20.c_str(), "aircraft[0].legs[0].to_speed_mps = 100.000000: needs a non-zero acceleration_mps2 that reaches it"},
                      BadCase{k21.c_str(), "aircraft[0].legs[0].acceleration_mps2 = -3: leaves the speed outside (0, 1000]"},
                      BadCase{k22.c_str(), "aircraft[0].legs[0].climb_rate_mps = 200: must be within ±100"},
                      BadCase{k23.c_str(), "terminal_area.acceleration_mps2[1] = 1: must be in [acceleration_mps2[0], 5]"},
                      BadCase{k24.c_str(), "terminal_area.turn_rate_deg_s = 0: must be in [0.5, 10]"},
                      BadCase{k25.c_str(), "terminal_area.runway.hdg = '3': unknown key"},
                      BadCase{k26.c_str(), "terminal_area.departures = '-1': must be in [0, 10000]"},
                      BadCase{k27.c_str(), "terminal_area.arrival_radius_m = 1000: must be in [25000, 500000]"},
                      BadCase{k28.c_str(), "terminal_area.interval_s = 0: must be in (0, 86400]"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return "case" + std::to_string(p.index); });

TEST(ScenarioYaml, MissingFileIsAScenarioError) {
  EXPECT_THROW((void)LoadScenario("/nonexistent/x.yaml"), ScenarioError);
}

// ---- Output files

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Writers, ConfigLoadsWithTheServiceLoader) {
  ScenarioFile f = LoadScenarioFile(kPaper);
  f.scenario.estimation.gate_chi2 = 12.5;
  const std::string yaml = ServiceConfigYaml(f.scenario, &f.service, "test");
  const io::ServiceConfig c = io::ParseConfig(yaml, "config.yaml");
  const SimOutput out = Simulate(f.scenario, 1);
  ASSERT_EQ(c.pipeline.network.radars.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const RadarSite& a = c.pipeline.network.radars[r];
    const RadarSite& b = out.options.network.radars[r];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.sac, b.sac);
    EXPECT_EQ(a.sic, b.sic);
    EXPECT_EQ(a.x_m, b.x_m);
    EXPECT_EQ(a.y_m, b.y_m);
    EXPECT_EQ(a.sigma_range_m, b.sigma_range_m);
    EXPECT_NEAR(a.sigma_azimuth_rad, b.sigma_azimuth_rad, 1e-15);
    EXPECT_EQ(a.max_range_m, b.max_range_m);
    EXPECT_EQ(a.scan_period_s, b.scan_period_s);
  }
  EXPECT_EQ(c.system.projection, io::Projection::kFlat);
  EXPECT_EQ(c.pipeline.estimation.block_period_s, out.options.estimation.block_period_s);
  EXPECT_EQ(c.pipeline.estimation.estimator, out.options.estimation.estimator);
  EXPECT_EQ(c.pipeline.estimation.scheme, out.options.estimation.scheme);
  EXPECT_EQ(c.pipeline.estimation.combination, out.options.estimation.combination);
  EXPECT_EQ(c.pipeline.estimation.track_velocity_sigma_mps,
            out.options.estimation.track_velocity_sigma_mps);
  EXPECT_EQ(c.pipeline.estimation.gate_chi2, 12.5);
  EXPECT_EQ(c.pipeline.transponder.enabled, out.options.transponder.enabled);
  // The truth never leaks into the service's config.
  for (const char* key : {" bias:", " range_bias_m:", " range_gain:", " azimuth_bias_deg:", "transponder_bias_m"})
    EXPECT_EQ(yaml.find(key), std::string::npos) << key;
}

TEST(Writers, PlotsCsvRoundTripsExactly) {
  const Scenario sc = LoadScenario(kPaper);
  SimOutput out = Simulate(sc, 3);
  // Edge case: an azimuth just below 2π must not print as 360.
  out.plots[0].azimuth_rad = std::nextafter(2 * kPi, 0.0);
  const auto dir = std::filesystem::temp_directory_path() / "ssrbias_sim_writers_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plots.csv").string();
  WritePlotsCsv(out, path);
  std::istringstream in(Slurp(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,radar,range_m,azimuth_deg,track_id,mode_s,mode_3a,flight_level");
  std::size_t i = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(i, out.plots.size());
    const Plot& p = out.plots[i];
    const SimAircraft& a = out.aircraft[p.aircraft];
    char radar[16], track[16], mode_s[16], mode_3a[16];
    double t = 0, r = 0, az = 0, fl = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%15[^,],%lf,%lf,%15[^,],%15[^,],%15[^,],%lf", &t, radar, &r,
                          &az, track, mode_s, mode_3a, &fl),
              8)
        << line;
    EXPECT_EQ(t, p.time_s);
    EXPECT_EQ(radar, out.options.network.radars[p.radar].id);
    EXPECT_EQ(r, p.range_m);
    ASSERT_GE(az, 0.0);
    ASSERT_LT(az, 360.0);
    if (i > 0) {
      EXPECT_NEAR(az * kDegToRad, p.azimuth_rad, 1e-14);
    }
    EXPECT_EQ(track, a.spec.track_id);
    EXPECT_EQ(mode_s, a.spec.mode_s);
    EXPECT_EQ(mode_3a, a.spec.mode_3a);
    EXPECT_EQ(fl, a.spec.flight_level);
    ++i;
  }
  EXPECT_EQ(i, out.plots.size());
  std::filesystem::remove_all(dir);
}

TEST(Writers, TruthJsonHasTheSummaryShape) {
  const Scenario sc = LoadScenario(kPaper);
  const SimOutput out = Simulate(sc, 3);
  const std::string j = TruthJson(out);
  EXPECT_NE(j.find("\"R1\": {\"range_bias_m\": 100, \"range_gain\": 0.00031645569620253165, "
                   "\"azimuth_bias_deg\": 0.04, \"sigma_range_bias_m\": 0"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"track:1001\": {\"bias_m\": 50, \"sigma_m\": 0, \"plots\": "), std::string::npos) << j;
  EXPECT_NE(j.find("\"counts\": {\"plots\": " + std::to_string(out.plots.size())), std::string::npos);
}

// A million plots: generation and a buffered write, timed (printed for the README).
TEST(Writers, MillionPlotsAreWrittenQuickly) {
  Scenario sc;
  for (int r = 0; r < 4; ++r) {
    SimRadar radar;
    radar.site.id = "R" + std::to_string(r + 1);
    radar.site.x_m = (r % 2 ? 1 : -1) * 100000.0;
    radar.site.y_m = (r / 2 ? 1 : -1) * 100000.0;
    sc.radars.push_back(radar);
  }
  sc.random_aircraft.count = 600;
  sc.duration_s = 1800;
  sc.generate_tracks = false;
  const auto t0 = std::chrono::steady_clock::now();
  const SimOutput out = Simulate(sc, 1);
  const auto t1 = std::chrono::steady_clock::now();
  ASSERT_GE(out.plots.size(), 1000000u);
  const auto dir = std::filesystem::temp_directory_path() / "ssrbias_sim_million_test";
  std::filesystem::create_directories(dir);
  WritePlotsCsv(out, (dir / "plots.csv").string(), 1000000);
  const auto t2 = std::chrono::steady_clock::now();
  const double sim_s = std::chrono::duration<double>(t1 - t0).count();
  const double write_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("1M plots: simulate %.3f s (%zu plots), write %.3f s (%.1f MB)\n", sim_s, out.plots.size(),
              write_s, static_cast<double>(std::filesystem::file_size(dir / "plots.csv")) / 1e6);
  EXPECT_LT(write_s, 5.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ssrbias::sim
