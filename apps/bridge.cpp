// ssrbias-asterix-bridge: live ASTERIX over UDP ↔ the service's DDS topics
// (ssrbias/dds/bridge.hpp). This file is the command line, logging and
// signals. Exit 0 on a clean stop (SIGINT/SIGTERM), 2 on bad usage, config,
// sockets or DDS entities, 1 on an internal error.
#include "cli.hpp"

#include "ssrbias/dds/bridge.hpp"
#include "ssrbias/dds/service.hpp"  // RouteFastDdsLogToSpdlog
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace {

using ssrbias::apps::kExitBadInput;
using ssrbias::apps::kExitInternal;
using ssrbias::apps::kExitOk;

constexpr const char* kProgram = "ssrbias-asterix-bridge";

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

void PrintError(const std::string& message) { std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str()); }

struct Args {
  std::string config;
  std::vector<std::string> listen;
  std::string interface = "0.0.0.0";
  std::string corrected_to;
  std::string status_to;
  std::string source = "0/0";
  int ttl = 1;
  double duplicate_window_s = 1.0;
  double pass_hold_s = 1.0;
  double wait_for_daemon_s = 0.0;
  double stats_period_s = 10.0;
  int batch = 256;
  std::string log_level;
};

CLI::Validator Endpoint() {
  return CLI::Validator(
      [](std::string& s) {
        ssrbias::io::UdpEndpoint e;
        std::string error;
        return ssrbias::io::ParseUdpEndpoint(s, &e, &error) ? std::string() : error;
      },
      "ADDR:PORT");
}

std::string Line(const ssrbias::dds::BridgeStats& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "asterix-bridge: datagrams %llu bytes %llu malformed %llu truncated %llu decode_errors %llu "
                "records %llu duplicates %llu plots_published %llu batches_published %llu tracks_published %llu adsb_published %llu not_published %llu "
                "forwarded %llu "
                "publish_failures %llu corrected_in %llu corrected_sent %llu corrected_without_input %llu "
                "estimates_in %llu status_sent %llu datagrams_sent %llu send_failures %llu unencodable %llu",
                static_cast<unsigned long long>(s.datagrams), static_cast<unsigned long long>(s.bytes),
                static_cast<unsigned long long>(s.datagrams_malformed),
                static_cast<unsigned long long>(s.datagrams_truncated),
                static_cast<unsigned long long>(s.decode_errors), static_cast<unsigned long long>(s.records),
                static_cast<unsigned long long>(s.duplicates), static_cast<unsigned long long>(s.plots_published),
                static_cast<unsigned long long>(s.batches_published),
                static_cast<unsigned long long>(s.tracks_published),
                static_cast<unsigned long long>(s.adsb_published),
                static_cast<unsigned long long>(s.records_not_published),
                static_cast<unsigned long long>(s.records_forwarded),
                static_cast<unsigned long long>(s.publish_failures), static_cast<unsigned long long>(s.corrected_in),
                static_cast<unsigned long long>(s.corrected_sent),
                static_cast<unsigned long long>(s.corrected_without_input),
                static_cast<unsigned long long>(s.estimates_in), static_cast<unsigned long long>(s.status_sent),
                static_cast<unsigned long long>(s.datagrams_sent), static_cast<unsigned long long>(s.send_failures),
                static_cast<unsigned long long>(s.unencodable));
  std::string line = buf;
  line += " duplicate_blocks " + std::to_string(s.duplicate_blocks) + " passed " + std::to_string(s.blocks_passed) +
          " held_timeouts " + std::to_string(s.held_timeouts);
  for (std::size_t c = 0; c < s.passed_by_category.size(); ++c) {  // "passed_cat034 12": one key per category
    if (s.passed_by_category[c] == 0) continue;
    char key[32];
    std::snprintf(key, sizeof key, " passed_cat%03zu ", c);
    line += key + std::to_string(s.passed_by_category[c]);
  }
  return line;
}

int Run(const Args& args) {
  namespace io = ssrbias::io;
  ssrbias::dds::BridgeOptions o;
  try {
    o.config = io::LoadConfig(args.config);
  } catch (const io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  auto logger = spdlog::stderr_color_mt(kProgram);
  logger->set_pattern("%n: %l: %v");
  logger->set_level(spdlog::level::from_str(args.log_level.empty() ? o.config.logging.level : args.log_level));
  spdlog::set_default_logger(logger);
  ssrbias::dds::RouteFastDdsLogToSpdlog();
  for (const auto& r : o.config.pipeline.network.radars) {
    if (r.sac < 0 || r.sic < 0) spdlog::warn("radar {} has no sac/sic: no ASTERIX can be mapped to it", r.id);
  }
  std::string error;
  for (const std::string& l : args.listen) {
    io::UdpEndpoint e;
    (void)io::ParseUdpEndpoint(l, &e, &error);  // checked by the parser
    o.listen.push_back(e);
  }
  if (!args.corrected_to.empty()) (void)io::ParseUdpEndpoint(args.corrected_to, &o.corrected_to, &error);
  if (!args.status_to.empty()) (void)io::ParseUdpEndpoint(args.status_to, &o.status_to, &error);
  (void)io::asterix::ParseDataSource(args.source, &o.system);
  o.multicast_interface = args.interface;
  o.multicast_ttl = args.ttl;
  o.duplicate_window_s = args.duplicate_window_s;
  o.pass_hold_s = args.pass_hold_s;
  o.wait_for_daemon_s = args.wait_for_daemon_s;
  o.stats_period_s = args.stats_period_s;
  o.batch = args.batch;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  ssrbias::dds::BridgeStats s;
  try {
    s = ssrbias::dds::RunBridge(o, &g_stop, [](const ssrbias::dds::BridgeStats& st) { spdlog::info("{}", Line(st)); });
  } catch (const io::IoError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const ssrbias::dds::BridgeSetupError& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  // One machine-readable line at the end (tests read it).
  std::printf("%s\n", Line(s).c_str());
  std::fflush(stdout);
  spdlog::info("ssrbias-asterix-bridge stopped");
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  ssrbias::apps::CommandLine cli(
      kProgram,
      "--config C.yaml --listen ADDR:PORT [--listen ADDR:PORT ...] [--interface IP]\n"
      "                      [--send-corrected ADDR:PORT] [--send-status ADDR:PORT] [--source SAC/SIC]\n"
      "                      [--ttl N] [--duplicate-window S] [--pass-hold S] [--wait-for-daemon S] [--stats-period S]\n"
      "                      [--batch N]\n"
      "                      [--log-level L] [--help] [--version]",
      "Receives ASTERIX over UDP (CAT048 plots, CAT062 tracks; unicast or multicast groups,\n"
      "per-radar or shared ports), maps SAC/SIC to the config's radars and publishes the\n"
      "plots onto ssr/plot_batches/<radar> (one PlotBatch per data block and radar; --batch 0:\n"
      "one sample per plot on ssr/plots/<radar>) and the tracks onto tracker/tracks for ssrbiasd;\n"
      "optionally sends ssrbiasd's corrected plots back out as CAT048 (the input record with\n"
      "I048/040 corrected), every data block of another category unchanged, and its estimates\n"
      "as CAT063.",
      "Malformed datagrams are counted and skipped. Runs until SIGINT/SIGTERM; then prints\n"
      "one 'asterix-bridge:' line of counters on stdout.\n"
      "Exit status: 0 clean stop, 2 bad usage, config, socket or DDS set-up, 1 internal error.");
  CLI::App& app = cli.app();
  using ssrbias::apps::NonEmpty;
  app.add_option("--config", args.config, "service configuration (radars with sac/sic, dds section)")
      ->required()->type_name("C.yaml")->check(NonEmpty());
  app.add_option("--listen", args.listen,
                 "receive ASTERIX here: local address (0.0.0.0 all, 127.0.0.1 this host) or a multicast group; "
                 "repeat for several ports or groups")
      ->required()->type_name("ADDR:PORT")->check(Endpoint());
  app.add_option("--interface", args.interface, "local IPv4 address of the interface for multicast (default 0.0.0.0)")
      ->type_name("IP");
  app.add_option("--send-corrected", args.corrected_to, "send ssrbiasd's corrected plots here as CAT048")
      ->type_name("ADDR:PORT")->check(Endpoint());
  app.add_option("--send-status", args.status_to, "send ssrbiasd's estimates here as CAT063 (one per radar per block)")
      ->type_name("ADDR:PORT")->check(Endpoint());
  app.add_option("--source", args.source, "data source (I063/010) of the CAT063 sent (default 0/0)")
      ->type_name("SAC/SIC")->check(CLI::Validator(
          [](std::string& s) {
            ssrbias::io::asterix::DataSource d;
            return ssrbias::io::asterix::ParseDataSource(s, &d) ? std::string() : std::string("expected SAC/SIC, each 0..255");
          },
          "SAC/SIC"));
  app.add_option("--ttl", args.ttl, "multicast TTL of what is sent (default 1)")->type_name("N")->check(CLI::Range(1, 255));
  app.add_option("--duplicate-window", args.duplicate_window_s,
                 "identical records within S seconds are one (A/B redundant feeds; 0 = keep all; default 1)")
      ->type_name("S")->check(ssrbias::apps::NonNegativeNumber("keep every record"));
  app.add_option("--pass-hold", args.pass_hold_s,
                 "a data block passed through (any category but CAT048) or a CAT048 record forwarded unchanged "
                 "waits up to S seconds for the corrected plots received before it (default 1)")
      ->type_name("S")->check(ssrbias::apps::NonNegativeNumber("do not wait"));
  app.add_option("--wait-for-daemon", args.wait_for_daemon_s,
                 "at start, wait up to S seconds for ssrbiasd's endpoints before receiving (default 0)")
      ->type_name("S")->check(ssrbias::apps::NonNegativeNumber("do not wait"));
  app.add_option("--stats-period", args.stats_period_s, "log the counters every S seconds (0 = only at the end; default 10)")
      ->type_name("S")->check(ssrbias::apps::NonNegativeNumber("only at the end"));
  app.add_option("--batch", args.batch,
                 "at most N plots per PlotBatch (a data block with more is split); 0 = one sample per plot on "
                 "ssr/plots/<radar>, corrected plots read from tracker/corrected_plots (default 256)")
      ->type_name("N")->check(CLI::Range(0, 256));
  app.add_option("--log-level", args.log_level, "trace|debug|info|warn|error|critical|off (default: the config's)")
      ->type_name("L")->check(ssrbias::apps::LogLevel());
  if (const int rc = cli.Parse(argc, argv); rc >= 0) return rc;
  try {
    return Run(args);
  } catch (const std::exception& e) {
    PrintError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
