// ssrbiasd: DDS edge + processing thread around the core Pipeline (service.hpp).
// This file wires the parts (service_impl.hpp) and runs the loop; what each
// sample does is in service_process.cpp.
#include "service_impl.hpp"

#include "ssrbias/dds/topics.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <algorithm>

namespace ssrbias::dds {
namespace {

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

StreamSequencer<InputEvent>::Options SequencerOptionsFor(const ServiceOptions& o) {
  StreamSequencer<InputEvent>::Options s;
  s.capacity = o.reorder_capacity;
  s.reorder_timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.reorder_timeout_s));
  return s;
}

void CheckRadarIds(const std::vector<RadarSite>& radars) {
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (radars[r].id.size() > 32) {
      throw DdsError("radars[" + std::to_string(r) + "].id \"" + radars[r].id +
                     "\": longer than 32 characters, the bound of Plot.radar on DDS");
    }
  }
}

}  // namespace

Service::Impl::Impl(ServiceOptions o)
    : opt(std::move(o)),
      cfg(opt.config),
      replay_mode(cfg.dds.mode == io::DaemonMode::kReplay),
      pipeline(cfg.pipeline, opt.projection),
      queue(static_cast<std::size_t>(cfg.dds.input_queue_capacity), cfg.pipeline.network.radars.size() + 1),
      warm_start(cfg.state.checkpoint),
      sequencer(SequencerOptionsFor(opt), this, &limiter),
      shedder(cfg.dds.shed_backlog_s, &limiter),
      metrics(MetricsOptionsFor(cfg)),
      lane_dropped_logged(cfg.pipeline.network.radars.size() + 1, 0),
      writer(&stopping, &limiter),
      corrected_out(cfg, &writer),
      status(cfg, &writer) {
  CheckRadarIds(cfg.pipeline.network.radars);
  warm_start.Start(&pipeline);  // docs/design.md "state.checkpoint"
  OpenEndpoints();
}

void Service::Impl::OpenEndpoints() {
  participant = std::make_unique<Participant>(ParticipantOptionsFrom(cfg, "ssrbiasd"));
  Participant& p = *participant;
  // Outputs first: the processing thread may publish as soon as it starts.
  corrected_out.Open(p);
  for (const RadarSite& site : cfg.pipeline.network.radars) {
    const std::string topic = BiasTopic(cfg.dds, site.id);
    bias_listeners.push_back(std::make_unique<OutputListener>(topic));
    bias_writers.push_back(p.CreateOutputWriter(p.Topic<msg::BiasEstimatePubSubType>(topic), kBiasWriterProfile,
                                                bias_listeners.back().get(),
                                                fdds::StatusMask::publication_matched()));
  }
  status.Open(p);
  OpenInputs(p);
}

void Service::Impl::OpenInputs(Participant& p) {
  const auto& radars = cfg.pipeline.network.radars;
  const fdds::StatusMask mask = fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched();
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const std::string topic = PlotsTopic(cfg.dds, radars[r].id);
    plot_listeners.push_back(std::make_unique<InputListener<msg::Plot>>(this, static_cast<RadarIndex>(r), topic));
    readers.push_back(
        p.CreateReader(p.Topic<msg::PlotPubSubType>(topic), kInputReaderProfile, plot_listeners.back().get(), mask));
  }
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const std::string topic = PlotBatchesTopic(cfg.dds, radars[r].id);
    batch_listeners.push_back(
        std::make_unique<InputListener<msg::PlotBatch>>(this, static_cast<RadarIndex>(r), topic));
    readers.push_back(p.CreateReader(p.Topic<msg::PlotBatchPubSubType>(topic), kBatchReaderProfile,
                                     batch_listeners.back().get(), mask));
  }
  track_listener = std::make_unique<InputListener<msg::TrackState>>(this, -1, cfg.dds.tracks_topic);
  readers.push_back(p.CreateReader(p.Topic<msg::TrackStatePubSubType>(cfg.dds.tracks_topic), kInputReaderProfile,
                                   track_listener.get(), mask));
  adsb_listener = std::make_unique<InputListener<msg::AdsbReport>>(this, -1, cfg.dds.adsb_topic);
  // adsb.enabled false (a site without an ADS-B feed): no subscription, and
  // the pipeline's ADS-B stage is off.
  if (cfg.pipeline.adsb.enabled) {
    try {
      readers.push_back(p.CreateReader(p.Topic<msg::AdsbReportPubSubType>(cfg.dds.adsb_topic), kInputReaderProfile,
                                       adsb_listener.get(), mask));
    } catch (const DdsError& e) {
      // A site's DDS Security permissions that predate the ADS-B topic must
      // not stop the service: ADS-B input is off, and the log says why.
      if (!cfg.dds.security.enabled) throw;
      spdlog::warn("{}: ADS-B input off ({}); grant ssrbiasd subscribe on it to use ADS-B", cfg.dds.adsb_topic,
                   e.what());
    }
  }
  control_listener = std::make_unique<InputListener<msg::StreamControl>>(this, -1, cfg.dds.control_topic);
  readers.push_back(p.CreateReader(p.Topic<msg::StreamControlPubSubType>(cfg.dds.control_topic),
                                   kControlReaderProfile, control_listener.get(), mask));
}

Service::Impl::~Impl() {
  stopping.store(true);
  queue.Close();
  if (worker.joinable()) worker.join();
  // Endpoints go first so no listener runs while the members it touches die.
  if (participant) participant->DeleteEndpoints();
}

// ---- processing thread -----------------------------------------------------

void Service::Impl::Worker() {
  std::vector<InputEvent> batch;
  batch.reserve(queue.capacity());
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::max(0.1, opt.status_period_s)));
  constexpr auto kProgressPeriod = std::chrono::milliseconds{50};
  const std::uint64_t kProgressSeqs = std::max<std::uint64_t>(1, opt.reorder_capacity / 8);
  const auto start = Clock::now();
  status.StartPeriod(start);
  auto next_status = start + period;
  auto next_progress = start + kProgressPeriod;
  PublishStatus(false);       // at once: a replay reads the block count before it starts
  PublishMetrics(start, 0);   // /health: the loop is alive from the start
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
    corrected_out.Flush();
    const auto now = Clock::now();
    sequencer.Pump(now);
    PublishMetrics(now, batch.size());
    if (opt.loop_hook) opt.loop_hook(now, backlog);
    if (dropped_pending.exchange(false, std::memory_order_relaxed)) LogDrops();
    if (now >= next_status) {
      CopyExternalCounters();
      status.LogLine(pipeline, metrics, now);
      PublishStatus(false);
      next_status = now + period;
      next_progress = now + kProgressPeriod;
    } else if (const bool replaying = sequencer.replaying();
               now >= next_progress || (replaying && sequencer.next_seq() >= status_seq + kProgressSeqs)) {
      // A replay in progress paces itself on the processed seq: every 50 ms,
      // and every kProgressSeqs seqs processed (at 500,000 plots/s the 50 ms
      // alone would hold a replay to its window per 50 ms).
      if (replaying) PublishStatus(false);
      next_progress = now + kProgressPeriod;
    }
    if (!open) break;
  }
}

ServiceSide Service::Impl::Side(bool end_of_stream) const {
  ServiceSide s;
  s.stream = sequencer.stream();
  s.last_seq = end_of_stream ? sequencer.end_last_seq() : sequencer.next_seq() - 1;
  s.stream_plots_out = stream_plots_out;
  s.stream_gaps = sequencer.stream_gaps();
  s.replay_mode = replay_mode;
  s.last_block_time = last_block_time;
  return s;
}

void Service::Impl::PublishStatus(bool end_of_stream) {
  CopyExternalCounters();
  status.Publish(Side(end_of_stream), pipeline, metrics, end_of_stream);
  status_seq = sequencer.next_seq();
}

void Service::Impl::PublishMetrics(Clock::time_point now, std::size_t batch) {
  metrics.LoopIteration(now, pipeline.counters(), batch, static_cast<std::int64_t>(queue.dropped()));
  metrics.SetRadarHealth(pipeline.radar_health());
  CopyExternalCounters();
}

// Counts the parts keep (the sequencer's, the writer's, the warm start's, the
// input queue's, the security plugins') copied into the service's counter table.
void Service::Impl::CopyExternalCounters() {
  edge.Set(SC::dropped_queue_full, static_cast<std::int64_t>(queue.dropped()));
  edge.Set(SC::write_retries, writer.retries());
  edge.Set(SC::write_failures, writer.failures());
  edge.Set(SC::sequence_gaps, sequencer.gaps());
  edge.Set(SC::late_samples, sequencer.late());
  edge.Set(SC::streams_finished, sequencer.streams_finished());
  edge.Set(SC::batches_out, corrected_out.batches_out());
  edge.Set(SC::checkpoint_failures, warm_start.failures());
  const SecurityCounts sec = SecurityCountsNow();
  edge.Set(SC::participants_authenticated, sec.participants_authenticated);
  edge.Set(SC::participants_rejected, sec.participants_rejected);
  edge.Set(SC::security_denied, sec.denied);
}

// ---- Service -----------------------------------------------------------------

Service::Service(ServiceOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Service::~Service() = default;

int Service::run() {
  Impl& m = *impl_;
  std::string names;
  for (const auto& r : m.cfg.pipeline.network.radars) names += (names.empty() ? "" : ", ") + r.id;
  if (const std::string note = m.cfg.pipeline.estimation.PairRobustnessNote(); !note.empty()) {
    spdlog::info("{}", note);
  }
  spdlog::info("ssrbiasd running: domain {}, profile \"{}\", radars [{}], block {} s of data time, mode {}{}",
               m.cfg.dds.domain_id, m.cfg.dds.participant_profile, names, m.cfg.pipeline.estimation.block_period_s,
               m.replay_mode ? "replay" : "live",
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
  spdlog::info("ssrbiasd stopped: plots received {} out {}, dropped {}, invalid {}, gaps {}", s.plots_received,
               s.plots_out, s[ops::ServiceCounter::dropped_queue_full], s[ops::ServiceCounter::invalid_samples],
               s[ops::ServiceCounter::sequence_gaps]);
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
  Impl& m = *impl_;
  m.CopyExternalCounters();
  ServiceStats s;
  s.plots_received = m.metrics.plots_received_total();
  s.plots_out = m.metrics.plots_out_total();
  s.counters = m.edge.Read();
  return s;
}

}  // namespace ssrbias::dds
