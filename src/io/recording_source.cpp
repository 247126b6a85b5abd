// One recording, one processing order, one output set (recording_source.hpp).
#include "ssrbias/io/recording_source.hpp"

#include "ssrbias/io/asterix_delay.hpp"
#include "ssrbias/io/asterix_reader.hpp"
#include "ssrbias/io/text.hpp"
#include "ssrbias/io/time_merge.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssrbias::io {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------- CSV
class CsvSource final : public RecordingSource {
 public:
  CsvSource(const ServiceConfig& config, const RecordingFiles& files, AircraftRegistry* aircraft,
            const RecordingOptions& options)
      : plots_(CsvLineSource::OpenFile(files.plots), config.pipeline.network, aircraft),
        clock_(config.pipeline),
        adsb_ahead_s_(config.pipeline.adsb.max_gap_s) {
    // Tracks are read one record ahead, after the plot file's header, as the
    // offline run always has: identities are interned in that order.
    if (!options.plots_only && !files.tracks.empty()) {
      tracks_.emplace(CsvLineSource::OpenFile(files.tracks), aircraft);
    }
    if (options.on_issue) {
      plots_.SetIssueCallback(options.on_issue);
      if (tracks_) tracks_->SetIssueCallback(options.on_issue);
    }
    if (!options.plots_only && !files.adsb.empty()) {
      adsb_reader_.emplace(CsvLineSource::OpenFile(files.adsb), options.geodetic_to_plane);
      if (options.on_issue) adsb_reader_->SetIssueCallback(options.on_issue);
      adsb_pending_ = adsb_reader_->Next(&adsb_slot_[next_]);
    }
    plots_.SetForwardInvalid(true);  // every parsed line leaves on the in-line output
    // Tracks go in up to the network clock's horizon: a wild plot time cannot
    // pull the track file in early.
    merge_.emplace(&plots_, tracks_ ? &*tracks_ : nullptr, [this](const Plot& p) { return clock_.Horizon(p); });
  }

  Kind Next() override {
    for (;;) {
      if (plot_waiting_) {  // the ADS-B reports ahead of it first
        if (NextAdsbUpTo(adsb_until_s_)) return Kind::kAdsb;
        plot_waiting_ = false;
        plot_ = &merge_->plot();
        clock_.Observe(plot_->plot);
        return Kind::kPlot;
      }
      if (ended_) return NextAdsbUpTo(kInf) ? Kind::kAdsb : Kind::kEnd;  // the rest of the ADS-B file
      switch (merge_->Next()) {
        case TimeMerge::Kind::kEnd: ended_ = true; break;
        case TimeMerge::Kind::kTrack: track_ = &merge_->track(); return Kind::kTrack;
        case TimeMerge::Kind::kPlot: {
          const PlotRecord& r = merge_->plot();
          if (r.forward_only) {  // counted and reported by the reader
            plot_ = &r;
            return Kind::kAsMeasured;
          }
          plot_waiting_ = true;
          adsb_until_s_ = std::isfinite(r.plot.time_s) ? r.plot.time_s + adsb_ahead_s_ : -kInf;
          break;
        }
      }
    }
  }

  [[nodiscard]] std::string_view as_measured_status() const override { return ToString(plot_->reason); }
  [[nodiscard]] bool is_asterix() const override { return false; }
  [[nodiscard]] std::array<bool, kPlotColumnCount> columns() const override {
    std::array<bool, kPlotColumnCount> present{};
    for (int c = 0; c < kPlotColumnCount; ++c) present[c] = plots_.has_column(static_cast<PlotColumn>(c));
    return present;
  }
  [[nodiscard]] const std::string& plot_name() const override { return plots_.name(); }
  [[nodiscard]] const std::string& track_name() const override { return tracks_ ? tracks_->name() : plots_.name(); }
  void CheckReadErrors() const override {
    if (!plots_.read_error().empty()) throw IoError(plots_.read_error());
    if (tracks_ && !tracks_->read_error().empty()) throw IoError(tracks_->read_error());
    if (adsb_reader_ && !adsb_reader_->read_error().empty()) throw IoError(adsb_reader_->read_error());
  }
  [[nodiscard]] ReadStats plot_stats() const override { return plots_.stats(); }
  [[nodiscard]] ReadStats track_stats() const override { return tracks_ ? tracks_->stats() : ReadStats{}; }
  [[nodiscard]] RecordingProgress progress() const override {
    return {plots_.bytes_consumed(), plots_.size_bytes(), plots_.stats().data_lines};
  }
  [[nodiscard]] bool has_adsb() const override { return adsb_reader_.has_value(); }
  [[nodiscard]] ReadStats adsb_stats() const override { return adsb_reader_ ? adsb_reader_->stats() : ReadStats{}; }

 private:
  // The reader reads into one slot while the other holds the report given
  // out: no copy per report.
  bool NextAdsbUpTo(double t) {
    if (!adsb_pending_ || !(adsb_slot_[next_].report.time_s <= t)) return false;
    adsb_ = &adsb_slot_[next_];
    next_ ^= 1;
    adsb_pending_ = adsb_reader_->Next(&adsb_slot_[next_]);
    return true;
  }

  PlotCsvReader plots_;
  std::optional<TrackCsvReader> tracks_;
  std::optional<AdsbCsvReader> adsb_reader_;
  TrackHorizonClock clock_;
  std::optional<TimeMerge> merge_;
  const double adsb_ahead_s_;
  std::array<AdsbRecord, 2> adsb_slot_;
  std::size_t next_ = 0;  ///< the slot of the next report (read ahead)
  bool adsb_pending_ = false;
  bool plot_waiting_ = false;  ///< merge_->plot() goes out once the reports ahead of it have
  double adsb_until_s_ = 0.0;
  bool ended_ = false;
};

// ---------------------------------------------------------------- ASTERIX
// The ASTERIX output passes every block that is not CAT048 through whole.
asterix::ReaderOptions ReaderOptionsOf(const RecordingOptions& options) {
  asterix::ReaderOptions r;
  r.pass_blocks = options.keep_bytes;
  return r;
}

class AsterixSource final : public RecordingSource {
 public:
  AsterixSource(const ServiceConfig& config, const RecordingFiles& files, AircraftRegistry* aircraft,
                const RecordingOptions& options)
      : reader_(files.asterix, ReaderOptionsOf(options)),
        feed_(&reader_, config.pipeline.network, aircraft),
        delay_(config.pipeline.adsb.max_gap_s),
        keep_bytes_(options.keep_bytes),
        plots_only_(options.plots_only) {
    if (options.on_issue) feed_.SetIssueCallback(options.on_issue);
    if (options.adsb_geodetic_only) {
      feed_.SetAdsbGeodeticOnly(true);
    } else if (options.geodetic_to_plane) {
      feed_.SetGeodeticToPlane(options.geodetic_to_plane);
    } else {
      feed_.SetAdsbUnplacedReason(config.system.projection == Projection::kFlat
                                      ? "system.projection flat without system.origin: give the geodetic point of "
                                        "the plane's x = y = 0, or use wgs84"
                                      : "this build has no geo layer");
    }
    feed_.SetNumberText(options.number_text);
    feed_.SetForwardUnusable(options.keep_bytes);  // CAT048 records that are no plot still go out, unchanged
  }

  Kind Next() override {
    for (;;) {
      const Kind k = NextInOrder();
      if (!plots_only_ || k == Kind::kEnd || k == Kind::kPlot || k == Kind::kAsMeasured) return k;
    }
  }

  [[nodiscard]] std::string_view as_measured_status() const override { return "simulated_or_test"; }
  [[nodiscard]] bool is_asterix() const override { return true; }
  [[nodiscard]] std::array<bool, kPlotColumnCount> columns() const override {
    std::array<bool, kPlotColumnCount> present{};
    present.fill(true);
    present[static_cast<int>(PlotColumn::kTrackId)] = false;  // CAT048 carries no system track number
    return present;
  }
  [[nodiscard]] const std::string& plot_name() const override { return reader_.name(); }
  [[nodiscard]] const std::string& track_name() const override { return reader_.name(); }
  void CheckReadErrors() const override {}  // the reader throws IoError itself
  [[nodiscard]] ReadStats plot_stats() const override { return plot_stats_; }
  [[nodiscard]] ReadStats track_stats() const override { return {}; }
  [[nodiscard]] RecordingProgress progress() const override { return {0, 0, plot_stats_.data_lines}; }
  [[nodiscard]] bool has_adsb() const override { return feed_.stats().cat021 > 0; }
  [[nodiscard]] std::int64_t adsb_refused() const override {
    return static_cast<std::int64_t>(feed_.stats().cat021 - feed_.stats().adsb);  // CAT021 that gave no report
  }
  [[nodiscard]] asterix::DecodeStats asterix_decode() const override { return reader_.decode_stats(); }
  [[nodiscard]] AsterixFeedStats asterix_feed() const override { return feed_.stats(); }

 private:
  // Recording order through the delay line: before each new record, what the
  // recording's latest time has released; then the record itself, unless the
  // delay line is on (it waits in it); ADS-B reports never wait.
  Kind NextInOrder() {
    if (popped_) {
      delay_.Pop();
      popped_ = false;
    }
    for (;;) {
      if (AsterixDelay::Held* h = delay_.Ready(now_s_, ended_)) {
        popped_ = true;
        return FromHeld(*h);
      }
      if (ended_) return Kind::kEnd;
      if (have_current_) {
        have_current_ = false;
        if (current_ == AsterixFeed::Kind::kAdsb) {
          delay_.TurnOn();
          adsb_ = &feed_.adsb();
          return Kind::kAdsb;
        }
        if (!delay_.on()) return FromFeed(current_);
        Hold(current_);
        continue;
      }
      current_ = feed_.Next();
      if (current_ == AsterixFeed::Kind::kEnd) {
        ended_ = true;
        continue;
      }
      if (std::isfinite(feed_.record().time_s)) now_s_ = std::max(now_s_, feed_.record().time_s);
      have_current_ = true;
    }
  }

  Kind FromFeed(AsterixFeed::Kind kind) {
    bytes_ = keep_bytes_ ? feed_.record().bytes : std::span<const std::uint8_t>();
    if (kind == AsterixFeed::Kind::kTrack) {
      track_ = &feed_.track().record;
      return Kind::kTrack;
    }
    if (kind == AsterixFeed::Kind::kForward) return Kind::kForward;
    if (kind == AsterixFeed::Kind::kPassBlock) return Kind::kPassBlock;
    return YieldPlot(feed_.plot().record, feed_.plot().use_for_estimation);
  }

  Kind FromHeld(AsterixDelay::Held& h) {
    bytes_ = h.bytes;
    if (h.kind == AsterixFeed::Kind::kTrack) {
      held_track_ = TrackRecord{h.track, h.track_line};
      track_ = &held_track_;
      return Kind::kTrack;
    }
    if (h.kind == AsterixFeed::Kind::kForward) return Kind::kForward;
    if (h.kind == AsterixFeed::Kind::kPassBlock) return Kind::kPassBlock;
    return YieldPlot(h.plot, h.use_for_estimation);
  }

  Kind YieldPlot(const PlotRecord& record, bool use_for_estimation) {
    plot_ = &record;
    plot_stats_.data_lines++;
    if (!use_for_estimation) return Kind::kAsMeasured;  // SIM/TST: kept out of the pipeline
    plot_stats_.records++;
    return Kind::kPlot;
  }

  void Hold(AsterixFeed::Kind kind) {
    const double t = std::isfinite(feed_.record().time_s) ? feed_.record().time_s : now_s_;
    AsterixDelay::Held* h = delay_.Push(t);
    h->kind = kind;
    if (kind == AsterixFeed::Kind::kTrack) {
      h->track = feed_.track().record.track;
      h->track_line = feed_.track().record.line;
    } else if (kind == AsterixFeed::Kind::kPlot) {
      const AsterixPlot& ap = feed_.plot();
      h->plot = ap.record;
      h->use_for_estimation = ap.use_for_estimation;
      for (std::size_t c = 0; c < h->text.size(); ++c) {
        h->text[c].assign(ap.record.text[c]);
        h->plot.text[c] = h->text[c];
      }
    }
    if (keep_bytes_) {
      h->bytes.assign(feed_.record().bytes.begin(), feed_.record().bytes.end());
    } else {
      h->bytes.clear();
    }
  }

  asterix::Reader reader_;
  AsterixFeed feed_;
  AsterixDelay delay_;
  const bool keep_bytes_;
  const bool plots_only_;
  double now_s_ = -kInf;  ///< the recording's latest time
  AsterixFeed::Kind current_ = AsterixFeed::Kind::kEnd;
  bool have_current_ = false;  ///< current_ read from the feed, not yet handled
  bool popped_ = false;        ///< the delay line's front went out: pop it first
  bool ended_ = false;
  ReadStats plot_stats_;
  TrackRecord held_track_;
};

}  // namespace

std::unique_ptr<RecordingSource> OpenRecording(const ServiceConfig& config, const RecordingFiles& files,
                                               AircraftRegistry* aircraft, const RecordingOptions& options) {
  if (!config.pipeline.adsb.enabled && !files.adsb.empty()) {
    throw ConfigError(config.path + ": adsb.enabled = false: the ADS-B file " + files.adsb +
                      " would not be used (set adsb.enabled: true, or leave the file out)");
  }
  if (!files.asterix.empty()) return std::make_unique<AsterixSource>(config, files, aircraft, options);
  return std::make_unique<CsvSource>(config, files, aircraft, options);
}

void NeedsOf(const OutputFiles& outputs, RecordingOptions* options) {
  options->number_text = !outputs.corrected.empty();  // only the corrected CSV reads them
  options->keep_bytes = !outputs.asterix_out.empty();
}

// ---------------------------------------------------------------- outputs
OutputSet::OutputSet(const ServiceConfig& config, const OutputFiles& files, const RecordingSource& source)
    : summary_(files.summary) {
  const std::vector<RadarSite>& radars = config.pipeline.network.radars;
  const bool time_bias = config.pipeline.estimation.time_bias;
  if (!files.estimates.empty()) {
    std::vector<std::string> ids;
    for (const RadarSite& r : radars) ids.push_back(r.id);
    estimates_.emplace(files.estimates, std::move(ids), time_bias);
  }
  if (!files.corrected.empty()) corrected_.emplace(files.corrected, source.columns(), time_bias);
  // Fail now, not after an hour of data, if the summary cannot be written.
  if (!summary_.empty()) CheckWritable(summary_);
  if (!files.asterix_out.empty()) {
    for (const RadarSite& r : radars) {
      if (r.sac < 0 || r.sic < 0) {
        throw ConfigError(config.path + ": radar " + QuoteForMessage(r.id) +
                          " has no sac/sic: --asterix-out needs them to write its plots as CAT048");
      }
    }
    asterix_out_.emplace(files.asterix_out, radars, files.asterix_system);
  }
}

void OutputSet::Block(const BlockReport& report) {
  if (estimates_) estimates_->Write(report);
  if (asterix_out_) asterix_out_->stream().Block(report);
}

void OutputSet::Plot(const RecordingSource& source, const CorrectedPlot& out) {
  const PlotRecord& record = source.plot();
  if (corrected_) corrected_->Write(record.text, out);  // every plot, with its status
  if (!asterix_out_) return;
  if (source.is_asterix()) {
    asterix_out_->stream().CorrectedFromRecord(source.bytes(), out);
  } else {
    asterix_out_->stream().CorrectedFromCsv(record.text, out);
  }
}

void OutputSet::AsMeasured(const RecordingSource& source) {
  const PlotRecord& record = source.plot();
  if (corrected_) corrected_->WriteAsMeasured(record.text, source.as_measured_status());
  if (!asterix_out_) return;
  if (source.is_asterix()) {
    asterix_out_->stream().CopyRecord(source.bytes());
    return;
  }
  // As measured, when its values fit CAT048 at all (else counted).
  CorrectedPlot as_measured;
  as_measured.plot = record.plot;
  as_measured.status = PlotStatus::kNotFinite;
  as_measured.time_corrected_s = record.plot.time_s;
  asterix_out_->stream().CorrectedFromCsv(record.text, as_measured);
}

void OutputSet::Forward(const RecordingSource& source) {
  if (asterix_out_) asterix_out_->stream().CopyRecord(source.bytes());
}

void OutputSet::PassBlock(const RecordingSource& source) {
  if (asterix_out_) asterix_out_->stream().PassBlock(source.bytes());
}

void OutputSet::Close() {
  if (estimates_) estimates_->Close();
  if (corrected_) corrected_->Close();
  if (asterix_out_) asterix_out_->Close();
}

void OutputSet::WriteSummary(const Summary& summary) const {
  if (!summary_.empty()) WriteSummaryJson(summary_, summary);
}

asterix::OutputStats OutputSet::asterix_out_stats() {
  return asterix_out_ ? asterix_out_->stream().stats() : asterix::OutputStats{};
}

}  // namespace ssrbias::io
