// The daemon's own counters at the DDS edge and around the pipeline, each
// declared once (the companion of core/counters.hpp, which holds the
// pipeline's): SSRBIAS_SERVICE_COUNTERS is the one list. The service bumps
// the one ServiceCounters instance that Metrics owns; /metrics, the named
// ServiceStatus fields (dds/status_counters.cpp), Service::stats() and the
// status line all read it. No second copy is kept anywhere.
//
// Columns: X(name, Prometheus name, unit, help)
//   name            the enumerator and the ServiceStatus field (IDL)
//   Prometheus name its /metrics counter family
//
// Per-radar counts (plots received, taken, refused by reason, published)
// live in Metrics' per-radar table, which has the radar label; their totals
// are sums of it (Metrics::plots_received_total, plots_out_total).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

// clang-format off
#define SSRBIAS_SERVICE_COUNTERS(X)                                                                                  \
  X(tracks_received, "ssrbias_tracks_received_total", "samples", "Track samples taken from the tracks topic.")      \
  X(invalid_samples, "ssrbias_invalid_samples_total", "samples", "Samples refused at the DDS edge (all radars).")   \
  X(dropped_queue_full, "ssrbias_input_dropped_total", "samples", "Samples dropped because the input queue was full.") \
  X(write_retries, "ssrbias_write_retries_total", "writes", "DataWriter::write retried because readers were behind.") \
  X(write_failures, "ssrbias_write_failures_total", "samples", "Samples given up after write() was refused for 10 s.") \
  X(sequence_gaps, "ssrbias_sequence_gaps_total", "samples", "Replayed samples skipped after the reorder timeout.")  \
  X(late_samples, "ssrbias_late_samples_total", "samples", "Replayed samples older than the reorder window.")        \
  X(streams_finished, "ssrbias_streams_finished_total", "streams", "Replayed streams finished (END_OF_STREAM handled).") \
  X(replay_refused, "ssrbias_replay_refused_total", "samples",                                                       \
    "Live mode: samples of replayed streams refused (never estimated or forwarded).")                               \
  X(batches_received, "ssrbias_plot_batches_received_total", "batches", "PlotBatch samples taken by the listeners.") \
  X(batches_out, "ssrbias_corrected_batches_out_total", "batches", "CorrectedPlotBatch samples published.")          \
  X(estimates_published, "ssrbias_estimates_published_total", "samples", "BiasEstimate samples published.")         \
  X(checkpoint_failures, "ssrbias_checkpoint_failures_total", "checkpoints", "Checkpoints that could not be written.") \
  X(adsb_in, "ssrbias_adsb_received_total", "samples", "AdsbReport samples taken from the ADS-B topic.")            \
  X(adsb_invalid, "ssrbias_adsb_invalid_total", "samples",                                                           \
    "AdsbReport samples refused at the DDS edge (never reach the core).")                                           \
  X(adsb_accepted, "ssrbias_adsb_accepted_total", "samples", "AdsbReport samples checked, placed and given to the pipeline.") \
  X(participants_authenticated, "ssrbias_dds_participants_authenticated_total", "participants",                     \
    "dds.security: remote participants that passed authentication (0 without security).")                          \
  X(participants_rejected, "ssrbias_dds_participants_rejected_total", "participants",                               \
    "dds.security: remote participants that failed authentication (bad, expired or foreign credentials).")         \
  X(security_denied, "ssrbias_dds_security_denied_total", "refusals",                                                \
    "dds.security: refusals logged by the security plugins (an endpoint its permissions do not allow, a failed "    \
    "handshake, a message that does not verify).")
// clang-format on

namespace ssrbias::ops {

enum class ServiceCounter : int {
#define SSRBIAS_SERVICE_COUNTER_ENUM(name, metric, unit, help) name,
  SSRBIAS_SERVICE_COUNTERS(SSRBIAS_SERVICE_COUNTER_ENUM)
#undef SSRBIAS_SERVICE_COUNTER_ENUM
  kCount
};
inline constexpr std::size_t kServiceCounterCount = static_cast<std::size_t>(ServiceCounter::kCount);

struct ServiceCounterInfo {
  const char* name;
  const char* metric;
  const char* unit;
  const char* help;
};

inline constexpr std::array<ServiceCounterInfo, kServiceCounterCount> kServiceCounterTable = {{
#define SSRBIAS_SERVICE_COUNTER_ENTRY(name, metric, unit, help) {#name, metric, unit, help},
    SSRBIAS_SERVICE_COUNTERS(SSRBIAS_SERVICE_COUNTER_ENTRY)
#undef SSRBIAS_SERVICE_COUNTER_ENTRY
}};

/// A value of every service counter, in table order.
using ServiceCounterValues = std::array<std::int64_t, kServiceCounterCount>;

/// The counters themselves: relaxed atomics, written from the DDS listener
/// threads and the processing thread, read from any thread.
class ServiceCounters {
 public:
  void Add(ServiceCounter c, std::int64_t n = 1) { at(c).fetch_add(n, std::memory_order_relaxed); }
  /// For a count kept elsewhere (the input queue's drops, the security plugins'): copied in.
  void Set(ServiceCounter c, std::int64_t n) { at(c).store(n, std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t Get(ServiceCounter c) const {
    return v_[static_cast<std::size_t>(c)].load(std::memory_order_relaxed);
  }
  [[nodiscard]] ServiceCounterValues Read() const {
    ServiceCounterValues out{};
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = v_[i].load(std::memory_order_relaxed);
    return out;
  }

 private:
  std::atomic<std::int64_t>& at(ServiceCounter c) { return v_[static_cast<std::size_t>(c)]; }
  std::array<std::atomic<std::int64_t>, kServiceCounterCount> v_{};
};

}  // namespace ssrbias::ops
