// ops layer: the metrics registry and its Prometheus text, the
// /health verdict, the listen-address rule, journald priorities and the
// Fast DDS log rate limit. No network, no DDS participant.
#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/listen_address.hpp"
#include "ssrbias/ops/metrics.hpp"
#include "ssrbias/ops/systemd.hpp"

#include <gtest/gtest.h>
#include <spdlog/details/log_msg.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <vector>
#include <map>
#include <regex>
#include <sstream>
#include <string>

namespace ssrbias::ops {
namespace {

MetricsOptions TwoRadars() {
  MetricsOptions o;
  o.radars = {"R1", "R2"};
  o.reject_reasons = {"not_finite", "edge_radar_mismatch"};
  o.block_period_s = 60.0;
  o.health_input_timeout_s = 5.0;
  o.version = "9.9.9";
  return o;
}

// Every sample line of an exposition: "name{labels} value" → value.
std::map<std::string, double> Samples(const std::string& text) {
  std::map<std::string, double> out;
  std::istringstream in(text);
  std::string line;
  const std::regex sample(R"(^([a-zA-Z_:][a-zA-Z0-9_:]*(\{[^}]*\})?) (\S+)$)");
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::smatch m;
    EXPECT_TRUE(std::regex_match(line, m, sample)) << "not a sample line: " << line;
    if (m.size() == 4) out[m[1]] = m[3] == "NaN" ? kNaN : std::strtod(m[3].str().c_str(), nullptr);
  }
  return out;
}

TEST(Metrics, CountsPerRadarAndReason) {
  Metrics m(TwoRadars());
  for (int i = 0; i < 5; ++i) m.PlotReceived(0);
  m.PlotReceived(1);
  for (int i = 0; i < 5; ++i) m.PlotIn(0);
  for (int i = 0; i < 4; ++i) m.PlotOut(0);
  m.PlotRejected(0, 1);
  m.PlotRejected(1, 0);
  m.PlotRejected(1, 7);  // out of range: ignored, not a crash
  const auto s = Samples(m.RenderPrometheus(Clock::now()));
  EXPECT_EQ(s.at("ssrbias_plots_received_total{radar=\"R1\"}"), 5);
  EXPECT_EQ(s.at("ssrbias_plots_received_total{radar=\"R2\"}"), 1);
  EXPECT_EQ(s.at("ssrbias_plots_in_total{radar=\"R1\"}"), 5);
  EXPECT_EQ(s.at("ssrbias_plots_out_total{radar=\"R1\"}"), 4);
  EXPECT_EQ(s.at("ssrbias_plots_rejected_total{radar=\"R1\",reason=\"edge_radar_mismatch\"}"), 1);
  EXPECT_EQ(s.at("ssrbias_plots_rejected_total{radar=\"R2\",reason=\"not_finite\"}"), 1);
  EXPECT_EQ(s.at("ssrbias_plots_rejected_total{radar=\"R2\",reason=\"edge_radar_mismatch\"}"), 0);
  EXPECT_EQ(s.at("ssrbias_build_info{version=\"9.9.9\"}"), 1);
  // Plots served by a track, per radar, from the pipeline's radar health.
  EXPECT_EQ(s.at("ssrbias_plots_served_by_track_total{radar=\"R1\"}"), 0);
  std::vector<RadarHealth> health(2);
  health[0].plots_served_by_track = 17;
  health[1].plots_served_by_track = 3;
  m.SetRadarHealth(health);
  const auto served = Samples(m.RenderPrometheus(Clock::now()));
  EXPECT_EQ(served.at("ssrbias_plots_served_by_track_total{radar=\"R1\"}"), 17);
  EXPECT_EQ(served.at("ssrbias_plots_served_by_track_total{radar=\"R2\"}"), 3);
  // A radar index outside the config lands in "unknown", shown only then.
  EXPECT_EQ(s.count("ssrbias_plots_in_total{radar=\"unknown\"}"), 0u);
  m.PlotIn(-1);
  EXPECT_EQ(Samples(m.RenderPrometheus(Clock::now())).at("ssrbias_plots_in_total{radar=\"unknown\"}"), 1);
}

TEST(Metrics, EveryFamilyHasHelpAndTypeOnce) {
  Metrics m(TwoRadars());
  const std::string text = m.RenderPrometheus(Clock::now());
  std::istringstream in(text);
  std::string line;
  std::map<std::string, int> types;
  std::string current;
  while (std::getline(in, line)) {
    if (line.rfind("# TYPE ", 0) == 0) {
      std::istringstream f(line.substr(7));
      std::string type;
      f >> current >> type;
      EXPECT_TRUE(type == "counter" || type == "gauge" || type == "histogram") << line;
      ++types[current];
      if (type == "counter") {
        EXPECT_EQ(current.substr(current.size() - 6), "_total") << current;
      }
    } else if (line[0] != '#') {
      EXPECT_EQ(line.rfind(current, 0), 0u) << "sample outside its family: " << line;
    }
  }
  for (const auto& [name, n] : types) {
    EXPECT_EQ(n, 1) << name;
    EXPECT_EQ(name.rfind("ssrbias_", 0), 0u) << name;
  }
  EXPECT_GT(types.size(), 30u);
}

TEST(Metrics, HistogramBucketsAreCumulativeWithLeSemantics) {
  Metrics m(TwoRadars());
  using std::chrono::microseconds;
  m.ObserveStage(Stage::kTotal, microseconds{10});    // exactly on the 1e-5 bound: le="1e-05"
  m.ObserveStage(Stage::kTotal, microseconds{11});    // → 2.5e-05
  m.ObserveStage(Stage::kTotal, microseconds{900});   // → 0.001
  m.ObserveStage(Stage::kTotal, std::chrono::seconds{3});  // → +Inf
  const auto s = Samples(m.RenderPrometheus(Clock::now()));
  const auto b = [&](const char* le) {
    return s.at(std::string("ssrbias_stage_latency_seconds_bucket{stage=\"total\",le=\"") + le + "\"}");
  };
  EXPECT_EQ(b("1e-05"), 1);
  EXPECT_EQ(b("2.5e-05"), 2);
  EXPECT_EQ(b("0.0005"), 2);
  EXPECT_EQ(b("0.001"), 3);
  EXPECT_EQ(b("1"), 3);
  EXPECT_EQ(b("+Inf"), 4);
  EXPECT_EQ(s.at("ssrbias_stage_latency_seconds_count{stage=\"total\"}"), 4);
  EXPECT_NEAR(s.at("ssrbias_stage_latency_seconds_sum{stage=\"total\"}"), 3.000921, 1e-9);
  EXPECT_EQ(s.at("ssrbias_stage_latency_seconds_count{stage=\"queue\"}"), 0);
}

TEST(Metrics, BlockPublishesEstimatesSigmaStatusAndPairFigures) {
  Metrics m(TwoRadars());
  BlockReport r;
  r.block = 4;
  r.time_s = 300.0;
  r.radars.resize(2);
  r.radars[0].bias.range_bias_m = 100.5;
  r.radars[0].bias.range_gain = 3e-4;
  r.radars[0].bias.azimuth_bias_rad = 0.04 * kDegToRad;
  r.radars[0].covariance = Mat3::Zero();
  r.radars[0].covariance(0, 0) = 16.0;
  r.radars[0].covariance(1, 1) = 1e-10;
  r.radars[0].covariance(2, 2) = std::pow(0.002 * kDegToRad, 2);
  r.radars[0].status = EstimateStatus::kValid;
  r.radars[1].status = EstimateStatus::kStale;
  PairReport p;
  p.i = 1;
  p.j = 0;
  p.pairs = 150;
  p.observable = true;
  p.condition = 42.0;
  r.pair_reports.push_back(p);
  m.OnBlock(r, Clock::now());
  const auto s = Samples(m.RenderPrometheus(Clock::now()));
  EXPECT_EQ(s.at("ssrbias_block"), 4);
  EXPECT_EQ(s.at("ssrbias_range_bias_meters{radar=\"R1\"}"), 100.5);
  EXPECT_EQ(s.at("ssrbias_range_bias_sigma_meters{radar=\"R1\"}"), 4.0);
  EXPECT_NEAR(s.at("ssrbias_range_gain_sigma{radar=\"R1\"}"), 1e-5, 1e-18);
  EXPECT_NEAR(s.at("ssrbias_azimuth_bias_degrees{radar=\"R1\"}"), 0.04, 1e-15);
  EXPECT_NEAR(s.at("ssrbias_azimuth_bias_sigma_degrees{radar=\"R1\"}"), 0.002, 1e-15);
  EXPECT_EQ(s.at("ssrbias_estimate_status{radar=\"R1\",status=\"valid\"}"), 1);
  EXPECT_EQ(s.at("ssrbias_estimate_status{radar=\"R1\",status=\"stale\"}"), 0);
  EXPECT_EQ(s.at("ssrbias_estimate_status{radar=\"R2\",status=\"stale\"}"), 1);
  EXPECT_EQ(s.at("ssrbias_pair_block_pairs{radar_a=\"R1\",radar_b=\"R2\"}"), 150);
  EXPECT_EQ(s.at("ssrbias_pair_condition_number{radar_a=\"R1\",radar_b=\"R2\"}"), 42);
  EXPECT_EQ(s.at("ssrbias_pair_observable{radar_a=\"R1\",radar_b=\"R2\"}"), 1);
  EXPECT_EQ(m.StatusLine(), "plots in 0 out 0, blocks 0, dropped 0, R1 valid, R2 stale");
}

TEST(Metrics, HealthNeedsLiveInputsFreshEstimatesAndALoop) {
  Metrics m(TwoRadars());  // input timeout 5 s, block timeout 3 × 60 s
  const auto t0 = Clock::now();
  Health h = m.health(t0);
  EXPECT_FALSE(h.ok());
  EXPECT_FALSE(h.inputs_live);
  EXPECT_EQ(h.last_plot_age_s, -1.0);
  m.PlotReceived(0);
  m.LoopIteration(Clock::now(), Counters{}, 1, 0);
  h = m.health(Clock::now());
  EXPECT_TRUE(h.inputs_live);
  EXPECT_TRUE(h.estimates_fresh);  // no block yet, but the first is not due
  EXPECT_TRUE(h.processing_alive);
  EXPECT_TRUE(h.ok());
  EXPECT_NE(m.RenderHealthJson(Clock::now()).find("\"status\": \"ok\""), std::string::npos);
  // Inputs stop: unhealthy after the input timeout (the loop still runs).
  const auto later = Clock::now() + std::chrono::seconds{6};
  m.LoopIteration(later, Counters{}, 0, 0);
  h = m.health(later);
  EXPECT_FALSE(h.inputs_live);
  EXPECT_TRUE(h.processing_alive);
  EXPECT_FALSE(h.ok());
  EXPECT_NE(m.RenderHealthJson(later).find("\"status\": \"unhealthy\", \"inputs_live\": false"), std::string::npos);
  // The processing loop stops iterating: not alive after 5 s.
  EXPECT_FALSE(m.health(later + std::chrono::seconds{6}).processing_alive);
  // No block within 3 T of the first plot: estimates not fresh.
  EXPECT_FALSE(m.health(t0 + std::chrono::seconds{181}).estimates_fresh);
  m.OnBlock(BlockReport{}, t0 + std::chrono::seconds{181});
  EXPECT_TRUE(m.health(t0 + std::chrono::seconds{182}).estimates_fresh);
  EXPECT_FALSE(m.health(t0 + std::chrono::seconds{362}).estimates_fresh);
}

TEST(Metrics, PipelineCountersAndQueueAreCopiedEachIteration) {
  Metrics m(TwoRadars());
  Counters n;
  n.plots_in = 10;
  n.pairs = 7;
  n.pairs_gated = 2;
  n.blocks = 3;
  n.plots_kinematic_outlier = 11;
  n.plots_same_scan = 4;
  n.pairs_downweighted = 9;
  n.pairs_manoeuvre = 13;
  n.bias_jumps = 1;
  m.LoopIteration(Clock::now(), n, 12, 5);
  m.LoopIteration(Clock::now(), n, 3, 6);
  const auto s = Samples(m.RenderPrometheus(Clock::now()));
  EXPECT_EQ(s.at("ssrbias_pairs_total"), 7);
  EXPECT_EQ(s.at("ssrbias_pairs_gated_total"), 2);
  EXPECT_EQ(s.at("ssrbias_blocks_total"), 3);
  EXPECT_EQ(s.at("ssrbias_plots_kinematic_outlier_total"), 11);
  EXPECT_EQ(s.at("ssrbias_plots_same_scan_total"), 4);
  EXPECT_EQ(s.at("ssrbias_pairs_downweighted_total"), 9);
  EXPECT_EQ(s.at("ssrbias_pairs_manoeuvre_total"), 13);
  EXPECT_EQ(s.at("ssrbias_bias_jumps_total"), 1);
  EXPECT_EQ(s.at("ssrbias_input_queue_depth"), 3);
  EXPECT_EQ(s.at("ssrbias_input_queue_depth_max"), 12);
  EXPECT_EQ(s.at("ssrbias_input_dropped_total"), 6);
}

TEST(ListenAddress, AcceptsHostPortAndBracketedV6RefusesTheRest) {
  std::string host, error;
  int port = 0;
  EXPECT_TRUE(io::ParseListenAddress("127.0.0.1:9464", &host, &port, &error));
  EXPECT_EQ(host, "127.0.0.1");
  EXPECT_EQ(port, 9464);
  EXPECT_TRUE(io::ParseListenAddress("[::1]:80", &host, &port, &error));
  EXPECT_EQ(host, "::1");
  EXPECT_EQ(port, 80);
  for (const char* bad : {"9464", "localhost", ":9464", "127.0.0.1:", "127.0.0.1:0", "127.0.0.1:65536",
                          "127.0.0.1:94x4", "::1:9464", "[::1]9464", "[::1]:", "a:b:c"}) {
    EXPECT_FALSE(io::ParseListenAddress(bad, &host, &port, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(ListenAddress, ConfigRefusesABadAddressNamingTheKey) {
  const std::string radars = "radars:\n  - id: R1\n    position: {x_m: 0, y_m: 0}\n";
  EXPECT_EQ(io::ParseConfig(radars).ops.metrics_listen, "127.0.0.1:9464");
  EXPECT_EQ(io::ParseConfig(radars + "ops:\n  metrics_listen: \"\"\n").ops.metrics_listen, "");
  EXPECT_EQ(io::ParseConfig(radars + "ops:\n  metrics_listen: 0.0.0.0:9100\n").ops.metrics_listen, "0.0.0.0:9100");
  try {
    (void)io::ParseConfig(radars + "ops:\n  metrics_listen: 9464\n", "c.yaml");
    FAIL() << "accepted";
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "c.yaml: ops.metrics_listen = 9464: must be host:port or [IPv6 address]:port (\"\" = off)");
  }
  EXPECT_THROW((void)io::ParseConfig(radars + "ops:\n  health_input_timeout_s: 0\n"), io::ConfigError);
  EXPECT_THROW((void)io::ParseConfig(radars + "ops:\n  health_block_timeout_s: -1\n"), io::ConfigError);
  EXPECT_THROW((void)io::ParseConfig(radars + "ops:\n  metrics_port: 1\n"), io::ConfigError);
  EXPECT_THROW((void)io::ParseConfig(radars + "dds:\n  status_topic: \"\"\n"), io::ConfigError);
  const io::ServiceConfig c = io::ParseConfig(radars + "dds:\n  status_topic: site/status\n  control_topic: site/control\n"
                                                  "ops:\n  metrics_listen: \"[::1]:9000\"\n  health_input_timeout_s: 7\n");
  EXPECT_EQ(c.dds.status_topic, "site/status");
  EXPECT_EQ(c.dds.control_topic, "site/control");
  std::string diff;
  EXPECT_TRUE(io::SameConfig(c, io::ParseConfig(io::ConfigToYaml(c)), &diff)) << diff;
}

TEST(Journal, PrioritiesFollowSyslog) {
  EXPECT_EQ(SyslogPriority(spdlog::level::debug), 7);
  EXPECT_EQ(SyslogPriority(spdlog::level::info), 6);
  EXPECT_EQ(SyslogPriority(spdlog::level::warn), 4);
  EXPECT_EQ(SyslogPriority(spdlog::level::err), 3);
  EXPECT_EQ(SyslogPriority(spdlog::level::critical), 2);
  const auto format = [](bool journal, spdlog::level::level_enum level) {
    auto f = DaemonLogFormatter(journal);
    spdlog::details::log_msg msg("ssrbiasd", level, "queue full");
    spdlog::memory_buf_t out;
    f->format(msg, out);
    return std::string(out.data(), out.size());
  };
  EXPECT_EQ(format(true, spdlog::level::warn), "<4>warning: queue full\n");
  EXPECT_EQ(format(true, spdlog::level::err), "<3>error: queue full\n");
  EXPECT_EQ(format(false, spdlog::level::info).substr(24), "ssrbiasd info: queue full\n");
}

TEST(Journal, StreamIsRecognisedOnlyWhenItIsStderr) {
  ::unsetenv("JOURNAL_STREAM");
  EXPECT_FALSE(StderrIsJournal());
  ::setenv("JOURNAL_STREAM", "1:2", 1);  // inherited, but not our stderr
  EXPECT_FALSE(StderrIsJournal());
  ::setenv("JOURNAL_STREAM", "garbage", 1);
  EXPECT_FALSE(StderrIsJournal());
  struct stat st {};
  ASSERT_EQ(fstat(2, &st), 0);
  const std::string mine = std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
  ::setenv("JOURNAL_STREAM", mine.c_str(), 1);
  EXPECT_TRUE(StderrIsJournal());
  ::unsetenv("JOURNAL_STREAM");
}

// A NOTIFY_SOCKET this test listens on, as systemd would.
class NotifySocket {
 public:
  NotifySocket() {
    path_ = "/tmp/ssrbias_ops_test_" + std::to_string(::getpid()) + ".sock";
    ::unlink(path_.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    std::strncpy(a.sun_path, path_.c_str(), sizeof a.sun_path - 1);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
  }
  ~NotifySocket() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  std::vector<std::string> Read() {
    std::vector<std::string> out;
    char buf[4096];
    for (ssize_t n; (n = ::recv(fd_, buf, sizeof buf, 0)) > 0;) out.emplace_back(buf, static_cast<std::size_t>(n));
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(Systemd, WatchdogIsPingedOnlyWhileTheLoopKeepsUp) {
  NotifySocket sock;
  ::setenv("WATCHDOG_USEC", "2000000", 1);  // WatchdogSec=2: a ping at most every 1 s
  Metrics m(TwoRadars());
  SystemdNotifier n(m, 10.0);
  ASSERT_TRUE(n.under_systemd());
  EXPECT_EQ(n.watchdog_interval(), std::chrono::seconds{2});
  n.Ready();
  EXPECT_TRUE(sock.Read().empty());  // READY=1 waits for the processing loop's first iteration
  const auto t0 = Clock::now();
  using std::chrono::milliseconds;
  n.Tick(t0, milliseconds{5});                          // READY=1, and keeping up: ping
  auto got = sock.Read();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], "READY=1\nSTATUS=running: plots in 0 out 0, blocks 0, dropped 0, R1 no_estimate, R2 no_estimate");
  EXPECT_EQ(got[1], "WATCHDOG=1");
  n.Tick(t0 + milliseconds{500}, milliseconds{5});      // within half the interval: no second ping
  n.Tick(t0 + milliseconds{1100}, milliseconds{1500});  // the oldest sample waited 1.5 s: no ping
  n.Tick(t0 + milliseconds{2500}, milliseconds{1500});
  EXPECT_TRUE(sock.Read().empty());
  n.Tick(t0 + milliseconds{2600}, milliseconds{2});     // caught up: pings again
  EXPECT_EQ(sock.Read(), std::vector<std::string>{"WATCHDOG=1"});
  EXPECT_EQ(n.pings(), 2);
  n.Tick(t0 + std::chrono::seconds{11}, milliseconds{2});  // status period 10 s: STATUS= too
  got = sock.Read();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].rfind("STATUS=plots in 0", 0), 0u);
  n.Stopping();
  EXPECT_EQ(sock.Read(), std::vector<std::string>{"STOPPING=1\nSTATUS=stopping"});
}

TEST(Systemd, OutsideSystemdNothingIsSent) {
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  Metrics m(TwoRadars());
  SystemdNotifier n(m, 10.0);
  EXPECT_FALSE(n.under_systemd());
  EXPECT_EQ(n.watchdog_interval(), Clock::duration::zero());
  n.Ready();
  n.Tick(Clock::now(), std::chrono::seconds{0});
  EXPECT_EQ(n.pings(), 0);
}

TEST(FastDdsLog, OneLinePerMessagePerPeriodWithTheSuppressedCount) {
  dds::LogRateLimiter l(10.0, 20);
  const auto t0 = dds::LogRateLimiter::Clock::now();
  std::int64_t suppressed = -1;
  ASSERT_TRUE(l.Allow("RTPS_TRANSPORT_SHM", "open port 7412: Permission denied", t0, &suppressed));
  EXPECT_EQ(suppressed, 0);
  // 545,650 of them within 18 s (the run of the issue): none printed within the period...
  int printed = 0;
  for (int i = 0; i < 545650; ++i) {
    const auto t = t0 + std::chrono::microseconds{static_cast<std::int64_t>(i) * 33};  // 18 s
    if (l.Allow("RTPS_TRANSPORT_SHM", "open port " + std::to_string(7412 + i % 9) + ": Permission denied", t,
                &suppressed)) {
      ++printed;
    }
  }
  EXPECT_EQ(printed, 1);  // the one at 10 s, saying how many it swallowed
  EXPECT_GT(suppressed, 300000);
  EXPECT_EQ(l.total_suppressed(), 545650 - 1);
  // A different message is its own group.
  EXPECT_TRUE(l.Allow("RTPS_PARTICIPANT", "other", t0 + std::chrono::seconds{19}, &suppressed));
}

TEST(FastDdsLog, ManyDistinctMessagesAreCappedPerPeriod) {
  dds::LogRateLimiter l(10.0, 20);
  const auto t0 = dds::LogRateLimiter::Clock::now();
  std::int64_t suppressed = 0;
  int printed = 0;
  for (int i = 0; i < 200; ++i) {
    if (l.Allow("cat" + std::string(1, static_cast<char>('a' + i % 26)) + std::string(1, static_cast<char>('a' + i / 26)),
                "x", t0, &suppressed)) {
      ++printed;
    }
  }
  EXPECT_LE(printed, 20);
  EXPECT_GE(printed, 15);  // 128 slots: a few categories may share one
  EXPECT_EQ(dds::LogRateLimiter::Key("c", "port 7412"), dds::LogRateLimiter::Key("c", "port 99"));
  EXPECT_NE(dds::LogRateLimiter::Key("c", "port 7412"), dds::LogRateLimiter::Key("d", "port 7412"));
}

}  // namespace
}  // namespace ssrbias::ops
