// ssrbias-asterix-bridge (see ssrbias/dds/bridge.hpp). One receive loop (UDP
// → decoder → feed → DDS writers) on the calling thread; the DDS listeners of
// the outputs only enqueue, and a sender thread turns the queue into CAT048 /
// CAT063 datagrams (Fast DDS examples: the listener enqueues, the work runs
// on its own thread).
#include "ssrbias/dds/take_listener.hpp"
#include "ssrbias/dds/bridge.hpp"
#include "record_memory.hpp"

#include "ssrbias/dds/entities.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/topics.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <bit>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <variant>

namespace ssrbias::dds {
namespace {

using Clock = std::chrono::steady_clock;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

double Seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

class Bridge {
 public:
  Bridge(const BridgeOptions& options, const std::atomic<bool>* stop)
      : o_(options), stop_(stop), radars_(options.config.pipeline.network.radars),
        decoder_("udp"), duplicates_(options.duplicate_window_s), clock_(300.0, 16),
        feed_("udp", options.config.pipeline.network, &aircraft_), memory_(options.remember_records) {
    for (std::size_t r = 0; r < radars_.size(); ++r) radar_index_[radars_[r].id] = static_cast<int>(r);
    decoder_.SetIssueCallback([this](const io::asterix::Issue& issue) {
      if (++issues_logged_ <= 20) spdlog::warn("{}", issue.message);
      if (issues_logged_ == 20) spdlog::warn("further decode messages suppressed; the counters count them all");
    });
    feed_.SetIssueCallback([](const io::LineIssue& issue) { spdlog::warn("{}", issue.message); });
    feed_.SetForwardUnusable(true);  // CAT048 records that are no plot still reach the tracker
    feed_.SetAdsbGeodeticOnly(true);  // CAT021 → ssr/adsb, geodetic: the daemon places it
    decoder_.SetPassBlocks(options.corrected_to.port != 0);  // every other category to the tracker, whole
  }

  BridgeStats Run(const std::function<void(const BridgeStats&)>& on_stats) {
    io::UdpReceiver receiver(o_.listen, o_.multicast_interface);
    const bool out_corrected = o_.corrected_to.port != 0;
    const bool out_status = o_.status_to.port != 0;
    if (out_corrected) {
      corrected_sender_ = std::make_unique<io::UdpSender>(o_.corrected_to, o_.multicast_ttl, o_.multicast_interface);
    }
    if (out_status) {
      status_sender_ = std::make_unique<io::UdpSender>(o_.status_to, o_.multicast_ttl, o_.multicast_interface);
    }
    auto sink = [this](io::UdpSender* s) {
      return [this, s](std::span<const std::uint8_t> block) {
        if (s == nullptr) return;
        if (s->Send(block)) {
          ++out_.datagrams_sent;
        } else {
          ++out_.send_failures;
        }
      };
    };
    corrected_out_.emplace(radars_, o_.system, sink(corrected_sender_.get()));
    status_out_.emplace(radars_, o_.system, sink(status_sender_.get()));
    CreateEntities(out_corrected, out_status);
    if (o_.wait_for_daemon_s > 0) WaitForDaemon(out_corrected || out_status);

    std::string listening;
    for (const auto& e : o_.listen) listening += (listening.empty() ? "" : ", ") + e.ToString();
    spdlog::info("ssrbias-asterix-bridge running: ASTERIX from udp {} -> DDS domain {}{}{}", listening,
                 o_.config.dds.domain_id,
                 out_corrected ? "; corrected CAT048 -> udp " + o_.corrected_to.ToString() : std::string(),
                 out_status ? "; CAT063 -> udp " + o_.status_to.ToString() : std::string());
    std::thread sender([this] { SenderLoop(); });

    std::vector<std::uint8_t> buffer;
    buffer.reserve(65536);
    auto next_stats = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(std::max(o_.stats_period_s, 0.1)));
    while (!stopped()) {
      std::size_t endpoint = 0;
      bool truncated = false;
      if (receiver.Receive(std::chrono::milliseconds{100}, &buffer, &endpoint, &truncated)) {
        if (truncated) ++in_.datagrams_truncated;
        OnDatagram(buffer);
      }
      if (o_.stats_period_s > 0 && on_stats && Clock::now() >= next_stats) {
        next_stats = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(o_.stats_period_s));
        on_stats(Snapshot());
      }
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    sender.join();
    participant_->DeleteEndpoints();  // listeners go after their readers
    const BridgeStats s = Snapshot();
    if (on_stats) on_stats(s);
    return s;
  }

 private:
  [[nodiscard]] bool stopped() const { return stop_ != nullptr && stop_->load(); }

  void CreateEntities(bool out_corrected, bool out_status) {
    participant_ = std::make_unique<Participant>(ParticipantOptionsFrom(o_.config, "ssrbias-asterix-bridge"));
    Participant& p = *participant_;
    for (const RadarSite& site : radars_) {
      plot_writers_.push_back(
          batching() ? p.CreateWriter(p.Topic<msg::PlotBatchPubSubType>(PlotBatchesTopic(o_.config.dds, site.id)),
                                      kFrontendBatchWriterProfile)
                     : p.CreateWriter(p.Topic<msg::PlotPubSubType>(PlotsTopic(o_.config.dds, site.id)),
                                      kFrontendWriterProfile));
    }
    if (batching()) {
      pending_.resize(radars_.size());
      for (msg::PlotBatch& b : pending_) b.plots().reserve(static_cast<std::size_t>(o_.batch));
    }
    track_writer_ = p.CreateWriter(p.Topic<msg::TrackStatePubSubType>(o_.config.dds.tracks_topic), kFrontendWriterProfile);
    try {
      adsb_writer_ = p.CreateWriter(p.Topic<msg::AdsbReportPubSubType>(o_.config.dds.adsb_topic), kFrontendWriterProfile);
    } catch (const DdsError& e) {
      // Permissions that predate the ADS-B topic: CAT021 is then not published (counted).
      if (!o_.config.dds.security.enabled) throw;
      spdlog::warn("{}: CAT021 not published ({})", o_.config.dds.adsb_topic, e.what());
    }
    const fdds::StatusMask data = fdds::StatusMask::data_available();
    if (out_corrected && batching()) {
      auto on = [this](const msg::CorrectedPlotBatch& b) { EnqueueBatch(b); };
      listeners_.push_back(std::make_unique<TakeListener<msg::CorrectedPlotBatch, decltype(on)>>(on));
      readers_.push_back(
          p.CreateOutputReader(p.Topic<msg::CorrectedPlotBatchPubSubType>(o_.config.dds.corrected_batches_topic),
                               kCorrectedBatchReaderProfile, listeners_.back().get(), data));
    } else if (out_corrected) {
      auto on = [this](const msg::CorrectedPlot& c) { Enqueue(Item{c}); };
      listeners_.push_back(std::make_unique<TakeListener<msg::CorrectedPlot, decltype(on)>>(on));
      readers_.push_back(p.CreateOutputReader(p.Topic<msg::CorrectedPlotPubSubType>(o_.config.dds.corrected_topic),
                                        kCorrectedReaderProfile, listeners_.back().get(), data));
    }
    if (out_status) {
      for (std::size_t r = 0; r < radars_.size(); ++r) {
        auto on = [this, r](const msg::BiasEstimate& b) { Enqueue(Item{Estimate{static_cast<int>(r), b}}); };
        listeners_.push_back(std::make_unique<TakeListener<msg::BiasEstimate, decltype(on)>>(on));
        readers_.push_back(p.CreateOutputReader(p.Topic<msg::BiasEstimatePubSubType>(BiasTopic(o_.config.dds, radars_[r].id)),
                                          kBiasRecorderProfile, listeners_.back().get(), data));
      }
    }
  }

  void WaitForDaemon(bool outputs) {
    const auto timeout = std::chrono::milliseconds{static_cast<std::int64_t>(o_.wait_for_daemon_s * 1000.0)};
    bool all = true;
    for (auto* w : plot_writers_) all = WaitForReaders(w, 1, timeout, stop_) && all;
    all = WaitForReaders(track_writer_, 1, timeout, stop_) && all;
    if (outputs) {
      for (auto* r : readers_) all = WaitForWriters(r, 1, timeout, stop_) && all;
    }
    if (!all) {
      spdlog::warn("ssrbiasd not matched on every topic within {} s: publishing anyway (live data)",
                   o_.wait_for_daemon_s);
      return;
    }
    // Our side has matched; give the daemon's side of discovery the same chance.
    std::this_thread::sleep_for(std::chrono::milliseconds{500});
  }

  // ---- in: one datagram
  void OnDatagram(std::span<const std::uint8_t> datagram) {
    ++in_.datagrams;
    in_.bytes += datagram.size();
    if (datagram.empty()) {  // holds no block at all: not ASTERIX
      ++in_.datagrams_malformed;
      return;
    }
    const std::uint64_t errors_before = decoder_.stats().total_errors();
    decoder_.Reset(datagram, offset_);
    offset_ += datagram.size();
    const double now_s = Seconds(Clock::now());
    while (decoder_.Next(&record_)) {
      // A new data block: the previous block's plots go out, one batch per radar.
      if (const std::uint64_t b = decoder_.stats().blocks; b != block_) {
        FlushBatches();
        block_ = b;
      }
      if (record_.whole_block) {
        PassBlock(now_s);
        continue;
      }
      ++in_.records;
      if (o_.duplicate_window_s > 0 &&
          duplicates_.Seen(record_.bytes, static_cast<int>(record_.category), now_s)) {
        ++in_.duplicates;
        continue;
      }
      const auto tod = record_.time_of_day_s();
      record_.time_s = tod ? clock_.Unwrap(*tod) : kNaN;
      switch (feed_.Take(record_)) {
        case io::AsterixFeed::Kind::kPlot:
          PublishPlot();
          break;
        case io::AsterixFeed::Kind::kTrack:
          PublishTrack();
          break;
        case io::AsterixFeed::Kind::kAdsb:  // CAT021
          PublishAdsb();
          break;
        case io::AsterixFeed::Kind::kForward:  // no plot (AsterixSkip): unchanged to the tracker
          ForwardUnchanged();
          break;
        default:
          ++in_.records_not_published;
          break;
      }
    }
    FlushBatches();
    const std::uint64_t errors = decoder_.stats().total_errors();
    if (errors > errors_before) {
      ++in_.datagrams_malformed;
      in_.decode_errors += errors - errors_before;
    }
  }

  void Write(fdds::DataWriter* w, void* sample, std::uint64_t* published) {
    if (WriteReliable(w, sample, stop_, std::chrono::milliseconds{500}).ok) {
      ++*published;
    } else {
      ++in_.publish_failures;
    }
  }

  void PublishPlot() {
    const io::AsterixPlot& ap = feed_.plot();
    if (!ap.use_for_estimation) {  // SIM/TST: kept out of the pipeline as offline, still to the tracker
      ForwardUnchanged();
      return;
    }
    const auto& text = ap.record.text;
    const Identity id{std::string(), std::string(text[static_cast<int>(io::PlotColumn::kModeS)]),
                      std::string(text[static_cast<int>(io::PlotColumn::kMode3A)])};
    const double azimuth_deg = *record_.cat048.azimuth_deg;  // as decoded: the daemon's deg → rad = offline's
    const RadarIndex r = ap.record.plot.radar;
    const std::string& radar_id = radars_[static_cast<std::size_t>(r)].id;
    if (ToMsg(ap.record.plot, radar_id, id, &pm_, azimuth_deg) != EdgeError::kNone) {
      ++in_.publish_failures;
      return;
    }
    pm_.stream(0);  // live: ToMsg carries the feed's plot counter as seq, which would make it a replayed stream
    pm_.seq(0);
    memory_.Put(KeyOf(r, pm_.time_s(), pm_.range_m(), pm_.azimuth_deg()), record_.bytes);
    if (!batching()) {
      Write(plot_writers_[static_cast<std::size_t>(r)], &pm_, &in_.plots_published);
      return;
    }
    msg::PlotBatch& b = pending_[static_cast<std::size_t>(r)];
    b.plots().push_back(pm_);
    if (b.plots().size() >= static_cast<std::size_t>(o_.batch)) FlushBatch(static_cast<std::size_t>(r));
  }

  [[nodiscard]] bool batching() const { return o_.batch > 0; }

  void FlushBatch(std::size_t r) {
    msg::PlotBatch& b = pending_[r];
    const std::uint64_t n = b.plots().size();
    if (n == 0) return;
    if (WriteReliable(plot_writers_[r], &b, stop_, std::chrono::milliseconds{500}).ok) {
      ++in_.batches_published;
      in_.plots_published += n;
    } else {
      in_.publish_failures += n;
    }
    b.plots().clear();
  }

  void FlushBatches() {
    for (std::size_t r = 0; r < pending_.size(); ++r) FlushBatch(r);
  }

  /// A CAT048 record the daemon has no use for (SIM/TST, or no plot) goes to
  /// the tracker unchanged, as the offline replay's --asterix-out copies it
  /// (docs/design.md "in-line guarantee"): through the sender queue, so it leaves in
  /// order with the corrected records already queued.
  void ForwardUnchanged() {
    ++in_.records_not_published;
    if (!corrected_out_ || o_.corrected_to.port == 0) return;
    ++in_.records_forwarded;
    HoldUnchanged(false);
  }

  /// A data block of a category other than CAT048 (docs/design.md
  /// "pass-through"): dropped when byte-identical to one seen within the
  /// duplicate window (A/B), else to the corrected output whole.
  void PassBlock(double now_s) {
    if (o_.duplicate_window_s > 0 &&
        duplicates_.Seen(record_.bytes, 256 + static_cast<int>(record_.category), now_s)) {
      ++in_.duplicate_blocks;
      return;
    }
    HoldUnchanged(true);
  }

  /// The current record's (or whole block's) bytes to the sender, to wait
  /// for the plots published before it.
  void HoldUnchanged(bool block) {
    Enqueue(Item{Unchanged{std::vector<std::uint8_t>(record_.bytes.begin(), record_.bytes.end()), block,
                           PlotsSoFar(), Clock::now()}});
  }

  /// Plots published so far, those waiting in this block's batches included.
  [[nodiscard]] std::uint64_t PlotsSoFar() const {
    std::uint64_t n = in_.plots_published;
    for (const msg::PlotBatch& b : pending_) n += b.plots().size();
    return n;
  }

  void PublishTrack() {
    const TrackState& t = feed_.track().record.track;
    const Identity id = TrackIdentity(aircraft_, t);  // with the address: the daemon links address-only plots
    const auto& c = record_.cat062;
    if (ToMsg(t, id, &tm_, c.x_m.value_or(kNaN), c.y_m.value_or(kNaN)) != EdgeError::kNone) {
      ++in_.publish_failures;
      return;
    }
    tm_.stream(0);
    tm_.seq(0);
    Write(track_writer_, &tm_, &in_.tracks_published);
  }

  void PublishAdsb() {
    if (adsb_writer_ == nullptr || ToMsg(feed_.adsb(), &am_) != AdsbEdgeError::kNone) {
      ++in_.publish_failures;
      return;
    }
    Write(adsb_writer_, &am_, &in_.adsb_published);
  }

  // ---- out: the daemon's corrected plots and estimates
  struct Estimate {
    int radar = -1;
    msg::BiasEstimate sample;
  };
  /// What leaves unchanged: a CAT048 record (SIM/TST, no plot) or a whole
  /// data block of another category. It waits (held_) until the corrected
  /// plots of the plots published before it have gone out, or
  /// pass_hold_s has passed: its order relative to the plots is kept.
  struct Unchanged {
    std::vector<std::uint8_t> bytes;  // a copy: a block every few plots at most
    bool block = false;
    std::uint64_t plots_before = 0;   // plots published when it arrived
    Clock::time_point at;
  };
  using Item = std::variant<msg::CorrectedPlot, Estimate, Unchanged>;

  void Enqueue(Item item) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(item));
    }
    cv_.notify_one();
  }

  void EnqueueBatch(const msg::CorrectedPlotBatch& b) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const msg::CorrectedPlot& c : b.plots()) queue_.emplace_back(c);
    }
    cv_.notify_one();
  }

  void SenderLoop() {
    std::vector<std::uint8_t> bytes;
    std::deque<Item> batch;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        const auto ready = [this] { return quit_ || !queue_.empty(); };
        if (held_.empty()) {
          cv_.wait(lock, ready);
        } else {
          cv_.wait_until(lock, held_.front().at + hold_, ready);
        }
        if (queue_.empty() && quit_) break;
        batch.swap(queue_);
      }
      ReleaseHeld(Clock::now());
      for (Item& item : batch) {
        if (auto* c = std::get_if<msg::CorrectedPlot>(&item)) {
          SendCorrected(*c, &bytes);
          ++plots_back_;
          ReleaseHeld(Clock::now());
        } else if (auto* u = std::get_if<Unchanged>(&item)) {
          held_.push_back(std::move(*u));
          ReleaseHeld(Clock::now());
        } else {
          const Estimate& e = std::get<Estimate>(item);
          std::int64_t block = 0;
          TimeS time_s = 0.0;
          const RadarEstimate estimate = FromMsg(e.sample, &block, &time_s);
          std::lock_guard<std::mutex> lock(out_mutex_);
          ++out_.estimates_in;
          status_out_->SensorStatus(e.radar, estimate, time_s);
        }
      }
      batch.clear();
      std::lock_guard<std::mutex> lock(out_mutex_);
      corrected_out_->Flush();  // the batch leaves now: latency over packing
      status_out_->Flush();
    }
    ReleaseHeld(Clock::time_point::max());  // stopping: what waits goes now
    std::lock_guard<std::mutex> lock(out_mutex_);
    corrected_out_->Flush();
    status_out_->Flush();
  }

  /// Held records and blocks whose earlier plots are back (or that waited
  /// pass_hold_s) go out, in their order. One released by the timeout
  /// counts the plots it waited for as back (lost or shed), so that one
  /// missing plot does not make every later block wait the timeout.
  void ReleaseHeld(Clock::time_point now) {
    while (!held_.empty() &&
           (held_.front().plots_before <= plots_back_ || now >= held_.front().at + hold_)) {
      Unchanged& u = held_.front();
      std::lock_guard<std::mutex> lock(out_mutex_);
      if (u.plots_before > plots_back_) {
        ++out_.held_timeouts;
        plots_back_ = u.plots_before;
      }
      if (u.block) {
        corrected_out_->PassBlock(u.bytes);
      } else {
        corrected_out_->CopyRecord(u.bytes);
      }
      held_.pop_front();
    }
  }

  void SendCorrected(const msg::CorrectedPlot& c, std::vector<std::uint8_t>* bytes) {
    const msg::Plot& in = c.input();
    const auto it = radar_index_.find(in.radar().to_string());
    const int radar = it == radar_index_.end() ? -1 : it->second;
    const auto status = static_cast<PlotStatus>(
        std::min<int>(c.status(), static_cast<int>(PlotStatus::kCount) - 1));
    std::lock_guard<std::mutex> lock(out_mutex_);
    ++out_.corrected_in;
    if (radar >= 0 && memory_.Get(KeyOf(radar, in.time_s(), in.range_m(), in.azimuth_deg()), bytes)) {
      // I048/140: the corrected time (estimation.time_bias; a shift of 0 otherwise).
      corrected_out_->CorrectedFromRecord(*bytes, status, c.range_corrected_m(), c.azimuth_corrected_deg(),
                                          in.time_s() - c.time_corrected_s());
      return;
    }
    // Not from this bridge, or forgotten: the whole record from the sample.
    ++out_.corrected_without_input;
    CorrectedPlot cp;
    cp.plot.time_s = in.time_s();
    cp.plot.radar = radar;
    cp.plot.range_m = in.range_m();
    cp.plot.azimuth_rad = in.azimuth_deg() * kDegToRad;
    cp.plot.flight_level = in.flight_level();
    cp.range_corrected_m = c.range_corrected_m();
    cp.azimuth_corrected_rad = c.azimuth_corrected_deg() * kDegToRad;
    cp.status = status;
    cp.time_corrected_s = c.time_corrected_s();
    const std::string mode_s = in.mode_s().to_string(), mode_3a = in.mode_3a().to_string();
    std::array<std::string_view, io::kPlotColumnCount> text{};
    text[static_cast<int>(io::PlotColumn::kModeS)] = mode_s;
    text[static_cast<int>(io::PlotColumn::kMode3A)] = mode_3a;
    corrected_out_->CorrectedFromCsv(text, cp);
  }

  BridgeStats Snapshot() {
    BridgeStats s = in_;
    std::lock_guard<std::mutex> lock(out_mutex_);
    s.corrected_in = out_.corrected_in;
    s.corrected_without_input = out_.corrected_without_input;
    s.estimates_in = out_.estimates_in;
    s.datagrams_sent = out_.datagrams_sent;
    s.send_failures = out_.send_failures;
    s.corrected_sent = corrected_out_ ? corrected_out_->stats().cat048 : 0;
    s.status_sent = status_out_ ? status_out_->stats().cat063 : 0;
    s.held_timeouts = out_.held_timeouts;
    if (corrected_out_) {
      s.blocks_passed = corrected_out_->stats().passed;
      s.passed_by_category = corrected_out_->stats().passed_by_category;
    }
    s.unencodable = (corrected_out_ ? corrected_out_->stats().unencodable : 0) +
                    (status_out_ ? status_out_->stats().unencodable : 0);
    return s;
  }

  const BridgeOptions& o_;
  const std::atomic<bool>* stop_;
  const std::vector<RadarSite>& radars_;
  std::map<std::string, int> radar_index_;

  // In (receive thread).
  io::asterix::BlockDecoder decoder_;
  io::asterix::DuplicateFilter duplicates_;
  io::asterix::DayUnwrapper clock_;
  AircraftRegistry aircraft_;
  io::AsterixFeed feed_;
  io::asterix::Record record_;
  std::uint64_t offset_ = 0;
  std::uint64_t issues_logged_ = 0;
  msg::Plot pm_;
  std::vector<msg::PlotBatch> pending_;  // per radar: the current data block's plots (batch > 0)
  std::uint64_t block_ = 0;              // decoder_.stats().blocks of the pending plots
  msg::TrackState tm_;
  BridgeStats in_;
  RecordMemory memory_;

  // Out (sender thread; Snapshot reads under out_mutex_).
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool quit_ = false;
  std::deque<Unchanged> held_;     // sender thread only
  std::uint64_t plots_back_ = 0;   // corrected plots the sender has handled
  Clock::duration hold_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o_.pass_hold_s));
  std::mutex out_mutex_;
  BridgeStats out_;
  std::unique_ptr<io::UdpSender> corrected_sender_;
  std::unique_ptr<io::UdpSender> status_sender_;
  std::optional<io::asterix::OutputStream> corrected_out_;
  std::optional<io::asterix::OutputStream> status_out_;

  // DDS: the participant (and its readers) is destroyed before the listeners.
  std::vector<std::unique_ptr<fdds::DataReaderListener>> listeners_;
  std::unique_ptr<Participant> participant_;
  std::vector<fdds::DataWriter*> plot_writers_;
  fdds::DataWriter* track_writer_ = nullptr;
  fdds::DataWriter* adsb_writer_ = nullptr;
  msg::AdsbReport am_;
  std::vector<fdds::DataReader*> readers_;
};

}  // namespace

BridgeStats RunBridge(const BridgeOptions& options, const std::atomic<bool>* stop,
                      const std::function<void(const BridgeStats&)>& on_stats) {
  if (options.listen.empty()) throw io::ConfigError("the bridge needs at least one udp endpoint to listen on");
  if (options.batch < 0 || options.batch > 256) {
    throw io::ConfigError("batch " + std::to_string(options.batch) + ": must be 0..256 (0 = single plots)");
  }
  try {
    Bridge bridge(options, stop);
    return bridge.Run(on_stats);
  } catch (const DdsError& e) {
    throw BridgeSetupError(e.what());
  }
}

}  // namespace ssrbias::dds
