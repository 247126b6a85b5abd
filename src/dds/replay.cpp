// ssrbias-replay --dds: publisher and recorder (replay.hpp). RunReplayOverDds
// is a ReplaySession run step by step: (1) files, (2) DDS entities, (3) wait
// for ssrbiasd, (4) publish with pacing, (5) end of stream, (6) the daemon's
// answer and outputs, (7) the files.
#include "ssrbias/dds/take_listener.hpp"
#include "ssrbias/dds/replay.hpp"
#include "replay_recording.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/status_counters.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/recording_source.hpp"
#include "ssrbias/io/summary.hpp"
#include "ssrbias/io/text.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <condition_variable>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <thread>
#include <vector>

namespace ssrbias::dds {
namespace {

using replay::Clock;
using replay::Recording;

std::chrono::milliseconds Ms(double seconds) {
  return std::chrono::milliseconds{static_cast<std::int64_t>(seconds * 1000.0)};
}

std::uint32_t RandomStreamId() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = static_cast<std::uint32_t>(rd());
  return id;
}

/// One replay, in the steps of RunReplayOverDds: open the files, create the
/// DDS entities, wait for ssrbiasd, publish (paced), end the stream, collect
/// the daemon's outputs, write the files.
class ReplaySession {
 public:
  ReplaySession(const ReplayDdsOptions& options, const std::atomic<bool>* stop)
      : options_(options),
        stop_(stop),
        cfg_(options.config),
        radars_(options.config.pipeline.network.radars),
        recording_(!options.summary.empty() || !options.estimates.empty() || !options.corrected.empty()) {
    result_.stream = RandomStreamId();
    result_.recorded = recording_;
    rec_ = std::make_unique<Recording>(result_.stream, radars_.size());
  }

  ReplayDdsResult Run() {
    CheckBatching();
    OpenFiles();
    CreateEntities();
    WaitForDaemon();
    Publish();
    if (stopped()) return Finished();
    EndStream();
    msg::ServiceStatus fin;
    if (!AwaitFinalStatus(&fin)) return result_;  // stopped while waiting
    if (!recording_) {
      result_.complete = fin.stream_gaps() == 0;
      return Finished();
    }
    // The outputs travel on other topics than the status: wait for them.
    const bool all = rec_->WaitFor(Ms(options_.finish_timeout_s), stop_, [&] {
      return rec_->received() >= fin.stream_plots_out() &&
             rec_->CompleteBlocks(blocks_before_, fin.blocks()) >= fin.blocks() - blocks_before_;
    });
    result_.loop_seconds = std::chrono::duration<double>(Clock::now() - publish_started_).count();
    std::lock_guard<std::mutex> lock(rec_->mutex());  // listeners may still run (stragglers)
    CountOutputs(fin, all);
    WriteEstimates(fin);
    WriteCorrected();
    outputs_->Close();
    WriteSummary(fin);
    return Finished();
  }

 private:
  [[nodiscard]] bool stopped() const { return stop_ != nullptr && stop_->load(); }

  ReplayDdsResult Finished() {
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    return result_;
  }

  // A batch held longer than the daemon waits for a missing seq (its
  // reorder timeout, 2 s) would be skipped as lost: at --speed F a batch
  // waits up to batch_span_s / F of wall time.
  void CheckBatching() const {
    if (options_.batch < 0 || options_.batch > 256) {
      throw io::ConfigError("--batch " + std::to_string(options_.batch) + ": must be 0..256 (0 = single plots)");
    }
    if (std::isnan(options_.batch_span_s) || std::isinf(options_.batch_span_s)) {
      throw io::ConfigError("--batch-span " + io::FormatDouble(options_.batch_span_s) + ": must be finite (>= 0; negative = the default)");
    }
    if (batching() && options_.speed > 0 && span_s_ / options_.speed > 1.0) {
      throw io::ConfigError("--batch-span " + io::FormatDouble(span_s_) + " at --speed " +
                            io::FormatDouble(options_.speed) + ": a batch would wait " +
                            io::FormatDouble(span_s_ / options_.speed) +
                            " s of wall time, more than 1 s (the daemon gives a missing sample up after 2 s)");
    }
  }

  // ---- (1) inputs and outputs first, as offline: a bad path fails before any DDS
  [[nodiscard]] io::RecordingFiles Inputs() const {
    return {options_.plots, options_.tracks, options_.adsb, options_.asterix};
  }
  [[nodiscard]] io::OutputFiles Outputs() const {
    io::OutputFiles f;
    f.summary = options_.summary;
    f.estimates = options_.estimates;
    f.corrected = options_.corrected;
    return f;
  }

  void OpenFiles() {
    io::RecordingOptions o;
    o.on_issue = options_.on_issue;
    o.geodetic_to_plane = options_.geodetic_to_plane;  // CSV lat_deg,lon_deg files are checked with it
    o.adsb_geodetic_only = true;  // CAT021 goes on the wire geodetic: the daemon places it
    // The degrees as decoded (shortest round trip), as a CSV's as read: the
    // daemon's deg * kDegToRad is then the feed's value.
    o.number_text = true;
    source_ = io::OpenRecording(cfg_, Inputs(), &aircraft_, o);
    outputs_.emplace(cfg_, Outputs(), *source_);
  }

  // ---- (2) DDS entities
  void CreateEntities() {
    participant_ = std::make_unique<Participant>(ParticipantOptionsFrom(cfg_, "ssrbias-replay"));
    Participant& p = *participant_;
    const fdds::StatusMask data = fdds::StatusMask::data_available();
    for (const RadarSite& site : radars_) {
      plot_writers_.push_back(
          batching()
              ? p.CreateWriter(p.Topic<msg::PlotBatchPubSubType>(PlotBatchesTopic(cfg_.dds, site.id)), kBatchWriterProfile)
              : p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg_.dds, site.id)), kInputWriterProfile));
    }
    if (batching()) {
      pending_.resize(radars_.size());
      for (Pending& b : pending_) b.msg.plots().reserve(static_cast<std::size_t>(options_.batch));
    }
    track_writer_ = !options_.tracks.empty() || !options_.asterix.empty()
                        ? p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(cfg_.dds.tracks_topic), kInputWriterProfile)
                        : nullptr;
    control_writer_ = p.CreateWriter(p.Topic<msg::StreamControlPubSubType>(cfg_.dds.control_topic), kControlWriterProfile);
    if (!options_.adsb.empty() || !options_.asterix.empty()) {
      adsb_writer_ = p.CreateWriter(p.Topic<msg::AdsbReportPubSubType>(cfg_.dds.adsb_topic), kInputWriterProfile);
    }

    Recording& rec = *rec_;
    listeners_.push_back(MakeListener<msg::ServiceStatus>([&rec](const msg::ServiceStatus& s) { rec.OnStatus(s); }));
    readers_.push_back(p.CreateOutputReader(p.Topic<msg::ServiceStatusPubSubType>(cfg_.dds.status_topic), kStatusReaderProfile,
                                      listeners_.back().get(), data));
    reader_topics_.emplace_back(cfg_.dds.status_topic);
    if (!recording_) return;
    if (batching()) {
      // The daemon then writes the corrected plots as batches only (unless a
      // single-plot reader, a tracker, is matched too).
      listeners_.push_back(MakeListener<msg::CorrectedPlotBatch>(
          [&rec](const msg::CorrectedPlotBatch& b) { rec.OnCorrectedBatch(b); }));
      readers_.push_back(
          p.CreateOutputReader(p.Topic<msg::CorrectedPlotBatchPubSubType>(cfg_.dds.corrected_batches_topic),
                               kCorrectedBatchReaderProfile, listeners_.back().get(), data));
      reader_topics_.push_back(cfg_.dds.corrected_batches_topic);
    } else {
      listeners_.push_back(
          MakeListener<msg::CorrectedPlot>([&rec](const msg::CorrectedPlot& c) { rec.OnCorrected(c); }));
      readers_.push_back(p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg_.dds.corrected_topic),
                                        kCorrectedReaderProfile, listeners_.back().get(), data));
      reader_topics_.push_back(cfg_.dds.corrected_topic);
    }
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      listeners_.push_back(
          MakeListener<msg::BiasEstimate>([&rec, r](const msg::BiasEstimate& b) { rec.OnBias(r, b); }));
      const std::string topic = BiasTopic(cfg_.dds, radars_[r].id);
      readers_.push_back(p.CreateOutputReader(p.Topic<msg::BiasEstimatePubSubType>(topic), kBiasRecorderProfile,
                                        listeners_.back().get(), data));
      reader_topics_.push_back(topic);
    }
  }

  // ---- (3) wait for ssrbiasd: every endpoint matched, its first status read
  [[nodiscard]] NoDaemonError NoDaemon(const std::string& topic) const {
    return NoDaemonError("no ssrbiasd on DDS domain " + std::to_string(cfg_.dds.domain_id) + ": topic \"" + topic +
                         "\" unmatched after " + io::FormatDouble(options_.match_timeout_s) + " s");
  }

  void WaitForDaemon() {
    const auto match_timeout = Ms(options_.match_timeout_s);
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      if (!WaitForReaders(plot_writers_[r], 1, match_timeout, stop_)) {
        throw NoDaemon(batching() ? PlotBatchesTopic(cfg_.dds, radars_[r].id) : PlotsTopic(cfg_.dds, radars_[r].id));
      }
    }
    if (track_writer_ != nullptr && !WaitForReaders(track_writer_, 1, match_timeout, stop_)) {
      throw NoDaemon(cfg_.dds.tracks_topic);
    }
    if (adsb_writer_ != nullptr && !WaitForReaders(adsb_writer_, 1, match_timeout, stop_)) {
      throw NoDaemon(cfg_.dds.adsb_topic);
    }
    if (!WaitForReaders(control_writer_, 1, match_timeout, stop_)) throw NoDaemon(cfg_.dds.control_topic);
    for (std::size_t i = 0; i < readers_.size(); ++i) {
      if (!WaitForWriters(readers_[i], 1, match_timeout, stop_)) throw NoDaemon(reader_topics_[i]);
    }
    // Our side has matched; give the daemon's side of discovery the same chance
    // (its writers must know our readers before it writes what we record).
    std::this_thread::sleep_for(Ms(options_.settle_s));
    if (!rec_->WaitFor(match_timeout, stop_, [&] { return rec_->latest().has_value(); })) {
      throw NoDaemon(cfg_.dds.status_topic);
    }
    {
      std::lock_guard<std::mutex> lock(rec_->mutex());
      blocks_before_ = rec_->latest()->blocks();
      adsb_invalid_before_ = rec_->latest()->adsb_invalid();
      if (!rec_->latest()->replay_mode()) {
        // Replay isolation: never mix a replay into live estimates,
        // the live checkpoint or the tracker's feed.
        throw DdsError("the ssrbiasd on DDS domain " + std::to_string(cfg_.dds.domain_id) +
                       " serves live traffic (dds.mode: live): a replay would mix its plots into the live "
                       "estimates, checkpoint and tracker feed; replay onto a daemon started with --mode replay, "
                       "or on another dds.domain_id");
      }
    }
    spdlog::info("replaying {} as stream {:08x} at {}", source_->plot_name(), result_.stream,
                 options_.speed > 0 ? io::FormatDouble(options_.speed) + "x real time" : std::string("full speed"));
  }

  // ---- (4) publish: the offline merge (io::TimeMerge), numbered and paced
  // Sleeps until data time t is due at --speed, then keeps at most `window`
  // samples beyond what the daemon has processed (flow control).
  void Pace(TimeS t) {
    if (options_.speed > 0) {
      if (!paced_) {
        paced_ = true;
        t0_ = t;
        wall0_ = Clock::now();
      }
      // Sleep until data time t is due, in slices so that a signal stops the
      // replay at once, and never longer than kMaxPause for one sample: a
      // wild time stamp (one line an hour ahead) is sent without waiting and
      // the pacing goes on; two such samples in a row are a real gap in the
      // recording, and the pacing restarts from the second.
      constexpr double kMaxPauseS = 10.0;
      const double wait_s = (t - t0_) / options_.speed -
                            std::chrono::duration<double>(Clock::now() - wall0_).count();
      if (!(wait_s <= kMaxPauseS)) {  // NaN too
        if (ahead_) {
          spdlog::info("a gap of {} s of wall time at {}x in the data: pacing restarts at data time {} s",
                       io::FormatDouble(wait_s), io::FormatDouble(options_.speed), io::FormatDouble(t));
          t0_ = t;
          wall0_ = Clock::now();
          ahead_ = false;
        } else {
          spdlog::warn("data time {} s is {} s of wall time ahead at {}x: sent without waiting (pauses are capped at "
                       "{} s)", io::FormatDouble(t), io::FormatDouble(wait_s), io::FormatDouble(options_.speed),
                       io::FormatDouble(kMaxPauseS));
          ahead_ = true;
        }
      } else if (ahead_ = false; wait_s > 0) {
        const auto target = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(wait_s));
        while (!stopped()) {
          const auto now = Clock::now();
          if (now >= target) break;
          std::this_thread::sleep_for(std::min<Clock::duration>(target - now, std::chrono::milliseconds{50}));
        }
      }
    }
    if (seq_ > options_.window) {
      // The daemon waits for the lowest seq not yet received: write the
      // pending batches before waiting for it.
      if (batching() && !WithinWindow()) FlushBatches();
      const bool ok = rec_->WaitFor(Ms(options_.finish_timeout_s), stop_,
                                    [&] { return seq_ - rec_->processed() <= options_.window; });
      if (!ok && !stopped()) {
        throw NoDaemonError("ssrbiasd stopped processing (no progress for " +
                            io::FormatDouble(options_.finish_timeout_s) + " s at seq " + std::to_string(seq_) + ")");
      }
    }
  }

  [[nodiscard]] bool batching() const { return options_.batch > 0; }

  [[nodiscard]] bool WithinWindow() {
    std::lock_guard<std::mutex> lock(rec_->mutex());
    return seq_ - rec_->processed() <= options_.window;
  }

  // A radar's batch in the making: written when full, when the data time has
  // moved batch_span_s past its first plot, before a flow-control wait and at
  // the end.
  struct Pending {
    msg::PlotBatch msg;
    TimeS first_s = 0.0;
  };

  void FlushBatch(std::size_t r) {
    Pending& b = pending_[r];
    if (b.msg.plots().empty()) return;
    Write(plot_writers_[r], &b.msg);
    ++result_.batches_published;
    b.msg.plots().clear();
  }

  void FlushBatches() {
    for (std::size_t r = 0; r < pending_.size(); ++r) FlushBatch(r);
  }

  // Before a sample of data time t: the batches t is not within the span
  // of, either way — a wild stamp (a line an hour ahead, or behind) that
  // opened a batch must not hold it, and with it the daemon's sequence, while
  // the ordinary times go on; a NaN time closes the pending batches too.
  void FlushBatchesBefore(TimeS t) {
    for (std::size_t r = 0; r < pending_.size(); ++r) {
      if (!pending_[r].msg.plots().empty() && !(std::abs(t - pending_[r].first_s) <= span_s_)) FlushBatch(r);
    }
  }

  void AddToBatch(std::size_t r, const msg::Plot& m) {
    Pending& b = pending_[r];
    if (b.msg.plots().empty()) b.first_s = m.time_s();
    b.msg.plots().push_back(m);
    if (b.msg.plots().size() >= static_cast<std::size_t>(options_.batch)) FlushBatch(r);
  }

  void Write(fdds::DataWriter* w, void* sample) {
    if (!WriteReliable(w, sample, stop_).ok && !stopped()) throw DdsError("write failed");
  }

  // The readers intern identities as they read (the track reader one line
  // ahead), exactly as offline; announce each new one, in order, before the
  // next sample, so the daemon numbers the aircraft as the offline run does.
  void Announce() {
    for (; announced_ < aircraft_.size(); ++announced_) {
      const std::string& name = aircraft_.Name(static_cast<AircraftIndex>(announced_));
      if (name.size() > 40) {
        spdlog::warn("aircraft identity \"{}\" longer than 40 characters: numbering not replayed", name);
        continue;
      }
      intern_.identity(name);
      intern_.seq(++seq_);
      Write(control_writer_, &intern_);
    }
  }

  void PublishTrack(const io::TrackRecord& track) {
    const Identity id = TrackIdentity(aircraft_, track.track);
    if (batching()) FlushBatchesBefore(track.track.time_s);
    Pace(track.track.time_s);
    Announce();
    if (ToMsg(track.track, id, &tm_) == EdgeError::kNone) {
      tm_.stream(result_.stream);
      tm_.seq(++seq_);
      Write(track_writer_, &tm_);
      ++result_.tracks_published;
    } else {
      spdlog::warn("{}:{}: track_id longer than 16 characters: not published", source_->track_name(), track.line);
    }
  }

  // An ADS-B report, geodetic on the wire (a plane-only CSV report is put back
  // on WGS-84 through the plane's inverse), in the one sequence.
  void PublishAdsb(const io::AdsbRecord& in) {
    io::AdsbRecord r = in;
    if (!(std::isfinite(r.lat_deg) && std::isfinite(r.lon_deg))) {
      if (!options_.plane_to_geodetic || !options_.plane_to_geodetic(r.report.p, &r.lat_deg, &r.lon_deg)) {
        if (result_.adsb_not_published++ == 0) {
          spdlog::error("{}: ADS-B reports in x_m,y_m cannot be published: the topic carries WGS-84, and "
                        "system.projection flat without system.origin has no geodetic anchor (reports skipped)",
                        options_.adsb);
        }
        return;
      }
    }
    if (batching()) FlushBatchesBefore(r.report.time_s);
    Pace(r.report.time_s);
    Announce();
    if (ToMsg(r, &am_) != AdsbEdgeError::kNone) {
      ++result_.adsb_not_published;
      return;
    }
    am_.stream(result_.stream);
    am_.seq(++seq_);
    Write(adsb_writer_, &am_);
    ++result_.adsb_published;
  }

  void PublishPlot(const io::PlotRecord& record) {
    const auto& text = record.text;
    Identity id{std::string(text[static_cast<int>(io::PlotColumn::kTrackId)]),
                std::string(text[static_cast<int>(io::PlotColumn::kModeS)]),
                std::string(text[static_cast<int>(io::PlotColumn::kMode3A)])};
    // The degrees as read: the daemon's deg * kDegToRad is then the reader's value.
    double azimuth_deg = kNaN;
    if (io::ParseDouble(text[static_cast<int>(io::PlotColumn::kAzimuth)], &azimuth_deg) != io::NumberParse::kOk) {
      azimuth_deg = kNaN;
    }
    if (batching()) FlushBatchesBefore(record.plot.time_s);
    Pace(record.plot.time_s);
    Announce();
    const RadarIndex r = record.plot.radar;
    if (ToMsg(record.plot, radars_[static_cast<std::size_t>(r)].id, id, &pm_, azimuth_deg) != EdgeError::kNone) {
      spdlog::warn("{}:{}: an identity is longer than its DDS bound: not published", source_->plot_name(),
                   record.line);
      plot_seq_.push_back(0);
      return;
    }
    pm_.stream(result_.stream);
    pm_.seq(++seq_);
    if (batching()) {
      AddToBatch(static_cast<std::size_t>(r), pm_);
    } else {
      Write(plot_writers_[static_cast<std::size_t>(r)], &pm_);
    }
    plot_seq_.push_back(seq_);
    ++result_.plots_published;
  }

  // What the source yields, in its order (the offline run's), numbered.
  void Publish() {
    publish_started_ = Clock::now();
    pm_.stream(result_.stream);
    tm_.stream(result_.stream);
    intern_.kind(msg::CONTROL_INTERN);
    intern_.stream(result_.stream);
    for (io::RecordingSource::Kind kind;
         !stopped() && (kind = source_->Next()) != io::RecordingSource::Kind::kEnd;) {
      switch (kind) {
        case io::RecordingSource::Kind::kPlot: PublishPlot(source_->plot()); break;
        case io::RecordingSource::Kind::kTrack: PublishTrack(source_->track()); break;
        case io::RecordingSource::Kind::kAdsb: PublishAdsb(source_->adsb()); break;
        case io::RecordingSource::Kind::kAsMeasured:  // offline keeps it out of the pipeline: the second pass writes it
          plot_seq_.push_back(0);
          ++result_.plots_not_published;
          break;
        case io::RecordingSource::Kind::kForward:
        case io::RecordingSource::Kind::kEnd: break;
      }
    }
    source_->CheckReadErrors();
    result_.plot_file = source_->plot_stats();
    result_.track_file = source_->track_stats();
  }

  // ---- (5) everything acknowledged by the daemon's readers, then the end marker
  void EndStream() {
    if (batching()) FlushBatches();
    const eprosima::fastrtps::Duration_t ack_timeout(static_cast<std::int32_t>(options_.finish_timeout_s), 0);
    for (auto* w : plot_writers_) w->wait_for_acknowledgments(ack_timeout);
    if (track_writer_ != nullptr) track_writer_->wait_for_acknowledgments(ack_timeout);
    if (adsb_writer_ != nullptr) adsb_writer_->wait_for_acknowledgments(ack_timeout);
    result_.publish_seconds = std::chrono::duration<double>(Clock::now() - publish_started_).count();
    msg::StreamControl end;
    end.kind(msg::CONTROL_END_OF_STREAM);
    end.stream(result_.stream);
    end.last_seq(seq_);
    Write(control_writer_, &end);
    spdlog::info("published {} plots ({}) and {} tracks in {:.3f} s; end of stream sent", result_.plots_published,
                 batching() ? fmt::format("in {} batches", result_.batches_published) : std::string("one sample each"),
                 result_.tracks_published, result_.publish_seconds);
  }

  // ---- (6) the daemon's answer: its final status for this stream
  // false when stopped while waiting.
  bool AwaitFinalStatus(msg::ServiceStatus* fin) {
    if (!rec_->WaitFor(Ms(options_.finish_timeout_s), stop_, [&] { return rec_->end().has_value(); })) {
      if (stopped()) return false;
      throw NoDaemonError("ssrbiasd did not finish stream " + fmt::format("{:08x}", result_.stream) + " within " +
                          io::FormatDouble(options_.finish_timeout_s) + " s");
    }
    {
      std::lock_guard<std::mutex> lock(rec_->mutex());
      *fin = *rec_->end();
      // A replay-mode daemon restarts each stream from its starting state:
      // the blocks before this stream are those of that state, which its
      // status at the stream's start gives (else the count before publishing).
      if (rec_->base_blocks()) blocks_before_ = *rec_->base_blocks();
    }
    if (blocks_before_ > 0) {
      spdlog::warn("ssrbiasd started this stream from the state it resumed at start-up ({} block(s)): the outputs "
                   "do not equal an offline run (start it without state.checkpoint for that)", blocks_before_);
    }
    result_.corrected_expected = fin->stream_plots_out();
    result_.blocks_expected = fin->blocks() - blocks_before_;
    result_.daemon_gaps = fin->stream_gaps();
    result_.daemon_dropped = fin->dropped_queue_full();
    return true;
  }

  // Under rec_->mutex().
  void CountOutputs(const msg::ServiceStatus& fin, bool all) {
    result_.corrected_received = rec_->received();
    result_.corrected_duplicates = rec_->duplicates();
    result_.estimates_received = rec_->CompleteBlocks(blocks_before_, fin.blocks());
    result_.estimates_missing = result_.blocks_expected - result_.estimates_received;
    result_.complete = all && result_.corrected_duplicates == 0 && fin.stream_gaps() == 0 &&
                       result_.corrected_received == result_.corrected_expected;
  }

  // ---- (7) the files, as offline (under rec_->mutex())
  void WriteEstimates(const msg::ServiceStatus& fin) {
    if (!outputs_->has_estimates()) return;
    for (auto it = rec_->blocks().lower_bound(blocks_before_); it != rec_->blocks().end() && it->first < fin.blocks();
         ++it) {
      BlockReport report;
      report.block = it->first;
      report.time_s = it->second.time_s;
      bool complete = true;
      for (const auto& e : it->second.radars) {
        if (!e) {
          complete = false;
          break;
        }
        report.radars.push_back(*e);
      }
      if (complete) outputs_->Block(report);
    }
  }

  // Second pass over the input, through the same source: the same plots in
  // the same order, so the rows carry the text as read (or decoded) and the
  // as-measured rows, exactly like the offline writer's.
  void WriteCorrected() {
    if (!outputs_->has_corrected_csv()) return;
    AircraftRegistry again;
    io::RecordingOptions o;
    o.plots_only = true;
    io::NeedsOf(Outputs(), &o);
    const std::unique_ptr<io::RecordingSource> pass = io::OpenRecording(cfg_, Inputs(), &again, o);
    const auto& slots = rec_->corrected();
    std::size_t i = 0;
    for (io::RecordingSource::Kind kind; (kind = pass->Next()) != io::RecordingSource::Kind::kEnd;) {
      const std::uint64_t s = i < plot_seq_.size() ? plot_seq_[i] : 0;
      ++i;
      if (kind == io::RecordingSource::Kind::kAsMeasured) {
        outputs_->AsMeasured(*pass);
        continue;
      }
      if (s == 0 || s >= slots.size() || !slots[s].has) continue;  // not published, or lost
      CorrectedPlot out = slots[s].out;
      out.plot = pass->plot().plot;
      outputs_->Plot(*pass, out);
    }
  }

  void WriteSummary(const msg::ServiceStatus& fin) {
    if (options_.summary.empty()) return;
    io::Summary summary;
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      RadarEstimate e;
      if (r < fin.radars().size()) e = FromMsg(fin.radars()[r]);
      summary.radars.push_back({radars_[r].id, e});
    }
    for (const msg::TransponderEntry& t : fin.transponders()) {
      if (t.updates() <= 0) continue;
      TransponderEstimate e;
      e.bias_m = t.bias_m();
      e.sigma_m = t.sigma_m();
      e.plots = t.plots();
      e.updates = t.updates();
      summary.transponders.push_back({t.aircraft().to_string(), e});
    }
    std::sort(summary.transponders.begin(), summary.transponders.end(),
              [](const auto& x, const auto& y) { return x.aircraft < y.aircraft; });
    summary.counters = CountersFromStatus(fin);
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      RadarHealth h;
      if (r < fin.radar_consistency().size()) h.consistency = fin.radar_consistency()[r];
      if (r < fin.radar_bias_jumps().size()) h.jumps = fin.radar_bias_jumps()[r];
      if (r < fin.radar_plots_served_by_track().size()) h.plots_served_by_track = fin.radar_plots_served_by_track()[r];
      summary.health.push_back(h);
    }
    summary.plot_file = result_.plot_file;
    summary.track_file = result_.track_file;
    AddAdsb(fin, &summary);
    outputs_->WriteSummary(summary);
  }

  // The "adsb" block, as the offline run writes it (io::AddAdsbSummary) when
  // it had ADS-B (--adsb, or CAT021 in the recording): the daemon's ADS-B
  // section of its final status, and what this side refused before the wire.
  void AddAdsb(const msg::ServiceStatus& fin, io::Summary* summary) const {
    if (!source_->has_adsb()) return;
    summary->has_adsb = true;
    for (const msg::AdsbRadarStatus& a : fin.adsb_radars()) summary->adsb.push_back(FromMsg(a));
    const AdsbStatusCounters a = AdsbCountersFromStatus(fin);
    summary->adsb_stats = a.stats;
    summary->adsb_filter = a.filter;
    summary->adsb_in_filter = a.in_filter;
    summary->adsb_reports = a.filter.reports;
    // Refused: by the core, at the daemon's edge, here (not publishable), and
    // CAT021 records that gave no report (AsterixSkip), as offline counts them.
    summary->adsb_reports_refused = a.filter.reports_refused + (fin.adsb_invalid() - adsb_invalid_before_) +
                                    static_cast<std::int64_t>(result_.adsb_not_published) + source_->adsb_refused();
    summary->adsb_file = source_->adsb_stats();
  }

  const ReplayDdsOptions& options_;
  const std::atomic<bool>* stop_;
  const io::ServiceConfig& cfg_;
  const std::vector<RadarSite>& radars_;
  const bool recording_;
  const Clock::time_point started_ = Clock::now();
  ReplayDdsResult result_;

  // Files.
  AircraftRegistry aircraft_;
  std::unique_ptr<io::RecordingSource> source_;
  std::optional<io::OutputSet> outputs_;

  // DDS. Destroyed in reverse order: the participant (and its readers) before
  // the listeners, the listeners before the recording they write into.
  std::unique_ptr<Recording> rec_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::unique_ptr<Participant> participant_;
  std::vector<fdds::DataWriter*> plot_writers_;
  fdds::DataWriter* track_writer_ = nullptr;
  fdds::DataWriter* control_writer_ = nullptr;
  fdds::DataWriter* adsb_writer_ = nullptr;
  std::vector<fdds::DataReader*> readers_;  // each must match the daemon's writer
  std::vector<std::string> reader_topics_;
  std::int64_t blocks_before_ = 0;
  std::int64_t adsb_invalid_before_ = 0;  // the daemon's edge refusals before this stream (all-time counter)

  // Publishing.
  Clock::time_point publish_started_;
  std::uint64_t seq_ = 0;
  std::vector<std::uint64_t> plot_seq_;  // seq of the i-th plot record (corrected file, second pass)
  msg::Plot pm_;
  std::vector<Pending> pending_;  // per radar, when batching
  // The batches' data-time span (options_.batch_span_s, or its default).
  const double span_s_ = options_.batch_span_s >= 0.0 ? options_.batch_span_s
                         : options_.speed > 0       ? 0.5
                                                    : std::numeric_limits<double>::infinity();
  msg::TrackState tm_;
  msg::AdsbReport am_;
  msg::StreamControl intern_;
  std::size_t announced_ = 0;
  bool paced_ = false;
  bool ahead_ = false;  // the previous sample was beyond the pause cap
  TimeS t0_ = 0.0;
  Clock::time_point wall0_;
};

}  // namespace

ReplayDdsResult RunReplayOverDds(const ReplayDdsOptions& options, const std::atomic<bool>* stop) {
  ReplaySession session(options, stop);
  return session.Run();
}

}  // namespace ssrbias::dds
