// ssrbiasd: what each sample does on the processing thread (service_impl.hpp).
#include "service_impl.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/dds/topics.hpp"

#include <algorithm>

namespace ssrbias::dds {
namespace {

// Metrics reasons: the pipeline's Reject reasons, then the DDS edge's as edge_*.
constexpr int kRejectReasons = static_cast<int>(Reject::kCount) - 1;
int MetricsReason(Reject r) { return static_cast<int>(r) - 1; }
int MetricsReason(EdgeError e) { return kRejectReasons + static_cast<int>(e) - 1; }
// Then the service's own: estimation shed under overload.
constexpr int kMetricsShed = kRejectReasons + static_cast<int>(EdgeError::kCount) - 1;

}  // namespace

void Service::Impl::Dispatch(const InputEvent& e) {
  // Live samples (seq 0) are processed as they come and may be shed under
  // overload; a replayed stream's are re-sequenced and never shed (the
  // replay's flow control bounds their backlog) — and refused outright by a
  // live daemon (replay isolation).
  if (const auto* plot = std::get_if<msg::Plot>(&e.sample)) {
    if (plot->seq() == 0) {
      ProcessPlot(*plot, e.radar, e.received, true);
    } else if (!RefuseReplayed(plot->stream())) {
      sequencer.Sample(plot->stream(), plot->seq(), e, Clock::now());
    }
  } else if (const auto* track = std::get_if<msg::TrackState>(&e.sample)) {
    if (track->seq() == 0) {
      ProcessTrack(*track);
    } else if (!RefuseReplayed(track->stream())) {
      sequencer.Sample(track->stream(), track->seq(), e, Clock::now());
    }
  } else if (const auto* adsb = std::get_if<msg::AdsbReport>(&e.sample)) {
    if (adsb->seq() == 0) {
      ProcessAdsb(*adsb);
    } else if (!RefuseReplayed(adsb->stream())) {
      sequencer.Sample(adsb->stream(), adsb->seq(), e, Clock::now());
    }
  } else {
    const auto& c = std::get<msg::StreamControl>(e.sample);
    if (c.stream() != 0 && RefuseReplayed(c.stream())) return;
    if (c.kind() == msg::CONTROL_INTERN && c.seq() != 0) {
      sequencer.Sample(c.stream(), c.seq(), e, Clock::now());
    } else if (c.kind() == msg::CONTROL_END_OF_STREAM && c.stream() != 0) {
      sequencer.End(c.stream(), c.last_seq(), Clock::now());
    }
  }
}

// A replayed sample in its turn (StreamSequencer::Sink).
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

// Replay mode: every stream starts from the daemon's starting state — a fresh
// pipeline, or the checkpoint it resumed at start-up — never from the previous
// stream's, so each replay of a file gives the offline run's outputs
// (docs/design.md "DDS"). Live, the state goes on. Until the next stream
// starts, the status and /metrics show the finished one.
void Service::Impl::OnStreamStart(std::uint32_t /*stream*/) {
  stream_plots_out = 0;
  status_seq = 1;
  if (!replay_mode) return;
  warm_start.Restart(&pipeline, cfg.pipeline, opt.projection);
  last_block_time = kNaN;
  // At once, before any of its samples: the replay reads the block count its
  // stream starts from (this status's `blocks`, with last_seq 0).
  PublishStatus(false);
}

// Every seq of the stream is in: as the offline run at the end of the file.
void Service::Impl::OnStreamFinish(std::uint32_t stream) {
  corrected_out.Flush();
  pipeline.Finish();
  HandleBlockReports();
  // As the offline run at its end (io/offline.cpp): the plots still waiting for
  // their ADS-B bracket drained, the judge and the reference solved once more,
  // so the final status's ADS-B section is the offline summary's. Only when
  // the stream brought ADS-B: without it nothing changes.
  const AdsbCounters& adsb = pipeline.adsb().counters();  // this stream's: the pipeline starts fresh with it
  if (adsb.reports + adsb.reports_refused > 0) pipeline.JudgeAdsb();
  PublishStatus(true);
  const Counters& n = pipeline.counters();
  spdlog::info("replayed stream {:08x} finished: {} plots out, {} gaps; totals: plots {} rejected {} pairs {} blocks {}",
               stream, stream_plots_out, sequencer.stream_gaps(), n.plots_in, n.plots_rejected(), n.pairs, n.blocks);
}

bool Service::Impl::RefuseReplayed(std::uint32_t s) {
  if (replay_mode) return false;
  edge.Add(SC::replay_refused);
  std::int64_t suppressed = 0;
  if (s != refused_stream || limiter.Allow("replay", "replayed stream refused", Clock::now(), &suppressed)) {
    refused_stream = s;
    spdlog::error(
        "replayed stream {:08x} refused: this ssrbiasd serves live traffic (dds.mode: live), and a replay would mix "
        "its plots into the live estimates, checkpoint and tracker feed; replay onto a daemon started with "
        "--mode replay, or on another dds.domain_id ({} refused sample(s) so far)",
        s, edge.Get(SC::replay_refused));
  }
  return true;
}

void Service::Impl::LogDrops() {
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t lane = 0; lane < queue.lanes(); ++lane) {
    const std::uint64_t dropped = queue.dropped(lane);
    if (dropped == lane_dropped_logged[lane]) continue;
    const std::string topic =
        lane < radars.size() ? PlotsTopic(cfg.dds, radars[lane].id) : std::string("tracks and control");
    std::int64_t suppressed = 0;
    // The topic as the category: the limiter reads digits in a message as one
    // number, and radar ids often differ only in them.
    if (!limiter.Allow(topic, "input queue full", Clock::now(), &suppressed)) continue;
    lane_dropped_logged[lane] = dropped;
    spdlog::warn("input queue of {} full ({} samples): {} sample(s) dropped so far ({} similar suppressed)", topic,
                 queue.capacity(), dropped, suppressed);
  }
}

// A plot the edge refuses (EdgeError) is counted, logged and forwarded as
// measured all the same: the tracker never loses a plot.
void Service::Impl::RefuseAtEdge(const msg::Plot& m, RadarIndex topic_radar, EdgeError err) {
  edge.Add(SC::invalid_samples);
  metrics.PlotRejected(topic_radar, MetricsReason(err));
  std::int64_t suppressed = 0;
  if (limiter.Allow("plot refused at the edge", ToString(err), Clock::now(), &suppressed)) {
    spdlog::warn("plot refused at the DDS edge: {} (radar field \"{}\" on {}) ({} similar suppressed)", ToString(err),
                 m.radar().c_str(),
                 topic_radar >= 0
                     ? PlotsTopic(cfg.dds, cfg.pipeline.network.radars[static_cast<std::size_t>(topic_radar)].id)
                     : std::string("?"),
                 suppressed);
  }
  CorrectedPlot corrected;
  corrected.status = PlotStatus::kUnknownRadar;
  corrected.range_corrected_m = m.range_m();
  corrected.azimuth_corrected_rad = m.azimuth_deg() * kDegToRad;
  corrected.x_m = corrected.y_m = kNaN;
  corrected.time_corrected_s = m.time_s();
  Forward(corrected, m, topic_radar);
}

void Service::Impl::ProcessPlot(const msg::Plot& m, RadarIndex topic_radar, Clock::time_point received,
                                bool may_shed) {
  Plot plot;
  metrics.PlotIn(topic_radar);
  const EdgeError err = FromMsg(m, topic_radar, cfg.pipeline.network, &pipeline.aircraft(), &plot);
  if (err != EdgeError::kNone) {
    RefuseAtEdge(m, topic_radar, err);
    return;
  }
  CorrectedPlot corrected;
  const auto t0 = Clock::now();
  const bool shed = may_shed && shedder.ShouldShed(t0 - received, pipeline.counters().plots_shed, t0);
  const Reject reject = shed ? pipeline.Shed(plot, &corrected) : pipeline.Process(plot, &corrected);
  const auto t1 = Clock::now();
  if (shed && reject == Reject::kNone) metrics.PlotRejected(topic_radar, kMetricsShed);
  status.ObserveProcess(t1 - t0);
  metrics.ObserveStage(ops::Stage::kQueue, t0 - received);
  metrics.ObserveStage(ops::Stage::kProcess, t1 - t0);
  if (reject != Reject::kNone) {
    metrics.PlotRejected(topic_radar, MetricsReason(reject));
    std::int64_t suppressed = 0;
    if (limiter.Allow("plot rejected", ToString(reject), t1, &suppressed)) {
      spdlog::warn("plot rejected: {} (radar {}, t={}, range={}, az={}) ({} similar suppressed)", ToString(reject),
                   m.radar().c_str(), m.time_s(), m.range_m(), m.azimuth_deg(), suppressed);
    }
  }
  // Every plot goes out, corrected or with the status that says why not.
  Forward(corrected, m, plot.radar);
  const auto t2 = Clock::now();
  status.ObserveWrite(t2 - t1);
  metrics.ObserveStage(ops::Stage::kWrite, t2 - t1);
  metrics.ObserveStage(ops::Stage::kTotal, t2 - received);
  HandleBlockReports();
}

void Service::Impl::Forward(const CorrectedPlot& corrected, const msg::Plot& m, RadarIndex radar) {
  if (!corrected_out.Forward(corrected, m, radar)) return;
  if (m.stream() != 0 && m.stream() == sequencer.stream()) ++stream_plots_out;
  metrics.PlotOut(radar);
}

// ADS-B: checked and placed on the system plane at the edge; a bad sample is
// counted by reason, logged (rate-limited) and never reaches the core.
void Service::Impl::ProcessAdsb(const msg::AdsbReport& m) {
  AdsbReport report;
  const AdsbEdgeError e = FromMsg(m, opt.geodetic_to_plane, &report);
  if (e != AdsbEdgeError::kNone) {
    edge.Add(SC::adsb_invalid);
    adsb_invalid_by_reason[static_cast<std::size_t>(e)].fetch_add(1, std::memory_order_relaxed);
    std::int64_t suppressed = 0;
    if (limiter.Allow("ADS-B report refused", ToString(e), Clock::now(), &suppressed)) {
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
  edge.Add(SC::adsb_accepted);
  (void)pipeline.OnAdsb(report);  // quality / order refusals counted by the core (AdsbCounters)
}

void Service::Impl::ProcessTrack(const msg::TrackState& m) {
  TrackState track;
  FromMsg(m, &pipeline.aircraft(), &track);
  if (!pipeline.OnTrack(track)) {
    std::int64_t suppressed = 0;
    if (limiter.Allow("track rejected", "", Clock::now(), &suppressed)) {
      spdlog::warn("track rejected (track_id \"{}\", t={}, v=({}, {})) ({} similar suppressed)", m.track_id().c_str(),
                   m.time_s(), m.vx_mps(), m.vy_mps(), suppressed);
    }
  }
}

// The blocks this plot closed, after its corrected plot is out: publication
// and the checkpoint never delay the correction path (core hands the reports
// back as values).
void Service::Impl::HandleBlockReports() {
  if (!pipeline.has_reports()) return;
  corrected_out.Flush();
  for (const BlockReport& report : pipeline.TakeReports()) PublishBlock(report);
  warm_start.Save(pipeline);
}

void Service::Impl::PublishBlock(const BlockReport& report) {
  last_block_time = report.time_s;
  metrics.OnBlock(report, Clock::now());
  LogBiasJumps(report);
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size() && r < report.radars.size(); ++r) {
    ToMsg(report.radars[r], radars[r].id, report.block, report.time_s, &bias_msg);
    if (writer.Write(bias_writers[r], &bias_msg, "ssr/bias")) edge.Add(SC::estimates_published);
  }
  WaitForBlockAcknowledged(report);
  if (spdlog::should_log(spdlog::level::debug)) {
    spdlog::debug("block {} closed at t={:.3f}: {} pairs, {} pair filters updated", report.block, report.time_s,
                  report.pairs, report.pair_filters_updated);
  }
}

// A detected bias jump: one line per event, rate-limited.
void Service::Impl::LogBiasJumps(const BlockReport& report) {
  const auto& radars = cfg.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size() && r < report.radar_reports.size() && r < report.radars.size(); ++r) {
    if (!report.radar_reports[r].jump) continue;
    std::int64_t suppressed = 0;
    if (limiter.Allow("bias jump", "", Clock::now(), &suppressed)) {
      const RadarEstimate& e = report.radars[r];
      spdlog::warn("radar {}: bias jump detected at block {} (t={:.1f} s, block NIS {:.1f}); estimate taken again from "
                   "the new data: range_bias_m {:.2f} range_gain {:.3e} azimuth_bias_deg {:.4f} ({} similar suppressed)",
                   radars[r].id, report.block, report.time_s, report.radar_reports[r].nis, e.bias.range_bias_m,
                   e.bias.range_gain, e.bias.azimuth_bias_rad * kRadToDeg, suppressed);
    }
  }
}

// ssr/bias/<radar> is KEEP_LAST 1 (docs/design.md "DDS"): the next block
// replaces this estimate in the writer's history. Live, blocks are a minute
// apart and reliability has all that time; a replay fires them as fast as it
// is fed, so wait until every matched reader (the replay's recorder) has this
// one before going on. Bounded: a stuck reader costs at most 1 s per block.
void Service::Impl::WaitForBlockAcknowledged(const BlockReport& report) {
  if (!sequencer.in_stream()) return;
  const eprosima::fastrtps::Duration_t max_wait(1, 0);
  for (fdds::DataWriter* w : bias_writers) {
    if (w->wait_for_acknowledgments(max_wait) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::int64_t suppressed = 0;
      if (limiter.Allow("write", "block not acknowledged", Clock::now(), &suppressed)) {
        spdlog::warn("{}: a reader did not acknowledge block {} within 1 s ({} similar suppressed)",
                     w->get_topic()->get_name(), report.block, suppressed);
      }
    }
  }
}

}  // namespace ssrbias::dds
