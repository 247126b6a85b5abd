// ssrbias-replay --dds: the run control and the DDS wiring (replay.hpp).
// RunReplayOverDds is a ReplaySession run step by step: (1) files, (2) DDS
// entities, (3) wait for ssrbiasd, (4) publish with pacing
// (replay_publisher.hpp), (5) end of stream, (6) the daemon's answer and
// outputs, (7) the files (replay_outputs.hpp). This is the one file of the
// replay that includes Fast DDS.
#include "ssrbias/dds/take_listener.hpp"
#include "ssrbias/dds/replay.hpp"
#include "replay_outputs.hpp"
#include "replay_recording.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/replay_publisher.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/recording_source.hpp"
#include "ssrbias/io/text.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace ssrbias::dds {
namespace {

using replay::Clock;
using replay::Ms;
using replay::Recording;

std::uint32_t RandomStreamId() {
  std::random_device rd;
  std::uint32_t id = 0;
  while (id == 0) id = static_cast<std::uint32_t>(rd());
  return id;
}

/// The replay's writers as the publisher's wire, and the daemon's processed
/// seq from its status (flow control).
class DdsWire final : public replay::Wire {
 public:
  DdsWire(Recording* rec, const std::atomic<bool>* stop) : rec_(rec), stop_(stop) {}

  void Plot(std::size_t radar, msg::Plot* sample) override { Write(plots[radar], sample); }
  void Batch(std::size_t radar, msg::PlotBatch* sample) override { Write(plots[radar], sample); }
  void Track(msg::TrackState* sample) override { Write(track, sample); }
  void Adsb(msg::AdsbReport* sample) override { Write(adsb, sample); }
  void Control(msg::StreamControl* sample) override { Write(control, sample); }
  bool Processed(std::uint64_t seq) override {
    std::lock_guard<std::mutex> lock(rec_->mutex());
    return rec_->processed() >= seq;
  }
  bool AwaitProcessed(std::uint64_t seq, double timeout_s) override {
    return rec_->WaitFor(Ms(timeout_s), stop_, [&] { return rec_->processed() >= seq; });
  }

  std::vector<fdds::DataWriter*> plots;  ///< per radar: batches, or single plots
  fdds::DataWriter* track = nullptr;
  fdds::DataWriter* adsb = nullptr;
  fdds::DataWriter* control = nullptr;

 private:
  void Write(fdds::DataWriter* w, void* sample) {
    if (!WriteReliable(w, sample, stop_).ok && !(stop_ != nullptr && stop_->load())) throw DdsError("write failed");
  }

  Recording* rec_;
  const std::atomic<bool>* stop_;
};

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
    wire_.emplace(rec_.get(), stop_);
    outputs_.emplace(options_, rec_.get(), stop_, &result_);
  }

  ReplayDdsResult Run() {
    replay::CheckBatching(options_);
    OpenFiles();
    CreateWriters();
    CreateReaders();
    WaitForDaemon();
    publish_started_ = Clock::now();
    publisher_->Run();
    if (stopped()) return Finished();
    EndStream();
    msg::ServiceStatus fin;
    if (!outputs_->AwaitFinalStatus(&fin)) return result_;  // stopped while waiting
    if (!recording_) {
      result_.complete = fin.stream_gaps() == 0;
      return Finished();
    }
    const bool all = outputs_->AwaitOutputs(fin);
    result_.loop_seconds = std::chrono::duration<double>(Clock::now() - publish_started_).count();
    outputs_->Write(fin, all, *source_, publisher_->plot_seq(), &*files_);
    return Finished();
  }

 private:
  [[nodiscard]] bool stopped() const { return stop_ != nullptr && stop_->load(); }
  [[nodiscard]] bool batching() const { return options_.batch > 0; }

  ReplayDdsResult Finished() {
    result_.wall_seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    return result_;
  }

  // ---- (1) inputs and outputs first, as offline: a bad path fails before any DDS
  void OpenFiles() {
    io::RecordingOptions o;
    o.on_issue = options_.on_issue;
    o.geodetic_to_plane = options_.geodetic_to_plane;  // CSV lat_deg,lon_deg files are checked with it
    o.adsb_geodetic_only = true;  // CAT021 goes on the wire geodetic: the daemon places it
    // The degrees as decoded (shortest round trip), as a CSV's as read: the
    // daemon's deg * kDegToRad is then the feed's value.
    o.number_text = true;
    source_ = io::OpenRecording(cfg_, replay::InputsOf(options_), &aircraft_, o);
    files_.emplace(cfg_, replay::OutputsOf(options_), *source_);
    publisher_.emplace(options_, result_.stream, source_.get(), aircraft_, &*wire_, stop_, &result_);
  }

  // ---- (2) DDS entities: the inputs the daemon reads, then the outputs it writes
  void CreateWriters() {
    participant_ = std::make_unique<Participant>(ParticipantOptionsFrom(cfg_, "ssrbias-replay"));
    Participant& p = *participant_;
    DdsWire& w = *wire_;
    for (const RadarSite& site : radars_) {
      w.plots.push_back(
          batching()
              ? p.CreateWriter(p.Topic<msg::PlotBatchPubSubType>(PlotBatchesTopic(cfg_.dds, site.id)), kBatchWriterProfile)
              : p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg_.dds, site.id)), kInputWriterProfile));
    }
    if (!options_.tracks.empty() || !options_.asterix.empty()) {
      w.track = p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(cfg_.dds.tracks_topic), kInputWriterProfile);
    }
    w.control = p.CreateWriter(p.Topic<msg::StreamControlPubSubType>(cfg_.dds.control_topic), kControlWriterProfile);
    if (!options_.adsb.empty() || !options_.asterix.empty()) {
      w.adsb = p.CreateWriter(p.Topic<msg::AdsbReportPubSubType>(cfg_.dds.adsb_topic), kInputWriterProfile);
    }
  }

  template <class Msg, class PubSub, class On>
  void AddReader(const std::string& topic, const std::string& profile, On on) {
    Participant& p = *participant_;
    listeners_.push_back(MakeListener<Msg>(std::move(on)));
    readers_.push_back(p.CreateOutputReader(p.Topic<PubSub>(topic), profile, listeners_.back().get(),
                                            fdds::StatusMask::data_available()));
    reader_topics_.push_back(topic);
  }

  void CreateReaders() {
    Recording& rec = *rec_;
    AddReader<msg::ServiceStatus, msg::ServiceStatusPubSubType>(
        cfg_.dds.status_topic, kStatusReaderProfile, [&rec](const msg::ServiceStatus& s) { rec.OnStatus(s); });
    if (!recording_) return;
    if (batching()) {
      // The daemon then writes the corrected plots as batches only (unless a
      // single-plot reader, a tracker, is matched too).
      AddReader<msg::CorrectedPlotBatch, msg::CorrectedPlotBatchPubSubType>(
          cfg_.dds.corrected_batches_topic, kCorrectedBatchReaderProfile,
          [&rec](const msg::CorrectedPlotBatch& b) { rec.OnCorrectedBatch(b); });
    } else {
      AddReader<msg::CorrectedPlot, msg::CorrectedPlotPubSubType>(
          cfg_.dds.corrected_topic, kCorrectedReaderProfile, [&rec](const msg::CorrectedPlot& c) { rec.OnCorrected(c); });
    }
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      AddReader<msg::BiasEstimate, msg::BiasEstimatePubSubType>(
          BiasTopic(cfg_.dds, radars_[r].id), kBiasRecorderProfile,
          [&rec, r](const msg::BiasEstimate& b) { rec.OnBias(r, b); });
    }
  }

  // ---- (3) wait for ssrbiasd: every endpoint matched, its first status read
  [[nodiscard]] NoDaemonError NoDaemon(const std::string& topic) const {
    return NoDaemonError("no ssrbiasd on DDS domain " + std::to_string(cfg_.dds.domain_id) + ": topic \"" + topic +
                         "\" unmatched after " + io::FormatDouble(options_.match_timeout_s) + " s");
  }

  void WaitForMatches() const {
    const auto timeout = Ms(options_.match_timeout_s);
    const DdsWire& w = *wire_;
    for (std::size_t r = 0; r < radars_.size(); ++r) {
      if (!WaitForReaders(w.plots[r], 1, timeout, stop_)) {
        throw NoDaemon(batching() ? PlotBatchesTopic(cfg_.dds, radars_[r].id) : PlotsTopic(cfg_.dds, radars_[r].id));
      }
    }
    if (w.track != nullptr && !WaitForReaders(w.track, 1, timeout, stop_)) throw NoDaemon(cfg_.dds.tracks_topic);
    if (w.adsb != nullptr && !WaitForReaders(w.adsb, 1, timeout, stop_)) throw NoDaemon(cfg_.dds.adsb_topic);
    if (!WaitForReaders(w.control, 1, timeout, stop_)) throw NoDaemon(cfg_.dds.control_topic);
    for (std::size_t i = 0; i < readers_.size(); ++i) {
      if (!WaitForWriters(readers_[i], 1, timeout, stop_)) throw NoDaemon(reader_topics_[i]);
    }
  }

  void WaitForDaemon() {
    WaitForMatches();
    // Our side has matched; give the daemon's side of discovery the same chance
    // (its writers must know our readers before it writes what we record).
    std::this_thread::sleep_for(Ms(options_.settle_s));
    if (!rec_->WaitFor(Ms(options_.match_timeout_s), stop_, [&] { return rec_->latest().has_value(); })) {
      throw NoDaemon(cfg_.dds.status_topic);
    }
    {
      std::lock_guard<std::mutex> lock(rec_->mutex());
      outputs_->SetBaseline(*rec_->latest());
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

  // ---- (5) everything acknowledged by the daemon's readers, then the end marker
  void EndStream() {
    if (batching()) publisher_->FlushBatches();
    const eprosima::fastrtps::Duration_t ack_timeout(static_cast<std::int32_t>(options_.finish_timeout_s), 0);
    DdsWire& w = *wire_;
    for (auto* plots : w.plots) plots->wait_for_acknowledgments(ack_timeout);
    if (w.track != nullptr) w.track->wait_for_acknowledgments(ack_timeout);
    if (w.adsb != nullptr) w.adsb->wait_for_acknowledgments(ack_timeout);
    result_.publish_seconds = std::chrono::duration<double>(Clock::now() - publish_started_).count();
    msg::StreamControl end;
    end.kind(msg::CONTROL_END_OF_STREAM);
    end.stream(result_.stream);
    end.last_seq(publisher_->last_seq());
    w.Control(&end);
    spdlog::info("published {} plots ({}) and {} tracks in {:.3f} s; end of stream sent", result_.plots_published,
                 batching() ? fmt::format("in {} batches", result_.batches_published) : std::string("one sample each"),
                 result_.tracks_published, result_.publish_seconds);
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
  std::optional<io::OutputSet> files_;

  // DDS. Destroyed in reverse order: the participant (and its readers) before
  // the listeners, the listeners before the recording they write into.
  std::unique_ptr<Recording> rec_;
  std::optional<replay::StreamOutputs> outputs_;
  std::optional<DdsWire> wire_;
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::unique_ptr<Participant> participant_;
  std::vector<fdds::DataReader*> readers_;  // each must match the daemon's writer
  std::vector<std::string> reader_topics_;

  // Publishing.
  Clock::time_point publish_started_;
  std::optional<replay::Publisher> publisher_;
};

}  // namespace

ReplayDdsResult RunReplayOverDds(const ReplayDdsOptions& options, const std::atomic<bool>* stop) {
  ReplaySession session(options, stop);
  return session.Run();
}

}  // namespace ssrbias::dds
