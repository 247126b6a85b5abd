// Config loading: every rejection (one line naming key, value and rule), the
// defaults, and the round trip ParseConfig(ConfigToYaml(c)) == c.
#include "ssrbias/io/config.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace ssrbias::io {
namespace {

constexpr const char* kMinimal =
    "radars:\n"
    "  - id: R1\n"
    "    position: {x_m: 0, y_m: 0}\n"
    "  - id: R2\n"
    "    position: {x_m: 150000, y_m: 0}\n";

// The message of the ConfigError that parsing `yaml` throws ("" if none).
std::string Error(const std::string& yaml) {
  try {
    (void)ParseConfig(yaml, "config.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A config with one radar block edited: `radar_extra` is appended to R1.
std::string WithRadar1(const std::string& radar_extra) {
  return "radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0}\n" + radar_extra +
         "  - id: R2\n    position: {x_m: 150000, y_m: 0}\n";
}

std::string WithSection(const std::string& section) { return std::string(kMinimal) + section; }

TEST(Config, MinimalFileGetsEveryDefault) {
  const ServiceConfig c = ParseConfig(kMinimal, "config.yaml");
  EXPECT_EQ(c.path, "config.yaml");
  // No system.origin: a flat plane with no geodetic anchor (CAT021 cannot be placed).
  EXPECT_FALSE(c.system.origin_given);
  ASSERT_EQ(c.pipeline.network.radars.size(), 2u);
  const RadarSite defaults;
  const RadarSite& r = c.pipeline.network.radars[1];
  EXPECT_EQ(r.id, "R2");
  EXPECT_EQ(r.x_m, 150000.0);
  EXPECT_EQ(r.sac, -1);
  EXPECT_EQ(r.sigma_range_m, defaults.sigma_range_m);
  EXPECT_EQ(r.sigma_azimuth_rad, defaults.sigma_azimuth_rad);
  EXPECT_EQ(r.max_range_m, defaults.max_range_m);
  EXPECT_EQ(r.scan_period_s, defaults.scan_period_s);
  ServiceConfig expected;
  expected.pipeline.network = c.pipeline.network;
  std::string diff;
  EXPECT_TRUE(SameConfig(c, expected, &diff)) << diff;
}

TEST(Config, ReadsEveryKey) {
  const std::string yaml = R"(
system:
  projection: flat
  origin: {lat_deg: 41.5, lon_deg: 2.1}
  default_height_m: 7000
radars:
  - id: LEBA
    sac: 25
    sic: 11
    position: {x_m: -1000.5, y_m: 2000}
    sigma_range_m: 40
    sigma_azimuth_deg: 0.08
    max_range_m: 370000
    scan_period_s: 5
  - id: R2
    position: {x_m: 150000, y_m: 0}
fixed_transponders:
  - id: PARROT1
    mode_3a: "7776"
    position: {x_m: 50000, y_m: -20000.5, height_m: 650}
    delay_m: 12.5
    sigma_delay_m: 2
    sigma_position_m: 0.5
  - id: PARROT2
    mode_s: 3c0f01
    position: {x_m: 1, y_m: 2}
estimation:
  block_period_s: 30
  estimator: ekf
  scheme: 4
  combination: mean
  pairs: adjacent
  coupling: pair
  pair_max_gap_s: 3
  gate_chi2: 13.8
  min_pairs_per_block: 20
  max_condition_number: 1e8
  track_velocity_sigma_mps: 1.5
  manoeuvre_sigma_mps2: 0.25
  transponder_nuisance: false
  transponder_prior_sigma_m: 25
  time_bias: false
  time_bias_prior_sigma_s: 0.02
  prior_sigma_range_bias_m: 500
  prior_sigma_range_gain: 1e-3
  prior_sigma_azimuth_deg: 0.5
  process_noise_range_bias_m: 0.01
  process_noise_range_gain: 1e-8
  process_noise_azimuth_deg: 1e-5
  ekf_plant_noise_range_bias_m: 0.001
  ekf_plant_noise_range_gain: 1e-9
  ekf_plant_noise_azimuth_deg: 1e-6
  bootstrap_iterations: 7
  aircraft_timeout_s: 300
  stale_after_blocks: 5
  fixed_transponder_mode: distributed
  fixed_transponder_range_gain_sigma: 2e-4
transponder:
  enabled: false
  prior_sigma_m: 20
  apply_below_sigma_m: 10
dds:
  domain_id: 7
  profiles_file: /etc/ssrbias/dds.xml
  participant_profile: p
  mode: replay
  ownership_strength: 20
  liveliness_lease_s: 0.2
  input_queue_capacity: 1024
  shed_backlog_s: 0.5
  plots_topic_prefix: a/
  tracks_topic: b
  adsb_topic: ads/b
  corrected_topic: c
  bias_topic_prefix: d/
state:
  checkpoint: /tmp/state
logging:
  level: debug
  status_period_s: 2.5
)";
  const ServiceConfig c = ParseConfig(yaml, "config.yaml");
  EXPECT_EQ(c.system.origin_lat_deg, 41.5);
  EXPECT_EQ(c.system.origin_lon_deg, 2.1);
  EXPECT_TRUE(c.system.origin_given);
  EXPECT_EQ(c.system.default_height_m, 7000);
  const RadarSite& r = c.pipeline.network.radars[0];
  EXPECT_EQ(r.id, "LEBA");
  EXPECT_EQ(r.sac, 25);
  EXPECT_EQ(r.sic, 11);
  EXPECT_EQ(r.x_m, -1000.5);
  EXPECT_EQ(r.y_m, 2000);
  EXPECT_EQ(r.sigma_range_m, 40);
  EXPECT_DOUBLE_EQ(r.sigma_azimuth_rad, 0.08 * kDegToRad);  // degrees in YAML, radians inside
  EXPECT_EQ(r.max_range_m, 370000);
  EXPECT_EQ(r.scan_period_s, 5);
  const EstimationOptions& e = c.pipeline.estimation;
  EXPECT_EQ(e.block_period_s, 30);
  EXPECT_EQ(e.estimator, Estimator::kEkf);
  EXPECT_EQ(e.combination, Combination::kMean);
  EXPECT_EQ(e.pairs, PairSelection::kAdjacent);
  EXPECT_EQ(e.pair_max_gap_s, 3);
  EXPECT_EQ(e.gate_chi2, 13.8);
  EXPECT_EQ(e.min_pairs_per_block, 20);
  EXPECT_EQ(e.max_condition_number, 1e8);
  EXPECT_EQ(e.track_velocity_sigma_mps, 1.5);
  EXPECT_EQ(e.manoeuvre_sigma_mps2, 0.25);
  EXPECT_FALSE(e.transponder_nuisance);
  EXPECT_EQ(e.transponder_prior_sigma_m, 25);
  EXPECT_FALSE(e.time_bias);  // true needs coupling network; this file has pair (rejection tests)
  EXPECT_EQ(e.time_bias_prior_sigma_s, 0.02);
  EXPECT_EQ(e.prior_sigma_range_bias_m, 500);
  EXPECT_EQ(e.prior_sigma_range_gain, 1e-3);
  EXPECT_EQ(e.prior_sigma_azimuth_deg, 0.5);
  EXPECT_EQ(e.process_noise_range_bias_m, 0.01);
  EXPECT_EQ(e.process_noise_range_gain, 1e-8);
  EXPECT_EQ(e.process_noise_azimuth_deg, 1e-5);
  EXPECT_EQ(e.ekf_plant_noise_range_bias_m, 0.001);
  EXPECT_EQ(e.ekf_plant_noise_range_gain, 1e-9);
  EXPECT_EQ(e.ekf_plant_noise_azimuth_deg, 1e-6);
  EXPECT_EQ(e.coupling, Coupling::kPair);
  EXPECT_EQ(e.bootstrap_iterations, 7);
  EXPECT_EQ(e.aircraft_timeout_s, 300);
  EXPECT_EQ(e.stale_after_blocks, 5);
  EXPECT_EQ(e.fixed_transponder_mode, FixedTransponderMode::kDistributed);
  EXPECT_EQ(e.fixed_transponder_range_gain_sigma, 2e-4);
  const auto& ft = c.pipeline.network.fixed_transponders;
  ASSERT_EQ(ft.size(), 2u);
  EXPECT_EQ(ft[0].id, "PARROT1");
  EXPECT_EQ(ft[0].identity, "mode_3a:7776");  // the identity the plot reader builds
  EXPECT_EQ(ft[0].x_m, 50000);
  EXPECT_EQ(ft[0].y_m, -20000.5);
  EXPECT_EQ(ft[0].height_m, 650);
  EXPECT_EQ(ft[0].delay_m, 12.5);
  EXPECT_EQ(ft[0].sigma_delay_m, 2);
  EXPECT_EQ(ft[0].sigma_position_m, 0.5);
  EXPECT_EQ(ft[1].identity, "mode_s:3C0F01");
  EXPECT_TRUE(std::isnan(ft[1].height_m));
  EXPECT_EQ(ft[1].sigma_delay_m, FixedTransponderSite{}.sigma_delay_m);
  EXPECT_FALSE(c.pipeline.transponder.enabled);
  EXPECT_EQ(c.pipeline.transponder.prior_sigma_m, 20);
  EXPECT_EQ(c.pipeline.transponder.apply_below_sigma_m, 10);
  EXPECT_EQ(c.dds.domain_id, 7);
  EXPECT_EQ(c.dds.profiles_file, "/etc/ssrbias/dds.xml");
  EXPECT_EQ(c.dds.participant_profile, "p");
  EXPECT_EQ(c.dds.mode, DaemonMode::kReplay);
  EXPECT_EQ(c.dds.ownership_strength, 20);
  EXPECT_EQ(c.dds.liveliness_lease_s, 0.2);
  EXPECT_EQ(c.dds.input_queue_capacity, 1024);
  EXPECT_EQ(c.dds.shed_backlog_s, 0.5);
  EXPECT_EQ(c.dds.plots_topic_prefix, "a/");
  EXPECT_EQ(c.dds.tracks_topic, "b");
  EXPECT_EQ(c.dds.adsb_topic, "ads/b");
  EXPECT_EQ(c.dds.corrected_topic, "c");
  EXPECT_EQ(c.dds.bias_topic_prefix, "d/");
  EXPECT_EQ(c.state.checkpoint, "/tmp/state");
  EXPECT_EQ(c.logging.level, "debug");
  EXPECT_EQ(c.logging.status_period_s, 2.5);

  // Round trip of a config where (nearly) every field differs from its default.
  const std::string text = ConfigToYaml(c);
  const ServiceConfig back = ParseConfig(text, "roundtrip.yaml");
  std::string diff;
  EXPECT_TRUE(SameConfig(c, back, &diff)) << diff << "\n" << text;
}

TEST(Config, Wgs84PositionsAndRoundTrip) {
  const std::string yaml = R"(
system: {projection: wgs84, origin: {lat_deg: 40.0, lon_deg: -3.5}}
radars:
  - {id: R1, position: {lat_deg: 40.1, lon_deg: -3.9, alt_m: 700}}
  - {id: R2, position: {lat_deg: 39.9, lon_deg: -2.1, alt_m: 650.5}}
fixed_transponders:
  - {id: P1, track_id: "99", position: {lat_deg: 40.05, lon_deg: -3.0, alt_m: 600}}
estimation: {fixed_transponder_mode: distributed}
)";
  const ServiceConfig c = ParseConfig(yaml, "config.yaml");
  EXPECT_EQ(c.system.projection, Projection::kWgs84);
  EXPECT_EQ(c.pipeline.network.radars[1].lat_deg, 39.9);
  EXPECT_EQ(c.pipeline.network.radars[1].lon_deg, -2.1);
  EXPECT_EQ(c.pipeline.network.radars[1].alt_m, 650.5);
  ASSERT_EQ(c.fixed_transponder_geodetic.size(), 1u);
  EXPECT_EQ(c.fixed_transponder_geodetic[0].lat_deg, 40.05);
  EXPECT_EQ(c.fixed_transponder_geodetic[0].lon_deg, -3.0);
  EXPECT_EQ(c.pipeline.network.fixed_transponders[0].identity, "track:99");
  EXPECT_EQ(c.pipeline.network.fixed_transponders[0].height_m, 600);
  std::string diff;
  EXPECT_TRUE(SameConfig(c, ParseConfig(ConfigToYaml(c)), &diff)) << diff;
}

TEST(Config, RoundTripOfDefaultsAndAwkwardValues) {
  ServiceConfig c;
  c.pipeline.network.radars.resize(2);
  c.pipeline.network.radars[0].id = "R-1.a_b";
  c.pipeline.network.radars[1].id = "2";  // numeric-looking id stays a string
  c.pipeline.network.radars[1].x_m = 0.1 + 0.2;  // not a short decimal
  c.pipeline.network.radars[1].sigma_azimuth_rad = 0.0123456789 * kDegToRad;
  c.pipeline.network.radars[0].sigma_azimuth_rad = 1e-6;
  c.dds.plots_topic_prefix = "";
  c.state.checkpoint = "/var/lib/ssrbias/state \"x\"";
  std::string diff;
  EXPECT_TRUE(SameConfig(c, ParseConfig(ConfigToYaml(c)), &diff)) << diff << "\n" << ConfigToYaml(c);
}

TEST(Config, SameConfigNamesTheDifference) {
  ServiceConfig a = ParseConfig(kMinimal);
  ServiceConfig b = a;
  b.pipeline.estimation.gate_chi2 = 3;
  std::string diff;
  EXPECT_FALSE(SameConfig(a, b, &diff));
  EXPECT_NE(diff.find("estimation.gate_chi2"), std::string::npos) << diff;
  b = a;
  b.pipeline.network.radars[1].max_range_m = 1;
  EXPECT_FALSE(SameConfig(a, b, &diff));
  EXPECT_NE(diff.find("radars[1].max_range_m"), std::string::npos) << diff;
}

// The one key table drives writing and comparison: every key the writer
// emits is one the parser knows (the round trip), and a change to any field
// is named by SameConfig with its key.
TEST(Config, SameConfigNamesEveryKeyOfTheTable) {
  const ServiceConfig base = ParseConfig(kMinimal);
  struct Change {
    const char* key;
    std::function<void(ServiceConfig&)> apply;
  };
  const Change changes[] = {
      {"system.projection", [](auto& c) { c.system.projection = Projection::kWgs84; }},
      {"system.origin", [](auto& c) {
         c.system.origin_given = true;
         c.system.origin_lon_deg = 2.0;
       }},
      {"system.default_height_m", [](auto& c) { c.system.default_height_m = 1.0; }},
      {"radars (count)", [](auto& c) { c.pipeline.network.radars.pop_back(); }},
      {"radars[0].id", [](auto& c) { c.pipeline.network.radars[0].id = std::string("X"); }},
      {"radars[0].sac", [](auto& c) { c.pipeline.network.radars[0].sac = 3; }},
      {"radars[1].position", [](auto& c) { c.pipeline.network.radars[1].y_m = 1.0; }},
      {"radars[1].sigma_azimuth_deg", [](auto& c) { c.pipeline.network.radars[1].sigma_azimuth_rad *= 2; }},
      {"radars[0].scan_period_s", [](auto& c) { c.pipeline.network.radars[0].scan_period_s = 5; }},
      {"estimation.block_period_s", [](auto& c) { c.pipeline.estimation.block_period_s = 30; }},
      {"estimation.estimator", [](auto& c) { c.pipeline.estimation.estimator = Estimator::kEkf; }},
      {"estimation.coupling", [](auto& c) { c.pipeline.estimation.coupling = Coupling::kPair; }},
      {"estimation.own_kinematics", [](auto& c) { c.pipeline.estimation.own_kinematics = OwnKinematics::kCv; }},
      {"estimation.manoeuvre_exclusion", [](auto& c) { c.pipeline.estimation.manoeuvre_exclusion = false; }},
      {"estimation.transponder_nuisance", [](auto& c) { c.pipeline.estimation.transponder_nuisance = false; }},
      {"estimation.time_bias", [](auto& c) { c.pipeline.estimation.time_bias = true; }},
      {"estimation.time_bias_prior_sigma_s", [](auto& c) { c.pipeline.estimation.time_bias_prior_sigma_s = 0.02; }},
      {"estimation.bootstrap_iterations", [](auto& c) { c.pipeline.estimation.bootstrap_iterations = 1; }},
      {"estimation.clock_window_s", [](auto& c) { c.pipeline.estimation.clock_window_s = 60; }},
      {"estimation.late_tolerance_s", [](auto& c) { c.pipeline.estimation.late_tolerance_s = 2; }},
      {"estimation.fixed_transponder_mode",
       [](auto& c) { c.pipeline.estimation.fixed_transponder_mode = FixedTransponderMode::kDistributed; }},
      {"transponder.apply_below_sigma_m", [](auto& c) { c.pipeline.transponder.apply_below_sigma_m = 5; }},
      {"dds.domain_id", [](auto& c) { c.dds.domain_id = 9; }},
      {"dds.profiles_file", [](auto& c) { c.dds.profiles_file = std::string("x.xml"); }},
      {"dds.mode", [](auto& c) { c.dds.mode = DaemonMode::kReplay; }},
      {"dds.ownership_strength", [](auto& c) { c.dds.ownership_strength = 3; }},
      {"dds.liveliness_lease_s", [](auto& c) { c.dds.liveliness_lease_s = 1.0; }},
      {"dds.input_queue_capacity", [](auto& c) { c.dds.input_queue_capacity = 64; }},
      {"dds.shed_backlog_s", [](auto& c) { c.dds.shed_backlog_s = 1.0; }},
      {"dds.plots_topic_prefix", [](auto& c) { c.dds.plots_topic_prefix.clear(); }},
      {"dds.security", [](auto& c) {
         c.dds.security.enabled = true;
         c.dds.security.identity_ca = c.dds.security.certificate = c.dds.security.private_key = "f";
         c.dds.security.permissions_ca = c.dds.security.governance = c.dds.security.permissions = "f";
       }},
      {"state.checkpoint", [](auto& c) { c.state.checkpoint = std::string("/tmp/s"); }},
      {"logging.level", [](auto& c) { c.logging.level = std::string("warn"); }},
      {"logging.status_period_s", [](auto& c) { c.logging.status_period_s = 1; }},
  };
  for (const Change& change : changes) {
    ServiceConfig changed = base;
    change.apply(changed);
    std::string diff;
    EXPECT_FALSE(SameConfig(base, changed, &diff)) << change.key;
    EXPECT_EQ(diff.rfind(change.key, 0), 0u) << "expected " << change.key << ", got " << diff;
  }
}

TEST(Config, WrittenKeysAreTheParsedOnes) {
  // Every "key:" line of the written file parses: a key the writer emits but
  // the parser did not know would be refused as unknown here.
  ServiceConfig c = ParseConfig(kMinimal);
  c.pipeline.network.radars[0].sac = 1;
  c.pipeline.network.radars[0].sic = 2;
  c.state.checkpoint = "/var/lib/ssrbias/state";
  c.dds.profiles_file = "p.xml";
  c.system.origin_given = true;  // written only when given
  const std::string text = ConfigToYaml(c);
  for (const char* key : {"block_period_s:", "fixed_transponder_range_gain_sigma:", "apply_below_sigma_m:",
                          "bias_topic_prefix:", "checkpoint:", "status_period_s:", "sac: 1", "sic: 2",
                          "origin: {lat_deg: 40, lon_deg: -3.5}", "position: {x_m: 150000, y_m: 0}"}) {
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  }
  std::string diff;
  EXPECT_TRUE(SameConfig(c, ParseConfig(text), &diff)) << diff << "\n" << text;
}

TEST(Config, SecurityBlockParsesResolvesAndRoundTrips) {
  const ServiceConfig none = ParseConfig(kMinimal);
  EXPECT_FALSE(none.dds.security.enabled);  // absent: no DDS Security
  const ServiceConfig c = ParseConfig(
      std::string(kMinimal) +
          "dds:\n  security:\n    identity_ca: pki/ca.pem\n    certificate: pki/ssrbiasd.pem\n"
          "    private_key: /abs/ssrbiasd.key\n    permissions_ca: pki/ca.pem\n    governance: pki/governance.p7s\n"
          "    permissions: pki/ssrbiasd.permissions.p7s\n",
      "/etc/ssrbias/ssrbiasd.yaml");
  ASSERT_TRUE(c.dds.security.enabled);
  EXPECT_EQ(c.dds.security.certificate, "pki/ssrbiasd.pem");
  const DdsSecurityConfig r = ResolveSecurityFiles(c);
  EXPECT_EQ(r.identity_ca, "/etc/ssrbias/pki/ca.pem");
  EXPECT_EQ(r.certificate, "/etc/ssrbias/pki/ssrbiasd.pem");
  EXPECT_EQ(r.private_key, "/abs/ssrbiasd.key");  // absolute: as written
  EXPECT_EQ(r.permissions, "/etc/ssrbias/pki/ssrbiasd.permissions.p7s");
  std::string diff;
  const ServiceConfig back = ParseConfig(ConfigToYaml(c), "/etc/ssrbias/ssrbiasd.yaml");
  EXPECT_TRUE(SameConfig(c, back, &diff)) << diff << "\n" << ConfigToYaml(c);
  EXPECT_TRUE(back.dds.security.enabled);
  EXPECT_EQ(back.dds.security.governance, "pki/governance.p7s");
}

TEST(Config, EmptySectionsMeanDefaults) {
  EXPECT_EQ(Error(WithSection("estimation:\ntransponder:\ndds:\nstate:\nlogging:\n")), "");
  EXPECT_EQ(Error(WithSection("state: {checkpoint: }\n")), "");
}

TEST(Config, BooleansInYamlSpellings) {
  EXPECT_FALSE(ParseConfig(WithSection("transponder: {enabled: no}\n")).pipeline.transponder.enabled);
  EXPECT_TRUE(ParseConfig(WithSection("transponder: {enabled: On}\n")).pipeline.transponder.enabled);
}

// ---- rejections: each one, with the exact wording users see ----------------

struct Rejection {
  const char* name;
  std::string yaml;
  std::string message;  // expected substring
};

class ConfigRejects : public ::testing::TestWithParam<Rejection> {};

TEST_P(ConfigRejects, OneLineNamingKeyValueAndRule) {
  const Rejection& r = GetParam();
  const std::string e = Error(r.yaml);
  ASSERT_FALSE(e.empty()) << "accepted:\n" << r.yaml;
  EXPECT_NE(e.find(r.message), std::string::npos) << "message: " << e << "\nexpected: " << r.message;
  EXPECT_EQ(e.rfind("config.yaml", 0), 0u) << e;   // starts with the file
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  // No control byte, no ESC, no non-ASCII byte: user text arrives escaped.
  for (const char ch : e) {
    const auto c = static_cast<unsigned char>(ch);
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << static_cast<int>(c) << " in: " << e;
  }
}

const Rejection kRejections[] = {
    // The example in the brief, verbatim.
    {"negative_block_period", WithSection("estimation:\n  block_period_s: -5\n"),
     "config.yaml: estimation.block_period_s = -5: must be in [1, 86400]"},
    {"unknown_key", WithSection("estimation:\n  blok_period_s: 60\n"),
     "config.yaml: estimation.blok_period_s: unknown key (did you mean estimation.block_period_s?)"},
    {"unknown_top_key", WithSection("estimaton: {}\n"), "config.yaml: estimaton: unknown key (did you mean estimation?)"},
    {"unknown_radar_key", WithRadar1("    sigma_rang_m: 3\n"), "radars[0].sigma_rang_m: unknown key"},
    {"unknown_key_far_from_any", WithSection("logging: {colour: red}\n"), "logging.colour: unknown key"},
    {"duplicate_key", WithSection("estimation:\n  scheme: 4\n  scheme: 4\n"), "estimation.scheme: duplicate key"},
    {"syntax_error", "radars: [\n  - id: R1\n", "config.yaml:"},
    {"syntax_error_has_line", "radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0\n", "YAML syntax error"},
    {"tab_indentation", "radars:\n\t- id: R1\n", "YAML syntax error"},
    {"top_level_not_map", "- 1\n- 2\n", "(top level) = (a list): must be a mapping"},
    {"section_not_map", WithSection("estimation: 5\n"), "estimation = 5: must be a mapping"},
    {"missing_radars", "system: {projection: flat}\n", "config.yaml: radars: required"},
    {"empty_file", "", "radars: required"},
    {"radars_not_list", "radars: {id: R1}\n", "radars = (a mapping): must be a list of radars"},
    {"radars_empty", "radars: []\n", "radars = (a list): must list at least one radar"},
    {"radar_not_map", "radars: [R1]\n", "radars[0] = R1: must be a mapping"},
    {"radar_without_id", "radars:\n  - position: {x_m: 0, y_m: 0}\n", "radars[0].id: required"},
    {"radar_bad_id", "radars:\n  - id: \"R 1\"\n    position: {x_m: 0, y_m: 0}\n",
     "radars[0].id = R 1: must be 1 to 64 characters of A-Z a-z 0-9 _ - ."},
    {"radar_id_with_comma", "radars:\n  - id: \"R1,R2\"\n    position: {x_m: 0, y_m: 0}\n", "radars[0].id = R1,R2: must be"},
    {"duplicate_radar_id", "radars:\n  - {id: R1, position: {x_m: 0, y_m: 0}}\n  - {id: R1, position: {x_m: 1, y_m: 0}}\n",
     "radars[1].id = R1: duplicate radar id (also radars[0])"},
    {"missing_position_flat", "radars:\n  - id: R1\n", "radars[0].position: required ({x_m, y_m} with system.projection flat)"},
    {"missing_position_wgs84", "system: {projection: wgs84}\nradars:\n  - id: R1\n",
     "radars[0].position: required ({lat_deg, lon_deg, alt_m} with system.projection wgs84)"},
    {"flat_position_missing_y", "radars:\n  - {id: R1, position: {x_m: 0}}\n", "radars[0].position.y_m: required with system.projection flat"},
    {"flat_position_given_latlon", "radars:\n  - {id: R1, position: {lat_deg: 40, lon_deg: -3, alt_m: 0}}\n",
     "radars[0].position.lat_deg: not valid with system.projection flat (expects x_m, y_m)"},
    {"wgs84_position_given_xy", "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {x_m: 0, y_m: 0}}\n",
     "radars[0].position.x_m: not valid with system.projection wgs84"},
    {"wgs84_missing_alt", "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {lat_deg: 40, lon_deg: -3}}\n",
     "radars[0].position.alt_m: required with system.projection wgs84"},
    {"wgs84_lat_out_of_range", "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {lat_deg: 91, lon_deg: -3, alt_m: 0}}\n",
     "radars[0].position.lat_deg = 91: must be in [-90, 90]"},
    {"wgs84_lon_out_of_range", "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {lat_deg: 40, lon_deg: 181, alt_m: 0}}\n",
     "radars[0].position.lon_deg = 181: must be in [-180, 180]"},
    {"position_not_number", WithRadar1("").replace(WithRadar1("").find("x_m: 0"), 6, "x_m: east"),
     "radars[0].position.x_m = east: must be a number"},
    {"position_not_map", "radars:\n  - {id: R1, position: [0, 0]}\n", "radars[0].position = (a list): must be a mapping"},
    {"zero_sigma_range", WithRadar1("    sigma_range_m: 0\n"), "radars[0].sigma_range_m = 0: must be in [0.1, 10000]"},
    {"negative_sigma_azimuth", WithRadar1("    sigma_azimuth_deg: -0.05\n"), "radars[0].sigma_azimuth_deg = -0.05: must be in [1e-05, 10]"},
    {"zero_max_range", WithRadar1("    max_range_m: 0\n"), "radars[0].max_range_m = 0: must be in [1000, 1000000]"},
    {"negative_scan_period", WithRadar1("    scan_period_s: -4\n"), "radars[0].scan_period_s = -4: must be in [0.5, 60]"},
    {"sigma_not_number", WithRadar1("    sigma_range_m: thirty\n"), "radars[0].sigma_range_m = thirty: must be a number"},
    {"sigma_is_list", WithRadar1("    sigma_range_m: [30]\n"), "radars[0].sigma_range_m = (a list): must be a number"},
    {"sigma_empty", WithRadar1("    sigma_range_m:\n"), "radars[0].sigma_range_m = (empty): must be a number"},
    {"sigma_infinite", WithRadar1("    sigma_range_m: 1e999\n"), "radars[0].sigma_range_m = 1e999: must be a finite number"},
    {"sigma_nan", WithRadar1("    sigma_range_m: nan\n"), "radars[0].sigma_range_m = nan: must be a finite number"},
    {"sac_too_big", WithRadar1("    sac: 256\n    sic: 1\n"), "radars[0].sac = 256: must be in [0, 255]"},
    {"sic_negative", WithRadar1("    sac: 1\n    sic: -1\n"), "radars[0].sic = -1: must be in [0, 255]"},
    {"sac_not_integer", WithRadar1("    sac: 2.5\n    sic: 1\n"), "radars[0].sac = 2.5: must be an integer"},
    {"sac_without_sic", WithRadar1("    sac: 25\n"), "radars[0].sic: required when sac is given"},
    {"duplicate_data_source",
     "radars:\n  - {id: R1, sac: 1, sic: 2, position: {x_m: 0, y_m: 0}}\n  - {id: R2, sac: 1, sic: 2, position: {x_m: 1, y_m: 0}}\n",
     "radars[1].sac/sic = 1/2: duplicate ASTERIX data source (also radars[0])"},
    {"bad_projection", WithSection("system: {projection: utm}\n"), "system.projection = utm: must be one of flat|wgs84"},
    {"origin_lat", WithSection("system: {origin: {lat_deg: -100, lon_deg: 0}}\n"), "system.origin.lat_deg = -100: must be in [-90, 90]"},
    {"origin_lon", WithSection("system: {origin: {lat_deg: 0, lon_deg: 200}}\n"), "system.origin.lon_deg = 200: must be in [-180, 180]"},
    {"default_height", WithSection("system: {default_height_m: 1e6}\n"), "system.default_height_m = 1e6: must be in [-1000, 100000]"},
    {"bad_estimator", WithSection("estimation: {estimator: kalman}\n"), "estimation.estimator = kalman: must be one of lse|mse|ekf"},
    {"estimator_wrong_case", WithSection("estimation: {estimator: MSE}\n"), "estimation.estimator = MSE: must be one of lse|mse|ekf"},
    {"scheme_zero", WithSection("estimation: {scheme: 0}\n"), "estimation.scheme = 0: must be in [1, 4]"},
    {"scheme_five", WithSection("estimation: {scheme: 5}\n"), "estimation.scheme = 5: must be in [1, 4]"},
    {"scheme_not_integer", WithSection("estimation: {scheme: four}\n"), "estimation.scheme = four: must be an integer"},
    {"bad_combination", WithSection("estimation: {combination: median}\n"), "estimation.combination = median: must be one of mean|bayes"},
    {"bad_pairs", WithSection("estimation: {pairs: some}\n"), "estimation.pairs = some: must be one of all|disjoint|adjacent"},
    {"negative_pair_gap", WithSection("estimation: {pair_max_gap_s: -1}\n"), "estimation.pair_max_gap_s = -1: must be in [0, 600]"},
    {"negative_manoeuvre_sigma", WithSection("estimation: {manoeuvre_sigma_mps2: -0.5}\n"), "estimation.manoeuvre_sigma_mps2 = -0.5: must be in [0, 100]"},
    {"bad_coupling", WithSection("estimation: {coupling: tight}\n"), "estimation.coupling = tight: must be one of auto|network|pair"},
    {"bad_own_kinematics", WithSection("estimation: {own_kinematics: kalman}\n"), "estimation.own_kinematics = kalman: must be one of imm|cv"},
    {"bad_manoeuvre_exclusion", WithSection("estimation: {manoeuvre_exclusion: 3}\n"), "estimation.manoeuvre_exclusion = 3: must be true or false"},
    {"bootstrap_too_many", WithSection("estimation: {bootstrap_iterations: 51}\n"), "estimation.bootstrap_iterations = 51: must be in [0, 50]"},
    {"bad_fixed_mode", WithSection("estimation: {fixed_transponder_mode: central}\n"),
     "estimation.fixed_transponder_mode = central: must be one of centralised|distributed"},
    {"zero_fixed_gain_sigma", WithSection("estimation: {fixed_transponder_range_gain_sigma: 0}\n"),
     "estimation.fixed_transponder_range_gain_sigma = 0: must be in [1e-09, 0.1]"},
    {"fixed_not_list", WithSection("fixed_transponders: {id: P}\n"), "fixed_transponders = (a mapping): must be a list"},
    {"fixed_without_id", WithSection("fixed_transponders:\n  - {mode_3a: \"7776\", position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[0].id: required"},
    {"fixed_without_identity", WithSection("fixed_transponders:\n  - {id: P, position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[0]: needs the identity of its plots: one of track_id, mode_s, mode_3a"},
    {"fixed_two_identities", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", mode_s: 3C0F01, position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[0].mode_s: give one of track_id, mode_s, mode_3a (also mode_3a)"},
    {"fixed_bad_mode_s", WithSection("fixed_transponders:\n  - {id: P, mode_s: 3C0F0, position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[0].mode_s = 3C0F0: must be 6 hex digits"},
    {"fixed_bad_mode_3a", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7778\", position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[0].mode_3a = 7778: must be 4 octal digits"},
    {"fixed_without_position", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\"}\n"),
     "fixed_transponders[0].position: required"},
    {"fixed_missing_y", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0}}\n"),
     "fixed_transponders[0].position.y_m: required with system.projection flat"},
    {"fixed_wgs84_missing_lat",
     "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {lat_deg: 40, lon_deg: -3, alt_m: 0}}\n"
     "fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {lon_deg: -3}}\n",
     "fixed_transponders[0].position.lat_deg: required with system.projection wgs84"},
    {"fixed_duplicate_id",
     WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0, y_m: 0}}\n"
                 "  - {id: P, mode_3a: \"7775\", position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[1].id = P: duplicate fixed transponder id (also fixed_transponders[0])"},
    {"fixed_duplicate_identity",
     WithSection("fixed_transponders:\n  - {id: P, mode_s: 3c0f01, position: {x_m: 0, y_m: 0}}\n"
                 "  - {id: Q, mode_s: 3C0F01, position: {x_m: 0, y_m: 0}}\n"),
     "fixed_transponders[1].mode_s = 3C0F01: duplicate fixed transponder identity (also fixed_transponders[0])"},
    {"fixed_zero_sigma_delay", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0, y_m: 0}, sigma_delay_m: 0}\n"),
     "fixed_transponders[0].sigma_delay_m = 0: must be in [0.001, 10000]"},
    {"fixed_negative_sigma_position", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0, y_m: 0}, sigma_position_m: -1}\n"),
     "fixed_transponders[0].sigma_position_m = -1: must be in [0, 10000]"},
    {"fixed_unknown_key", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0, y_m: 0}, delay: 3}\n"),
     "fixed_transponders[0].delay: unknown key (did you mean fixed_transponders[0].delay_m?)"},
    {"zero_gate", WithSection("estimation: {gate_chi2: 0}\n"), "estimation.gate_chi2 = 0: must be in [1, 10000]"},
    {"negative_plot_check", WithSection("estimation: {plot_check_chi2: -1}\n"), "estimation.plot_check_chi2 = -1: must be in [0, 1000000]"},
    {"negative_plot_floor", WithSection("estimation: {plot_check_floor_m: -5}\n"), "estimation.plot_check_floor_m = -5: must be in [0, 100000]"},
    {"one_plot_not_bool", WithSection("estimation: {one_plot_per_scan: sometimes}\n"), "estimation.one_plot_per_scan = sometimes: must be true or false"},
    {"identity_check_not_bool", WithSection("estimation: {identity_check: maybe}\n"), "estimation.identity_check = maybe: must be true or false"},
    {"identity_window_short", WithSection("estimation: {identity_window_s: 0.5}\n"), "estimation.identity_window_s = 0.5: must be in [1, 86400]"},
    {"robust_loss_unknown", WithSection("estimation: {robust_loss: tukey}\n"), "estimation.robust_loss = tukey: must be one of none|huber"},
    {"huber_k_small", WithSection("estimation: {huber_k: 0.1}\n"), "estimation.huber_k = 0.1: must be in [0.5, 100]"},
    {"jump_detection_not_bool", WithSection("estimation: {jump_detection: 2}\n"), "estimation.jump_detection = 2: must be true or false"},
    {"jump_threshold_zero", WithSection("estimation: {jump_threshold: 0}\n"), "estimation.jump_threshold = 0: must be in [1, 1000000]"},
    {"jump_inflation_below_one", WithSection("estimation: {jump_inflation: 0.5}\n"), "estimation.jump_inflation = 0.5: must be in [1, 1000000]"},
    {"jump_sized_not_bool", WithSection("estimation: {jump_sized: 3}\n"), "estimation.jump_sized = 3: must be true or false"},
    {"consistency_blocks_zero", WithSection("estimation: {consistency_blocks: 0}\n"), "estimation.consistency_blocks = 0: must be in [1, 1000]"},
    {"adsb_min_nacp_zero", WithSection("adsb: {min_nacp: 0}\n"), "adsb.min_nacp = 0: must be in [1, 11]"},
    {"adsb_min_nic_high", WithSection("adsb: {min_nic: 12}\n"), "adsb.min_nic = 12: must be in [0, 11]"},
    {"adsb_assumed_nacp_low", WithSection("adsb: {assumed_nacp: -2}\n"), "adsb.assumed_nacp = -2: must be in [-1, 11]"},
    {"adsb_max_gap_zero", WithSection("adsb: {max_gap_s: 0}\n"), "adsb.max_gap_s = 0: must be in [0.1, 60]"},
    {"adsb_bad_chi2_low", WithSection("adsb: {bad_chi2_per_dof: 0.5}\n"), "adsb.bad_chi2_per_dof = 0.5: must be in [1, 1000000]"},
    {"adsb_bad_min_plots_one", WithSection("adsb: {bad_min_plots: 1}\n"), "adsb.bad_min_plots = 1: must be in [2, 1000000]"},
    {"adsb_bad_delay_low", WithSection("adsb: {bad_delay_sigmas: 0}\n"), "adsb.bad_delay_sigmas = 0: must be in [1, 1000000]"},
    {"adsb_enabled_not_bool", WithSection("adsb: {enabled: perhaps}\n"), "adsb.enabled = perhaps: must be true or false"},
    {"adsb_in_filter_not_bool", WithSection("adsb: {in_filter: perhaps}\n"), "adsb.in_filter = perhaps: must be true or false"},
    {"adsb_window_short", WithSection("adsb: {judge_window_s: 10}\n"), "adsb.judge_window_s = 10: must be in [60, 100000000]"},
    {"adsb_unknown_key", WithSection("adsb: {min_nacq: 7}\n"), "adsb.min_nacq: unknown key (did you mean adsb.min_nacp?)"},
    {"zero_min_pairs", WithSection("estimation: {min_pairs_per_block: 0}\n"), "estimation.min_pairs_per_block = 0: must be in [1, 1000000000]"},
    {"condition_number_one", WithSection("estimation: {max_condition_number: 1}\n"), "estimation.max_condition_number = 1: must be in (1, 1e+15]"},
    {"negative_velocity_sigma", WithSection("estimation: {track_velocity_sigma_mps: -2}\n"), "estimation.track_velocity_sigma_mps = -2: must be in [0, 100]"},
    {"nuisance_not_bool", WithSection("estimation: {transponder_nuisance: maybe}\n"), "estimation.transponder_nuisance = maybe: must be true or false"},
    {"time_bias_not_bool", WithSection("estimation: {time_bias: 2}\n"), "estimation.time_bias = 2: must be true or false"},
    {"time_bias_prior_zero", WithSection("estimation: {time_bias_prior_sigma_s: 0}\n"), "estimation.time_bias_prior_sigma_s = 0: must be in [0.001, 10]"},
    {"time_bias_prior_large", WithSection("estimation: {time_bias_prior_sigma_s: 11}\n"), "estimation.time_bias_prior_sigma_s = 11: must be in [0.001, 10]"},
    {"time_bias_pair_coupling", WithSection("estimation: {time_bias: true, coupling: pair}\n"), "estimation.time_bias = true: needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all)"},
    {"time_bias_scheme3", WithSection("estimation: {time_bias: true, scheme: 3}\n"), "estimation.time_bias = true: needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all)"},
    {"zero_transponder_prior", WithSection("estimation: {transponder_prior_sigma_m: 0}\n"), "estimation.transponder_prior_sigma_m = 0: must be in [0.001, 10000]"},
    {"zero_prior_range_bias", WithSection("estimation: {prior_sigma_range_bias_m: 0}\n"), "estimation.prior_sigma_range_bias_m = 0: must be in [0.001, 100000]"},
    {"zero_prior_gain", WithSection("estimation: {prior_sigma_range_gain: 0}\n"), "estimation.prior_sigma_range_gain = 0: must be in [1e-09, 0.1]"},
    {"zero_prior_azimuth", WithSection("estimation: {prior_sigma_azimuth_deg: -1}\n"), "estimation.prior_sigma_azimuth_deg = -1: must be in [1e-06, 10]"},
    {"negative_process_noise_r", WithSection("estimation: {process_noise_range_bias_m: -1}\n"), "estimation.process_noise_range_bias_m = -1: must be in [0, 100]"},
    {"negative_process_noise_k", WithSection("estimation: {process_noise_range_gain: -1}\n"), "estimation.process_noise_range_gain = -1: must be in [0, 0.01]"},
    {"negative_process_noise_a", WithSection("estimation: {process_noise_azimuth_deg: -1}\n"), "estimation.process_noise_azimuth_deg = -1: must be in [0, 1]"},
    {"negative_plant_noise_r", WithSection("estimation: {ekf_plant_noise_range_bias_m: -1}\n"), "estimation.ekf_plant_noise_range_bias_m = -1: must be in [0, 100]"},
    {"negative_plant_noise_k", WithSection("estimation: {ekf_plant_noise_range_gain: -1}\n"), "estimation.ekf_plant_noise_range_gain = -1: must be in [0, 0.01]"},
    {"negative_plant_noise_a", WithSection("estimation: {ekf_plant_noise_azimuth_deg: -1}\n"), "estimation.ekf_plant_noise_azimuth_deg = -1: must be in [0, 1]"},
    {"zero_aircraft_timeout", WithSection("estimation: {aircraft_timeout_s: 0}\n"), "estimation.aircraft_timeout_s = 0: must be in [1, 86400]"},
    {"zero_stale_blocks", WithSection("estimation: {stale_after_blocks: 0}\n"), "estimation.stale_after_blocks = 0: must be in [1, 1000000000]"},
    {"transponder_enabled_not_bool", WithSection("transponder: {enabled: 2}\n"), "transponder.enabled = 2: must be true or false"},
    {"transponder_prior", WithSection("transponder: {prior_sigma_m: 0}\n"), "transponder.prior_sigma_m = 0: must be in [0.001, 10000]"},
    {"transponder_apply_below", WithSection("transponder: {apply_below_sigma_m: -1}\n"), "transponder.apply_below_sigma_m = -1: must be in (0, 1000000000]"},
    {"domain_id_range", WithSection("dds: {domain_id: 233}\n"), "dds.domain_id = 233: must be in [0, 232]"},
    {"domain_id_not_integer", WithSection("dds: {domain_id: zero}\n"), "dds.domain_id = zero: must be an integer"},
    {"mode_unknown", WithSection("dds: {mode: test}\n"), "dds.mode = test: must be one of live|replay"},
    {"ownership_negative", WithSection("dds: {ownership_strength: -1}\n"), "dds.ownership_strength = -1: must be in [0, 1000000000]"},
    {"lease_too_short", WithSection("dds: {liveliness_lease_s: 0.001}\n"), "dds.liveliness_lease_s = 0.001: must be in [0.05, 3600]"},
    {"queue_too_small", WithSection("dds: {input_queue_capacity: 4}\n"), "dds.input_queue_capacity = 4: must be in [16, 16777216]"},
    {"shed_zero", WithSection("dds: {shed_backlog_s: 0}\n"), "dds.shed_backlog_s = 0: must be in [0.001, 3600]"},
    {"empty_profiles_file", WithSection("dds: {profiles_file: \"\"}\n"), "dds.profiles_file = \"\": must not be empty"},
    // dds.security: all six files or none.
    {"security_not_map", WithSection("dds: {security: pki}\n"),
     "dds.security = pki: must be a mapping of identity_ca, certificate, private_key, permissions_ca, governance, permissions"},
    {"security_empty", WithSection("dds: {security: }\n"),
     "dds.security = (empty): must be a mapping of identity_ca, certificate, private_key, permissions_ca, governance, permissions"},
    {"security_missing_permissions", WithSection("dds:\n  security: {identity_ca: ca.pem, certificate: c.pem, private_key: c.key, permissions_ca: ca.pem, governance: g.p7s}\n"),
     "dds.security.permissions: required when dds.security is given"},
    {"security_unknown_key", WithSection("dds:\n  security: {identity_ca: ca.pem, certificate: c.pem, private_key: c.key, permissions_ca: ca.pem, governance: g.p7s, permission: p.p7s}\n"),
     "dds.security.permission: unknown key (did you mean dds.security.permissions?)"},
    {"security_empty_path", WithSection("dds:\n  security: {identity_ca: ca.pem, certificate: c.pem, private_key: c.key, permissions_ca: ca.pem, governance: g.p7s, permissions: \"\"}\n"), "dds.security.permissions = \"\": must not be empty"},
    {"security_path_list", WithSection("dds:\n  security: {identity_ca: ca.pem, certificate: c.pem, private_key: c.key, permissions_ca: ca.pem, governance: g.p7s, permissions: [a]}\n"), "dds.security.permissions = (a list): must be a string"},
    {"profiles_file_null", WithSection("dds: {profiles_file: }\n"), "dds.profiles_file = (empty): must be a string"},
    {"tracks_topic_list", WithSection("dds: {tracks_topic: [a]}\n"), "dds.tracks_topic = (a list): must be a string"},
    {"adsb_topic_empty", WithSection("dds: {adsb_topic: \"\"}\n"), "dds.adsb_topic = \"\": must not be empty"},
    {"checkpoint_map", WithSection("state: {checkpoint: {a: 1}}\n"), "state.checkpoint = (a mapping): must be a string"},
    {"bad_log_level", WithSection("logging: {level: verbose}\n"), "logging.level = verbose: must be one of trace|debug|info|warn|error|critical|off"},
    // Nonsense that used to be accepted (exit 0, no estimate or silent overflow).
    {"block_period_milli", WithSection("estimation: {block_period_s: 1e-3}\n"),
     "config.yaml: estimation.block_period_s = 0.001: must be in [1, 86400]"},
    {"block_period_denormal", WithSection("estimation: {block_period_s: 1e-300}\n"),
     "estimation.block_period_s = 1e-300: must be in [1, 86400]"},
    {"block_period_two_days", WithSection("estimation: {block_period_s: 172800}\n"),
     "estimation.block_period_s = 172800: must be in [1, 86400]"},
    {"process_noise_huge", WithSection("estimation: {process_noise_range_bias_m: 1e300}\n"),
     "estimation.process_noise_range_bias_m = 1e+300: must be in [0, 100]"},
    {"plant_noise_huge", WithSection("estimation: {ekf_plant_noise_azimuth_deg: 1e200}\n"),
     "estimation.ekf_plant_noise_azimuth_deg = 1e+200: must be in [0, 1]"},
    {"gate_denormal", WithSection("estimation: {gate_chi2: 1e-300}\n"), "estimation.gate_chi2 = 1e-300: must be in [1, 10000]"},
    {"gate_huge", WithSection("estimation: {gate_chi2: 1e9}\n"), "estimation.gate_chi2 = 1000000000: must be in [1, 10000]"},
    {"condition_number_huge", WithSection("estimation: {max_condition_number: 1e300}\n"),
     "estimation.max_condition_number = 1e+300: must be in (1, 1e+15]"},
    {"timeout_huge", WithSection("estimation: {aircraft_timeout_s: 1e300}\n"),
     "estimation.aircraft_timeout_s = 1e+300: must be in [1, 86400]"},
    {"prior_gain_huge", WithSection("estimation: {prior_sigma_range_gain: 1e10}\n"),
     "estimation.prior_sigma_range_gain = 1e+10: must be in [1e-09, 0.1]"},
    {"scan_period_tiny", WithRadar1("    scan_period_s: 1e-300\n"), "radars[0].scan_period_s = 1e-300: must be in [0.5, 60]"},
    {"scan_period_hour", WithRadar1("    scan_period_s: 3600\n"), "radars[0].scan_period_s = 3600: must be in [0.5, 60]"},
    {"sigma_range_huge", WithRadar1("    sigma_range_m: 1e300\n"), "radars[0].sigma_range_m = 1e+300: must be in [0.1, 10000]"},
    {"sigma_azimuth_huge", WithRadar1("    sigma_azimuth_deg: 90\n"), "radars[0].sigma_azimuth_deg = 90: must be in [1e-05, 10]"},
    {"max_range_huge", WithRadar1("    max_range_m: 1e9\n"), "radars[0].max_range_m = 1000000000: must be in [1000, 1000000]"},
    {"position_huge", WithRadar1("").replace(WithRadar1("").find("x_m: 0"), 6, "x_m: 1e300"),
     "radars[0].position.x_m = 1e+300: must be in [-10000000, 10000000]"},
    {"fixed_delay_huge", WithSection("fixed_transponders:\n  - {id: P, mode_3a: \"7776\", position: {x_m: 0, y_m: 0}, delay_m: 1e300}\n"),
     "fixed_transponders[0].delay_m = 1e+300: must be in [-10000, 10000]"},
    {"transponder_prior_huge", WithSection("transponder: {prior_sigma_m: 1e300}\n"),
     "transponder.prior_sigma_m = 1e+300: must be in [0.001, 10000]"},
    {"clock_window_short", WithSection("estimation: {clock_window_s: 5}\n"), "estimation.clock_window_s = 5: must be in [10, 86400]"},
    {"late_tolerance_over_window", WithSection("estimation: {clock_window_s: 20, late_tolerance_s: 30}\n"),
     "config.yaml: estimation.late_tolerance_s = 30: must be in [0, clock_window_s]"},  // the core's cross-field rule
    {"status_period_tiny", WithSection("logging: {status_period_s: 1e-9}\n"), "logging.status_period_s = 1e-9: must be in [0.1, 86400]"},
    // User text in a message is escaped (a key, a value, a radar id).
    {"escaped_key", WithSection("estimation:\n  \"blo\\x1b[31mk\": 1\n"), "estimation.blo\\x1b[31mk: unknown key"},
    {"escaped_key_newline", WithSection("logging:\n  \"a\\nb\": 1\n"), "logging.a\\nb: unknown key"},
    {"escaped_radar_id", "radars:\n  - id: \"R\\n1\"\n    position: {x_m: 0, y_m: 0}\n",
     "radars[0].id = \"R\\n1\": must be 1 to 64 characters"},
    {"escaped_value_esc", WithSection("estimation: {estimator: \"\\e[2Jmse\"}\n"),
     "estimation.estimator = \"\\x1b[2Jmse\": must be one of lse|mse|ekf"},
    {"escaped_value_utf8_c1", WithSection("logging: {level: \"\\u009b31m\"}\n"),
     "logging.level = \"\\xc2\\x9b31m\": must be one of"},
    {"escaped_backslash", WithSection("estimation: {pairs: \"a\\\\b\"}\n"), "estimation.pairs = \"a\\\\b\": must be one of"},
    {"zero_status_period", WithSection("logging: {status_period_s: 0}\n"), "logging.status_period_s = 0: must be in [0.1, 86400]"},
};

INSTANTIATE_TEST_SUITE_P(Every, ConfigRejects, ::testing::ValuesIn(kRejections),
                         [](const ::testing::TestParamInfo<Rejection>& p) { return p.param.name; });

// A field added to the core's options needs its row in the section's key
// table (src/io/config.cpp: parse, write and compare in one) and a line in
// ReadsEveryKey.
// This catches the addition; update the expected sizes with the config code.
TEST(Config, EveryCoreOptionHasAConfigKey) {
  EXPECT_EQ(sizeof(EstimationOptions), 320u) << "EstimationOptions changed: update src/io/config.cpp";
  EXPECT_EQ(sizeof(TransponderOptions), 24u) << "TransponderOptions changed: update src/io/config.cpp";
  EXPECT_EQ(sizeof(RadarSite), 112u) << "RadarSite changed: update src/io/config.cpp";
  EXPECT_EQ(sizeof(NetworkOptions), 48u) << "NetworkOptions changed: update src/io/config.cpp";
  EXPECT_EQ(sizeof(FixedTransponderSite), 112u) << "FixedTransponderSite changed: update src/io/config.cpp";
}

// Rules the core owns (PipelineOptions::Validate) come back as a ConfigError too.
TEST(Config, CoreValidationBecomesConfigError) {
  std::string yaml = "radars:\n";
  for (int i = 0; i < 129; ++i) {
    yaml += "  - {id: R" + std::to_string(i) + ", position: {x_m: " + std::to_string(1000 * i) + ", y_m: 0}}\n";
  }
  const std::string e = Error(yaml);
  EXPECT_EQ(e.rfind("config.yaml: radars", 0), 0u) << e;
  EXPECT_NE(e.find("at most 128 radars per service"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

TEST(Config, LoadConfigReadsAFileAndNamesIt) {
  const auto dir = std::filesystem::temp_directory_path() / ("ssrbias_config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "c.yaml").string();
  {
    std::ofstream(path) << kMinimal << "dds: {profiles_file: profiles.xml}\n";
  }
  const ServiceConfig c = LoadConfig(path);
  EXPECT_EQ(c.path, path);
  EXPECT_EQ(ResolveConfigPath(c, c.dds.profiles_file), (dir / "profiles.xml").string());
  EXPECT_EQ(ResolveConfigPath(c, "/abs/p.xml"), "/abs/p.xml");
  {
    std::ofstream(path) << kMinimal << "estimation: {block_period_s: -5}\n";
  }
  try {
    (void)LoadConfig(path);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": estimation.block_period_s = -5: must be in [1, 86400]");
  }
  std::filesystem::remove_all(dir);
}

// No dds.profiles_file = the installed profile (or, from the build
// tree, the source tree's copy); a relative one is taken from the config's directory.
TEST(Config, DdsProfilesFileDefaultAndRelative) {
  const ServiceConfig c = ParseConfig(kMinimal, "/srv/site/c.yaml");
  EXPECT_TRUE(c.dds.profiles_file.empty());
  const std::string def = ResolveDdsProfilesFile(c);
  EXPECT_EQ(def, DefaultDdsProfilesFile());
  EXPECT_TRUE(std::filesystem::path(def).is_absolute()) << def;
  EXPECT_TRUE(std::filesystem::exists(def)) << def;  // installed, or config/dds_profiles.xml of this tree
  EXPECT_EQ(std::filesystem::path(def).filename(), "dds_profiles.xml");
  EXPECT_EQ(ConfigToYaml(c).find("profiles_file"), std::string::npos);  // absent stays absent
  EXPECT_EQ(ResolveDdsProfilesFile(ParseConfig(WithSection("dds: {profiles_file: q/p.xml}\n"), "/srv/site/c.yaml")),
            "/srv/site/q/p.xml");
  EXPECT_EQ(ResolveDdsProfilesFile(ParseConfig(WithSection("dds: {profiles_file: ../p.xml}\n"), "/srv/site/c.yaml")),
            "/srv/p.xml");
  EXPECT_EQ(ResolveDdsProfilesFile(ParseConfig(WithSection("dds: {profiles_file: /etc/p.xml}\n"), "/srv/site/c.yaml")),
            "/etc/p.xml");
}

TEST(Config, LoadConfigRefusesAMissingFileOrADirectory) {
  try {
    (void)LoadConfig("/nonexistent/ssrbias.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/ssrbias.yaml: cannot read: No such file or directory");
  }
  try {
    (void)LoadConfig("/tmp");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "/tmp: cannot read: is a directory");
  }
}

TEST(Config, SyntaxErrorNamesTheLine) {
  const std::string e = Error("radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0\n");
  EXPECT_EQ(e.rfind("config.yaml:", 0), 0u);
  EXPECT_NE(e.find(":4:"), std::string::npos) << e;  // yaml-cpp reports the end of the flow map
}

TEST(Config, GarbageNeverCrashes) {
  // Bytes that are not YAML, binary, deep nesting: a ConfigError, never a crash.
  const std::string inputs[] = {
      std::string("\0\1\2\3radars", 10), "{{{{{{{{{{", "radars: &a [*a]", "radars: !!binary AAAA",
      std::string(200, '['), "radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0}\n    <<: {a: 1}\n",
      "? [complex, key]\n: value\n", "radars:\n  - id: [R1]\n    position: {x_m: 0, y_m: 0}\n",
      "radars:\n  - {id: R1, position: {x_m: 0, y_m: 0}, position: {x_m: 1, y_m: 1}}\n"};
  for (const std::string& in : inputs) {
    EXPECT_FALSE(Error(in).empty()) << in;
  }
}

}  // namespace
}  // namespace ssrbias::io
