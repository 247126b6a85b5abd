// ServiceStatus (ssrbiasd's status topic) and the periodic status line: the
// pipeline's counters and the service's own, filled in one place and written.
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/corrected_output.hpp"
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/ops/metrics.hpp"

#include "ssrbias_msgs.h"

#include <chrono>
#include <cstdint>

namespace ssrbias::dds {

/// The service's side of a status: the stream it is in. Its counters are the
/// service counter table that ops::Metrics holds (ops/service_counters.hpp).
struct ServiceSide {
  std::uint32_t stream = 0;        ///< replayed stream (0: live)
  std::uint64_t last_seq = 0;      ///< last seq processed (announced last seq at the end)
  std::int64_t stream_plots_out = 0;
  std::int64_t stream_gaps = 0;
  bool replay_mode = false;
  TimeS last_block_time = kNaN;    ///< data time of the last block published
};

class StatusPublisher {
 public:
  StatusPublisher(const io::ServiceConfig& cfg, CheckedWriter* writer);
  /// Creates the status writer (the listener is this object's).
  void Open(Participant& p);

  /// Fills and writes a ServiceStatus; `end_of_stream`: the final one of a
  /// replayed stream, with the estimates of every radar and transponder.
  void Publish(const ServiceSide& side, const Pipeline& pipeline, const ops::Metrics& metrics, bool end_of_stream);

  /// The stream of `side`, every counter of both tables (dds/status_counters.hpp)
  /// and the radars' health into `s` (every status).
  static void FillCounters(const ServiceSide& side, const Pipeline& pipeline, const ops::Metrics& metrics,
                           msg::ServiceStatus* s);
  /// The final estimates (end of stream): radars, transponders, ADS-B radars.
  void FillEstimates(const ServiceSide& side, const Pipeline& pipeline, msg::ServiceStatus* s) const;

  /// Longest Pipeline::Process and corrected-plot write of the status period.
  void ObserveProcess(std::chrono::steady_clock::duration d) { process_max_ = std::max(process_max_, d); }
  void ObserveWrite(std::chrono::steady_clock::duration d) { write_max_ = std::max(write_max_, d); }
  /// The status line (log): rates since the last one, counters, estimates.
  void LogLine(const Pipeline& pipeline, const ops::Metrics& metrics, std::chrono::steady_clock::time_point now);
  void StartPeriod(std::chrono::steady_clock::time_point now) { last_line_at_ = now; }

 private:
  const io::ServiceConfig& cfg_;
  CheckedWriter* writer_;
  OutputListener listener_;
  fdds::DataWriter* status_ = nullptr;
  std::chrono::steady_clock::duration process_max_{}, write_max_{};
  std::chrono::steady_clock::time_point last_line_at_{};
  std::int64_t last_line_plots_ = 0;
};

}  // namespace ssrbias::dds
