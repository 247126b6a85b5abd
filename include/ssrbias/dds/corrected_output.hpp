// The service's outputs on DDS: a checked write (back-pressure retried,
// a stuck reader given up after 10 s, both counted and logged), the listener
// that counts an output's matched readers, and the corrected plots (single
// samples, batches, or both, as readers are matched).
#pragma once

#include "ssrbias/core/types.hpp"
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/io/config.hpp"

#include "ssrbias_msgs.h"

#include <atomic>
#include <cstdint>
#include <string>

namespace ssrbias::dds {

/// Counts the matched readers of an output writer.
class OutputListener final : public fdds::DataWriterListener {
 public:
  explicit OutputListener(std::string topic) : topic_(std::move(topic)) {}
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
  [[nodiscard]] int readers() const { return readers_.load(std::memory_order_relaxed); }

 private:
  std::string topic_;
  std::atomic<int> readers_{0};
};

/// write() of the processing thread: KEEP_ALL writers block while a reader
/// is behind (back-pressure, zero loss); a reader that stays stuck for 10 s
/// is a fault: the sample is dropped and that is said.
class CheckedWriter {
 public:
  CheckedWriter(const std::atomic<bool>* stopping, LogRateLimiter* limiter) : stopping_(stopping), limiter_(limiter) {}
  /// true: written. `what`: the topic, for the log.
  bool Write(fdds::DataWriter* writer, void* sample, const char* what);
  [[nodiscard]] std::int64_t retries() const { return retries_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::int64_t failures() const { return failures_.load(std::memory_order_relaxed); }
  [[nodiscard]] LogRateLimiter& limiter() const { return *limiter_; }

 private:
  const std::atomic<bool>* stopping_;
  LogRateLimiter* limiter_;
  std::atomic<std::int64_t> retries_{0}, failures_{0};
};

/// The corrected plots. A plot goes on the single-plot topic when a reader of
/// it is matched (or no reader of either: then to the single topic), and into
/// the pending batch when a reader of the batch topic is matched; the batch
/// goes out on Flush() (end of the loop pass, before a block's publication:
/// the estimates never overtake a corrected plot) and when full.
class CorrectedOutput {
 public:
  static constexpr std::size_t kBatchPlots = 256;

  CorrectedOutput(const io::ServiceConfig& cfg, CheckedWriter* writer);
  /// Creates the two writers (KEEP_LAST live, KEEP_ALL in replay mode). The
  /// listeners are this object's: it must outlive the participant's endpoints.
  void Open(Participant& p);

  /// `corrected` of the plot `input` that came on the topic of `radar`
  /// (-1: unknown). true: the plot went out (the caller counts it: Metrics::PlotOut).
  bool Forward(const CorrectedPlot& corrected, const msg::Plot& input, RadarIndex radar);
  /// Writes the pending batch, if any.
  void Flush();

  [[nodiscard]] std::int64_t batches_out() const { return batches_out_.load(std::memory_order_relaxed); }

 private:
  const io::ServiceConfig& cfg_;
  CheckedWriter* writer_;
  OutputListener single_listener_, batch_listener_;
  fdds::DataWriter* single_ = nullptr;
  fdds::DataWriter* batch_ = nullptr;
  msg::CorrectedPlot sample_;       // scratch (processing thread)
  msg::CorrectedPlotBatch pending_;  // corrected plots of this loop pass
  std::atomic<std::int64_t> batches_out_{0};
};

}  // namespace ssrbias::dds
