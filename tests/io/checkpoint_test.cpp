// Checkpoint file: round trip, atomic replacement, every rejection.
#include "ssrbias/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

namespace ssrbias::io {
namespace {

PipelineCheckpoint Sample() {
  PipelineCheckpoint cp;
  cp.blocks = 17;
  cp.data_time = 43210.125;
  PipelineCheckpoint::Radar r;
  r.id = "LE Madrid 1";  // a space: escaped
  r.estimate.status = EstimateStatus::kValid;
  r.estimate.bias = RadarBias{99.25, 3.1e-4, 6.98e-4};
  r.estimate.covariance << 34.0, 1e-4, 2e-6, 1e-4, 1.2e-9, 3e-11, 2e-6, 3e-11, 9e-10;
  cp.radars.push_back(r);
  r.id = "R2%";
  r.estimate.status = EstimateStatus::kStale;
  cp.radars.push_back(r);
  cp.transponders.push_back({"track:1001", TransponderEstimate{48.5, 12.25, 300, 150}});
  cp.aircraft = {"track:1001", "mode_s:4CA 2F1"};
  cp.state.push_back({"bank.network", {1.0, -0.0, 0.1, 1e-300, 4.9e-324, 1.7976931348623157e308,
                                       std::nan(""), -std::numeric_limits<double>::infinity(), 2.0 / 3.0}});
  cp.state.push_back({"empty", {}});
  return cp;
}

TEST(Checkpoint, RoundTripIsExact) {
  const PipelineCheckpoint cp = Sample();
  std::string error;
  const auto back = ParseCheckpoint(CheckpointToText(cp), "x", &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->blocks, cp.blocks);
  EXPECT_EQ(back->data_time, cp.data_time);
  ASSERT_EQ(back->radars.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(back->radars[i].id, cp.radars[i].id);
    EXPECT_EQ(back->radars[i].estimate.status, cp.radars[i].estimate.status);
    EXPECT_EQ(back->radars[i].estimate.bias.vec(), cp.radars[i].estimate.bias.vec());
    EXPECT_EQ(back->radars[i].estimate.covariance, cp.radars[i].estimate.covariance);
  }
  ASSERT_EQ(back->transponders.size(), 1u);
  EXPECT_EQ(back->transponders[0].aircraft, "track:1001");
  EXPECT_EQ(back->transponders[0].estimate.bias_m, 48.5);
  EXPECT_EQ(back->transponders[0].estimate.sigma_m, 12.25);
  EXPECT_EQ(back->transponders[0].estimate.plots, 300);
  EXPECT_EQ(back->transponders[0].estimate.updates, 150);
  // The full state: every number exactly, NaN and infinities included.
  EXPECT_EQ(back->aircraft, cp.aircraft);
  ASSERT_EQ(back->state.size(), cp.state.size());
  for (std::size_t k = 0; k < cp.state.size(); ++k) {
    EXPECT_EQ(back->state[k].name, cp.state[k].name);
    ASSERT_EQ(back->state[k].values.size(), cp.state[k].values.size());
    for (std::size_t i = 0; i < cp.state[k].values.size(); ++i) {
      const double a = cp.state[k].values[i], b = back->state[k].values[i];
      EXPECT_TRUE(std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b))) << k << "," << i << ": " << a << " " << b;
    }
  }
}

// A refused file is kept for inspection under the first free .rejected-<n>.
TEST(Checkpoint, RefusedFilesAreMovedAsideUnderFreshNames) {
  const auto dir = std::filesystem::temp_directory_path() / "ssrbias_checkpoint_aside_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "state").string();
  std::string error;
  for (int n = 1; n <= 2; ++n) {
    std::ofstream(path) << "torn " << n;
    const std::string aside = MoveCheckpointAside(path, &error);
    EXPECT_EQ(aside, path + ".rejected-" + std::to_string(n)) << error;
    EXPECT_FALSE(std::filesystem::exists(path));
  }
  std::ifstream in(path + ".rejected-1");
  std::string first((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(first, "torn 1");  // never overwritten
  EXPECT_TRUE(MoveCheckpointAside(path, &error).empty());  // nothing there: says so
  EXPECT_NE(error.find("cannot move aside"), std::string::npos) << error;
  // Temporaries of writers that are gone are removed, a live one's kept.
  std::ofstream(path + ".tmp.999999999.0") << "x";
  std::ofstream(path + ".tmp." + std::to_string(::getpid()) + ".7") << "x";
  EXPECT_EQ(RemoveStaleCheckpointTemporaries(path), 1);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp.999999999.0"));
  EXPECT_TRUE(std::filesystem::exists(path + ".tmp." + std::to_string(::getpid()) + ".7"));
  std::filesystem::remove_all(dir);
}

TEST(Checkpoint, SaveReplacesAtomicallyAndLoadSaysWhenThereIsNone) {
  const auto dir = std::filesystem::temp_directory_path() / "ssrbias_checkpoint_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "state").string();
  std::filesystem::remove(path);
  std::string error = "x";
  EXPECT_FALSE(LoadCheckpoint(path, &error));
  EXPECT_TRUE(error.empty());  // no file: a first start, not an error
  ASSERT_TRUE(SaveCheckpoint(path, Sample(), &error)) << error;
  PipelineCheckpoint second = Sample();
  second.blocks = 18;
  ASSERT_TRUE(SaveCheckpoint(path, second, &error)) << error;
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const auto back = LoadCheckpoint(path, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->blocks, 18);
  // An unwritable place fails and says so.
  EXPECT_FALSE(SaveCheckpoint((dir / "no" / "such" / "dir" / "state").string(), Sample(), &error));
  EXPECT_NE(error.find("cannot create"), std::string::npos) << error;
  // No temporary file is left behind by a successful save.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find("state.tmp"), std::string::npos) << e.path();
}

// A file missing anything is refused, not resumed silently:
// cut at a line boundary, a line removed, trailing bytes, a changed digit.
TEST(Checkpoint, CompletenessCheckRefusesWhatIsMissing) {
  PipelineCheckpoint cp = Sample();
  const std::string text = CheckpointToText(cp);
  std::string error;
  ASSERT_TRUE(ParseCheckpoint(text, "state", &error)) << error;
  const std::size_t end_at = text.rfind("end ");
  ASSERT_NE(end_at, std::string::npos);
  EXPECT_FALSE(ParseCheckpoint(text.substr(0, end_at), "state", &error));  // cut before the end line
  EXPECT_NE(error.find("no end line"), std::string::npos) << error;
  const std::size_t radar_at = text.find("radar ");
  const std::size_t radar_end = text.find('\n', radar_at) + 1;
  EXPECT_FALSE(ParseCheckpoint(text.substr(0, radar_at) + text.substr(radar_end), "state", &error));  // a radar lost
  EXPECT_NE(error.find("incomplete"), std::string::npos) << error;
  EXPECT_FALSE(ParseCheckpoint(text + "garbage\n", "state", &error));
  EXPECT_NE(error.find("trailing"), std::string::npos) << error;
  std::string altered = text;
  altered[radar_at + 10] = altered[radar_at + 10] == '1' ? '2' : '1';
  EXPECT_FALSE(ParseCheckpoint(altered, "state", &error));
  // A version 1 file (before the end line; no full state) is still read once
  // after an upgrade.
  PipelineCheckpoint estimates_only = cp;
  estimates_only.aircraft.clear();
  estimates_only.state.clear();
  const std::string text1 = CheckpointToText(estimates_only);
  std::string v1 = text1.substr(0, text1.rfind("end "));
  v1.replace(v1.find("checkpoint 4"), 12, "checkpoint 1");
  EXPECT_TRUE(ParseCheckpoint(v1, "state", &error)) << error;
}

// Version 4: a radar's time-stamp bias (estimation.time_bias) round-trips
// exactly; a radar without one has none after the trip; a version 3 file
// (no time-bias fields) is still read.
TEST(Checkpoint, TimeBiasRoundTripAndVersion3StillRead) {
  PipelineCheckpoint cp = Sample();
  RadarEstimate& e = cp.radars[0].estimate;
  e.has_time_bias = true;
  e.time_bias_s = 0.0401234567890123;
  e.time_bias_var = 2.5e-3;
  e.relative_time_bias_var = 1.25e-6;
  e.common_time_bias_var = 2.4e-3;
  std::string error;
  const std::string text = CheckpointToText(cp);
  EXPECT_EQ(text.rfind("ssrbias-checkpoint 4\n", 0), 0u);
  const auto back = ParseCheckpoint(text, "x", &error);
  ASSERT_TRUE(back) << error;
  const RadarEstimate& b = back->radars[0].estimate;
  EXPECT_TRUE(b.has_time_bias);
  EXPECT_EQ(b.time_bias_s, e.time_bias_s);
  EXPECT_EQ(b.time_bias_var, e.time_bias_var);
  EXPECT_EQ(b.relative_time_bias_var, e.relative_time_bias_var);
  EXPECT_EQ(b.common_time_bias_var, e.common_time_bias_var);
  EXPECT_FALSE(back->radars[1].estimate.has_time_bias);
  // A version 3 file (what the previous release wrote): no time-bias
  // fields, header 3, its end line's checksum over that body.
  auto reseal = [](const std::string& t, const char* header) {
    std::string body = t.substr(0, t.rfind("end "));
    body.replace(0, body.find('\n'), header);
    std::string end = t.substr(t.rfind("end "));
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : body) {
      h ^= c;
      h *= 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    end.replace(end.rfind(' ') + 1, 16, hex);
    return body + end;
  };
  const std::string v3 = reseal(CheckpointToText(Sample()), "ssrbias-checkpoint 3");
  const auto back3 = ParseCheckpoint(v3, "x", &error);
  ASSERT_TRUE(back3) << error;
  EXPECT_FALSE(back3->radars[0].estimate.has_time_bias);
  EXPECT_EQ(back3->radars[0].estimate.bias.vec(), Sample().radars[0].estimate.bias.vec());
  // A time_bias field in a version 3 file is not known there.
  EXPECT_FALSE(ParseCheckpoint(reseal(text, "ssrbias-checkpoint 3"), "x", &error));
  // A malformed time-bias field is refused with its reason.
  std::string garbled = text;
  garbled.replace(garbled.find(" time_bias "), 11, " time_bias x");
  EXPECT_FALSE(ParseCheckpoint(garbled, "x", &error));
}

struct Bad {
  const char* name;
  const char* text;
  const char* message;
};
class CheckpointRejects : public ::testing::TestWithParam<Bad> {};

TEST_P(CheckpointRejects, WithFileLineAndReason) {
  std::string error;
  EXPECT_FALSE(ParseCheckpoint(GetParam().text, "state", &error));
  EXPECT_NE(error.find(GetParam().message), std::string::npos) << error;
  EXPECT_EQ(error.rfind("state.checkpoint state:", 0), 0u) << error;
  for (const char ch : error) EXPECT_TRUE(ch >= 0x20 && ch < 0x7f) << error;
}

INSTANTIATE_TEST_SUITE_P(
    All, CheckpointRejects,
    ::testing::Values(
        Bad{"empty", "", "empty file"},
        Bad{"not_ours", "hello 1\n", "not an ssrbias checkpoint"},
        Bad{"version", "ssrbias-checkpoint 5\n", "version 5 not supported"},
        Bad{"blocks", "ssrbias-checkpoint 1\nblocks -1 data_time 0\n", "malformed blocks line"},
        Bad{"radar_short", "ssrbias-checkpoint 1\nradar R1 valid 1 2\n", "malformed radar line"},
        Bad{"radar_cov", "ssrbias-checkpoint 1\nradar R1 valid 1 2 3 1 0 0 0 1 0 0 0\n", "malformed radar covariance"},
        Bad{"status", "ssrbias-checkpoint 1\nradar R1 great 1 2 3 1 0 0 0 1 0 0 0 1\n", "unknown status"},
        Bad{"nan", "ssrbias-checkpoint 1\nradar R1 valid nan 2 3 1 0 0 0 1 0 0 0 1\n", "malformed radar"},
        Bad{"escape", "ssrbias-checkpoint 1\nradar R%G valid 1 2 3 1 0 0 0 1 0 0 0 1\n", "bad radar id"},
        Bad{"tp", "ssrbias-checkpoint 1\ntransponder track:1 5\n", "malformed transponder line"},
        Bad{"tp_sigma", "ssrbias-checkpoint 1\ntransponder track:1 5 0 1 1\n", "not finite / not positive"},
        Bad{"unknown", "ssrbias-checkpoint 1\nplot 1 2 3\n", "unknown line \"plot\""},
        // User text in the message arrives escaped: no ESC, no line break.
        Bad{"unknown_escaped", "ssrbias-checkpoint 1\n\x1b[2Jplot 1 2 3\n", "unknown line \"\\x1b[2Jplot\""},
        Bad{"status_escaped", "ssrbias-checkpoint 1\nradar R1 \x1b]0;x\x07 1 2 3 1 0 0 0 1 0 0 0 1\n",
            "unknown status \"\\x1b]0;x\\x07\""},
        Bad{"state_count", "ssrbias-checkpoint 3\nstate bank.network 3 1 2\n", "2 values, the line says 3"},
        Bad{"state_number", "ssrbias-checkpoint 3\nstate bank.network 2 1 x\n", "not a number \"x\""},
        Bad{"state_in_v2", "ssrbias-checkpoint 2\nstate bank.network 1 1\n", "unknown line \"state\""},
        Bad{"aircraft_order", "ssrbias-checkpoint 3\naircraft 1 track:1\n", "index out of order"},
        Bad{"no_end_v3", "ssrbias-checkpoint 3\naircraft 0 track:1\n", "no end line"},
        Bad{"tp_id_escaped", "ssrbias-checkpoint 1\ntransponder a%0Ab 5 0 1 1\n", "transponder \"a\\nb\": bias or sigma"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ssrbias::io
