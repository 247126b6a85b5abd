// ssrbiasd --config C.yaml: the deployed bias-correction service on Fast DDS
// (DESIGN "Data flow", "DDS", "Command lines"). The service itself is
// ssrbias::dds::Service; this file is the command line, logging and signals.
//
// Exit status: 0 after SIGINT/SIGTERM (clean stop), 2 on bad usage, a bad
// config or a DDS entity that cannot be created (one line on stderr), 1 on an
// internal error.
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/service.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/ops/http_server.hpp"
#include "ssrbias/ops/systemd.hpp"
#ifdef SSRBIAS_HAVE_GEO
#include "ssrbias/geo/wgs84_projection.hpp"
#endif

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

constexpr const char* kProgram = "ssrbiasd";
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

constexpr const char* kUsage =
    "usage: ssrbiasd --config C.yaml [--log-level L] [--help]\n"
    "\n"
    "SSR bias-correction service on DDS: subscribes ssr/plots/<radar> for every\n"
    "configured radar and tracker/tracks, forwards every plot corrected on\n"
    "tracker/corrected_plots and publishes each block's estimates on\n"
    "ssr/bias/<radar>. Stops cleanly on SIGINT/SIGTERM.\n"
    "\n"
    "  --config C.yaml  service configuration (radars, estimation, dds, logging)\n"
    "  --log-level L    trace|debug|info|warn|error|critical|off (default: logging.level)\n"
    "  --help           this text\n"
    "\n"
    "Exit status: 0 clean stop, 2 bad usage, bad config or DDS set-up failure, 1 internal error.\n";

/// The command line as a plain struct (Fast DDS examples).
struct DaemonArgs {
  std::string config;
  std::string log_level;
  bool help = false;
};

void PrintError(const std::string& message) { std::fprintf(stderr, "%s: %s\n", kProgram, message.c_str()); }

bool ParseArgs(int argc, char** argv, DaemonArgs* args, std::string* error) {
  for (int i = 1; i < argc; ++i) {
    std::string_view arg = argv[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string_view::npos) {
      value = std::string(arg.substr(eq + 1));
      arg = arg.substr(0, eq);
      has_value = true;
    }
    const auto take = [&](std::string* out) {
      if (!has_value) {
        if (i + 1 >= argc) {
          *error = std::string(arg) + " needs a value";
          return false;
        }
        value = argv[++i];
      }
      if (value.empty()) {
        *error = std::string(arg) + " needs a non-empty value";
        return false;
      }
      *out = value;
      return true;
    };
    if (arg == "--config") {
      if (!take(&args->config)) return false;
    } else if (arg == "--log-level") {
      if (!take(&args->log_level)) return false;
      if (!ssrbias::io::IsValidLogLevel(args->log_level)) {
        *error = "--log-level " + args->log_level + ": must be one of trace|debug|info|warn|error|critical|off";
        return false;
      }
    } else if (arg == "--help" || arg == "-h") {
      if (has_value) {
        *error = "--help takes no value";
        return false;
      }
      args->help = true;
    } else {
      *error = "unknown argument " + std::string(argv[i]);
      return false;
    }
  }
  if (!args->help && args->config.empty()) {
    *error = "--config is required";
    return false;
  }
  return true;
}

#ifdef SSRBIAS_HAVE_GEO
// Plane positions of the sites and fixed transponders (the pair selection uses
// x_m, y_m) and the WGS-84 projection: the same steps as apps/replay.cpp.
std::shared_ptr<const ssrbias::PlaneProjection> PrepareWgs84(ssrbias::io::ServiceConfig* config) {
  const double lat0 = config->system.origin_lat_deg;
  const double lon0 = config->system.origin_lon_deg;
  ssrbias::geo::AssignPlanePositions(&config->pipeline.network.radars, lat0, lon0);
  auto& fixed = config->pipeline.network.fixed_transponders;
  for (std::size_t i = 0; i < fixed.size() && i < config->fixed_transponder_geodetic.size(); ++i) {
    ssrbias::RadarSite site;  // SitePlanePosition reads lat/lon only
    site.lat_deg = config->fixed_transponder_geodetic[i].lat_deg;
    site.lon_deg = config->fixed_transponder_geodetic[i].lon_deg;
    const ssrbias::Vec2 p = ssrbias::geo::SitePlanePosition(site, lat0, lon0);
    fixed[i].x_m = p.x();
    fixed[i].y_m = p.y();
  }
  ssrbias::geo::Wgs84Options w;
  w.origin_lat_deg = lat0;
  w.origin_lon_deg = lon0;
  w.default_height_m = config->system.default_height_m;
  return ssrbias::geo::MakeWgs84Projection(config->pipeline.network.radars, w);
}
#endif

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

int Run(const DaemonArgs& args) {
  ssrbias::io::ServiceConfig config;
  try {
    config = ssrbias::io::LoadConfig(args.config);
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  }
  // system.projection wgs84: the plane projection comes from the geo layer,
  // prepared exactly as ssrbias-replay prepares it (same estimates).
  std::shared_ptr<const ssrbias::PlaneProjection> projection;  // null: the core's flat one
  if (config.system.projection == ssrbias::io::Projection::kWgs84) {
#ifdef SSRBIAS_HAVE_GEO
    try {
      projection = PrepareWgs84(&config);
    } catch (const std::invalid_argument& e) {
      PrintError(config.path + ": " + e.what());
      return kExitBadInput;
    }
#else
    PrintError(config.path + ": system.projection = wgs84: this build has no geo layer");
    return kExitBadInput;
#endif
  }
  SetUpLogging(args.log_level.empty() ? config.logging.level : args.log_level);

  // SIGINT/SIGTERM are taken by sigtimedwait on one thread: block them here,
  // before any thread exists, so every DDS and worker thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  ssrbias::dds::ServiceOptions options;
  options.config = config;
  options.projection = projection;
  options.status_period_s = config.logging.status_period_s;
  // Operations (issue 14): the watchdog is pinged from the processing loop;
  // the notifier exists before run() starts that loop.
  std::unique_ptr<ssrbias::ops::SystemdNotifier> notifier;
  std::unique_ptr<ssrbias::ops::MetricsServer> metrics_server;
  options.loop_hook = [&notifier](auto now, auto backlog) { notifier->Tick(now, backlog); };
  std::unique_ptr<ssrbias::dds::Service> service;
  try {
    service = std::make_unique<ssrbias::dds::Service>(std::move(options));
  } catch (const ssrbias::dds::DdsError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const ssrbias::io::ConfigError& e) {
    PrintError(e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {  // options the core refuses
    PrintError(config.path + ": " + e.what());
    return kExitBadInput;
  }
  notifier = std::make_unique<ssrbias::ops::SystemdNotifier>(service->metrics(), config.logging.status_period_s);
  if (!config.ops.metrics_listen.empty()) {
    try {
      metrics_server = std::make_unique<ssrbias::ops::MetricsServer>(service->metrics(), config.ops.metrics_listen);
    } catch (const ssrbias::ops::ListenError& e) {
      PrintError(config.path + ": " + e.what());
      return kExitBadInput;
    }
    spdlog::info("metrics on http://{}/metrics, health on /health", metrics_server->address());
  }
  if (notifier->watchdog_interval() > std::chrono::steady_clock::duration::zero()) {
    spdlog::info("systemd watchdog: pinged every {} ms while the processing loop keeps up",
                 std::chrono::duration_cast<std::chrono::milliseconds>(notifier->watchdog_interval()).count() / 2);
  }
  notifier->Ready();  // DDS entities and the metrics endpoint are up: READY=1 from the loop's first iteration

  std::atomic<bool> done{false};
  std::thread waiter([&] {
    const timespec tick{0, 200 * 1000 * 1000};
    while (!done.load()) {
      const int sig = sigtimedwait(&signals, nullptr, &tick);
      if (sig == SIGINT || sig == SIGTERM) {
        spdlog::info("{} received: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
        notifier->Stopping();
        service->stop();
        return;
      }
    }
  });
  const int rc = service->run();
  done.store(true);
  waiter.join();
  metrics_server.reset();
  service.reset();  // entities deleted before the logger goes
  spdlog::shutdown();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  DaemonArgs args;
  std::string error;
  if (!ParseArgs(argc, argv, &args, &error)) {
    PrintError(error);
    std::fputs(kUsage, stderr);
    return kExitBadInput;
  }
  if (args.help) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  try {
    return Run(args);
  } catch (const std::exception& e) {
    PrintError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
