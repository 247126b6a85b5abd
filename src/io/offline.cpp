#include "ssrbias/io/offline.hpp"

#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/text.hpp"
#include "ssrbias/io/time_merge.hpp"

#include <chrono>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

namespace ssrbias::io {

std::string DescribeReject(Reject reason, const PlotRecord& record, const std::string& file,
                           const RadarSite& site, double last_time_s) {
  std::string m = file + ":" + std::to_string(record.line) + ": ";
  const Plot& p = record.plot;
  switch (reason) {
    case Reject::kTimeBackwards:
      m += "time_s " + FormatDouble(p.time_s) + " goes backwards for radar " + QuoteForMessage(site.id) + " (last plot at " +
           FormatDouble(last_time_s) + ")";
      break;
    case Reject::kBeyondMaxRange:
      m += "range_m " + FormatDouble(p.range_m) + " is beyond the range radar " + QuoteForMessage(site.id) +
           " can see (max_range_m " + FormatDouble(site.max_range_m) + ")";
      break;
    case Reject::kClockOutlier:
      m += "time_s " + FormatDouble(p.time_s) + " of radar \"" + site.id +
           "\" is far from the network's time: forwarded corrected, kept out of estimation";
      break;
    case Reject::kDuplicate:
      m += "duplicate of a recent plot of radar \"" + site.id + "\" (same time, range, azimuth): kept out of estimation";
      break;
    default:
      m += std::string("refused by the pipeline: ") + ToString(reason);
      break;
  }
  return m;
}

namespace {

// --asterix with CAT021: the ADS-B reference beside the pipeline, as --adsb
// runs it. The recording interleaves reports and plots in arrival order, so a
// plot is matched once the stream has passed its time by max_gap_s plus a
// margin for the ground station's latency: its bracketing reports are in.
class AsterixAdsb {
 public:
  static constexpr double kLatencyMarginS = 2.0;
  AsterixAdsb(const ServiceConfig& config, const PlaneProjection& projection) {
    options_.transponder_sigma_m = config.pipeline.estimation.transponder_prior_sigma_m;
    tracks_.emplace(options_);
    std::vector<double> sr, st;
    for (const RadarSite& r : config.pipeline.network.radars) {
      sr.push_back(r.sigma_range_m);
      st.push_back(r.sigma_azimuth_rad);
    }
    ref_.emplace(projection, sr, st, options_);
  }
  void OnReport(const AdsbReport& r) {
    ++(tracks_->Push(r) == AdsbTracks::Add::kAccepted ? used_ : refused_);
    Advance(r.time_s);
  }
  void OnPlot(const PlotRecord& record) {
    std::uint32_t address = 0;
    if (ParseModeSAddress(record.text[static_cast<int>(PlotColumn::kModeS)], &address)) {
      pending_.push_back({record.plot, address});
    }
    Advance(record.plot.time_s);
  }
  void Finish(const AsterixFeedStats& feed, Summary* s) {
    for (const Pending& p : pending_) Match(p);
    pending_.clear();
    ref_->Solve();
    s->has_adsb = true;
    s->adsb = ref_->estimates();
    s->adsb_stats = ref_->stats();
    s->adsb_reports = used_;
    // CAT021 records that gave no report (AsterixSkip) count as refused.
    s->adsb_reports_refused = refused_ + static_cast<std::int64_t>(feed.cat021 - feed.adsb);
  }

 private:
  struct Pending {
    Plot plot;
    std::uint32_t address;
  };
  void Advance(double now_s) {
    if (!(now_s > now_s_)) return;
    now_s_ = now_s;
    while (!pending_.empty() && pending_.front().plot.time_s + options_.max_gap_s + kLatencyMarginS < now_s_) {
      Match(pending_.front());
      pending_.pop_front();
    }
  }
  void Match(const Pending& p) { ref_->OnPlot(p.plot, p.address, p.plot.flight_level * 30.48, *tracks_); }

  AdsbOptions options_;
  std::optional<AdsbTracks> tracks_;
  std::optional<AdsbReference> ref_;
  std::deque<Pending> pending_;
  double now_s_ = -std::numeric_limits<double>::infinity();
  std::int64_t used_ = 0, refused_ = 0;
};

// --asterix: the recording's CAT048 plots and CAT062 tracks in recording order
// (a recorder writes them as they arrived), through the same pipeline and
// writers as the CSV run. The corrected CSV carries the decoded values with
// the radar's config id; simulated/test reports leave as measured.
OfflineResult RunOfflineAsterix(const ServiceConfig& config, const OfflineFiles& files, const OfflineHooks& hooks,
                                Pipeline* pipeline, const PlaneProjection* adsb_projection,
                                std::chrono::steady_clock::time_point started) {
  asterix::Reader reader(files.asterix);
  AsterixFeed feed(&reader, config.pipeline.network, &pipeline->aircraft());
  if (hooks.on_issue) feed.SetIssueCallback(hooks.on_issue);
  // CAT021 in the recording: ADS-B reports, as --adsb gives them (AdsbCsvReader).
  if (hooks.geodetic_to_plane) {
    feed.SetGeodeticToPlane(hooks.geodetic_to_plane);
  } else {
    feed.SetAdsbUnplacedReason(config.system.projection == Projection::kFlat
                                   ? "system.projection flat without system.origin: give the geodetic point of the "
                                     "plane's x = y = 0, or use wgs84"
                                   : "this build has no geo layer");
  }
  AsterixAdsb adsb(config, *adsb_projection);
  std::optional<EstimatesCsvWriter> estimates;
  if (!files.estimates.empty()) {
    std::vector<std::string> ids;
    for (const RadarSite& r : config.pipeline.network.radars) ids.push_back(r.id);
    estimates.emplace(files.estimates, std::move(ids));
  }
  std::optional<CorrectedCsvWriter> corrected;
  if (!files.corrected.empty()) {
    std::array<bool, kPlotColumnCount> present{};
    present.fill(true);
    present[static_cast<int>(PlotColumn::kTrackId)] = false;  // CAT048 carries no system track number
    corrected.emplace(files.corrected, present);
  }
  if (!files.summary.empty()) CheckWritable(files.summary);
  feed.SetNumberText(corrected.has_value());  // only the corrected CSV reads them
  std::optional<asterix::OutputRecording> asterix_out;
  if (!files.asterix_out.empty()) {
    asterix_out.emplace(files.asterix_out, config.pipeline.network.radars, files.asterix_system);
    feed.SetForwardUnusable(true);  // CAT048 records that are no plot still go out, unchanged
  }
  auto write_blocks = [&] {
    if (!pipeline->has_reports()) return;
    for (const BlockReport& report : pipeline->TakeReports()) {
      if (estimates) estimates->Write(report);
      if (asterix_out) asterix_out->stream().Block(report);
    }
  };
  CorrectedPlot out;
  ReadStats plot_stats;
  for (AsterixFeed::Kind kind; (kind = feed.Next()) != AsterixFeed::Kind::kEnd;) {
    if (kind == AsterixFeed::Kind::kTrack) {
      (void)pipeline->OnTrack(feed.track().record.track);  // refusals counted by the core
      continue;
    }
    if (kind == AsterixFeed::Kind::kForward) {
      if (asterix_out) asterix_out->stream().CopyRecord(feed.record().bytes);
      continue;
    }
    if (kind == AsterixFeed::Kind::kAdsb) {
      adsb.OnReport(feed.adsb().report);
      continue;
    }
    if (kind != AsterixFeed::Kind::kPlot) continue;
    const AsterixPlot& ap = feed.plot();
    plot_stats.data_lines++;
    if (!ap.use_for_estimation) {
      if (corrected) corrected->WriteAsMeasured(ap.record.text, "simulated_or_test");
      if (asterix_out) asterix_out->stream().CopyRecord(feed.record().bytes);
      continue;
    }
    plot_stats.records++;
    const Reject rejected = pipeline->Process(ap.record.plot, (corrected || asterix_out) ? &out : nullptr);
    if (rejected == Reject::kNone) adsb.OnPlot(ap.record);
    write_blocks();
    if (corrected) corrected->Write(ap.record.text, out);
    if (asterix_out) asterix_out->stream().CorrectedFromRecord(feed.record().bytes, out);
  }
  pipeline->Finish();
  write_blocks();
  if (estimates) estimates->Close();
  if (corrected) corrected->Close();
  OfflineResult result;
  if (asterix_out) {
    asterix_out->Close();
    result.asterix_out = asterix_out->stream().stats();
  }
  result.summary = MakeSummary(*pipeline, plot_stats, ReadStats{});
  result.asterix_decode = reader.decode_stats();
  result.asterix_feed = feed.stats();
  if (feed.stats().cat021 > 0) adsb.Finish(feed.stats(), &result.summary);
  if (!files.summary.empty()) WriteSummaryJson(files.summary, result.summary);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace

OfflineResult RunOffline(const ServiceConfig& config, const OfflineFiles& files, const OfflineHooks& hooks,
                         std::shared_ptr<const PlaneProjection> projection) {
  const auto started = std::chrono::steady_clock::now();
  if (config.system.projection == Projection::kWgs84 && !projection) {
    // The core's default is the flat projection from x_m, y_m: meaningless
    // for slant ranges from geodetic sites.
    throw ConfigError(config.path + ": system.projection = wgs84: this program was built without the geo layer "
                      "(no WGS-84 projection)");
  }
  std::unique_ptr<Pipeline> pipeline;
  try {
    pipeline = projection ? std::make_unique<Pipeline>(config.pipeline, std::move(projection))
                          : std::make_unique<Pipeline>(config.pipeline);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.path + ": " + e.what());
  }
  const std::vector<RadarSite>& radars = config.pipeline.network.radars;
  if (!files.asterix.empty()) {
    return RunOfflineAsterix(config, files, hooks, pipeline.get(), adsb_projection.get(), started);
  }

  // Inputs first (a missing column is the likelier mistake), then outputs.
  PlotCsvReader plots(CsvLineSource::OpenFile(files.plots), config.pipeline.network, &pipeline->aircraft());
  std::optional<TrackCsvReader> tracks;
  if (!files.tracks.empty()) tracks.emplace(CsvLineSource::OpenFile(files.tracks), &pipeline->aircraft());
  if (hooks.on_issue) {
    plots.SetIssueCallback(hooks.on_issue);
    if (tracks) tracks->SetIssueCallback(hooks.on_issue);
  }
  // ADS-B: read ahead of the plots by max_gap_s so that a plot's bracketing
  // reports are in the pipeline's store when its group is formed.
  std::optional<AdsbCsvReader> adsb;
  AdsbRecord adsb_next;
  bool adsb_pending = false;
  if (!files.adsb.empty()) {
    adsb.emplace(CsvLineSource::OpenFile(files.adsb), hooks.geodetic_to_plane);
    if (hooks.on_issue) adsb->SetIssueCallback(hooks.on_issue);
    adsb_pending = adsb->Next(&adsb_next);
  }
  const double adsb_ahead_s = config.pipeline.adsb.max_gap_s;
  auto adsb_until = [&](TimeS t) {
    while (adsb_pending && adsb_next.report.time_s <= t + adsb_ahead_s) {
      (void)pipeline->OnAdsb(adsb_next.report);
      adsb_pending = adsb->Next(&adsb_next);
    }
  };

  std::optional<EstimatesCsvWriter> estimates;
  if (!files.estimates.empty()) {
    std::vector<std::string> ids;
    for (const RadarSite& r : radars) ids.push_back(r.id);
    estimates.emplace(files.estimates, std::move(ids));
  }
  std::optional<CorrectedCsvWriter> corrected;
  if (!files.corrected.empty()) {
    std::array<bool, kPlotColumnCount> present{};
    for (int c = 0; c < kPlotColumnCount; ++c) present[c] = plots.has_column(static_cast<PlotColumn>(c));
    corrected.emplace(files.corrected, present);
  }
  if (!files.summary.empty()) {
    // Fail now, not after an hour of data, if the summary cannot be written.
    CheckWritable(files.summary);
  }
  std::optional<asterix::OutputRecording> asterix_out;
  if (!files.asterix_out.empty()) {
    for (const RadarSite& r : radars) {
      if (r.sac < 0 || r.sic < 0) {
        throw ConfigError(config.path + ": radar " + QuoteForMessage(r.id) +
                          " has no sac/sic: --asterix-out needs them to write its plots as CAT048");
      }
    }
    asterix_out.emplace(files.asterix_out, radars, files.asterix_system);
  }
  // Block reports come back as values after Process/Finish.
  auto write_blocks = [&] {
    if (!pipeline->has_reports()) return;
    for (const BlockReport& report : pipeline->TakeReports()) {
      if (estimates) estimates->Write(report);
      if (asterix_out) asterix_out->stream().Block(report);
    }
  };

  // Last accepted time per radar, only to word the time-backwards message.
  std::vector<double> last_time(radars.size(), -std::numeric_limits<double>::infinity());
  plots.SetForwardInvalid(true);  // every parsed line leaves on the corrected output
  // Tracks go in up to the pipeline's horizon: a wild plot time cannot pull
  // the track file in early (Pipeline::TrackHorizon).
  TimeMerge merge(&plots, tracks ? &*tracks : nullptr,
                  [&pipeline](const Plot& p) { return pipeline->TrackHorizon(p); });
  CorrectedPlot out;
  std::uint64_t next_progress = 65536;
  for (TimeMerge::Kind kind; (kind = merge.Next()) != TimeMerge::Kind::kEnd;) {
    if (kind == TimeMerge::Kind::kTrack) {
      const TrackRecord& track = merge.track();
      if (!pipeline->OnTrack(track.track) && hooks.on_issue) {  // counted by the core
        LineIssue issue;
        issue.file = tracks->name();
        issue.line = track.line;
        issue.reason = "track_refused";
        issue.message = tracks->name() + ":" + std::to_string(track.line) + ": track refused by the pipeline";
        hooks.on_issue(issue);
      }
      continue;
    }
    const PlotRecord& record = merge.plot();
    if (record.forward_only) {  // counted and reported by the reader
      if (corrected) corrected->WriteAsMeasured(record.text, ToString(record.reason));
      if (asterix_out) {  // as measured, when its values fit CAT048 at all (else counted)
        CorrectedPlot as_measured;
        as_measured.plot = record.plot;
        as_measured.status = PlotStatus::kNotFinite;
        asterix_out->stream().CorrectedFromCsv(record.text, as_measured);
      }
      continue;
    }
    if (adsb && std::isfinite(record.plot.time_s)) adsb_until(record.plot.time_s);
    const Reject r = pipeline->Process(record.plot, (corrected || asterix_out) ? &out : nullptr);
    write_blocks();
    if (corrected) corrected->Write(record.text, out);  // every plot, with its status
    if (asterix_out) asterix_out->stream().CorrectedFromCsv(record.text, out);
    if (r == Reject::kNone) {
      last_time[record.plot.radar] = record.plot.time_s;
    } else if (hooks.on_issue) {
      LineIssue issue;
      issue.file = plots.name();
      issue.line = record.line;
      issue.reason = ToString(r);
      issue.message = DescribeReject(r, record, plots.name(), radars[record.plot.radar],
                                     last_time[record.plot.radar]);
      hooks.on_issue(issue);
    }
    if (hooks.on_progress && plots.stats().data_lines >= next_progress) {
      next_progress = plots.stats().data_lines + 65536;
      hooks.on_progress({plots.bytes_consumed(), plots.size_bytes(), plots.stats().data_lines});
    }
  }
  if (!plots.read_error().empty()) throw IoError(plots.read_error());
  if (tracks && !tracks->read_error().empty()) throw IoError(tracks->read_error());
  pipeline->Finish();
  write_blocks();

  if (estimates) estimates->Close();
  if (corrected) corrected->Close();
  OfflineResult result;
  if (asterix_out) {
    asterix_out->Close();
    result.asterix_out = asterix_out->stream().stats();
  }
  result.summary = MakeSummary(*pipeline, plots.stats(), tracks ? tracks->stats() : ReadStats{});
  if (adsb) {
    if (!adsb->read_error().empty()) throw IoError(adsb->read_error());
    adsb_until(std::numeric_limits<double>::infinity());  // the rest of the file, counted
    pipeline->JudgeAdsb();
    AddAdsbSummary(*pipeline, adsb->stats(), &result.summary);
  }
  if (!files.summary.empty()) WriteSummaryJson(files.summary, result.summary);
  if (hooks.on_progress) hooks.on_progress({plots.bytes_consumed(), plots.size_bytes(), plots.stats().data_lines});
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace ssrbias::io
