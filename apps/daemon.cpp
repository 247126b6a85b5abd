// ssrbiasd --config C.yaml: the deployed bias-correction service on Fast DDS
// (docs/design.md "Data flow", "DDS", "Command lines"). The service itself is
// ssrbias::dds::Service; this file is the command line, logging and signals.
//
// Exit status: 0 after SIGINT/SIGTERM (clean stop), 2 on bad usage, a bad
// config or a DDS entity that cannot be created (one line on stderr), 1 on an
// internal error.
#include "cli.hpp"
#include "plane_projection.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/service.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/ops/http_server.hpp"
#include "ssrbias/ops/systemd.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

namespace {

using ssrbias::apps::kExitBadInput;
using ssrbias::apps::kExitInternal;

constexpr const char* kProgram = "ssrbiasd";

/// The command line as a plain struct (Fast DDS examples).
struct DaemonArgs {
  std::string config;
  std::string log_level;
  std::string mode;  ///< "" = the config's dds.mode
};

void PrintError(const std::string& message) { std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str()); }

void SetUpLogging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt(kProgram);
  // Under systemd the journal stamps each line itself and takes its priority
  // from a "<N>" prefix.
  logger->set_formatter(ssrbias::ops::DaemonLogFormatter(ssrbias::ops::StderrIsJournal()));
  spdlog::set_default_logger(logger);
  ssrbias::dds::SetLogLevel(level);
  spdlog::flush_on(spdlog::level::warn);
  ssrbias::dds::RouteFastDdsLogToSpdlog();
}

// ---- option checks: the config, its plane projection, --mode

// false (one line printed) when the config or its projection is refused.
bool PrepareConfig(const DaemonArgs& args, ssrbias::io::ServiceConfig* config,
                   std::shared_ptr<const ssrbias::PlaneProjection>* projection) {
  try {
    *config = ssrbias::io::LoadConfig(args.config);
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return false;
  }
  // system.projection wgs84: the plane projection comes from the geo layer,
  // prepared exactly as ssrbias-replay prepares it (same estimates).
  try {
    *projection = ssrbias::apps::MakePlaneProjection(config);  // null: the core's flat one
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return false;
  }
  if (!args.mode.empty()) {
    config->dds.mode = args.mode == "replay" ? ssrbias::io::DaemonMode::kReplay : ssrbias::io::DaemonMode::kLive;
  }
  return true;
}

// SIGINT/SIGTERM are taken by sigtimedwait on one thread: block them here,
// before any thread exists, so every DDS and worker thread inherits the mask.
sigset_t BlockStopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

// ---- the service and its operations side

/// What runs beside the service: the systemd notifier (READY, watchdog,
/// STOPPING) and the metrics endpoint.
struct Operations {
  std::unique_ptr<ssrbias::ops::SystemdNotifier> notifier;
  std::unique_ptr<ssrbias::ops::MetricsServer> metrics_server;
};

// null (one line printed) when the service cannot be set up.
std::unique_ptr<ssrbias::dds::Service> MakeService(const ssrbias::io::ServiceConfig& config,
                                                   std::shared_ptr<const ssrbias::PlaneProjection> projection,
                                                   Operations* ops) {
  ssrbias::dds::ServiceOptions options;
  options.config = config;
  options.projection = std::move(projection);
  options.geodetic_to_plane = ssrbias::apps::MakeGeodeticToPlane(config);
  options.status_period_s = config.logging.status_period_s;
  // Operations: the watchdog is pinged from the processing loop;
  // the notifier exists before run() starts that loop.
  options.loop_hook = [ops](auto now, auto backlog) { ops->notifier->Tick(now, backlog); };
  try {
    return std::make_unique<ssrbias::dds::Service>(std::move(options));
  } catch (const ssrbias::dds::DdsError& e) {
    PrintError(e.what());
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
  } catch (const std::invalid_argument& e) {  // options the core refuses
    PrintError(config.path + ": " + e.what());
  }
  return nullptr;
}

// false (one line printed) when the metrics endpoint cannot listen.
bool StartOperations(const ssrbias::io::ServiceConfig& config, ssrbias::dds::Service& service, Operations* ops) {
  ops->notifier = std::make_unique<ssrbias::ops::SystemdNotifier>(service.metrics(), config.logging.status_period_s);
  if (!config.ops.metrics_listen.empty()) {
    try {
      ops->metrics_server = std::make_unique<ssrbias::ops::MetricsServer>(service.metrics(), config.ops.metrics_listen);
    } catch (const ssrbias::ops::ListenError& e) {
      PrintError(config.path + ": " + e.what());
      return false;
    }
    spdlog::info("metrics on http://{}/metrics, health on /health", ops->metrics_server->address());
  }
  if (ops->notifier->watchdog_interval() > std::chrono::steady_clock::duration::zero()) {
    spdlog::info("systemd watchdog: pinged every {} ms while the processing loop keeps up",
                 std::chrono::duration_cast<std::chrono::milliseconds>(ops->notifier->watchdog_interval()).count() / 2);
  }
  ops->notifier->Ready();  // DDS entities and the metrics endpoint are up: READY=1 from the loop's first iteration
  return true;
}

// The service's loop until SIGINT/SIGTERM (taken on a waiter thread).
int ServeUntilSignal(const sigset_t& signals, ssrbias::dds::Service& service, ssrbias::ops::SystemdNotifier& notifier) {
  std::atomic<bool> done{false};
  std::thread waiter([&] {
    const timespec tick{0, 200 * 1000 * 1000};
    while (!done.load()) {
      const int sig = sigtimedwait(&signals, nullptr, &tick);
      if (sig == SIGINT || sig == SIGTERM) {
        spdlog::info("{} received: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
        notifier.Stopping();
        service.stop();
        return;
      }
    }
  });
  const int rc = service.run();
  done.store(true);
  waiter.join();
  return rc;
}

int Run(const DaemonArgs& args) {
  ssrbias::io::ServiceConfig config;
  std::shared_ptr<const ssrbias::PlaneProjection> projection;
  if (!PrepareConfig(args, &config, &projection)) return kExitBadInput;
  SetUpLogging(args.log_level.empty() ? config.logging.level : args.log_level);
  const sigset_t signals = BlockStopSignals();

  Operations ops;
  std::unique_ptr<ssrbias::dds::Service> service = MakeService(config, std::move(projection), &ops);
  if (!service || !StartOperations(config, *service, &ops)) return kExitBadInput;
  // After the set-up, so that a start-up failure stays the one line above.
  spdlog::info("{} starting: config {}, DDS profiles {}", ssrbias::apps::VersionLine(kProgram), config.path,
               ssrbias::io::ResolveDdsProfilesFile(config));
  const int rc = ServeUntilSignal(signals, *service, *ops.notifier);
  ops.metrics_server.reset();
  service.reset();  // entities deleted before the logger goes
  spdlog::shutdown();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  DaemonArgs args;
  ssrbias::apps::CommandLine cli(
      kProgram, "--config C.yaml [--mode live|replay] [--log-level L] [--help] [--version]",
      "SSR bias-correction service on DDS: subscribes ssr/plots/<radar> for every\n"
      "configured radar and tracker/tracks, forwards every plot corrected on\n"
      "tracker/corrected_plots and publishes each block's estimates on\n"
      "ssr/bias/<radar>. Stops cleanly on SIGINT/SIGTERM. A live daemon refuses\n"
      "replayed streams (ssrbias-replay --dds); --mode replay serves them instead.",
      "Exit status: 0 clean stop, 2 bad usage, bad config or DDS set-up failure, 1 internal error.");
  cli.app()
      .add_option("--config", args.config, "service configuration (radars, estimation, dds, logging)")
      ->required()
      ->type_name("C.yaml")
      ->check(ssrbias::apps::NonEmpty());
  cli.app()
      .add_option("--mode", args.mode, "live|replay (default: dds.mode, live): what the daemon serves")
      ->type_name("M")
      ->check(CLI::IsMember({"live", "replay"}));
  cli.app()
      .add_option("--log-level", args.log_level, "trace|debug|info|warn|error|critical|off (default: logging.level)")
      ->type_name("L")
      ->check(ssrbias::apps::LogLevel());
  if (const int rc = cli.Parse(argc, argv); rc >= 0) return rc;
  try {
    return Run(args);
  } catch (const std::exception& e) {
    PrintError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
