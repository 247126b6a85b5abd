// ssrbiasd, the deployed service (docs/design.md "Data flow", "DDS"): Fast DDS in,
// the core Pipeline in the middle, Fast DDS out.
//
//   ssr/plots/<radar> ──┐  listeners only enqueue     one processing thread
//   tracker/tracks ─────┤
//   ssr/adsb ───────────┼─▶ (bounded, drop-and-count) ─▶ owns the Pipeline ─┬─▶ tracker/corrected_plots
//   ssrbias/control ────┘                                                  ├─▶ ssr/bias/<radar> (per block)
//                                                                          └─▶ ssrbias/status
//
// Structure after the Fast DDS examples: a plain options struct, run()/stop(),
// every entity created and checked in the constructor (a failure throws: an
// error at start-up), shutdown by an atomic flag plus a condition variable.
// No Fast DDS header here: apps/daemon.cpp needs none.
#pragma once

#include "ssrbias/core/projection.hpp"
#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/ops/metrics.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ssrbias::dds {

struct ServiceOptions {
  io::ServiceConfig config;
  /// system.projection wgs84: the plane projection the application made with
  /// the geo layer (as ssrbias-replay does); null = the core's flat one.
  std::shared_ptr<const PlaneProjection> projection;
  /// Geodetic (ADS-B, dds.adsb_topic) → system plane: the geo layer's plane
  /// (wgs84, or flat with system.origin). Empty: every ADS-B report is
  /// refused as adsb_not_placed (counted, logged).
  io::GeodeticToPlane geodetic_to_plane;
  /// Re-sequencing window of a replayed stream, in samples.
  std::size_t reorder_capacity = 16384;
  /// A missing seq of a replayed stream is given up after this long (wall clock).
  double reorder_timeout_s = 2.0;
  /// Status line and ServiceStatus period (wall clock); config logging.status_period_s.
  double status_period_s = 10.0;
  /// Called on the processing thread once per loop iteration (at least every
  /// 100 ms) with the time and how long the oldest sample of the iteration
  /// waited in the queue: the daemon pings the systemd watchdog from it.
  std::function<void(std::chrono::steady_clock::time_point, std::chrono::steady_clock::duration)> loop_hook;
};

/// Counters of the DDS edge and the processing thread (thread-safe snapshot).
struct ServiceStats {
  std::int64_t plots_received = 0;  ///< plot samples taken by the listeners (all radars)
  std::int64_t plots_out = 0;       ///< corrected plots published
  ops::ServiceCounterValues counters{};  ///< the service's counter table (ops/service_counters.hpp)
  [[nodiscard]] std::int64_t operator[](ops::ServiceCounter c) const { return counters[static_cast<std::size_t>(c)]; }
};

class Service {
 public:
  /// Creates the Pipeline and every DDS entity. Throws (DdsError,
  /// std::invalid_argument from the Pipeline, io::ConfigError): start-up errors.
  explicit Service(ServiceOptions options);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Processes until stop(); returns 0 (clean stop).
  int run();
  /// Thread-safe; run() returns promptly after it.
  void stop();

  [[nodiscard]] ServiceStats stats() const;
  /// Counters, latencies, estimates and health (read by the metrics endpoint).
  [[nodiscard]] const ops::Metrics& metrics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// spdlog level from a config name (io::IsValidLogLevel names).
void SetLogLevel(const std::string& level);
/// Routes Fast DDS's own log (warnings and errors) into spdlog.
void RouteFastDdsLogToSpdlog();

}  // namespace ssrbias::dds
