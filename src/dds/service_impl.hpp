// ssrbiasd's processing core (service.hpp): the parts it wires and the DDS
// input listeners. Private to src/dds (service.cpp: construction, DDS wiring
// and the loop; service_process.cpp: what each sample does).
//
// Ordering and the offline equality (docs/design.md "Command lines"):
//  - live samples (stream 0, seq 0) are processed in arrival order;
//  - a replayed stream is processed in `seq` order (StreamSequencer), which
//    is the order of the offline replay's time merge of plots and tracks;
//  - StreamControl END_OF_STREAM fires the block in progress
//    (Pipeline::Finish, as offline at the end of the file) once every seq up
//    to last_seq has been processed, then ServiceStatus.end_of_stream carries
//    the final counters and transponder estimates for the replay's summary.
#pragma once

#include "ssrbias/dds/service.hpp"

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/corrected_output.hpp"
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/input_queue.hpp"
#include "ssrbias/dds/log_rate_limiter.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/overload_shedder.hpp"
#include "ssrbias/dds/status_publisher.hpp"
#include "ssrbias/dds/stream_sequencer.hpp"
#include "ssrbias/dds/warm_start.hpp"
#include "ssrbias/ops/metrics.hpp"

#include "ssrbias_msgs.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

namespace ssrbias::dds {

using Clock = std::chrono::steady_clock;

struct InputEvent {
  std::variant<msg::Plot, msg::TrackState, msg::StreamControl, msg::AdsbReport> sample;
  RadarIndex radar = -1;         ///< radar of the topic a plot came on
  Clock::time_point received{};  ///< taken by the listener (metrics: queue and total latency)
};

struct Service::Impl final : StreamSequencer<InputEvent>::Sink {
  template <class Msg>
  class InputListener;

  explicit Impl(ServiceOptions o);
  ~Impl() override;

  // Edge (listener threads): `m` taken on the topic of `radar` (-1: not a
  // radar's) into the queue, through the listener's scratch event `e`.
  template <class Msg>
  void Enqueue(RadarIndex radar, const Msg& m, InputEvent* e);
  void Enqueue(RadarIndex radar, const msg::PlotBatch& batch, InputEvent* e);

  // Wiring (service.cpp).
  void OpenEndpoints();
  void OpenInputs(Participant& p);
  void Worker();
  void PublishStatus(bool end_of_stream);
  void PublishMetrics(Clock::time_point now, std::size_t batch);
  void CopyExternalCounters();
  [[nodiscard]] ServiceSide Side(bool end_of_stream) const;

  // What each sample does (service_process.cpp).
  void Dispatch(const InputEvent& e);
  void Process(const InputEvent& e) override;
  void OnStreamStart(std::uint32_t stream) override;
  void OnStreamFinish(std::uint32_t stream) override;
  void ProcessPlot(const msg::Plot& m, RadarIndex topic_radar, Clock::time_point received, bool may_shed);
  void RefuseAtEdge(const msg::Plot& m, RadarIndex topic_radar, EdgeError err);
  void Forward(const CorrectedPlot& corrected, const msg::Plot& m, RadarIndex radar);
  void ProcessTrack(const msg::TrackState& m);
  void ProcessAdsb(const msg::AdsbReport& m);
  bool RefuseReplayed(std::uint32_t stream);
  void HandleBlockReports();
  void PublishBlock(const BlockReport& report);
  void LogBiasJumps(const BlockReport& report);
  void WaitForBlockAcknowledged(const BlockReport& report);
  void LogDrops();

  ServiceOptions opt;
  const io::ServiceConfig& cfg;
  const bool replay_mode;
  Pipeline pipeline;
  std::atomic<bool> stopping{false};
  std::mutex stop_mutex;
  std::condition_variable stop_cv;

  // One limiter for every log line of the service: at most one line per
  // message and 10 s, the next says how many were suppressed.
  LogRateLimiter limiter{10.0, 200};
  InputQueue<InputEvent> queue;
  WarmStart warm_start;
  StreamSequencer<InputEvent> sequencer;
  OverloadShedder shedder;
  ops::Metrics metrics;  // /metrics, /health, systemd STATUS= (ops layer)

  // The service's counters: the table metrics owns (ops/service_counters.hpp),
  // bumped in place; the parts' own counts are copied in (CopyExternalCounters).
  ops::ServiceCounters& edge = metrics.service_counters();
  using SC = ops::ServiceCounter;
  std::array<std::atomic<std::int64_t>, static_cast<int>(AdsbEdgeError::kCount)> adsb_invalid_by_reason{};
  std::atomic<bool> dropped_pending{false};

  // Processing thread.
  std::int64_t stream_plots_out = 0;  // corrected plots of the current replayed stream
  std::uint64_t status_seq = 0;       // sequencer.next_seq() at the last ServiceStatus
  std::uint32_t refused_stream = 0;
  std::vector<std::uint64_t> lane_dropped_logged;
  TimeS last_block_time = kNaN;
  msg::BiasEstimate bias_msg;  // scratch

  // DDS. Listeners (in the outputs too) are declared before the participant,
  // so they outlive the readers and writers that call them (members are
  // destroyed in reverse).
  CheckedWriter writer;
  CorrectedOutput corrected_out;
  StatusPublisher status;
  std::vector<std::unique_ptr<InputListener<msg::Plot>>> plot_listeners;
  std::vector<std::unique_ptr<InputListener<msg::PlotBatch>>> batch_listeners;
  std::unique_ptr<InputListener<msg::TrackState>> track_listener;
  std::unique_ptr<InputListener<msg::StreamControl>> control_listener;
  std::unique_ptr<InputListener<msg::AdsbReport>> adsb_listener;
  std::vector<std::unique_ptr<OutputListener>> bias_listeners;
  std::unique_ptr<Participant> participant;
  std::vector<fdds::DataWriter*> bias_writers;
  std::vector<fdds::DataReader*> readers;

  std::thread worker;
};

// Listener of one input topic: takes every sample and hands it to Enqueue
// (single samples: one input event; a radar's batch: one per plot, all pushed
// under one lock), nothing else.
template <class Msg>
class Service::Impl::InputListener final : public fdds::DataReaderListener {
 public:
  InputListener(Impl* impl, RadarIndex radar, std::string topic)
      : impl_(impl), radar_(radar), topic_(std::move(topic)) {}

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) impl_->Enqueue(radar_, sample_, &event_);  // else dispose / unregister
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    spdlog::debug("{}: {} writer(s) matched", topic_, s.current_count);
  }

 private:
  Impl* impl_;
  RadarIndex radar_;
  std::string topic_;
  Msg sample_;  // reused: keeps the deserialisation allocation-free
  InputEvent event_;
};

template <class Msg>
void Service::Impl::Enqueue(RadarIndex radar, const Msg& m, InputEvent* e) {
  e->radar = radar;
  e->sample = m;
  e->received = Clock::now();
  if constexpr (std::is_same_v<Msg, msg::Plot>) {
    metrics.PlotReceived(radar);
  } else if constexpr (std::is_same_v<Msg, msg::TrackState>) {
    metrics.TrackReceived();
  } else if constexpr (std::is_same_v<Msg, msg::AdsbReport>) {
    edge.Add(SC::adsb_in);
  }
  // Each radar's plots have their own lane; tracks and control share the last.
  const std::size_t lane = radar >= 0 ? static_cast<std::size_t>(radar) : queue.lanes() - 1;
  if (!queue.TryPush(*e, lane)) dropped_pending.store(true, std::memory_order_relaxed);
}

// A radar's batch: the per-sample DDS cost is paid once per batch, not once per plot.
inline void Service::Impl::Enqueue(RadarIndex radar, const msg::PlotBatch& batch, InputEvent* e) {
  const auto& plots = batch.plots();
  const auto received = Clock::now();
  edge.Add(SC::batches_received);
  for (std::size_t i = 0; i < plots.size(); ++i) metrics.PlotReceived(radar);
  const std::size_t pushed = queue.PushEach(plots.size(), static_cast<std::size_t>(radar), [&](std::size_t i) {
    e->radar = radar;
    e->sample = plots[i];
    e->received = received;
    return *e;
  });
  if (pushed < plots.size()) dropped_pending.store(true, std::memory_order_relaxed);
}

}  // namespace ssrbias::dds
