// RunOffline on generated two-radar data: bad lines and shuffled columns do
// not change the estimates, every bad line is counted and reported with its
// file:line, unusable files fail before any processing, and the estimates
// land near the injected biases (wiring and units end to end).
#include "ssrbias/io/offline.hpp"

#include "../integration/replay_testdata.hpp"
#include "ssrbias/io/text.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ssrbias::io {
namespace {

class OfflineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("ssrbias_offline_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    data_ = new testdata::Data(testdata::Generate());
    Write("config.yaml", data_->config_yaml);
    Write("plots.csv", data_->plots_csv);
    Write("tracks.csv", data_->tracks_csv);
    Write("dirty.csv", data_->dirty_csv);
    Write("shuffled.csv", data_->shuffled_csv);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete data_;
  }
  static std::string Path(const std::string& name) { return (*dir_ / name).string(); }
  static void Write(const std::string& name, const std::string& text) {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  static std::string Slurp(const std::string& name) {
    std::ifstream in(Path(name), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static ServiceConfig Config() { return LoadConfig(Path("config.yaml")); }

  struct Run {
    OfflineResult result;
    std::vector<LineIssue> issues;
  };
  static Run Replay(const std::string& plots, const std::string& tag, bool tracks = true) {
    return Replay(Config(), plots, tag, tracks);
  }
  static Run Replay(const ServiceConfig& config, const std::string& plots, const std::string& tag, bool tracks = true) {
    Run run;
    OfflineFiles f;
    f.plots = Path(plots);
    if (tracks) f.tracks = Path("tracks.csv");
    f.summary = Path(tag + ".json");
    f.estimates = Path(tag + "_estimates.csv");
    f.corrected = Path(tag + "_corrected.csv");
    OfflineHooks hooks;
    hooks.on_issue = [&run](const LineIssue& i) {
      LineIssue copy = i;
      run.issues.push_back(copy);
    };
    run.result = RunOffline(config, f, hooks);
    return run;
  }

  static std::filesystem::path* dir_;
  static testdata::Data* data_;
};
std::filesystem::path* OfflineTest::dir_ = nullptr;
testdata::Data* OfflineTest::data_ = nullptr;

TEST_F(OfflineTest, CleanRunProcessesEveryPlotAndFiresEveryBlock) {
  const Run run = Replay("plots.csv", "clean");
  const Summary& s = run.result.summary;
  EXPECT_TRUE(run.issues.empty());
  EXPECT_EQ(s.counters.plots_in, static_cast<std::int64_t>(data_->plots));
  EXPECT_EQ(s.counters.plots_accepted, static_cast<std::int64_t>(data_->plots));
  EXPECT_EQ(s.counters.plots_rejected(), 0);
  // 600 s of data / 60 s blocks, plus the partial block Finish() closes.
  EXPECT_GE(s.counters.blocks, 10);
  EXPECT_LE(s.counters.blocks, 11);
  EXPECT_GT(s.counters.pairs, 0);
  EXPECT_GT(s.counters.tracks_in, 0);
  // Estimates: a header and one row per radar per block.
  std::size_t rows = 0;
  for (const char c : Slurp("clean_estimates.csv")) rows += (c == '\n');
  EXPECT_EQ(rows, 1u + 2u * static_cast<std::size_t>(s.counters.blocks));
  // Corrected: a header and one row per accepted plot.
  rows = 0;
  for (const char c : Slurp("clean_corrected.csv")) rows += (c == '\n');
  EXPECT_EQ(rows, 1u + data_->plots);
  EXPECT_EQ(Slurp("clean.json"), SummaryToJson(s));
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == '\n') {
      out.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

TEST_F(OfflineTest, BadLinesAreCountedAndDoNotChangeTheEstimates) {
  const Run clean = Replay("plots.csv", "clean2");
  const Run dirty = Replay("dirty.csv", "dirty");
  EXPECT_EQ(Slurp("dirty_estimates.csv"), Slurp("clean2_estimates.csv"));
  // In-line guarantee: every line that parses leaves on the corrected output,
  // the bad ones forwarded as measured with their reason; the corrected rows
  // are those of the clean file, in order.
  std::string kept;
  std::map<std::string, int> forwarded;
  for (const std::string& line : Lines(Slurp("dirty_corrected.csv"))) {
    if (line.empty()) continue;
    const std::string status = line.substr(line.rfind(',') + 1);
    if (status == "corrected" || status == "status") {
      kept += line + "\n";
    } else {
      forwarded[status]++;
    }
  }
  EXPECT_EQ(kept, Slurp("clean2_corrected.csv"));
  EXPECT_GT(forwarded.size(), 0u);
  for (const auto& [status, n] : forwarded) {
    EXPECT_NE(status, "malformed") << "an unparseable line cannot be forwarded";
  }

  const Summary& s = dirty.result.summary;
  std::map<std::string, std::int64_t> counted;
  for (int e = 0; e < static_cast<int>(LineError::kCount); ++e) {
    if (s.plot_file.skipped[e]) counted[ToString(static_cast<LineError>(e))] += s.plot_file.skipped[e];
  }
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) {
    if (s.counters.rejected[r]) counted[ToString(static_cast<Reject>(r))] += s.counters.rejected[r];
  }
  std::map<std::string, std::int64_t> expected;
  for (const auto& [reason, n] : data_->dirty_rejects) expected[reason] = n;
  EXPECT_EQ(counted, expected);
  EXPECT_EQ(static_cast<int>(dirty.issues.size()), data_->dirty_total);

  // Each message names the file and the line, and that line is the bad one.
  std::vector<std::string> lines;
  {
    std::istringstream in(data_->dirty_csv);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  for (const LineIssue& i : dirty.issues) {
    EXPECT_EQ(i.file, Path("dirty.csv"));
    EXPECT_EQ(i.message.rfind(Path("dirty.csv") + ":" + std::to_string(i.line) + ": ", 0), 0u) << i.message;
    ASSERT_GE(i.line, 1u);
    ASSERT_LE(i.line, lines.size());
    const std::string& bad = lines[i.line - 1];
    if (std::string(i.reason) == "unknown_radar") {
      EXPECT_NE(bad.find(",R9,"), std::string::npos) << bad;
    }
    if (std::string(i.reason) == "time_backwards") {
      EXPECT_NE(i.message.find("goes backwards for radar \"R1\""), std::string::npos) << i.message;
    }
  }
  const std::string json = Slurp("dirty.json");
  EXPECT_NE(json.find("\"rejected\": " + std::to_string(data_->dirty_total)), std::string::npos) << json;
  // Same final estimates as the clean run.
  const auto radars = [](const std::string& j) { return j.substr(0, j.find("\"counts\"")); };
  EXPECT_EQ(radars(json), radars(Slurp("clean2.json")));
  (void)clean;
}

std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

// The corrected CSV's time_corrected_s column: only with estimation.time_bias
// (the 3-term model's file is unchanged), last, and per row the stamp minus
// the Δt its radar's range and azimuth were corrected with — 0 before the
// radar's first estimate, then one of the Δt the estimates CSV published for
// that radar (the previous block's), constant between blocks; a line
// forwarded as measured carries its time as read.
TEST_F(OfflineTest, CorrectedTimeColumnOnlyWithTimeBias) {
  (void)Replay("dirty.csv", "tb_off");
  const std::vector<std::string> off = Lines(Slurp("tb_off_corrected.csv"));
  ASSERT_FALSE(off.empty());
  EXPECT_EQ(off[0].find("time_corrected_s"), std::string::npos) << off[0];
  EXPECT_EQ(off[0].substr(off[0].size() - 7), ",status");

  ServiceConfig cfg = Config();
  cfg.pipeline.estimation.time_bias = true;
  std::string error;
  ASSERT_TRUE(cfg.pipeline.Validate(&error)) << error;
  (void)Replay(cfg, "dirty.csv", "tb_on");
  const std::vector<std::string> on = Lines(Slurp("tb_on_corrected.csv"));
  ASSERT_EQ(on.size(), off.size());
  EXPECT_EQ(on[0], off[0] + ",time_corrected_s");
  // The Δt published per radar, in block order (estimates CSV: ...,time_bias_s,sigma_time_bias_s,sigma_relative...).
  std::map<std::string, std::vector<double>> published;
  const std::vector<std::string> est = Lines(Slurp("tb_on_estimates.csv"));
  ASSERT_NE(est[0].find(",time_bias_s,"), std::string::npos);
  for (std::size_t i = 1; i < est.size(); ++i) {
    if (est[i].empty()) continue;
    const auto f = Fields(est[i]);
    published[f[2]].push_back(std::stod(f[f.size() - 3]));
  }
  ASSERT_EQ(published.size(), 2u);
  const std::vector<std::string> header = Fields(on[0]);
  int radar_col = -1;
  for (int c = 0; c < static_cast<int>(header.size()); ++c) radar_col = header[c] == "radar" ? c : radar_col;
  ASSERT_EQ(header[0], "time_s");
  ASSERT_GE(radar_col, 0);
  std::map<std::string, std::size_t> at;  // radar → index into published of the Δt in use (SIZE_MAX: none yet)
  std::int64_t corrected = 0, shifted = 0, forwarded = 0;
  for (std::size_t i = 1; i < on.size(); ++i) {
    if (on[i].empty()) continue;
    const auto f = Fields(on[i]);
    const std::string& status = f[f.size() - 2];
    const std::string& radar = f[static_cast<std::size_t>(radar_col)];
    if (status != "corrected" && status != "mode_c_implausible" && status != "time_backwards" &&
        status != "clock_outlier" && status != "duplicate") {
      // As measured: the time as read (the text, or its value when the plot parsed).
      if (f.back() != f[0]) EXPECT_EQ(std::stod(f.back()), std::stod(f[0])) << on[i];
      ++forwarded;
      continue;
    }
    const double dt = std::stod(f[0]) - std::stod(f.back());
    ++corrected;
    if (dt == 0.0 && !at.count(radar)) continue;  // before the radar's first Δt
    const auto& list = published[radar];
    std::size_t k = at.count(radar) ? at[radar] : 0;
    while (k < list.size() && std::abs(list[k] - dt) > 1e-9) ++k;  // blocks only move forward
    ASSERT_LT(k, list.size()) << "row " << i << ": Δt " << dt << " was never published for " << radar;
    at[radar] = k;
    shifted += dt != 0.0;
  }
  std::printf("time_corrected_s: %lld corrected rows (%lld shifted), %lld forwarded as measured\n",
              static_cast<long long>(corrected), static_cast<long long>(shifted), static_cast<long long>(forwarded));
  EXPECT_GT(shifted, corrected / 2);
  EXPECT_GT(forwarded, 0);
  EXPECT_EQ(at.size(), 2u);
}

TEST_F(OfflineTest, ColumnOrderUnknownColumnsAndCrlfDoNotChangeTheEstimates) {
  (void)Replay("plots.csv", "clean3");
  (void)Replay("shuffled.csv", "shuffled");
  EXPECT_EQ(Slurp("shuffled_estimates.csv"), Slurp("clean3_estimates.csv"));
}

TEST_F(OfflineTest, RunsAreDeterministic) {
  (void)Replay("plots.csv", "a");
  (void)Replay("plots.csv", "b");
  EXPECT_EQ(Slurp("a_estimates.csv"), Slurp("b_estimates.csv"));
  EXPECT_EQ(Slurp("a_corrected.csv"), Slurp("b_corrected.csv"));
  EXPECT_EQ(Slurp("a.json"), Slurp("b.json"));
}

TEST_F(OfflineTest, EstimatesLandNearTheInjectedBiases) {
  const Run run = Replay("plots.csv", "truth");
  const testdata::Truth truth;
  const Summary& s = run.result.summary;
  ASSERT_EQ(s.radars.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    const RadarEstimate& e = s.radars[r].estimate;
    EXPECT_TRUE(e.observable()) << s.radars[r].id << " " << ToString(e.status);
    const double sr = std::sqrt(e.covariance(0, 0));
    const double sk = std::sqrt(e.covariance(1, 1));
    const double sa = std::sqrt(e.covariance(2, 2)) * kRadToDeg;
    // 5σ plus a floor: this checks units and signs end to end, not accuracy
    // (that is the core's Monte Carlo tests' job).
    EXPECT_NEAR(e.bias.range_bias_m, truth.range_bias_m[r], 5 * sr + 10) << s.radars[r].id;
    EXPECT_NEAR(e.bias.range_gain, truth.range_gain[r], 5 * sk + 1e-4) << s.radars[r].id;
    EXPECT_NEAR(e.bias.azimuth_bias_rad * kRadToDeg, truth.azimuth_bias_deg[r], 5 * sa + 0.005) << s.radars[r].id;
  }
}

TEST_F(OfflineTest, WithoutTracksTheRunStillWorks) {
  const Run run = Replay("plots.csv", "notracks", /*tracks=*/false);
  EXPECT_EQ(run.result.summary.counters.tracks_in, 0);
  EXPECT_GE(run.result.summary.counters.blocks, 10);
}

TEST_F(OfflineTest, UnusableFilesFailBeforeAnyOutput) {
  OfflineFiles f;
  f.plots = Path("missing.csv");
  EXPECT_THROW(RunOffline(Config(), f), IoError);

  Write("nocolumn.csv", "time_s,radar,range_m\n1,R1,100\n");
  f.plots = Path("nocolumn.csv");
  try {
    RunOffline(Config(), f);
    ADD_FAILURE();
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), Path("nocolumn.csv") + ":1: missing required column \"azimuth_deg\"");
  }

  f.plots = Path("plots.csv");
  f.tracks = Path("missing_tracks.csv");
  EXPECT_THROW(RunOffline(Config(), f), IoError);

  f.tracks.clear();
  f.summary = Path("no/such/dir/summary.json");
  EXPECT_THROW(RunOffline(Config(), f), IoError);
  f.summary.clear();
  f.estimates = Path("no/such/dir/e.csv");
  EXPECT_THROW(RunOffline(Config(), f), IoError);
  f.estimates.clear();
  f.corrected = Path("no/such/dir/c.csv");
  EXPECT_THROW(RunOffline(Config(), f), IoError);
}

TEST_F(OfflineTest, Wgs84NeedsAProjectionFromTheCaller) {
  ServiceConfig c = ParseConfig(
      "system: {projection: wgs84}\nradars:\n  - {id: R1, position: {lat_deg: 40, lon_deg: -3, alt_m: 0}}\n",
      "w.yaml");
  OfflineFiles f;
  f.plots = Path("plots.csv");
  try {
    RunOffline(c, f);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: system.projection = wgs84: "), std::string::npos) << e.what();
  }
  // With a projection from the caller (the geo layer's, in the application) it
  // runs; here any projection will do: R2's plots are unknown to this network.
  const OfflineResult r = RunOffline(c, f, {}, std::make_shared<FlatProjection>(c.pipeline.network.radars));
  EXPECT_GT(r.summary.counters.plots_accepted, 0);
  EXPECT_GT(r.summary.plot_file.count(LineError::kUnknownRadar), 0u);
}

// The ADS-B stage is a run switch: on only for an ADS-B source.
// An ADS-B file with adsb.enabled false is refused, naming the key; an ADS-B
// file without a report turns the stage on for plots that carry Mode S
// addresses, and the run equals the plots-only one (stage off) byte for byte.
TEST_F(OfflineTest, AdsbStageRunsOnlyForAnAdsbSourceWithTheSameResults) {
  Write("adsb_empty.csv", "time_s,mode_s,x_m,y_m,nacp\n");
  ServiceConfig off = Config();
  off.pipeline.adsb.enabled = false;
  OfflineFiles f;
  f.plots = Path("plots.csv");
  f.tracks = Path("tracks.csv");
  f.adsb = Path("adsb_empty.csv");
  try {
    RunOffline(off, f);
    ADD_FAILURE() << "an ADS-B file with adsb.enabled false must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("adsb.enabled = false"), std::string::npos) << e.what();
  }
  auto run = [&](const std::string& adsb, const std::string& tag) {
    OfflineFiles g = f;
    g.adsb = adsb;
    g.estimates = Path(tag + "_estimates.csv");
    g.corrected = Path(tag + "_corrected.csv");
    return RunOffline(Config(), g);
  };
  const OfflineResult with = run(Path("adsb_empty.csv"), "adsb_on");
  const OfflineResult without = run("", "adsb_off");
  EXPECT_GT(with.summary.counters.plots_accepted, 1000);
  EXPECT_EQ(with.summary.counters.pairs, without.summary.counters.pairs);
  EXPECT_EQ(Slurp("adsb_on_estimates.csv"), Slurp("adsb_off_estimates.csv"));
  EXPECT_EQ(Slurp("adsb_on_corrected.csv"), Slurp("adsb_off_corrected.csv"));
  EXPECT_FALSE(Slurp("adsb_on_estimates.csv").empty());
}

TEST_F(OfflineTest, TracksAreDeliveredBeforePlotsAtTheSameTime) {
  // One aircraft seen by both radars; its track at exactly the first plot's
  // time must arrive first. Observable through the counters: the track count
  // includes it even though no later plot follows.
  Write("one_plot.csv", "time_s,radar,range_m,azimuth_deg,track_id\n10,R1,50000,45,T1\n");
  Write("one_track.csv", "time_s,track_id,vx_mps,vy_mps\n10,T1,100,0\n10.5,T1,100,0\n");
  OfflineFiles f;
  f.plots = Path("one_plot.csv");
  f.tracks = Path("one_track.csv");
  const OfflineResult r = RunOffline(Config(), f);
  EXPECT_EQ(r.summary.counters.tracks_in, 1);  // the 10.5 s track is after the last plot
}

}  // namespace
}  // namespace ssrbias::io
