// ssrbias-replay --dds, the publishing side (replay_publisher.hpp).
#include "ssrbias/dds/replay_publisher.hpp"

#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/io/text.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

namespace ssrbias::dds::replay {
// A batch held longer than the daemon waits for a missing seq (its
// reorder timeout, 2 s) would be skipped as lost: at --speed F a batch
// waits up to batch_span_s / F of wall time.
void CheckBatching(const ReplayDdsOptions& options) {
  if (options.batch < 0 || options.batch > 256) {
    throw io::ConfigError("--batch " + std::to_string(options.batch) + ": must be 0..256 (0 = single plots)");
  }
  if (std::isnan(options.batch_span_s) || std::isinf(options.batch_span_s)) {
    throw io::ConfigError("--batch-span " + io::FormatDouble(options.batch_span_s) +
                          ": must be finite (>= 0; negative = the default)");
  }
  const double span_s = BatchSpan(options);
  if (options.batch > 0 && options.speed > 0 && span_s / options.speed > 1.0) {
    throw io::ConfigError("--batch-span " + io::FormatDouble(span_s) + " at --speed " +
                          io::FormatDouble(options.speed) + ": a batch would wait " +
                          io::FormatDouble(span_s / options.speed) +
                          " s of wall time, more than 1 s (the daemon gives a missing sample up after 2 s)");
  }
}

double BatchSpan(const ReplayDdsOptions& options) {
  return options.batch_span_s >= 0.0 ? options.batch_span_s
         : options.speed > 0         ? 0.5
                                     : std::numeric_limits<double>::infinity();
}

// ---- pacing ------------------------------------------------------------------

void Pacer::WaitUntilDue(TimeS t) {
  if (!(speed_ > 0)) return;
  if (!paced_) {
    paced_ = true;
    t0_ = t;
    wall0_ = Clock::now();
  }
  constexpr double kMaxPauseS = 10.0;
  const double wait_s = (t - t0_) / speed_ - std::chrono::duration<double>(Clock::now() - wall0_).count();
  if (wait_s <= kMaxPauseS) {
    ahead_ = false;
    if (wait_s > 0) Sleep(wait_s);
  } else if (ahead_) {  // NaN too
    spdlog::info("a gap of {} s of wall time at {}x in the data: pacing restarts at data time {} s",
                 io::FormatDouble(wait_s), io::FormatDouble(speed_), io::FormatDouble(t));
    t0_ = t;
    wall0_ = Clock::now();
    ahead_ = false;
  } else {
    spdlog::warn("data time {} s is {} s of wall time ahead at {}x: sent without waiting (pauses are capped at "
                 "{} s)", io::FormatDouble(t), io::FormatDouble(wait_s), io::FormatDouble(speed_),
                 io::FormatDouble(kMaxPauseS));
    ahead_ = true;
  }
}

void Pacer::Sleep(double seconds) const {
  const auto target =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (stop_ == nullptr || !stop_->load()) {
    const auto now = Clock::now();
    if (now >= target) break;
    std::this_thread::sleep_for(std::min<Clock::duration>(target - now, std::chrono::milliseconds{50}));
  }
}

// ---- the publisher -------------------------------------------------------------

Publisher::Publisher(const ReplayDdsOptions& options, std::uint32_t stream, io::RecordingSource* source,
                     const AircraftRegistry& aircraft, Wire* wire, const std::atomic<bool>* stop,
                     ReplayDdsResult* result)
    : options_(options),
      radars_(options.config.pipeline.network.radars),
      source_(source),
      aircraft_(aircraft),
      wire_(wire),
      stop_(stop),
      result_(result),
      stream_(stream),
      span_s_(BatchSpan(options)),
      pacer_(options.speed, stop) {
  if (batching()) {
    pending_.resize(radars_.size());
    for (Pending& b : pending_) b.msg.plots().reserve(static_cast<std::size_t>(options_.batch));
  }
  pm_.stream(stream);
  tm_.stream(stream);
  am_.stream(stream);
  intern_.kind(msg::CONTROL_INTERN);
  intern_.stream(stream);
}

// What the source yields, in its order (the offline run's), numbered.
void Publisher::Run() {
  using Kind = io::RecordingSource::Kind;
  for (Kind kind; !stopped() && (kind = source_->Next()) != Kind::kEnd;) {
    switch (kind) {
      case Kind::kPlot: PublishPlot(source_->plot()); break;
      case Kind::kTrack: PublishTrack(source_->track()); break;
      case Kind::kAdsb: PublishAdsb(source_->adsb()); break;
      case Kind::kAsMeasured:  // offline keeps it out of the pipeline: the second pass writes it
        plot_seq_.push_back(0);
        ++result_->plots_not_published;
        break;
      case Kind::kForward:
      case Kind::kPassBlock:  // the ASTERIX output only (not with --dds)
      case Kind::kEnd: break;
    }
  }
  source_->CheckReadErrors();
  result_->plot_file = source_->plot_stats();
  result_->track_file = source_->track_stats();
}

void Publisher::Prepare(TimeS t) {
  if (batching()) FlushBatchesBefore(t);
  pacer_.WaitUntilDue(t);
  AwaitWindow();
  Announce();
}

// Flow control: at most `window` samples beyond what the daemon has processed.
void Publisher::AwaitWindow() {
  if (seq_ <= options_.window) return;
  const std::uint64_t needed = seq_ - options_.window;
  // The daemon waits for the lowest seq not yet received: write the
  // pending batches before waiting for it.
  if (batching() && !wire_->Processed(needed)) FlushBatches();
  if (!wire_->AwaitProcessed(needed, options_.finish_timeout_s) && !stopped()) {
    throw NoDaemonError("ssrbiasd stopped processing (no progress for " +
                        io::FormatDouble(options_.finish_timeout_s) + " s at seq " + std::to_string(seq_) + ")");
  }
}

// The readers intern identities as they read (the track reader one line
// ahead), exactly as offline; announce each new one, in order, before the
// next sample, so the daemon numbers the aircraft as the offline run does.
void Publisher::Announce() {
  for (; announced_ < aircraft_.size(); ++announced_) {
    const std::string& name = aircraft_.Name(static_cast<AircraftIndex>(announced_));
    if (name.size() > 40) {
      spdlog::warn("aircraft identity \"{}\" longer than 40 characters: numbering not replayed", name);
      continue;
    }
    intern_.identity(name);
    intern_.seq(++seq_);
    wire_->Control(&intern_);
  }
}

void Publisher::FlushBatch(std::size_t r) {
  Pending& b = pending_[r];
  if (b.msg.plots().empty()) return;
  wire_->Batch(r, &b.msg);
  ++result_->batches_published;
  b.msg.plots().clear();
}

void Publisher::FlushBatches() {
  for (std::size_t r = 0; r < pending_.size(); ++r) FlushBatch(r);
}

// Before a sample of data time t: the batches t is not within the span
// of, either way — a wild stamp (a line an hour ahead, or behind) that
// opened a batch must not hold it, and with it the daemon's sequence, while
// the ordinary times go on; a NaN time closes the pending batches too.
void Publisher::FlushBatchesBefore(TimeS t) {
  for (std::size_t r = 0; r < pending_.size(); ++r) {
    if (!pending_[r].msg.plots().empty() && !(std::abs(t - pending_[r].first_s) <= span_s_)) FlushBatch(r);
  }
}

void Publisher::AddToBatch(std::size_t r, const msg::Plot& m) {
  Pending& b = pending_[r];
  if (b.msg.plots().empty()) b.first_s = m.time_s();
  b.msg.plots().push_back(m);
  if (b.msg.plots().size() >= static_cast<std::size_t>(options_.batch)) FlushBatch(r);
}

void Publisher::PublishPlot(const io::PlotRecord& record) {
  const auto& text = record.text;
  const Identity id{std::string(text[static_cast<int>(io::PlotColumn::kTrackId)]),
                    std::string(text[static_cast<int>(io::PlotColumn::kModeS)]),
                    std::string(text[static_cast<int>(io::PlotColumn::kMode3A)])};
  // The degrees as read: the daemon's deg * kDegToRad is then the reader's value.
  double azimuth_deg = kNaN;
  if (io::ParseDouble(text[static_cast<int>(io::PlotColumn::kAzimuth)], &azimuth_deg) != io::NumberParse::kOk) {
    azimuth_deg = kNaN;
  }
  Prepare(record.plot.time_s);
  const auto r = static_cast<std::size_t>(record.plot.radar);
  if (ToMsg(record.plot, radars_[r].id, id, &pm_, azimuth_deg) != EdgeError::kNone) {
    spdlog::warn("{}:{}: an identity is longer than its DDS bound: not published", source_->plot_name(),
                 record.line);
    plot_seq_.push_back(0);
    return;
  }
  pm_.stream(stream_);
  pm_.seq(++seq_);
  if (batching()) {
    AddToBatch(r, pm_);
  } else {
    wire_->Plot(r, &pm_);
  }
  plot_seq_.push_back(seq_);
  ++result_->plots_published;
}

void Publisher::PublishTrack(const io::TrackRecord& track) {
  const Identity id = TrackIdentity(aircraft_, track.track);
  Prepare(track.track.time_s);
  if (ToMsg(track.track, id, &tm_) == EdgeError::kNone) {
    tm_.stream(stream_);
    tm_.seq(++seq_);
    wire_->Track(&tm_);
    ++result_->tracks_published;
  } else {
    spdlog::warn("{}:{}: track_id longer than 16 characters: not published", source_->track_name(), track.line);
  }
}

// An ADS-B report, geodetic on the wire (a plane-only CSV report is put back
// on WGS-84 through the plane's inverse), in the one sequence.
void Publisher::PublishAdsb(const io::AdsbRecord& in) {
  io::AdsbRecord r = in;
  if (!(std::isfinite(r.lat_deg) && std::isfinite(r.lon_deg))) {
    if (!options_.plane_to_geodetic || !options_.plane_to_geodetic(r.report.p, &r.lat_deg, &r.lon_deg)) {
      if (result_->adsb_not_published++ == 0) {
        spdlog::error("{}: ADS-B reports in x_m,y_m cannot be published: the topic carries WGS-84, and "
                      "system.projection flat without system.origin has no geodetic anchor (reports skipped)",
                      options_.adsb);
      }
      return;
    }
  }
  Prepare(r.report.time_s);
  if (ToMsg(r, &am_) != AdsbEdgeError::kNone) {
    ++result_->adsb_not_published;
    return;
  }
  am_.stream(stream_);
  am_.seq(++seq_);
  wire_->Adsb(&am_);
  ++result_->adsb_published;
}

}  // namespace ssrbias::dds::replay
