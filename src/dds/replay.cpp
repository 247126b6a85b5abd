// ssrbias-replay --dds: publisher and recorder (replay.hpp). RunReplayOverDds
// is a ReplaySession run step by step: (1) files, (2) DDS entities, (3) wait
// for ssrbiasd, (4) publish with pacing, (5) end of stream, (6) the daemon's
// answer and outputs, (7) the files.
#include "ssrbias/dds/take_listener.hpp"
#include "ssrbias/dds/replay.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/asterix_delay.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_reader.hpp"
#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/summary.hpp"
#include "ssrbias/io/text.hpp"
#include "ssrbias/io/time_merge.hpp"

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

using Clock = std::chrono::steady_clock;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

std::chrono::milliseconds Ms(double seconds) {
  return std::chrono::milliseconds{static_cast<std::int64_t>(seconds * 1000.0)};
}

/// What the recorder's listeners collect. One mutex, taken once per sample
/// (a corrected batch is stored under one lock); the publisher only reads the
/// processed seq.
class Recording {
 public:
  struct Corrected {
    bool has = false;
    double range_corrected_m = 0.0;
    double azimuth_corrected_rad = 0.0;
    double transponder_bias_m = 0.0;
    double x_m = 0.0;
    double y_m = 0.0;
    double time_corrected_s = 0.0;
    HeightSource height_source = HeightSource::kDefault;
  };
  struct Block {
    TimeS time_s = kNaN;
    std::vector<std::optional<RadarEstimate>> radars;
  };

  Recording(std::uint32_t stream, std::size_t radars) : stream_(stream), radars_(radars) {}

  void OnCorrected(const msg::CorrectedPlot& c) {
    std::lock_guard<std::mutex> lock(mutex_);
    Store(c);
    cv_.notify_all();
  }

  void OnCorrectedBatch(const msg::CorrectedPlotBatch& b) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const msg::CorrectedPlot& c : b.plots()) Store(c);
    cv_.notify_all();
  }

  void OnBias(std::size_t radar, const msg::BiasEstimate& b) {
    std::int64_t block = 0;
    TimeS time_s = 0.0;
    RadarEstimate e = FromMsg(b, &block, &time_s);
    std::lock_guard<std::mutex> lock(mutex_);
    Block& entry = blocks_[block];
    entry.time_s = time_s;
    entry.radars.resize(radars_);
    if (!entry.radars[radar]) ++estimates_;
    entry.radars[radar] = e;
    cv_.notify_all();
  }

  void OnStatus(const msg::ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = s;
    if (s.stream() == stream_) {
      processed_ = std::max<std::uint64_t>(processed_, s.last_seq());
      if (s.end_of_stream()) end_ = s;
    }
    cv_.notify_all();
  }

  /// Waits (≤ timeout) until pred() holds under the lock.
  template <class Pred>
  bool WaitFor(std::chrono::milliseconds timeout, const std::atomic<bool>* stop, Pred pred) {
    const auto deadline = Clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!pred()) {
      if (stop != nullptr && stop->load()) return false;
      const auto now = Clock::now();
      if (now >= deadline) return false;
      cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds{50}));
    }
    return true;
  }

  std::mutex& mutex() { return mutex_; }
  // The accessors below are for use under mutex() or once the listeners are gone.
  [[nodiscard]] std::uint64_t processed() const { return processed_; }
  [[nodiscard]] const std::optional<msg::ServiceStatus>& latest() const { return latest_; }
  [[nodiscard]] const std::optional<msg::ServiceStatus>& end() const { return end_; }
  [[nodiscard]] std::int64_t received() const { return received_; }
  [[nodiscard]] std::int64_t duplicates() const { return duplicates_; }
  [[nodiscard]] const std::vector<Corrected>& corrected() const { return corrected_; }
  [[nodiscard]] const std::map<std::int64_t, Block>& blocks() const { return blocks_; }
  /// Blocks in [first, end) with every radar present.
  [[nodiscard]] std::int64_t CompleteBlocks(std::int64_t first, std::int64_t end) const {
    std::int64_t n = 0;
    for (auto it = blocks_.lower_bound(first); it != blocks_.end() && it->first < end; ++it) {
      if (std::all_of(it->second.radars.begin(), it->second.radars.end(),
                      [](const auto& r) { return r.has_value(); })) {
        ++n;
      }
    }
    return n;
  }

 private:
  // Under mutex_.
  void Store(const msg::CorrectedPlot& c) {
    if (c.input().stream() != stream_) return;  // another replay's, or a live plot
    const std::uint64_t seq = c.input().seq();
    if (seq >= corrected_.size()) corrected_.resize(std::max<std::size_t>(seq + 1, corrected_.size() * 2));
    Corrected& slot = corrected_[seq];
    if (slot.has) {
      ++duplicates_;
      return;
    }
    slot.has = true;
    slot.range_corrected_m = c.range_corrected_m();
    slot.azimuth_corrected_rad = c.azimuth_corrected_deg() * kDegToRad;
    slot.transponder_bias_m = c.transponder_bias_m();
    slot.x_m = c.x_m();
    slot.y_m = c.y_m();
    slot.time_corrected_s = c.time_corrected_s();
    slot.height_source = c.height_source() <= static_cast<std::uint8_t>(HeightSource::kDefault)
                             ? static_cast<HeightSource>(c.height_source())
                             : HeightSource::kDefault;
    ++received_;
  }

  std::uint32_t stream_;
  std::size_t radars_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<Corrected> corrected_;
  std::int64_t received_ = 0;
  std::int64_t duplicates_ = 0;
  std::int64_t estimates_ = 0;
  std::map<std::int64_t, Block> blocks_;
  std::optional<msg::ServiceStatus> latest_;
  std::optional<msg::ServiceStatus> end_;
  std::uint64_t processed_ = 0;
};



std::uint32_t RandomStreamId() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = static_cast<std::uint32_t>(rd());
  return id;
}

Counters CountersFrom(const msg::ServiceStatus& s) {
  Counters c;
  c.plots_in = s.plots_in();
  c.plots_accepted = s.plots_accepted();
  for (std::size_t i = 0; i < c.rejected.size() && i < s.rejected().size(); ++i) {
    c.rejected[i] = s.rejected()[i];
  }
  c.tracks_in = s.tracks_in();
  c.tracks_rejected = s.tracks_rejected();
  c.pairs = s.pairs();
  c.pairs_gated = s.pairs_gated();
  c.pairs_no_velocity = s.pairs_no_velocity();
  c.blocks = s.blocks();
  c.blocks_unobservable = s.blocks_unobservable();
  c.plots_kinematic_outlier = s.plots_kinematic_outlier();
  c.plots_same_scan = s.plots_same_scan();
  c.plots_identity_conflict = s.plots_identity_conflict();
  c.pairs_downweighted = s.pairs_downweighted();
  c.bias_jumps = s.bias_jumps();
  return c;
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
  void OpenFiles() {
    if (!options_.asterix.empty()) {
      OpenAsterix();
      return;
    }
    plots_.emplace(io::CsvLineSource::OpenFile(options_.plots), cfg_.pipeline.network, &aircraft_);
    if (!options_.tracks.empty()) tracks_.emplace(io::CsvLineSource::OpenFile(options_.tracks), &aircraft_);
    if (!options_.adsb.empty()) {
      adsb_.emplace(io::CsvLineSource::OpenFile(options_.adsb), options_.geodetic_to_plane);
      if (options_.on_issue) adsb_->SetIssueCallback(options_.on_issue);
      adsb_pending_ = adsb_->Next(&adsb_next_);
    }
    if (options_.on_issue) {
      plots_->SetIssueCallback(options_.on_issue);
      if (tracks_) tracks_->SetIssueCallback(options_.on_issue);
    }
    if (!options_.estimates.empty()) {
      std::vector<std::string> ids;
      for (const RadarSite& r : radars_) ids.push_back(r.id);
      estimates_.emplace(options_.estimates, std::move(ids), cfg_.pipeline.estimation.time_bias);
    }
    std::array<bool, io::kPlotColumnCount> present{};
    for (int c = 0; c < io::kPlotColumnCount; ++c) present[c] = plots_->has_column(static_cast<io::PlotColumn>(c));
    if (!options_.corrected.empty()) corrected_.emplace(options_.corrected, present, cfg_.pipeline.estimation.time_bias);
    if (!options_.summary.empty()) io::WriteFileAtomically(options_.summary, "{}\n");
  }

  void OpenOutputs(const std::array<bool, io::kPlotColumnCount>& present) {
    if (!options_.estimates.empty()) {
      std::vector<std::string> ids;
      for (const RadarSite& r : radars_) ids.push_back(r.id);
      estimates_.emplace(options_.estimates, std::move(ids), cfg_.pipeline.estimation.time_bias);
    }
    if (!options_.corrected.empty()) corrected_.emplace(options_.corrected, present, cfg_.pipeline.estimation.time_bias);
    if (!options_.summary.empty()) io::WriteFileAtomically(options_.summary, "{}\n");
  }

  // --asterix: the recording through io::AsterixFeed, as the offline run reads it.
  void OpenAsterix() {
    asterix_reader_.emplace(options_.asterix);
    feed_.emplace(&*asterix_reader_, cfg_.pipeline.network, &aircraft_);
    feed_->SetAdsbGeodeticOnly(true);  // CAT021 goes on the wire geodetic: the daemon places it
    if (options_.on_issue) feed_->SetIssueCallback(options_.on_issue);
    std::array<bool, io::kPlotColumnCount> present{};
    present.fill(true);
    present[static_cast<int>(io::PlotColumn::kTrackId)] = false;  // as offline: CAT048 has no system track number
    OpenOutputs(present);
  }

  [[nodiscard]] const std::string& InputName() const {
    return feed_ ? asterix_reader_->name() : plots_->name();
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
    track_writer_ =
        (tracks_ || feed_) ? p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(cfg_.dds.tracks_topic), kInputWriterProfile)
                : nullptr;
    control_writer_ = p.CreateWriter(p.Topic<msg::StreamControlPubSubType>(cfg_.dds.control_topic), kControlWriterProfile);
    if (adsb_ || feed_) {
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
      if (!rec_->latest()->replay_mode()) {
        // Replay isolation (issue 9): never mix a replay into live estimates,
        // the live checkpoint or the tracker's feed.
        throw DdsError("the ssrbiasd on DDS domain " + std::to_string(cfg_.dds.domain_id) +
                       " serves live traffic (dds.mode: live): a replay would mix its plots into the live "
                       "estimates, checkpoint and tracker feed; replay onto a daemon started with --mode replay, "
                       "or on another dds.domain_id");
      }
    }
    if (blocks_before_ > 0) {
      spdlog::warn("ssrbiasd has already fired {} block(s): its state carries over, the outputs will not equal "
                   "an offline run (start a fresh daemon for that)", blocks_before_);
    }
    spdlog::info("replaying {} as stream {:08x} at {}", feed_ ? options_.asterix : options_.plots, result_.stream,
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
    // The reader interned "track:<id>" (CSV, CAT062 with I062/040) or
    // "mode_s:<hex>" / "mode_3a:<oct>" (a track without a number); the wire
    // carries the bare value.
    Identity id;
    const std::string name = aircraft_.Name(track.track.aircraft);
    if (name.rfind("mode_s:", 0) == 0) {
      id.mode_s = name.substr(7);
    } else if (name.rfind("mode_3a:", 0) == 0) {
      id.mode_3a = name.substr(8);
    } else {
      id.track_id = name.rfind("track:", 0) == 0 ? name.substr(6) : name;
    }
    // With the address and code the tracker gives the track: its link to the
    // plots that carry only those (core/track_links.hpp).
    char text[8];
    if (id.mode_s.empty() && track.track.mode_s != 0) {
      std::snprintf(text, sizeof text, "%06X", static_cast<unsigned>(track.track.mode_s & 0xFFFFFFu));
      id.mode_s = text;
    }
    if (id.mode_3a.empty() && track.track.mode_3a != kNoMode3A) {
      std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(track.track.mode_3a & 07777u));
      id.mode_3a = text;
    }
    if (batching()) FlushBatchesBefore(track.track.time_s);
    Pace(track.track.time_s);
    Announce();
    if (ToMsg(track.track, id, &tm_) == EdgeError::kNone) {
      tm_.stream(result_.stream);
      tm_.seq(++seq_);
      Write(track_writer_, &tm_);
      ++result_.tracks_published;
    } else {
      spdlog::warn("{}:{}: track_id longer than 16 characters: not published",
                   feed_ ? asterix_reader_->name() : tracks_->name(), track.line);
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

  // The offline run's read-ahead (io/offline.cpp): reports up to a plot's
  // time + max_gap_s go in before it.
  void PublishAdsbUpTo(double t) {
    while (adsb_pending_ && adsb_next_.report.time_s <= t) {
      PublishAdsb(adsb_next_);
      adsb_pending_ = adsb_->Next(&adsb_next_);
    }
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
      spdlog::warn("{}:{}: an identity is longer than its DDS bound: not published", InputName(), record.line);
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

  void Publish() {
    publish_started_ = Clock::now();
    pm_.stream(result_.stream);
    tm_.stream(result_.stream);
    intern_.kind(msg::CONTROL_INTERN);
    intern_.stream(result_.stream);
    if (feed_) {
      PublishAsterix();
      return;
    }
    io::TimeMerge merge(&*plots_, tracks_ ? &*tracks_ : nullptr);
    for (io::TimeMerge::Kind kind; !stopped() && (kind = merge.Next()) != io::TimeMerge::Kind::kEnd;) {
      if (kind == io::TimeMerge::Kind::kTrack) {
        PublishTrack(merge.track());
      } else {
        // As offline: reports up to the plot's time + adsb.max_gap_s go before it.
        if (adsb_ && std::isfinite(merge.plot().plot.time_s)) {
          PublishAdsbUpTo(merge.plot().plot.time_s + cfg_.pipeline.adsb.max_gap_s);
        }
        PublishPlot(merge.plot());
      }
    }
    if (adsb_) {
      PublishAdsbUpTo(std::numeric_limits<double>::infinity());
      if (!adsb_->read_error().empty()) throw io::IoError(adsb_->read_error());
    }
    if (!plots_->read_error().empty()) throw io::IoError(plots_->read_error());
    if (tracks_ && !tracks_->read_error().empty()) throw io::IoError(tracks_->read_error());
    result_.plot_file = plots_->stats();
    if (tracks_) result_.track_file = tracks_->stats();
  }

  // In the order io::RunOffline's --asterix run processes the recording:
  // recording order, except that from the first CAT021 report on, plots and
  // tracks wait in the same delay line (io::AsterixDelay) until the recording
  // has passed their time by adsb.max_gap_s, so that each plot reaches the
  // daemon after the reports up to its time + max_gap_s — the order the
  // offline run feeds Pipeline::OnAdsb, and the --adsb replay's.
  void PublishAsterix() {
    io::AsterixDelay delay(cfg_.pipeline.adsb.max_gap_s);
    double now_s = -std::numeric_limits<double>::infinity();  // the recording's latest time
    auto release = [&](bool all) {
      while (io::AsterixDelay::Held* h = delay.Ready(now_s, all)) {
        if (h->kind == io::AsterixFeed::Kind::kTrack) {
          PublishTrack(io::TrackRecord{h->track, h->track_line});
        } else {
          PublishAsterixPlot(h->plot, h->use_for_estimation);
        }
        delay.Pop();
      }
    };
    for (io::AsterixFeed::Kind kind; !stopped() && (kind = feed_->Next()) != io::AsterixFeed::Kind::kEnd;) {
      if (std::isfinite(feed_->record().time_s)) now_s = std::max(now_s, feed_->record().time_s);
      release(false);
      if (kind == io::AsterixFeed::Kind::kAdsb) {
        delay.TurnOn();
        PublishAdsb(feed_->adsb());
        continue;
      }
      if (kind != io::AsterixFeed::Kind::kTrack && kind != io::AsterixFeed::Kind::kPlot) continue;
      if (!delay.on()) {
        if (kind == io::AsterixFeed::Kind::kTrack) {
          PublishTrack(feed_->track().record);
        } else {
          PublishAsterixPlot(feed_->plot().record, feed_->plot().use_for_estimation);
        }
        continue;
      }
      io::AsterixDelay::Held* h = delay.Push(std::isfinite(feed_->record().time_s) ? feed_->record().time_s : now_s);
      h->kind = kind;
      if (kind == io::AsterixFeed::Kind::kTrack) {
        h->track = feed_->track().record.track;
        h->track_line = feed_->track().record.line;
      } else {
        const io::AsterixPlot& ap = feed_->plot();
        h->plot = ap.record;
        h->use_for_estimation = ap.use_for_estimation;
        for (std::size_t c = 0; c < h->text.size(); ++c) {
          h->text[c].assign(ap.record.text[c]);
          h->plot.text[c] = h->text[c];
        }
      }
    }
    if (!stopped()) release(true);
  }

  void PublishAsterixPlot(const io::PlotRecord& record, bool use_for_estimation) {
    ++result_.plot_file.data_lines;
    if (!use_for_estimation) {  // SIM/TST: offline keeps it out of the pipeline
      plot_seq_.push_back(0);
      ++result_.plots_not_published;
      return;
    }
    ++result_.plot_file.records;
    PublishPlot(record);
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
    if (!estimates_) return;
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
      if (complete) estimates_->Write(report);
    }
    estimates_->Close();
  }

  void WriteCorrected() {
    if (!corrected_) return;
    // Second pass over the plot file: the same records in the same order, so
    // the rows carry the text as read, exactly like the offline writer's.
    if (feed_) {
      WriteCorrectedAsterix();
      return;
    }
    AircraftRegistry again;
    io::PlotCsvReader reader(io::CsvLineSource::OpenFile(options_.plots), cfg_.pipeline.network, &again);
    const auto& slots = rec_->corrected();
    std::size_t i = 0;
    io::PlotRecord record;
    CorrectedPlot out;
    while (reader.Next(&record)) {
      const std::uint64_t s = i < plot_seq_.size() ? plot_seq_[i] : 0;
      ++i;
      if (s == 0 || s >= slots.size() || !slots[s].has) continue;  // refused by the daemon
      out.plot = record.plot;
      out.range_corrected_m = slots[s].range_corrected_m;
      out.azimuth_corrected_rad = slots[s].azimuth_corrected_rad;
      out.transponder_bias_m = slots[s].transponder_bias_m;
      out.x_m = slots[s].x_m;
      out.y_m = slots[s].y_m;
      out.time_corrected_s = slots[s].time_corrected_s;
      out.height_source = slots[s].height_source;
      corrected_->Write(record.text, out);
    }
    corrected_->Close();
  }

  // Second pass over the recording, as the CSV's: rows in recording order.
  void WriteCorrectedAsterix() {
    AircraftRegistry again;
    io::asterix::Reader reader(options_.asterix);
    io::AsterixFeed feed(&reader, cfg_.pipeline.network, &again);
    const auto& slots = rec_->corrected();
    std::size_t i = 0;
    CorrectedPlot out;
    for (io::AsterixFeed::Kind kind; (kind = feed.Next()) != io::AsterixFeed::Kind::kEnd;) {
      if (kind != io::AsterixFeed::Kind::kPlot) continue;
      const io::AsterixPlot& ap = feed.plot();
      const std::uint64_t s = i < plot_seq_.size() ? plot_seq_[i] : 0;
      ++i;
      if (!ap.use_for_estimation) {
        corrected_->WriteAsMeasured(ap.record.text, "simulated_or_test");
        continue;
      }
      if (s == 0 || s >= slots.size() || !slots[s].has) continue;  // refused by the daemon
      out.plot = ap.record.plot;
      out.range_corrected_m = slots[s].range_corrected_m;
      out.azimuth_corrected_rad = slots[s].azimuth_corrected_rad;
      out.transponder_bias_m = slots[s].transponder_bias_m;
      out.x_m = slots[s].x_m;
      out.y_m = slots[s].y_m;
      out.time_corrected_s = slots[s].time_corrected_s;
      out.height_source = slots[s].height_source;
      corrected_->Write(ap.record.text, out);
    }
    corrected_->Close();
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
    summary.counters = CountersFrom(fin);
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
    io::WriteSummaryJson(options_.summary, summary);
  }

  // The "adsb" block, as the offline run writes it (io::AddAdsbSummary) when
  // it had ADS-B (--adsb, or CAT021 in the recording): the daemon's ADS-B
  // section of its final status, and what this side refused before the wire.
  void AddAdsb(const msg::ServiceStatus& fin, io::Summary* summary) const {
    const std::uint64_t cat021 = feed_ ? feed_->stats().cat021 : 0;
    if (!adsb_ && cat021 == 0) return;
    summary->has_adsb = true;
    for (const msg::AdsbRadarStatus& a : fin.adsb_radars()) summary->adsb.push_back(FromMsg(a));
    summary->adsb_stats.plots_matched = fin.adsb_plots_matched();
    summary->adsb_stats.plots_unmatched = fin.adsb_plots_unmatched();
    summary->adsb_stats.aircraft_excluded = fin.adsb_aircraft_excluded();
    summary->adsb_stats.plots_excluded = fin.adsb_plots_excluded();
    summary->adsb_reports = fin.adsb_reports();
    // Refused: by the core, at the daemon's edge, here (not publishable), and
    // CAT021 records that gave no report (AsterixSkip), as offline counts them.
    summary->adsb_reports_refused = fin.adsb_reports_refused() + fin.adsb_invalid() + static_cast<std::int64_t>(result_.adsb_not_published) +
                                    (feed_ ? static_cast<std::int64_t>(cat021 - feed_->stats().adsb) : 0);
    if (adsb_) summary->adsb_file = adsb_->stats();
    summary->adsb_filter.reports = fin.adsb_reports();
    summary->adsb_filter.reports_refused = fin.adsb_reports_refused();
    summary->adsb_filter.members = fin.adsb_members();
    summary->adsb_filter.members_gated = fin.adsb_members_gated();
    summary->adsb_filter.probation = fin.adsb_probation();
    summary->adsb_filter.excluded = fin.adsb_excluded();
    summary->adsb_filter.aircraft_excluded = fin.adsb_aircraft_excluded();
    summary->adsb_in_filter = fin.adsb_in_filter();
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
  std::optional<io::PlotCsvReader> plots_;
  std::optional<io::TrackCsvReader> tracks_;
  std::optional<io::asterix::Reader> asterix_reader_;  // --asterix instead of plots_/tracks_
  std::optional<io::AsterixFeed> feed_;
  std::optional<io::AdsbCsvReader> adsb_;
  io::AdsbRecord adsb_next_;
  bool adsb_pending_ = false;
  std::optional<io::EstimatesCsvWriter> estimates_;
  std::optional<io::CorrectedCsvWriter> corrected_;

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
