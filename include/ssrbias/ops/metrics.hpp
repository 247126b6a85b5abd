// Operational metrics of ssrbiasd: counters (the tables of core/counters.hpp
// and ops/service_counters.hpp), latency histograms,
// the published estimates and the health verdict, rendered in the Prometheus
// text exposition format (names ssrbias_*) by the HTTP endpoint
// (ops/http_server.hpp) and read for systemd's STATUS= line.
//
// Threads. Everything is written by the processing thread except
// PlotReceived/TrackReceived and the service counters (DDS listener threads
// too); everything is read by the HTTP thread. The writers never wait for a
// reader: the per-radar counters are relaxed atomics (single writer: load +
// store, no locked read-modify-write on the per-plot path), the service
// counters relaxed fetch_adds (several writers, a few per sample at most),
// the per-block estimates a seqlock the reader retries, and the processing
// thread copies the pipeline's counters in once per loop iteration. No lock
// is shared with the HTTP thread.
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/ops/service_counters.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ssrbias::ops {

using Clock = std::chrono::steady_clock;

/// A counter with one writer thread: Add is a relaxed load + store (no lock
/// prefix), readable from any thread.
class Counter {
 public:
  void Add(std::int64_t n = 1) { v_.store(v_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed); }
  void Set(std::int64_t n) { v_.store(n, std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t Get() const { return v_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::int64_t> v_{0};
};

/// Latency histogram with fixed bounds (seconds), one writer thread.
class LatencyHistogram {
 public:
  /// Upper bounds of the buckets, 10 µs … 1 s (1-2.5-5 steps), then +Inf.
  static constexpr std::array<double, 16> kBounds = {1e-5,   2.5e-5, 5e-5, 1e-4, 2.5e-4, 5e-4, 1e-3, 2.5e-3,
                                                     5e-3,   1e-2,   2.5e-2, 5e-2, 0.1,    0.25, 0.5,  1.0};
  void Observe(Clock::duration d);
  struct Snapshot {
    std::array<std::int64_t, kBounds.size() + 1> counts{};  ///< per bucket, not cumulative; last = +Inf
    std::int64_t count = 0;
    double sum_s = 0.0;
  };
  [[nodiscard]] Snapshot Read() const;

 private:
  std::array<Counter, kBounds.size() + 1> buckets_{};
  Counter count_;
  Counter sum_ns_;
};

/// Stages of the per-plot path timed by the service.
enum class Stage : int {
  kQueue = 0,  ///< listener took the sample → processing thread starts on it
  kProcess,    ///< Pipeline::Process (validate, correct, pair, and a block solve when the plot closes one)
  kWrite,      ///< corrected-plot DataWriter::write
  kTotal,      ///< plot in (listener) → corrected plot out (written)
  kCount
};
const char* ToString(Stage s);

struct MetricsOptions {
  std::vector<std::string> radars;          ///< radar ids, by RadarIndex
  std::vector<std::string> reject_reasons;  ///< names of the reasons a plot is refused, by index
  double block_period_s = 60.0;             ///< estimation.block_period_s (health default)
  /// Inputs are live while a plot was received within this many seconds.
  double health_input_timeout_s = 30.0;
  /// Estimates are fresh while a block fired within this many seconds (wall
  /// clock); 0 = 3 × block_period_s.
  double health_block_timeout_s = 0.0;
  std::string version;                      ///< ssrbias_build_info{version=...}
};

/// The /health verdict.
struct Health {
  bool inputs_live = false;
  bool estimates_fresh = false;
  bool processing_alive = false;  ///< the processing loop iterated within 5 s
  double last_plot_age_s = -1.0;  ///< -1: none yet
  double last_block_age_s = -1.0;
  double loop_age_s = -1.0;
  [[nodiscard]] bool ok() const { return inputs_live && estimates_fresh && processing_alive; }
};

class Metrics {
 public:
  explicit Metrics(MetricsOptions options);
  ~Metrics();
  Metrics(const Metrics&) = delete;
  Metrics& operator=(const Metrics&) = delete;

  // ---- DDS listener threads -------------------------------------------------
  void PlotReceived(RadarIndex radar);
  void TrackReceived();

  // ---- processing thread ----------------------------------------------------
  /// A plot the processing thread took (after the edge checks or not).
  void PlotIn(RadarIndex radar) { PerRadar(radar).in.Add(); }
  void PlotRejected(RadarIndex radar, int reason);
  void PlotOut(RadarIndex radar) { PerRadar(radar).out.Add(); }
  void ObserveStage(Stage s, Clock::duration d) { stages_[static_cast<std::size_t>(s)].Observe(d); }
  /// Once per processing-loop iteration: the pipeline's counters, the queue.
  void LoopIteration(Clock::time_point now, const Counters& pipeline, std::size_t queue_batch,
                     std::int64_t queue_dropped);
  /// The service's own counters (ops/service_counters.hpp), bumped in place
  /// by the service from any thread: the one copy /metrics renders.
  ServiceCounters& service_counters() { return service_; }
  [[nodiscard]] const ServiceCounters& service_counters() const { return service_; }
  /// Per radar, from the pipeline's radar health: the plots served by a track.
  void SetRadarHealth(const std::vector<RadarHealth>& health);
  /// After every block: the estimates, each pair's observability figures.
  void OnBlock(const BlockReport& report, Clock::time_point now);

  // ---- any thread (HTTP) ------------------------------------------------------
  [[nodiscard]] Health health(Clock::time_point now) const;
  /// Prometheus text exposition format 0.0.4.
  [[nodiscard]] std::string RenderPrometheus(Clock::time_point now) const;
  /// {"status": "ok"|"unhealthy", ...}: the /health body.
  [[nodiscard]] std::string RenderHealthJson(Clock::time_point now) const;
  /// One line for systemd's STATUS=: plots in/out, blocks, each radar's status.
  [[nodiscard]] std::string StatusLine() const;
  [[nodiscard]] const MetricsOptions& options() const { return opt_; }

  /// Read by the tests and StatusLine.
  [[nodiscard]] std::int64_t plots_out_total() const;
  [[nodiscard]] std::int64_t plots_received_total() const;
  [[nodiscard]] std::int64_t blocks() const { return pipeline_[CounterIndex(&Counters::blocks)].Get(); }

 private:
  struct Radar {
    std::atomic<std::int64_t> received{0};  // several listener threads: fetch_add
    Counter in, out;
    Counter served;                 // plots served by a track (RadarHealth)
    std::vector<Counter> rejected;  // by reason
  };
  Radar& PerRadar(RadarIndex r) {
    return r >= 0 && static_cast<std::size_t>(r) < radars_.size() ? *radars_[static_cast<std::size_t>(r)] : *radars_.back();
  }
  struct Estimates;  // seqlock-protected per-block snapshot
  class Writer;      // exposition text
  void RenderPerRadar(Writer& w) const;
  void RenderCounters(Writer& w) const;
  void RenderLatencies(Writer& w) const;
  void RenderEstimates(Writer& w) const;
  void RenderHealth(Writer& w, Clock::time_point now) const;

  MetricsOptions opt_;
  std::vector<std::unique_ptr<Radar>> radars_;  // + one "unknown" slot at the end
  std::array<LatencyHistogram, static_cast<std::size_t>(Stage::kCount)> stages_{};
  std::array<Counter, kCounterCount> pipeline_{};  // the pipeline's, in table order (core/counters.hpp)
  ServiceCounters service_;
  Counter queue_batch_, queue_high_water_;
  // Steady-clock nanoseconds (0 = never).
  std::atomic<std::int64_t> last_received_ns_{0}, first_received_ns_{0}, last_block_ns_{0}, last_loop_ns_{0};
  std::int64_t start_unix_s_ = 0;
  std::unique_ptr<Estimates> estimates_;
};

/// The counters of both tables as "name value" pairs, in table order, the
/// zeros left out (the daemon's status line).
[[nodiscard]] std::string CountersLine(const Counters& pipeline, const ServiceCounterValues& service);

}  // namespace ssrbias::ops
