// cpp-httplib server of the metrics endpoint (http_server.hpp).
#include "ssrbias/ops/http_server.hpp"

#include "ssrbias/io/listen_address.hpp"

#include <httplib.h>

#include <thread>

namespace ssrbias::ops {

struct MetricsServer::Impl {
  httplib::Server server;
  std::thread thread;
  std::string address;
};

MetricsServer::MetricsServer(const Metrics& metrics, const std::string& listen) : impl_(std::make_unique<Impl>()) {
  std::string host;
  int port = 0;
  std::string error;
  if (!io::ParseListenAddress(listen, &host, &port, &error)) throw ListenError("ops.metrics_listen = " + listen + ": " + error);
  httplib::Server& s = impl_->server;
  // A scrape every few seconds: one worker thread is plenty (the default pool
  // is one per core), and short timeouts keep a stuck client from holding it.
  s.new_task_queue = [] { return new httplib::ThreadPool(1); };
  s.set_read_timeout(std::chrono::seconds{5});
  s.set_write_timeout(std::chrono::seconds{5});
  s.set_keep_alive_max_count(20);
  s.set_payload_max_length(4096);
  // httplib's default sets SO_REUSEPORT: a second daemon could then bind the
  // same port and scrapes would go to either. SO_REUSEADDR only: a restart
  // rebinds at once (TIME_WAIT), a port in use is refused.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  s.Get("/metrics", [&metrics](const httplib::Request&, httplib::Response& res) {
    res.set_content(metrics.RenderPrometheus(Clock::now()), "text/plain; version=0.0.4; charset=utf-8");
  });
  s.Get("/health", [&metrics](const httplib::Request&, httplib::Response& res) {
    const auto now = Clock::now();
    res.status = metrics.health(now).ok() ? 200 : 503;
    res.set_content(metrics.RenderHealthJson(now), "application/json");
  });
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.status == 404) res.set_content("not found: try /metrics or /health\n", "text/plain");
  });
  if (!s.bind_to_port(host, port)) {
    throw ListenError("ops.metrics_listen = " + listen + ": cannot listen there (address in use, or not an address of this host)");
  }
  impl_->address = listen;
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  // stop() is a no-op until the loop runs: wait for it, so the destructor
  // cannot miss it (the loop sets is_running first thing).
  for (int i = 0; i < 5000 && !s.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds{1});
}

MetricsServer::~MetricsServer() {
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

const std::string& MetricsServer::address() const { return impl_->address; }

}  // namespace ssrbias::ops
