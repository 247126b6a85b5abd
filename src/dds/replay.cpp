// ssrbias-replay --dds: publisher and recorder (replay.hpp).
#include "ssrbias/dds/replay.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/summary.hpp"
#include "ssrbias/io/text.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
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

/// What the recorder's listeners collect. One mutex: the rates are modest
/// (one corrected plot per plot) and the publisher only reads the processed seq.
class Recording {
 public:
  struct Corrected {
    bool has = false;
    double range_corrected_m = 0.0;
    double azimuth_corrected_rad = 0.0;
    double transponder_bias_m = 0.0;
    double x_m = 0.0;
    double y_m = 0.0;
    HeightSource height_source = HeightSource::kDefault;
  };
  struct Block {
    TimeS time_s = kNaN;
    std::vector<std::optional<RadarEstimate>> radars;
  };

  Recording(std::uint32_t stream, std::size_t radars) : stream_(stream), radars_(radars) {}

  void OnCorrected(const msg::CorrectedPlot& c) {
    if (c.input().stream() != stream_) return;  // another replay's, or a live plot
    const std::uint64_t seq = c.input().seq();
    std::lock_guard<std::mutex> lock(mutex_);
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
    slot.height_source = c.height_source() <= static_cast<std::uint8_t>(HeightSource::kDefault)
                             ? static_cast<HeightSource>(c.height_source())
                             : HeightSource::kDefault;
    ++received_;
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

/// Takes every sample of a reader and hands it to `on`.
template <class Msg, class On>
class TakeListener final : public fdds::DataReaderListener {
 public:
  explicit TakeListener(On on) : on_(std::move(on)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) on_(sample_);
    }
  }

 private:
  On on_;
  Msg sample_;
};

template <class Msg, class On>
std::unique_ptr<fdds::DataReaderListener> MakeListener(On on) {
  return std::make_unique<TakeListener<Msg, On>>(std::move(on));
}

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
  return c;
}

}  // namespace

ReplayDdsResult RunReplayOverDds(const ReplayDdsOptions& options, const std::atomic<bool>* stop) {
  const auto started = Clock::now();
  const io::ServiceConfig& cfg = options.config;
  const auto& radars = cfg.pipeline.network.radars;
  const bool recording = !options.summary.empty() || !options.estimates.empty() || !options.corrected.empty();
  ReplayDdsResult result;
  result.stream = RandomStreamId();
  result.recorded = recording;

  // Inputs and outputs first, as offline: a bad path fails before any DDS.
  AircraftRegistry aircraft;
  io::PlotCsvReader plots(io::CsvLineSource::OpenFile(options.plots), cfg.pipeline.network, &aircraft);
  std::optional<io::TrackCsvReader> tracks;
  if (!options.tracks.empty()) tracks.emplace(io::CsvLineSource::OpenFile(options.tracks), &aircraft);
  if (options.on_issue) {
    plots.SetIssueCallback(options.on_issue);
    if (tracks) tracks->SetIssueCallback(options.on_issue);
  }
  std::optional<io::EstimatesCsvWriter> estimates;
  if (!options.estimates.empty()) {
    std::vector<std::string> ids;
    for (const RadarSite& r : radars) ids.push_back(r.id);
    estimates.emplace(options.estimates, std::move(ids));
  }
  std::optional<io::CorrectedCsvWriter> corrected;
  std::array<bool, io::kPlotColumnCount> present{};
  for (int c = 0; c < io::kPlotColumnCount; ++c) present[c] = plots.has_column(static_cast<io::PlotColumn>(c));
  if (!options.corrected.empty()) corrected.emplace(options.corrected, present);
  if (!options.summary.empty()) io::WriteFileAtomically(options.summary, "{}\n");

  // ---- DDS entities -----------------------------------------------------------
  Recording rec(result.stream, radars.size());
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners;  // outlive the participant's readers
  Participant p(ParticipantOptionsFrom(cfg, "ssrbias-replay"));
  const fdds::StatusMask data = fdds::StatusMask::data_available();

  std::vector<fdds::DataWriter*> plot_writers;
  for (const RadarSite& site : radars) {
    plot_writers.push_back(
        p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(cfg.dds, site.id)), kInputWriterProfile));
  }
  fdds::DataWriter* track_writer =
      tracks ? p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(cfg.dds.tracks_topic), kInputWriterProfile)
             : nullptr;
  fdds::DataWriter* control_writer =
      p.CreateWriter(p.Topic<msg::StreamControlPubSubType>(cfg.dds.control_topic), kControlWriterProfile);

  std::vector<fdds::DataReader*> readers;  // each must match the daemon's writer
  std::vector<std::string> reader_topics;
  listeners.push_back(MakeListener<msg::ServiceStatus>([&rec](const msg::ServiceStatus& s) { rec.OnStatus(s); }));
  readers.push_back(p.CreateReader(p.Topic<msg::ServiceStatusPubSubType>(cfg.dds.status_topic), kStatusReaderProfile,
                                   listeners.back().get(), data));
  reader_topics.emplace_back(cfg.dds.status_topic);
  if (recording) {
    listeners.push_back(
        MakeListener<msg::CorrectedPlot>([&rec](const msg::CorrectedPlot& c) { rec.OnCorrected(c); }));
    readers.push_back(p.CreateReader(p.Topic<msg::CorrectedPlotPubSubType>(cfg.dds.corrected_topic),
                                     kCorrectedReaderProfile, listeners.back().get(), data));
    reader_topics.push_back(cfg.dds.corrected_topic);
    for (std::size_t r = 0; r < radars.size(); ++r) {
      listeners.push_back(
          MakeListener<msg::BiasEstimate>([&rec, r](const msg::BiasEstimate& b) { rec.OnBias(r, b); }));
      const std::string topic = BiasTopic(cfg.dds, radars[r].id);
      readers.push_back(p.CreateReader(p.Topic<msg::BiasEstimatePubSubType>(topic), kBiasRecorderProfile,
                                       listeners.back().get(), data));
      reader_topics.push_back(topic);
    }
  }

  // ---- wait for ssrbiasd ---------------------------------------------------------
  const auto match_timeout = Ms(options.match_timeout_s);
  const auto no_daemon = [&](const std::string& topic) {
    return NoDaemonError("no ssrbiasd on DDS domain " + std::to_string(cfg.dds.domain_id) + ": topic \"" + topic +
                         "\" unmatched after " + io::FormatDouble(options.match_timeout_s) + " s");
  };
  for (std::size_t r = 0; r < radars.size(); ++r) {
    if (!WaitForReaders(plot_writers[r], 1, match_timeout, stop)) throw no_daemon(PlotsTopic(cfg.dds, radars[r].id));
  }
  if (track_writer != nullptr && !WaitForReaders(track_writer, 1, match_timeout, stop)) {
    throw no_daemon(cfg.dds.tracks_topic);
  }
  if (!WaitForReaders(control_writer, 1, match_timeout, stop)) throw no_daemon(cfg.dds.control_topic);
  for (std::size_t i = 0; i < readers.size(); ++i) {
    if (!WaitForWriters(readers[i], 1, match_timeout, stop)) throw no_daemon(reader_topics[i]);
  }
  // Our side has matched; give the daemon's side of discovery the same chance
  // (its writers must know our readers before it writes what we record).
  std::this_thread::sleep_for(Ms(options.settle_s));
  if (!rec.WaitFor(match_timeout, stop, [&] { return rec.latest().has_value(); })) {
    throw no_daemon(cfg.dds.status_topic);
  }
  std::int64_t blocks_before = 0;
  {
    std::lock_guard<std::mutex> lock(rec.mutex());
    blocks_before = rec.latest()->blocks();
  }
  if (blocks_before > 0) {
    spdlog::warn("ssrbiasd has already fired {} block(s): its state carries over, the outputs will not equal "
                 "an offline run (start a fresh daemon for that)", blocks_before);
  }
  spdlog::info("replaying {} as stream {:08x} at {}", options.plots, result.stream,
               options.speed > 0 ? io::FormatDouble(options.speed) + "x real time" : std::string("full speed"));

  // ---- publish: the offline merge, numbered ------------------------------------
  const auto publish_started = Clock::now();
  std::uint64_t seq = 0;
  std::vector<std::uint64_t> plot_seq;  // seq of the i-th plot record (corrected file, second pass)
  msg::Plot pm;
  msg::TrackState tm;
  pm.stream(result.stream);
  tm.stream(result.stream);
  bool paced = false;
  TimeS t0 = 0.0;
  Clock::time_point wall0;
  const auto pace = [&](TimeS t) {
    if (options.speed > 0) {
      if (!paced) {
        paced = true;
        t0 = t;
        wall0 = Clock::now();
      }
      const auto target = wall0 + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>((t - t0) / options.speed));
      if (target > Clock::now()) std::this_thread::sleep_until(target);
    }
    // Flow control: at most `window` samples beyond what the daemon processed.
    if (seq > options.window) {
      const bool ok = rec.WaitFor(Ms(options.finish_timeout_s), stop,
                                  [&] { return seq - rec.processed() <= options.window; });
      if (!ok && !(stop != nullptr && stop->load())) {
        throw NoDaemonError("ssrbiasd stopped processing (no progress for " +
                            io::FormatDouble(options.finish_timeout_s) + " s at seq " + std::to_string(seq) + ")");
      }
    }
  };
  const auto stopped = [&] { return stop != nullptr && stop->load(); };
  const auto write = [&](fdds::DataWriter* w, void* sample) {
    if (!WriteReliable(w, sample, stop).ok && !stopped()) throw DdsError("write failed");
  };
  // The readers intern identities as they read (the track reader one line
  // ahead), exactly as offline; announce each new one, in order, before the
  // next sample, so the daemon numbers the aircraft as the offline run does.
  std::size_t announced = 0;
  msg::StreamControl intern;
  intern.kind(msg::CONTROL_INTERN);
  intern.stream(result.stream);
  const auto announce = [&] {
    for (; announced < aircraft.size(); ++announced) {
      const std::string& name = aircraft.Name(static_cast<AircraftIndex>(announced));
      if (name.size() > 40) {
        spdlog::warn("aircraft identity \"{}\" longer than 40 characters: numbering not replayed", name);
        continue;
      }
      intern.identity(name);
      intern.seq(++seq);
      write(control_writer, &intern);
    }
  };

  io::TrackRecord track;
  bool have_track = tracks && tracks->Next(&track);
  io::PlotRecord record;
  const Identity no_identity;
  while (!stopped() && plots.Next(&record)) {
    while (have_track && track.track.time_s <= record.plot.time_s && !stopped()) {
      // The reader interned "track:<id>"; the wire carries the id.
      Identity id;
      std::string name = aircraft.Name(track.track.aircraft);
      id.track_id = name.rfind("track:", 0) == 0 ? name.substr(6) : name;
      pace(track.track.time_s);
      announce();
      if (ToMsg(track.track, id, &tm) == EdgeError::kNone) {
        tm.stream(result.stream);
        tm.seq(++seq);
        write(track_writer, &tm);
        ++result.tracks_published;
      } else {
        spdlog::warn("{}:{}: track_id longer than 16 characters: not published", tracks->name(), track.line);
      }
      have_track = tracks->Next(&track);
    }
    if (stopped()) break;
    const auto& text = record.text;
    Identity id{std::string(text[static_cast<int>(io::PlotColumn::kTrackId)]),
                std::string(text[static_cast<int>(io::PlotColumn::kModeS)]),
                std::string(text[static_cast<int>(io::PlotColumn::kMode3A)])};
    // The degrees as read: the daemon's deg * kDegToRad is then the reader's value.
    double azimuth_deg = kNaN;
    if (io::ParseDouble(text[static_cast<int>(io::PlotColumn::kAzimuth)], &azimuth_deg) != io::NumberParse::kOk) {
      azimuth_deg = kNaN;
    }
    pace(record.plot.time_s);
    announce();
    const RadarIndex r = record.plot.radar;
    if (ToMsg(record.plot, radars[static_cast<std::size_t>(r)].id, id, &pm, azimuth_deg) != EdgeError::kNone) {
      spdlog::warn("{}:{}: an identity is longer than its DDS bound: not published", plots.name(), record.line);
      plot_seq.push_back(0);
      continue;
    }
    pm.stream(result.stream);
    pm.seq(++seq);
    write(plot_writers[static_cast<std::size_t>(r)], &pm);
    plot_seq.push_back(seq);
    ++result.plots_published;
  }
  if (!plots.read_error().empty()) throw io::IoError(plots.read_error());
  if (tracks && !tracks->read_error().empty()) throw io::IoError(tracks->read_error());
  result.plot_file = plots.stats();
  if (tracks) result.track_file = tracks->stats();
  if (stopped()) {
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  }

  // Everything acknowledged by the daemon's readers, then the end marker.
  const eprosima::fastrtps::Duration_t ack_timeout(static_cast<std::int32_t>(options.finish_timeout_s), 0);
  for (auto* w : plot_writers) w->wait_for_acknowledgments(ack_timeout);
  if (track_writer != nullptr) track_writer->wait_for_acknowledgments(ack_timeout);
  result.publish_seconds = std::chrono::duration<double>(Clock::now() - publish_started).count();
  msg::StreamControl end;
  end.kind(msg::CONTROL_END_OF_STREAM);
  end.stream(result.stream);
  end.last_seq(seq);
  write(control_writer, &end);
  spdlog::info("published {} plots and {} tracks in {:.3f} s; end of stream sent", result.plots_published,
               result.tracks_published, result.publish_seconds);

  // ---- the daemon's answer ---------------------------------------------------------
  if (!rec.WaitFor(Ms(options.finish_timeout_s), stop, [&] { return rec.end().has_value(); })) {
    if (stopped()) return result;
    throw NoDaemonError("ssrbiasd did not finish stream " + fmt::format("{:08x}", result.stream) + " within " +
                        io::FormatDouble(options.finish_timeout_s) + " s");
  }
  msg::ServiceStatus fin;
  {
    std::lock_guard<std::mutex> lock(rec.mutex());
    fin = *rec.end();
  }
  result.corrected_expected = fin.stream_plots_out();
  result.blocks_expected = fin.blocks() - blocks_before;
  result.daemon_gaps = fin.stream_gaps();
  result.daemon_dropped = fin.dropped_queue_full();
  if (!recording) {
    result.complete = fin.stream_gaps() == 0;
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return result;
  }
  // The outputs travel on other topics than the status: wait for them.
  const bool all = rec.WaitFor(Ms(options.finish_timeout_s), stop, [&] {
    return rec.received() >= fin.stream_plots_out() &&
           rec.CompleteBlocks(blocks_before, fin.blocks()) >= fin.blocks() - blocks_before;
  });

  std::lock_guard<std::mutex> lock(rec.mutex());  // listeners may still run (stragglers)
  result.corrected_received = rec.received();
  result.corrected_duplicates = rec.duplicates();
  result.estimates_received = rec.CompleteBlocks(blocks_before, fin.blocks());
  result.estimates_missing = result.blocks_expected - result.estimates_received;
  result.complete = all && result.corrected_duplicates == 0 && fin.stream_gaps() == 0 &&
                    result.corrected_received == result.corrected_expected;

  // ---- the files, as offline ---------------------------------------------------------
  if (estimates) {
    for (auto it = rec.blocks().lower_bound(blocks_before); it != rec.blocks().end() && it->first < fin.blocks();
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
      if (complete) estimates->Write(report);
    }
    estimates->Close();
  }
  if (corrected) {
    // Second pass over the plot file: the same records in the same order, so
    // the rows carry the text as read, exactly like the offline writer's.
    AircraftRegistry again;
    io::PlotCsvReader reader(io::CsvLineSource::OpenFile(options.plots), cfg.pipeline.network, &again);
    const auto& slots = rec.corrected();
    std::size_t i = 0;
    CorrectedPlot out;
    while (reader.Next(&record)) {
      const std::uint64_t s = i < plot_seq.size() ? plot_seq[i] : 0;
      ++i;
      if (s == 0 || s >= slots.size() || !slots[s].has) continue;  // refused by the daemon
      out.plot = record.plot;
      out.range_corrected_m = slots[s].range_corrected_m;
      out.azimuth_corrected_rad = slots[s].azimuth_corrected_rad;
      out.transponder_bias_m = slots[s].transponder_bias_m;
      out.x_m = slots[s].x_m;
      out.y_m = slots[s].y_m;
      out.height_source = slots[s].height_source;
      corrected->Write(record.text, out);
    }
    corrected->Close();
  }
  if (!options.summary.empty()) {
    io::Summary summary;
    for (std::size_t r = 0; r < radars.size(); ++r) {
      RadarEstimate e;
      if (r < fin.radars().size()) e = FromMsg(fin.radars()[r]);
      summary.radars.push_back({radars[r].id, e});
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
    summary.plot_file = result.plot_file;
    summary.track_file = result.track_file;
    io::WriteSummaryJson(options.summary, summary);
  }
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace ssrbias::dds
