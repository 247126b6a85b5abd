// ssrbiasd: DDS edge + processing thread around the core Pipeline (service.hpp).
//
// Ordering and the offline equality (DESIGN "Command lines", issue 5):
//  - live samples (stream 0, seq 0) are processed in arrival order;
//  - a replayed stream is processed in `seq` order (ReorderBuffer), which is
//    the order of the offline replay's time merge of plots and tracks;
//  - StreamControl END_OF_STREAM fires the block in progress
//    (Pipeline::Finish, as offline at the end of the file) once every seq up
//    to last_seq has been processed, then ServiceStatus.end_of_stream carries
//    the final counters and transponder estimates for the replay's summary.
#include "ssrbias/io/checkpoint.hpp"

#include <cstdio>
#include "ssrbias/dds/service.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/input_queue.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/reorder_buffer.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/ops/metrics.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

namespace ssrbias::dds {
namespace {

using Clock = std::chrono::steady_clock;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

struct InputEvent {
  std::variant<msg::Plot, msg::TrackState, msg::StreamControl, msg::AdsbReport> sample;
  RadarIndex radar = -1;  ///< radar of the topic a plot came on
  Clock::time_point received{};  ///< taken by the listener (metrics: queue and total latency)
};

/// At most one log line per key and period; the next one says how many were
/// suppressed (bad input must never flood the log).
class RateLimiter {
 public:
  explicit RateLimiter(double period_s) : period_(std::chrono::duration<double>(period_s)) {}
  /// true: log now; *suppressed = messages swallowed since the last one.
  bool Allow(int key, std::int64_t* suppressed) {
    Entry& e = entries_[static_cast<std::size_t>(key) % entries_.size()];
    const auto now = Clock::now();
    if (e.last.time_since_epoch().count() != 0 && now - e.last < period_) {
      ++e.suppressed;
      return false;
    }
    *suppressed = e.suppressed;
    e.suppressed = 0;
    e.last = now;
    return true;
  }

 private:
  struct Entry {
    Clock::time_point last{};
    std::int64_t suppressed = 0;
  };
  std::chrono::duration<double> period_;
  std::array<Entry, 64> entries_{};
};

// Rate-limiter keys.
enum LogKey : int {
  kLogEdge = 0,                       // + EdgeError
  kLogReject = 8,                     // + Reject
  kLogTrack = 24,
  kLogDropped,
  kLogWriteRetry,
  kLogLate,
  kLogGap,
  kLogWriteFail,
  kLogShed,
  kLogRefused,
  kLogAdsb = 32,                      // + AdsbEdgeError (32..38)
  kLogBiasJump = 39,
  kLogDroppedLane = 40,               // + lane (radar), modulo the limiter's table
};

// Metrics reasons: the pipeline's Reject reasons, then the DDS edge's as edge_*.
constexpr int kRejectReasons = static_cast<int>(Reject::kCount) - 1;
int MetricsReason(Reject r) { return static_cast<int>(r) - 1; }
int MetricsReason(EdgeError e) { return kRejectReasons + static_cast<int>(e) - 1; }
// Then the service's own: estimation shed under overload.
constexpr int kMetricsShed = kRejectReasons + static_cast<int>(EdgeError::kCount) - 1;

ops::MetricsOptions MetricsOptionsFor(const io::ServiceConfig& cfg) {
  ops::MetricsOptions m;
  for (const RadarSite& r : cfg.pipeline.network.radars) m.radars.push_back(r.id);
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) m.reject_reasons.emplace_back(ToString(static_cast<Reject>(r)));
  for (int e = 1; e < static_cast<int>(EdgeError::kCount); ++e) {
    m.reject_reasons.push_back(std::string("edge_") + ToString(static_cast<EdgeError>(e)));
  }
  m.reject_reasons.emplace_back("shed");
  m.block_period_s = cfg.pipeline.estimation.block_period_s;
  m.health_input_timeout_s = cfg.ops.health_input_timeout_s;
  m.health_block_timeout_s = cfg.ops.health_block_timeout_s;
  return m;
}

}  // namespace

struct Service::Impl {
  // Listener of one input topic: takes every sample and enqueues it, nothing else.
  template <class Msg>
  class InputListener final : public fdds::DataReaderListener {
   public:
    InputListener(Impl* impl, RadarIndex radar, std::string topic)
        : impl_(impl), radar_(radar), topic_(std::move(topic)) {}

    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) continue;  // dispose / unregister
        event_.radar = radar_;
        event_.sample = sample_;
        event_.received = Clock::now();
        impl_->Enqueue<Msg>(event_);
      }
    }
    void on_subscription_matched(fdds::DataReader*,
                                 const fdds::SubscriptionMatchedStatus& s) override {
      spdlog::debug("{}: {} writer(s) matched", topic_, s.current_count);
    }

   private:
    Impl* impl_;
    RadarIndex radar_;
    std::string topic_;
    Msg sample_;
    InputEvent event_;
  };

  // Listener of a radar's batch topic: each plot of the batch becomes one
  // input event, all pushed under one lock (the per-sample DDS cost is paid
  // once per batch, not once per plot).
  class BatchListener final : public fdds::DataReaderListener {
   public:
    BatchListener(Impl* impl, RadarIndex radar, std::string topic)
        : impl_(impl), radar_(radar), topic_(std::move(topic)) {}

    void on_data_available(fdds::DataReader* reader) override {
      fdds::SampleInfo info;
      while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
        if (!info.valid_data) continue;
        const auto& plots = sample_.plots();
        const auto received = Clock::now();
        impl_->plots_received.fetch_add(static_cast<std::int64_t>(plots.size()), std::memory_order_relaxed);
        impl_->batches_received.fetch_add(1, std::memory_order_relaxed);
        for (std::size_t i = 0; i < plots.size(); ++i) impl_->metrics.PlotReceived(radar_);
        const std::size_t pushed = impl_->queue.PushEach(plots.size(), static_cast<std::size_t>(radar_),
                                                         [&](std::size_t i) {
                                                           event_.radar = radar_;
                                                           event_.sample = plots[i];
                                                           event_.received = received;
                                                           return event_;
                                                         });
        if (pushed < plots.size()) impl_->dropped_pending.store(true, std::memory_order_relaxed);
      }
    }
    void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
      spdlog::debug("{}: {} writer(s) matched", topic_, s.current_count);
    }

   private:
    Impl* impl_;
    RadarIndex radar_;
    std::string topic_;
    msg::PlotBatch sample_;
    InputEvent event_;
  };

  // Counts the matched readers of an output: the corrected plots go on the
  // single-plot topic, the batch topic, or both, as readers are matched.
  class OutputListener final : public fdds::DataWriterListener {
   public:
    explicit OutputListener(std::string topic) : topic_(std::move(topic)) {}
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& s) override {
      readers_.store(s.current_count, std::memory_order_relaxed);
      spdlog::debug("{}: {} reader(s) matched", topic_, s.current_count);
    }
    [[nodiscard]] int readers() const { return readers_.load(std::memory_order_relaxed); }

   private:
    std::string topic_;
    std::atomic<int> readers_{0};
  };

  explicit Impl(ServiceOptions o);
  ~Impl();

  template <class Msg>
  void Enqueue(const InputEvent& e) {
    if constexpr (std::is_same_v<Msg, msg::Plot>) {
      plots_received.fetch_add(1, std::memory_order_relaxed);
      metrics.PlotReceived(e.radar);
    } else if constexpr (std::is_same_v<Msg, msg::TrackState>) {
      tracks_received.fetch_add(1, std::memory_order_relaxed);
      metrics.TrackReceived();
    } else if constexpr (std::is_same_v<Msg, msg::AdsbReport>) {
      adsb_received.fetch_add(1, std::memory_order_relaxed);
    }
    // Each radar's plots have their own lane; tracks and control share the last.
    const std::size_t lane = e.radar >= 0 ? static_cast<std::size_t>(e.radar) : queue.lanes() - 1;
    if (!queue.TryPush(e, lane)) dropped_pending.store(true, std::memory_order_relaxed);
  }

  void Worker();
  void Dispatch(const InputEvent& e);
  void Sequenced(const InputEvent& e, std::uint32_t stream, std::uint64_t seq);
  void Process(const InputEvent& e);
  void HandleBlockReports();
  void Forward(const msg::Plot& m, RadarIndex radar);
  void FlushBatch();
  void ProcessPlot(const msg::Plot& m, RadarIndex topic_radar, Clock::time_point received, bool may_shed);
  bool ShouldShed(Clock::duration waited);
  bool RefuseReplayed(std::uint32_t stream);
  void LogDrops();
  void ProcessTrack(const msg::TrackState& m);
  void ProcessAdsb(const msg::AdsbReport& m);
  void HandleControl(const msg::StreamControl& c);
  void StartStream(std::uint32_t stream);
  void Pump(Clock::time_point now);
  void Drain();
  void FinishStream();
  bool Finished(std::uint32_t stream) const;
  void PublishBlock(const BlockReport& report);
  void PublishStatus(bool end_of_stream);
  void PublishMetrics(Clock::time_point now, std::size_t batch);
  void StatusLine(Clock::time_point now);
  bool Write(fdds::DataWriter* writer, void* sample, const char* what);

  ServiceOptions opt;
  const io::ServiceConfig& cfg;
  Pipeline pipeline;
  std::atomic<std::int64_t> checkpoint_failures{0};
  std::atomic<bool> stopping{false};
  std::mutex stop_mutex;
  std::condition_variable stop_cv;

  InputQueue<InputEvent> queue;
  ReorderBuffer<InputEvent> reorder;
  RateLimiter limiter{10.0};

  // Replayed-stream state (processing thread only).
  std::uint32_t stream = 0;
  std::deque<std::uint32_t> finished_streams;  // last few, to ignore stragglers
  bool end_pending = false;
  std::uint64_t end_last_seq = 0;
  Clock::time_point progress_at{};             // last time reorder.next() moved
  std::uint64_t progress_seq = 0;
  std::uint64_t status_seq = 0;                // reorder.next() at the last ServiceStatus
  std::int64_t stream_plots_out = 0;
  std::int64_t stream_gaps = 0;
  Clock::time_point last_sequenced_at{};
  bool stream_idle = false;
  static constexpr auto kStreamIdleTimeout = std::chrono::seconds{30};

  // Counters (atomics: read by stats() from other threads).
  std::atomic<std::int64_t> plots_received{0}, tracks_received{0}, invalid{0}, plots_out{0},
      estimates_out{0}, write_retries{0}, write_failures{0}, gaps{0}, late{0},
      streams_finished{0};
  std::atomic<bool> dropped_pending{false};
  std::atomic<std::int64_t> replay_refused{0};
  std::atomic<std::int64_t> adsb_received{0}, adsb_invalid{0}, adsb_accepted{0};
  std::array<std::atomic<std::int64_t>, static_cast<int>(AdsbEdgeError::kCount)> adsb_invalid_by_reason{};
  std::atomic<std::int64_t> batches_received{0}, batches_out{0};

  // Replay isolation (dds.mode) and overload shedding (processing thread).
  const bool replay_mode;
  const Clock::duration shed_after;
  bool shedding = false;
  std::int64_t shed_at_start = 0;  // plots_shed when the episode began
  Clock::time_point shed_since{};
  std::uint32_t refused_stream = 0;
  std::vector<std::uint64_t> lane_dropped_logged;
  ops::Metrics metrics;  // /metrics, /health, systemd STATUS= (ops layer)

  TimeS last_block_time = kNaN;

  // Status line bookkeeping.
  Clock::duration period_process_max{};  // longest Pipeline::Process (a block solve) this period
  Clock::duration period_write_max{};    // longest corrected-plot write() this period
  Clock::time_point last_status_at{};
  std::int64_t last_status_plots = 0;

  // Scratch samples (processing thread).
  CorrectedPlot corrected;
  msg::CorrectedPlot corrected_msg;
  msg::CorrectedPlotBatch batch_msg;          // pending corrected plots of this loop pass
  msg::BiasEstimate bias_msg;
  InputEvent ready;

  // DDS. Listeners are declared before the participant, so they outlive the
  // readers and writers that call them (members are destroyed in reverse).
  std::vector<std::unique_ptr<InputListener<msg::Plot>>> plot_listeners;
  std::vector<std::unique_ptr<BatchListener>> batch_listeners;
  std::unique_ptr<InputListener<msg::TrackState>> track_listener;
  std::unique_ptr<InputListener<msg::StreamControl>> control_listener;
  std::unique_ptr<InputListener<msg::AdsbReport>> adsb_listener;
  std::vector<std::unique_ptr<OutputListener>> output_listeners;
  std::unique_ptr<Participant> participant;
  fdds::DataWriter* corrected_writer = nullptr;
  fdds::DataWriter* corrected_batch_writer = nullptr;
  OutputListener* corrected_listener = nullptr;
  OutputListener* corrected_batch_listener = nullptr;
  std::vector<fdds::DataWriter*> bias_writers;
  fdds::DataWriter* status_writer = nullptr;
  std::vector<fdds::DataReader*> readers;

  std::thread worker;
};

Service::Impl::Impl(ServiceOptions o)
    : opt(std::move(o)),
      cfg(opt.config),
      pipeline(cfg.pipeline, opt.projection),
      queue(static_cast<std::size_t>(cfg.dds.input_queue_capacity), cfg.pipeline.network.radars.size() + 1),
      reorder(opt.reorder_capacity),
      replay_mode(cfg.dds.mode == io::DaemonMode::kReplay),
      shed_after(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.dds.shed_backlog_s))),
      lane_dropped_logged(cfg.pipeline.network.radars.size() + 1, 0),
      metrics(MetricsOptionsFor(cfg)) {
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (radars[r].id.size() > 32) {
      throw DdsError("radars[" + std::to_string(r) + "].id \"" + radars[r].id +
                     "\": longer than 32 characters, the bound of Plot.radar on DDS");
    }
  }
  // Warm restart (DESIGN state.checkpoint): what was estimated before a
  // restart applies from the first plot. An unusable file does not stop the
  // service: it is set aside and the service starts from no estimate.
  if (!cfg.state.checkpoint.empty()) {
    std::string error;
    io::RemoveStaleCheckpointTemporaries(cfg.state.checkpoint);
    const auto cp = io::LoadCheckpoint(cfg.state.checkpoint, &error);
    bool refused = !cp && !error.empty();
    if (cp) {
      if (pipeline.Resume(*cp, &error)) {
        if (pipeline.resumed_full_state()) {
          spdlog::info("resumed from {}: {} radars, {} transponders, block {} (full state)", cfg.state.checkpoint,
                       cp->radars.size(), cp->transponders.size(), cp->blocks);
        } else {
          spdlog::warn("resumed from {}: {} radars, block {} (estimates only, conservative: {})",
                       cfg.state.checkpoint, cp->radars.size(), cp->blocks, pipeline.resume_note());
        }
      } else {
        error = cfg.state.checkpoint + ": " + error;
        refused = true;
      }
    }
    if (refused) {  // kept for inspection, never resumed
      std::string merror;
      const std::string aside = io::MoveCheckpointAside(cfg.state.checkpoint, &merror);
      if (aside.empty()) spdlog::error("{}; {}; starting from no estimate", error, merror);
      else spdlog::error("{}; moved aside to {}, starting from no estimate", error, aside);
    }
    // Written once now: an unwritable state directory is found at start, not
    // after the first hour of data (the state resumed, or none, is kept).
    std::string werror;
    if (!io::SaveCheckpoint(cfg.state.checkpoint, pipeline.Checkpoint(), &werror)) throw io::ConfigError(werror);
  }

  participant = std::make_unique<Participant>(ParticipantOptionsFrom(cfg, "ssrbiasd"));
  Participant& p = *participant;
  const fdds::StatusMask reader_mask =
      fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched();
  const fdds::StatusMask writer_mask = fdds::StatusMask::publication_matched();

  // Outputs first: the processing thread may publish as soon as it starts.
  auto out_listener = [&](const std::string& topic) {
    output_listeners.push_back(std::make_unique<OutputListener>(topic));
    return output_listeners.back().get();
  };
  // Live, a consumer that stops must not block the writer (KEEP_LAST);
  // a replay's recorder must get everything (KEEP_ALL back-pressure).
  corrected_listener = out_listener(cfg.dds.corrected_topic);
  corrected_writer = p.CreateOutputWriter(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic),
                                          replay_mode ? kCorrectedReplayWriterProfile : kCorrectedWriterProfile,
                                          corrected_listener, writer_mask);
  corrected_batch_listener = out_listener(cfg.dds.corrected_batches_topic);
  corrected_batch_writer =
      p.CreateOutputWriter(p.Topic<msg::CorrectedPlotBatchPubSubType>(cfg.dds.corrected_batches_topic),
                           replay_mode ? kCorrectedBatchReplayWriterProfile : kCorrectedBatchWriterProfile,
                           corrected_batch_listener, writer_mask);
  batch_msg.plots().reserve(256);
  for (const RadarSite& site : radars) {
    const std::string topic = BiasTopic(cfg.dds, site.id);
    bias_writers.push_back(p.CreateOutputWriter(p.Topic<msg::BiasEstimatePubSubType>(topic),
                                          kBiasWriterProfile, out_listener(topic), writer_mask));
  }
  status_writer = p.CreateOutputWriter(p.Topic<msg::ServiceStatusPubSubType>(cfg.dds.status_topic),
                                 kStatusWriterProfile, out_listener(cfg.dds.status_topic), writer_mask);

  for (std::size_t r = 0; r < radars.size(); ++r) {
    const std::string topic = PlotsTopic(cfg.dds, radars[r].id);
    plot_listeners.push_back(
        std::make_unique<InputListener<msg::Plot>>(this, static_cast<RadarIndex>(r), topic));
    readers.push_back(p.CreateReader(p.Topic<msg::PlotPubSubType>(topic), kInputReaderProfile,
                                     plot_listeners.back().get(), reader_mask));
  }
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const std::string topic = PlotBatchesTopic(cfg.dds, radars[r].id);
    batch_listeners.push_back(std::make_unique<BatchListener>(this, static_cast<RadarIndex>(r), topic));
    readers.push_back(p.CreateReader(p.Topic<msg::PlotBatchPubSubType>(topic), kBatchReaderProfile,
                                     batch_listeners.back().get(), reader_mask));
  }
  track_listener = std::make_unique<InputListener<msg::TrackState>>(this, -1, cfg.dds.tracks_topic);
  readers.push_back(p.CreateReader(p.Topic<msg::TrackStatePubSubType>(cfg.dds.tracks_topic),
                                   kInputReaderProfile, track_listener.get(), reader_mask));
  adsb_listener = std::make_unique<InputListener<msg::AdsbReport>>(this, -1, cfg.dds.adsb_topic);
  // adsb.enabled false (a site without an ADS-B feed): no subscription, and
  // the pipeline's ADS-B stage is off (issue 12).
  if (cfg.pipeline.adsb.enabled) {
    try {
      readers.push_back(p.CreateReader(p.Topic<msg::AdsbReportPubSubType>(cfg.dds.adsb_topic), kInputReaderProfile,
                                       adsb_listener.get(), reader_mask));
    } catch (const DdsError& e) {
      // A site's DDS Security permissions that predate the ADS-B topic (issue 13)
      // must not stop the service: ADS-B input is off, and the log says why.
      if (!cfg.dds.security.enabled) throw;
      spdlog::warn("{}: ADS-B input off ({}); grant ssrbiasd subscribe on it to use ADS-B", cfg.dds.adsb_topic,
                   e.what());
    }
  }
  control_listener = std::make_unique<InputListener<msg::StreamControl>>(this, -1, cfg.dds.control_topic);
  readers.push_back(p.CreateReader(p.Topic<msg::StreamControlPubSubType>(cfg.dds.control_topic),
                                   kControlReaderProfile, control_listener.get(), reader_mask));
}

Service::Impl::~Impl() {
  stopping.store(true);
  queue.Close();
  if (worker.joinable()) worker.join();
  // Endpoints go first so no listener runs while the members it touches die.
  if (participant) participant->DeleteEndpoints();
}

bool Service::Impl::Write(fdds::DataWriter* writer, void* sample, const char* what) {
  // KEEP_ALL writers block while a reader is behind (back-pressure, zero
  // loss); a reader that stays stuck for 10 s is a fault: drop and say so.
  const WriteResult w = WriteReliable(writer, sample, &stopping, std::chrono::seconds{10});
  if (w.retries > 0) {
    write_retries.fetch_add(w.retries, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogWriteRetry, &suppressed)) {
      spdlog::warn("{}: readers behind, write retried {} time(s) ({} similar suppressed)", what,
                   w.retries, suppressed);
    }
  }
  if (!w.ok) {
    write_failures.fetch_add(1, std::memory_order_relaxed);
    if (!stopping.load()) {
      std::int64_t suppressed = 0;
      if (limiter.Allow(kLogWriteFail, &suppressed)) {
        spdlog::error("{}: write() refused for 10 s (a reader is stuck): sample dropped ({} similar suppressed)",
                      what, suppressed);
      }
    }
    return false;
  }
  return true;
}

// ---- processing thread -----------------------------------------------------

void Service::Impl::Worker() {
  std::vector<InputEvent> batch;
  batch.reserve(queue.capacity());
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::max(0.1, opt.status_period_s)));
  constexpr auto kProgressPeriod = std::chrono::milliseconds{50};
  const std::uint64_t kProgressSeqs = std::max<std::uint64_t>(1, opt.reorder_capacity / 8);
  last_status_at = Clock::now();
  auto next_status = last_status_at + period;
  auto next_progress = last_status_at + kProgressPeriod;
  PublishStatus(false);  // at once: a replay reads the block count before it starts
  PublishMetrics(last_status_at, 0);  // /health: the loop is alive from the start
  // Busy (the last batch held several samples: they come faster than we
  // wake): collect for a short while instead of being woken for every
  // sample. A wake-up is two context switches, tens of µs of CPU on a
  // virtualised host; at 50,000 plots/s that alone is a good part of a core.
  // Otherwise block until the next sample arrives: a lone plot is not delayed.
  constexpr auto kBusyPoll = std::chrono::microseconds{100};
  bool busy = false;
  while (true) {
    if (busy && !stopping.load(std::memory_order_relaxed)) std::this_thread::sleep_for(kBusyPoll);
    const auto deadline =
        busy ? Clock::now() : std::min({next_status, next_progress, Clock::now() + std::chrono::milliseconds{100}});
    const bool open = queue.PopAll(&batch, deadline);
    busy = batch.size() >= 2;
    const auto woke = Clock::now();
    const Clock::duration backlog = batch.empty() ? Clock::duration::zero() : woke - batch.front().received;
    for (const InputEvent& e : batch) Dispatch(e);
    FlushBatch();
    const auto now = Clock::now();
    Pump(now);
    PublishMetrics(now, batch.size());
    if (opt.loop_hook) opt.loop_hook(now, backlog);
    if (dropped_pending.exchange(false, std::memory_order_relaxed)) LogDrops();
    if (now >= next_status) {
      StatusLine(now);
      PublishStatus(false);
      next_status = now + period;
      next_progress = now + kProgressPeriod;
    } else if (const bool replaying = stream != 0 && !Finished(stream) && !stream_idle;
               now >= next_progress || (replaying && reorder.next() >= status_seq + kProgressSeqs)) {
      // A replay in progress paces itself on the processed seq: every 50 ms,
      // and every kProgressSeqs seqs processed (at 500,000 plots/s the 50 ms
      // alone would hold a replay to its window per 50 ms).
      if (replaying) PublishStatus(false);
      next_progress = now + kProgressPeriod;
    }
    if (!open) break;
  }
}

void Service::Impl::Dispatch(const InputEvent& e) {
  // Live samples (seq 0) are processed as they come and may be shed under
  // overload; a replayed stream's are re-sequenced and never shed (the
  // replay's flow control bounds their backlog) — and refused outright by a
  // live daemon (replay isolation).
  if (const auto* plot = std::get_if<msg::Plot>(&e.sample)) {
    if (plot->seq() == 0) {
      ProcessPlot(*plot, e.radar, e.received, true);
    } else if (!RefuseReplayed(plot->stream())) {
      Sequenced(e, plot->stream(), plot->seq());
    }
  } else if (const auto* track = std::get_if<msg::TrackState>(&e.sample)) {
    if (track->seq() == 0) {
      ProcessTrack(*track);
    } else if (!RefuseReplayed(track->stream())) {
      Sequenced(e, track->stream(), track->seq());
    }
  } else if (const auto* adsb = std::get_if<msg::AdsbReport>(&e.sample)) {
    if (adsb->seq() == 0) {
      ProcessAdsb(*adsb);
    } else if (!RefuseReplayed(adsb->stream())) {
      Sequenced(e, adsb->stream(), adsb->seq());
    }
  } else {
    const auto& c = std::get<msg::StreamControl>(e.sample);
    if (c.stream() != 0 && RefuseReplayed(c.stream())) return;
    if (c.kind() == msg::CONTROL_INTERN && c.seq() != 0) {
      Sequenced(e, c.stream(), c.seq());
    } else {
      HandleControl(c);
    }
  }
}

bool Service::Impl::RefuseReplayed(std::uint32_t s) {
  if (replay_mode) return false;
  replay_refused.fetch_add(1, std::memory_order_relaxed);
  std::int64_t suppressed = 0;
  if (s != refused_stream || limiter.Allow(kLogRefused, &suppressed)) {
    refused_stream = s;
    spdlog::error(
        "replayed stream {:08x} refused: this ssrbiasd serves live traffic (dds.mode: live), and a replay would mix "
        "its plots into the live estimates, checkpoint and tracker feed; replay onto a daemon started with "
        "--mode replay, or on another dds.domain_id ({} refused sample(s) so far)",
        s, replay_refused.load(std::memory_order_relaxed));
  }
  return true;
}

// Overload (issue 9): a live plot that waited in its input queue longer than
// dds.shed_backlog_s is still corrected and forwarded at once, but kept out
// of estimation, until the backlog has fallen below half of that
// (hysteresis: no flapping at the threshold).
bool Service::Impl::ShouldShed(Clock::duration waited) {
  const std::int64_t shed_now = pipeline.counters().plots_shed;
  if (!shedding && waited > shed_after) {
    shedding = true;
    shed_at_start = shed_now;
    shed_since = Clock::now();
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogShed, &suppressed)) {
      spdlog::warn("overload: a plot waited {:.1f} ms in the input queue (dds.shed_backlog_s {} s): estimation shed, "
                   "every plot still corrected and forwarded (status shed) ({} similar suppressed)",
                   std::chrono::duration<double, std::milli>(waited).count(), cfg.dds.shed_backlog_s, suppressed);
    }
  } else if (shedding && waited < shed_after / 2) {
    shedding = false;
    spdlog::info("overload over after {:.1f} s: {} plot(s) kept out of estimation",
                 std::chrono::duration<double>(Clock::now() - shed_since).count(), shed_now - shed_at_start);
  }
  return shedding;
}

void Service::Impl::LogDrops() {
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t lane = 0; lane < queue.lanes(); ++lane) {
    const std::uint64_t dropped = queue.dropped(lane);
    if (dropped == lane_dropped_logged[lane]) continue;
    std::int64_t suppressed = 0;
    if (!limiter.Allow(kLogDroppedLane + static_cast<int>(lane % 16), &suppressed)) continue;
    lane_dropped_logged[lane] = dropped;
    spdlog::warn("input queue of {} full ({} samples): {} sample(s) dropped so far ({} similar suppressed)",
                 lane < radars.size() ? PlotsTopic(cfg.dds, radars[lane].id) : std::string("tracks and control"),
                 queue.capacity(), dropped, suppressed);
  }
}

bool Service::Impl::Finished(std::uint32_t s) const {
  return std::find(finished_streams.begin(), finished_streams.end(), s) != finished_streams.end();
}

void Service::Impl::StartStream(std::uint32_t s) {
  if (stream != 0 && !Finished(stream)) {
    // A new replay while another was unfinished: process what is buffered of
    // the old one (gaps skipped) and forget it.
    while (!reorder.empty()) {
      const auto skipped = reorder.SkipGap();
      gaps.fetch_add(static_cast<std::int64_t>(skipped), std::memory_order_relaxed);
      Drain();
    }
    spdlog::warn("replayed stream {:08x} abandoned unfinished: stream {:08x} started", stream, s);
    finished_streams.push_back(stream);
  }
  stream = s;
  stream_idle = false;
  reorder.Reset(1);
  end_pending = false;
  stream_plots_out = 0;
  stream_gaps = 0;
  progress_at = Clock::now();
  progress_seq = 1;
  status_seq = 1;
  spdlog::info("replayed stream {:08x} started", s);
}

void Service::Impl::Sequenced(const InputEvent& e, std::uint32_t s, std::uint64_t seq) {
  last_sequenced_at = Clock::now();
  stream_idle = false;
  if (s != stream) {
    if (Finished(s)) {  // straggler of a finished stream
      late.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    StartStream(s);
  }
  auto r = reorder.Put(seq, e);
  while (r == ReorderBuffer<InputEvent>::Insert::kTooFarAhead) {
    // Beyond the window: give up on the oldest gap (or, empty, jump to seq).
    std::uint64_t skipped = 0;
    if (reorder.empty()) {
      skipped = seq - reorder.next();
      reorder.Reset(seq);
    } else {
      skipped = reorder.SkipGap();
      Drain();
    }
    gaps.fetch_add(static_cast<std::int64_t>(skipped), std::memory_order_relaxed);
    stream_gaps += static_cast<std::int64_t>(skipped);
    r = reorder.Put(seq, e);
  }
  if (r == ReorderBuffer<InputEvent>::Insert::kLate ||
      r == ReorderBuffer<InputEvent>::Insert::kDuplicate) {
    late.fetch_add(1, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogLate, &suppressed)) {
      spdlog::warn("stream {:08x}: seq {} arrived after its turn (expected {}), dropped ({} similar suppressed)",
                   s, seq, reorder.next(), suppressed);
    }
    return;
  }
  Drain();
}

void Service::Impl::Drain() {
  while (reorder.PopReady(&ready)) Process(ready);
}

void Service::Impl::Process(const InputEvent& e) {
  if (const auto* plot = std::get_if<msg::Plot>(&e.sample)) {
    ProcessPlot(*plot, e.radar, e.received, false);
  } else if (const auto* track = std::get_if<msg::TrackState>(&e.sample)) {
    ProcessTrack(*track);
  } else if (const auto* adsb = std::get_if<msg::AdsbReport>(&e.sample)) {
    ProcessAdsb(*adsb);
  } else if (const auto* c = std::get_if<msg::StreamControl>(&e.sample)) {
    // The offline readers' numbering of aircraft (idl: CONTROL_INTERN).
    if (c->kind() == msg::CONTROL_INTERN) pipeline.aircraft().Intern(c->identity().to_string());
  }
}

void Service::Impl::Pump(Clock::time_point now) {
  if (stream == 0 || Finished(stream)) return;
  if (!stream_idle && reorder.empty() && !end_pending && now - last_sequenced_at > kStreamIdleTimeout) {
    // Nothing for a while and no END_OF_STREAM: a quiet stretch of the
    // recording, or a replay that went away. Stop the progress statuses; the
    // next sample of the stream resumes it, another stream replaces it.
    stream_idle = true;
    spdlog::info("replayed stream {:08x}: no sample for {} s (idle)", stream,
                 std::chrono::duration_cast<std::chrono::seconds>(kStreamIdleTimeout).count());
  }
  if (reorder.next() != progress_seq) {
    progress_seq = reorder.next();
    progress_at = now;
  }
  const bool waiting = !reorder.empty() || (end_pending && reorder.next() <= end_last_seq);
  if (waiting && now - progress_at > std::chrono::duration<double>(opt.reorder_timeout_s)) {
    std::uint64_t skipped = 0;
    if (!reorder.empty()) {
      skipped = reorder.SkipGap();
    } else {  // end announced, the tail never came
      skipped = end_last_seq + 1 - reorder.next();
      reorder.Reset(end_last_seq + 1);
    }
    gaps.fetch_add(static_cast<std::int64_t>(skipped), std::memory_order_relaxed);
    stream_gaps += static_cast<std::int64_t>(skipped);
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogGap, &suppressed)) {
      spdlog::warn("stream {:08x}: {} sample(s) from seq {} never arrived within {} s, skipped",
                   stream, skipped, progress_seq, opt.reorder_timeout_s);
    }
    Drain();
    progress_seq = reorder.next();
    progress_at = now;
  }
  if (end_pending && reorder.next() > end_last_seq) FinishStream();
}

void Service::Impl::ProcessPlot(const msg::Plot& m, RadarIndex topic_radar, Clock::time_point received,
                                bool may_shed) {
  Plot plot;
  metrics.PlotIn(topic_radar);
  const EdgeError err = FromMsg(m, topic_radar, cfg.pipeline.network, &pipeline.aircraft(), &plot);
  if (err != EdgeError::kNone) {
    invalid.fetch_add(1, std::memory_order_relaxed);
    metrics.PlotRejected(topic_radar, MetricsReason(err));
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogEdge + static_cast<int>(err), &suppressed)) {
      spdlog::warn("plot refused at the DDS edge: {} (radar field \"{}\" on {}) ({} similar suppressed)",
                   ToString(err), m.radar().c_str(),
                   topic_radar >= 0 ? PlotsTopic(cfg.dds, cfg.pipeline.network.radars[static_cast<std::size_t>(topic_radar)].id)
                                    : std::string("?"),
                   suppressed);
    }
    // Forwarded as measured all the same: the tracker never loses a plot.
    corrected = CorrectedPlot{};
    corrected.status = PlotStatus::kUnknownRadar;
    corrected.range_corrected_m = m.range_m();
    corrected.azimuth_corrected_rad = m.azimuth_deg() * kDegToRad;
    corrected.x_m = corrected.y_m = kNaN;
    corrected.time_corrected_s = m.time_s();
    Forward(m, topic_radar);
    return;
  }
  const auto t0 = Clock::now();
  const bool shed = may_shed && ShouldShed(t0 - received);
  const Reject reject = shed ? pipeline.Shed(plot, &corrected) : pipeline.Process(plot, &corrected);
  const auto t1 = Clock::now();
  if (shed && reject == Reject::kNone) metrics.PlotRejected(topic_radar, kMetricsShed);
  period_process_max = std::max(period_process_max, t1 - t0);
  metrics.ObserveStage(ops::Stage::kQueue, t0 - received);
  metrics.ObserveStage(ops::Stage::kProcess, t1 - t0);
  if (reject != Reject::kNone) {
    metrics.PlotRejected(topic_radar, MetricsReason(reject));
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogReject + static_cast<int>(reject), &suppressed)) {
      spdlog::warn("plot rejected: {} (radar {}, t={}, range={}, az={}) ({} similar suppressed)",
                   ToString(reject), m.radar().c_str(), m.time_s(), m.range_m(), m.azimuth_deg(),
                   suppressed);
    }
  }
  // Every plot goes out, corrected or with the status that says why not.
  Forward(m, plot.radar);
  const auto t2 = Clock::now();
  period_write_max = std::max(period_write_max, t2 - t1);
  metrics.ObserveStage(ops::Stage::kWrite, t2 - t1);
  metrics.ObserveStage(ops::Stage::kTotal, t2 - received);
  HandleBlockReports();
}

// A corrected plot goes on the single-plot topic when a reader of it is
// matched (or no reader of either: then as before, to the single topic), and
// into the pending batch when a reader of the batch topic is matched; the
// batch goes out at the end of the loop pass, when full, and before a
// block's publication (so the estimates never overtake a corrected plot).
void Service::Impl::Forward(const msg::Plot& m, RadarIndex radar) {
  ToMsg(corrected, m, &corrected_msg);
  if (!corrected_msg.input().radar().size() && radar >= 0) {
    corrected_msg.input().radar(cfg.pipeline.network.radars[static_cast<std::size_t>(radar)].id);
  }
  const bool to_batch = corrected_batch_listener->readers() > 0;
  const bool to_single = corrected_listener->readers() > 0 || !to_batch;
  bool out = false;
  if (to_single && Write(corrected_writer, &corrected_msg, "tracker/corrected_plots")) out = true;
  if (to_batch) {
    batch_msg.plots().push_back(corrected_msg);
    if (!to_single) out = true;  // counted when the batch is written
    if (batch_msg.plots().size() >= 256) FlushBatch();
  }
  if (out) {
    plots_out.fetch_add(1, std::memory_order_relaxed);
    if (m.stream() != 0 && m.stream() == stream) ++stream_plots_out;
    metrics.PlotOut(radar);
  }
}

void Service::Impl::FlushBatch() {
  if (batch_msg.plots().empty()) return;
  if (Write(corrected_batch_writer, &batch_msg, "tracker/corrected_plot_batches")) {
    batches_out.fetch_add(1, std::memory_order_relaxed);
  }
  batch_msg.plots().clear();
}

// The blocks this plot closed, after its corrected plot is out: publication
// and the checkpoint never delay the correction path (core hands the reports
// back as values).
void Service::Impl::HandleBlockReports() {
  if (!pipeline.has_reports()) return;
  FlushBatch();
  for (const BlockReport& report : pipeline.TakeReports()) PublishBlock(report);
  if (!cfg.state.checkpoint.empty()) {
    std::string error;
    if (!io::SaveCheckpoint(cfg.state.checkpoint, pipeline.Checkpoint(), &error)) {
      checkpoint_failures.fetch_add(1, std::memory_order_relaxed);
      spdlog::error("{}", error);
    }
  }
}

// ADS-B (issue 13): checked and placed on the system plane at the edge; a bad
// sample is counted by reason, logged (rate-limited) and never reaches the core.
void Service::Impl::ProcessAdsb(const msg::AdsbReport& m) {
  AdsbReport report;
  const AdsbEdgeError e = FromMsg(m, opt.geodetic_to_plane, &report);
  if (e != AdsbEdgeError::kNone) {
    adsb_invalid.fetch_add(1, std::memory_order_relaxed);
    adsb_invalid_by_reason[static_cast<std::size_t>(e)].fetch_add(1, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogAdsb + static_cast<int>(e), &suppressed)) {
      spdlog::warn("{}: ADS-B report refused ({}): address {:06X}, t={}, lat/lon {}/{}, nacp {}, nic {}{} "
                   "({} similar suppressed)",
                   cfg.dds.adsb_topic, ToString(e), m.address(), m.time_s(), m.lat_deg(), m.lon_deg(), m.nacp(),
                   m.nic(),
                   e == AdsbEdgeError::kNotPlaced && !opt.geodetic_to_plane
                       ? ": no geodetic -> plane function (system.projection flat without system.origin)"
                       : "",
                   suppressed);
    }
    return;
  }
  adsb_accepted.fetch_add(1, std::memory_order_relaxed);
  (void)pipeline.OnAdsb(report);  // quality / order refusals counted by the core (AdsbCounters)
}

void Service::Impl::ProcessTrack(const msg::TrackState& m) {
  TrackState track;
  FromMsg(m, &pipeline.aircraft(), &track);
  if (!pipeline.OnTrack(track)) {
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogTrack, &suppressed)) {
      spdlog::warn("track rejected (track_id \"{}\", t={}, v=({}, {})) ({} similar suppressed)",
                   m.track_id().c_str(), m.time_s(), m.vx_mps(), m.vy_mps(), suppressed);
    }
  }
}

void Service::Impl::HandleControl(const msg::StreamControl& c) {
  if (c.kind() != msg::CONTROL_END_OF_STREAM || c.stream() == 0) return;
  if (Finished(c.stream())) return;  // repeated END
  if (c.stream() != stream) StartStream(c.stream());  // empty stream, or all of it lost
  end_pending = true;
  end_last_seq = c.last_seq();
  progress_at = Clock::now();
  spdlog::info("replayed stream {:08x}: end announced at seq {}", stream, end_last_seq);
  Pump(progress_at);
}

void Service::Impl::FinishStream() {
  FlushBatch();
  end_pending = false;
  pipeline.Finish();
  HandleBlockReports();
  // As the offline run at its end (io/offline.cpp): the plots still waiting for
  // their ADS-B bracket drained, the judge and the reference solved once more,
  // so the final status's ADS-B section is the offline summary's. Only when
  // the stream brought ADS-B: without it nothing changes.
  if (adsb_accepted.load(std::memory_order_relaxed) > 0) pipeline.JudgeAdsb();
  finished_streams.push_back(stream);
  if (finished_streams.size() > 16) finished_streams.pop_front();
  streams_finished.fetch_add(1, std::memory_order_relaxed);
  PublishStatus(true);
  const Counters& n = pipeline.counters();
  spdlog::info("replayed stream {:08x} finished: {} plots out, {} gaps; totals: plots {} rejected {} pairs {} blocks {}",
               stream, stream_plots_out, stream_gaps, n.plots_in, n.plots_rejected(), n.pairs,
               n.blocks);
}

void Service::Impl::PublishBlock(const BlockReport& report) {
  last_block_time = report.time_s;
  metrics.OnBlock(report, Clock::now());
  const auto& radars = cfg.pipeline.network.radars;
  // A detected bias jump (issue 10): one line per event, rate-limited.
  for (std::size_t r = 0; r < radars.size() && r < report.radar_reports.size() && r < report.radars.size(); ++r) {
    if (!report.radar_reports[r].jump) continue;
    std::int64_t suppressed = 0;
    if (limiter.Allow(kLogBiasJump, &suppressed)) {
      const RadarEstimate& e = report.radars[r];
      spdlog::warn("radar {}: bias jump detected at block {} (t={:.1f} s, block NIS {:.1f}); estimate taken again from "
                   "the new data: range_bias_m {:.2f} range_gain {:.3e} azimuth_bias_deg {:.4f} ({} similar suppressed)",
                   radars[r].id, report.block, report.time_s, report.radar_reports[r].nis, e.bias.range_bias_m,
                   e.bias.range_gain, e.bias.azimuth_bias_rad * kRadToDeg, suppressed);
    }
  }
  for (std::size_t r = 0; r < radars.size() && r < report.radars.size(); ++r) {
    ToMsg(report.radars[r], radars[r].id, report.block, report.time_s, &bias_msg);
    if (Write(bias_writers[r], &bias_msg, "ssr/bias")) {
      estimates_out.fetch_add(1, std::memory_order_relaxed);
    }
  }
  // ssr/bias/<radar> is KEEP_LAST 1 (DESIGN): the next block replaces this
  // estimate in the writer's history. Live, blocks are a minute apart and
  // reliability has all that time; a replay fires them as fast as it is fed,
  // so wait until every matched reader (the replay's recorder) has this one
  // before going on. Bounded: a stuck reader costs at most 1 s per block.
  if (stream != 0 && !Finished(stream)) {
    const eprosima::fastrtps::Duration_t max_wait(1, 0);
    for (fdds::DataWriter* w : bias_writers) {
      if (w->wait_for_acknowledgments(max_wait) != ReturnCode::RETCODE_OK) {
        std::int64_t suppressed = 0;
        if (limiter.Allow(kLogWriteRetry, &suppressed)) {
          spdlog::warn("{}: a reader did not acknowledge block {} within 1 s ({} similar suppressed)",
                       w->get_topic()->get_name(), report.block, suppressed);
        }
      }
    }
  }
  if (spdlog::should_log(spdlog::level::debug)) {
    spdlog::debug("block {} closed at t={:.3f}: {} pairs, {} pair filters updated", report.block,
                  report.time_s, report.pairs, report.pair_filters_updated);
  }
}

void Service::Impl::PublishStatus(bool end_of_stream) {
  msg::ServiceStatus s;
  const Counters& n = pipeline.counters();
  s.stream(stream);
  s.end_of_stream(end_of_stream);
  s.last_seq(end_of_stream ? end_last_seq : reorder.next() - 1);
  status_seq = reorder.next();
  s.stream_plots_out(stream_plots_out);
  s.stream_gaps(stream_gaps);
  s.plots_in(n.plots_in);
  s.plots_accepted(n.plots_accepted);
  s.plots_rejected(n.plots_rejected());
  s.tracks_in(n.tracks_in);
  s.tracks_rejected(n.tracks_rejected);
  s.pairs(n.pairs);
  s.pairs_gated(n.pairs_gated);
  s.pairs_no_velocity(n.pairs_no_velocity);
  s.blocks(n.blocks);
  s.blocks_unobservable(n.blocks_unobservable);
  s.plots_out(plots_out.load());
  s.dropped_queue_full(static_cast<std::int64_t>(queue.dropped()));
  s.invalid_samples(invalid.load());
  s.replay_mode(replay_mode);
  s.plots_shed(n.plots_shed);
  s.replay_refused(replay_refused.load());
  s.adsb_in(adsb_received.load());
  s.adsb_invalid(adsb_invalid.load());
  // The ADS-B estimation counters: the offline summary's "adsb" block.
  const AdsbStage& adsb = pipeline.adsb();
  s.adsb_reports(adsb.counters().reports);
  s.adsb_reports_refused(adsb.counters().reports_refused);
  s.adsb_plots_matched(adsb.reference().stats().plots_matched);
  s.adsb_plots_unmatched(adsb.reference().stats().plots_unmatched);
  s.adsb_aircraft_excluded(adsb.reference().stats().aircraft_excluded);
  s.adsb_plots_excluded(adsb.reference().stats().plots_excluded);
  s.adsb_in_filter(adsb.enabled_in_filter());
  s.adsb_members(adsb.counters().members);
  s.adsb_members_gated(adsb.counters().members_gated);
  s.adsb_probation(adsb.counters().probation);
  s.adsb_excluded(adsb.counters().excluded);
  const SecurityCounts sec = SecurityCountsNow();
  s.participants_rejected(sec.participants_rejected);
  s.security_denied(sec.denied);
  s.rejected().assign(n.rejected.begin(), n.rejected.end());
  s.plots_kinematic_outlier(n.plots_kinematic_outlier);
  s.plots_same_scan(n.plots_same_scan);
  s.plots_identity_conflict(n.plots_identity_conflict);
  s.pairs_downweighted(n.pairs_downweighted);
  s.bias_jumps(n.bias_jumps);
  for (const RadarHealth& h : pipeline.radar_health()) {
    s.radar_consistency().push_back(h.consistency);
    s.radar_bias_jumps().push_back(h.jumps);
    s.radar_plots_served_by_track().push_back(h.plots_served_by_track);
  }
  if (end_of_stream) {
    const auto& radars = cfg.pipeline.network.radars;
    for (std::size_t r = 0; r < radars.size(); ++r) {
      msg::BiasEstimate e;
      ToMsg(pipeline.radar_estimate(static_cast<RadarIndex>(r)), radars[r].id,
            pipeline.blocks_fired() - 1, last_block_time, &e);
      s.radars().push_back(e);
    }
    const AircraftRegistry& reg = pipeline.aircraft();
    for (AircraftIndex a = 0; a < static_cast<AircraftIndex>(reg.size()); ++a) {
      const TransponderEstimate t = pipeline.transponder(a);
      msg::TransponderEntry entry;
      entry.aircraft(reg.Name(a).substr(0, 40));
      entry.bias_m(t.bias_m);
      entry.sigma_m(t.sigma_m);
      entry.plots(t.plots);
      entry.updates(t.updates);
      s.transponders().push_back(entry);
    }
    for (const AdsbRadarEstimate& a : adsb.reference().estimates()) {
      msg::AdsbRadarStatus m;
      ToMsg(a, &m);
      s.adsb_radars().push_back(m);
    }
  }
  Write(status_writer, &s, cfg.dds.status_topic.c_str());
}

void Service::Impl::PublishMetrics(Clock::time_point now, std::size_t batch) {
  metrics.LoopIteration(now, pipeline.counters(), batch, static_cast<std::int64_t>(queue.dropped()));
  metrics.SetRadarHealth(pipeline.radar_health());
  ops::Metrics::ServiceCounters c;
  c.invalid_samples = invalid.load(std::memory_order_relaxed);
  c.write_retries = write_retries.load(std::memory_order_relaxed);
  c.write_failures = write_failures.load(std::memory_order_relaxed);
  c.sequence_gaps = gaps.load(std::memory_order_relaxed);
  c.late_samples = late.load(std::memory_order_relaxed);
  c.checkpoint_failures = checkpoint_failures.load(std::memory_order_relaxed);
  c.estimates_out = estimates_out.load(std::memory_order_relaxed);
  const SecurityCounts sec = SecurityCountsNow();
  c.participants_authenticated = sec.participants_authenticated;
  c.participants_rejected = sec.participants_rejected;
  c.security_denied = sec.denied;
  metrics.SetServiceCounters(c);
}

void Service::Impl::StatusLine(Clock::time_point now) {
  const Counters& n = pipeline.counters();
  const double dt = std::chrono::duration<double>(now - last_status_at).count();
  const double rate = dt > 0 ? static_cast<double>(n.plots_in - last_status_plots) / dt : 0.0;
  last_status_at = now;
  last_status_plots = n.plots_in;
  std::string line = fmt::format(
      "status: plots in {} out {} ({:.0f}/s) rejected {} pairs {} blocks {} tracks {} adsb {} (refused {}) | dropped {} "
      "invalid {} gaps {} | max process {:.3f} ms write {:.3f} ms",
      n.plots_in, plots_out.load(), rate, n.plots_rejected(), n.pairs, n.blocks, n.tracks_in, adsb_received.load(),
      adsb_invalid.load(), queue.dropped(), invalid.load(), gaps.load(),
      std::chrono::duration<double, std::milli>(period_process_max).count(),
      std::chrono::duration<double, std::milli>(period_write_max).count());
  period_process_max = Clock::duration::zero();
  period_write_max = Clock::duration::zero();
  if (cfg.dds.security.enabled) {
    const SecurityCounts sec = SecurityCountsNow();
    line += fmt::format(" | security: participants authenticated {} rejected {}, denied {}",
                        sec.participants_authenticated, sec.participants_rejected, sec.denied);
  }
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const RadarEstimate& e = pipeline.radar_estimate(static_cast<RadarIndex>(r));
    const auto sd = [&](int i) { return std::sqrt(std::max(0.0, e.covariance(i, i))); };
    line += fmt::format(" | {} dR {:.2f}±{:.2f} m K {:.3e}±{:.1e} dAz {:.4f}±{:.4f} deg ({})",
                        radars[r].id, e.bias.range_bias_m, sd(kRangeBias), e.bias.range_gain,
                        sd(kRangeGain), e.bias.azimuth_bias_rad * kRadToDeg,
                        sd(kAzimuthBias) * kRadToDeg, ToString(e.status));
  }
  spdlog::info("{}", line);
}

// ---- Service -----------------------------------------------------------------

Service::Service(ServiceOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Service::~Service() = default;

int Service::run() {
  Impl& m = *impl_;
  const auto& radars = m.cfg.pipeline.network.radars;
  std::string names;
  for (const auto& r : radars) names += (names.empty() ? "" : ", ") + r.id;
  {
    const EstimationOptions& e = m.cfg.pipeline.estimation;
    if (const std::string note = e.PairRobustnessNote(); !note.empty()) spdlog::info("{}", note);
  }
  spdlog::info("ssrbiasd running: domain {}, profile \"{}\", radars [{}], block {} s of data time, mode {}{}",
               m.cfg.dds.domain_id, m.cfg.dds.participant_profile, names,
               m.cfg.pipeline.estimation.block_period_s, m.replay_mode ? "replay" : "live",
               m.cfg.dds.ownership_strength > 0
                   ? fmt::format(", exclusive outputs of strength {} (lease {} s)", m.cfg.dds.ownership_strength,
                                 m.cfg.dds.liveliness_lease_s)
                   : std::string());
  m.worker = std::thread([&m] { m.Worker(); });
  {
    std::unique_lock<std::mutex> lock(m.stop_mutex);
    m.stop_cv.wait(lock, [&] { return m.stopping.load(); });
  }
  m.queue.Close();
  m.worker.join();
  const ServiceStats s = stats();
  spdlog::info("ssrbiasd stopped: plots received {} out {}, dropped {}, invalid {}, gaps {}",
               s.plots_received, s.plots_out, s.dropped_queue_full, s.invalid_samples,
               s.sequence_gaps);
  return 0;
}

void Service::stop() {
  {
    std::lock_guard<std::mutex> lock(impl_->stop_mutex);
    impl_->stopping.store(true);
  }
  impl_->stop_cv.notify_all();
}

const ops::Metrics& Service::metrics() const { return impl_->metrics; }

ServiceStats Service::stats() const {
  const Impl& m = *impl_;
  ServiceStats s;
  s.plots_received = m.plots_received.load();
  s.tracks_received = m.tracks_received.load();
  s.dropped_queue_full = static_cast<std::int64_t>(m.queue.dropped());
  s.invalid_samples = m.invalid.load();
  s.plots_out = m.plots_out.load();
  s.estimates_out = m.estimates_out.load();
  s.write_retries = m.write_retries.load();
  s.write_failures = m.write_failures.load();
  s.sequence_gaps = m.gaps.load();
  s.late_samples = m.late.load();
  s.streams_finished = m.streams_finished.load();
  s.replay_refused = m.replay_refused.load();
  s.adsb_received = m.adsb_received.load();
  s.adsb_invalid = m.adsb_invalid.load();
  s.adsb_accepted = m.adsb_accepted.load();
  const SecurityCounts sec = SecurityCountsNow();
  s.participants_rejected = sec.participants_rejected;
  s.security_denied = sec.denied;
  return s;
}

}  // namespace ssrbias::dds
