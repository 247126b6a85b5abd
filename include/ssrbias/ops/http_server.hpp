// The metrics endpoint of ssrbiasd (docs/design.md ops.metrics_listen): an HTTP server
// on its own thread answering
//   GET /metrics  Prometheus text exposition format 0.0.4 (Metrics::RenderPrometheus)
//   GET /health   200 {"status": "ok", ...} or 503 {"status": "unhealthy", ...}
// and 404 for anything else. It only reads the Metrics registry (no lock
// shared with the processing thread). cpp-httplib lives in the .cpp only.
#pragma once

#include "ssrbias/ops/metrics.hpp"

#include <memory>
#include <stdexcept>
#include <string>

namespace ssrbias::ops {

class ListenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class MetricsServer {
 public:
  /// Binds `listen` ("host:port") and starts serving. Throws ListenError
  /// (a start-up error: address malformed, in use, not local…).
  MetricsServer(const Metrics& metrics, const std::string& listen);
  ~MetricsServer();  ///< stops and joins the server thread
  MetricsServer(const MetricsServer&) = delete;
  MetricsServer& operator=(const MetricsServer&) = delete;

  /// The address actually bound ("127.0.0.1:9464").
  [[nodiscard]] const std::string& address() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssrbias::ops
