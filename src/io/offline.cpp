#include "ssrbias/io/offline.hpp"

#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/asterix_delay.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_reader.hpp"

#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/text.hpp"
#include "ssrbias/io/time_merge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <span>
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

// --asterix: the recording's CAT048 plots and CAT062 tracks in recording order
// (a recorder writes them as they arrived), through the same pipeline and
// writers as the CSV run. The corrected CSV carries the decoded values with
// the radar's config id; simulated/test reports leave as measured.
OfflineResult RunOfflineAsterix(const ServiceConfig& config, const OfflineFiles& files, const OfflineHooks& hooks,
                                Pipeline* pipeline, std::chrono::steady_clock::time_point started) {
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
  AsterixDelay delay(config.pipeline.adsb.max_gap_s);
  std::optional<EstimatesCsvWriter> estimates;
  if (!files.estimates.empty()) {
    std::vector<std::string> ids;
    for (const RadarSite& r : config.pipeline.network.radars) ids.push_back(r.id);
    estimates.emplace(files.estimates, std::move(ids), config.pipeline.estimation.time_bias);
  }
  std::optional<CorrectedCsvWriter> corrected;
  if (!files.corrected.empty()) {
    std::array<bool, kPlotColumnCount> present{};
    present.fill(true);
    present[static_cast<int>(PlotColumn::kTrackId)] = false;  // CAT048 carries no system track number
    corrected.emplace(files.corrected, present, config.pipeline.estimation.time_bias);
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
  // One record (or one that waited in the delay line) through the pipeline.
  auto handle = [&](AsterixFeed::Kind kind, const TrackState& track, const PlotRecord& plot, bool use,
                    std::span<const std::uint8_t> bytes) {
    if (kind == AsterixFeed::Kind::kTrack) {
      (void)pipeline->OnTrack(track);  // refusals counted by the core
      return;
    }
    if (kind == AsterixFeed::Kind::kForward) {
      if (asterix_out) asterix_out->stream().CopyRecord(bytes);
      return;
    }
    plot_stats.data_lines++;
    if (!use) {
      if (corrected) corrected->WriteAsMeasured(plot.text, "simulated_or_test");
      if (asterix_out) asterix_out->stream().CopyRecord(bytes);
      return;
    }
    plot_stats.records++;
    (void)pipeline->Process(plot.plot, (corrected || asterix_out) ? &out : nullptr);
    write_blocks();
    if (corrected) corrected->Write(plot.text, out);
    if (asterix_out) asterix_out->stream().CorrectedFromRecord(bytes, out);
  };
  double now_s = -std::numeric_limits<double>::infinity();  // the stream's latest time
  auto release = [&](bool all) {
    while (AsterixDelay::Held* h = delay.Ready(now_s, all)) {
      handle(h->kind, h->track, h->plot, h->use_for_estimation, h->bytes);
      delay.Pop();
    }
  };
  for (AsterixFeed::Kind kind; (kind = feed.Next()) != AsterixFeed::Kind::kEnd;) {
    if (std::isfinite(feed.record().time_s)) now_s = std::max(now_s, feed.record().time_s);
    release(false);
    if (kind == AsterixFeed::Kind::kAdsb) {
      delay.TurnOn();
      (void)pipeline->OnAdsb(feed.adsb().report);  // refusals counted by the core
      continue;
    }
    if (kind != AsterixFeed::Kind::kPlot && kind != AsterixFeed::Kind::kTrack && kind != AsterixFeed::Kind::kForward) {
      continue;
    }
    const bool keep_bytes = asterix_out.has_value();
    if (!delay.on()) {
      handle(kind, feed.track().record.track, feed.plot().record, feed.plot().use_for_estimation,
             keep_bytes ? feed.record().bytes : std::span<const std::uint8_t>());
      continue;
    }
    const double t = std::isfinite(feed.record().time_s) ? feed.record().time_s : now_s;
    AsterixDelay::Held* h = delay.Push(t);
    h->kind = kind;
    if (kind == AsterixFeed::Kind::kTrack) h->track = feed.track().record.track;
    if (kind == AsterixFeed::Kind::kPlot) {
      const AsterixPlot& ap = feed.plot();
      h->plot = ap.record;
      h->use_for_estimation = ap.use_for_estimation;
      for (int c = 0; c < kPlotColumnCount; ++c) {
        h->text[static_cast<std::size_t>(c)].assign(ap.record.text[static_cast<std::size_t>(c)]);
        h->plot.text[static_cast<std::size_t>(c)] = h->text[static_cast<std::size_t>(c)];
      }
    }
    if (keep_bytes) h->bytes.assign(feed.record().bytes.begin(), feed.record().bytes.end());
  }
  release(true);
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
  if (feed.stats().cat021 > 0) {
    pipeline->JudgeAdsb();
    AddAdsbSummary(*pipeline, ReadStats{}, &result.summary);
    // CAT021 records that gave no report (AsterixSkip) count as refused.
    result.summary.adsb_reports_refused += static_cast<std::int64_t>(feed.stats().cat021 - feed.stats().adsb);
  }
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
  if (!config.pipeline.adsb.enabled && !files.adsb.empty()) {
    throw ConfigError(config.path + ": adsb.enabled = false: the ADS-B file " + files.adsb +
                      " would not be used (set adsb.enabled: true, or leave the file out)");
  }
  // The ADS-B stage runs only when the run has an ADS-B source (issue 12: a
  // run switch, never inferred from the data): a plots-only replay spends
  // nothing per plot on it, with the same results.
  PipelineOptions options = config.pipeline;
  options.adsb.enabled = config.pipeline.adsb.enabled && (!files.adsb.empty() || !files.asterix.empty());
  std::unique_ptr<Pipeline> pipeline;
  try {
    pipeline = projection ? std::make_unique<Pipeline>(options, std::move(projection))
                          : std::make_unique<Pipeline>(options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.path + ": " + e.what());
  }
  const std::vector<RadarSite>& radars = config.pipeline.network.radars;
  if (!files.asterix.empty()) {
    return RunOfflineAsterix(config, files, hooks, pipeline.get(), started);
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
    estimates.emplace(files.estimates, std::move(ids), config.pipeline.estimation.time_bias);
  }
  std::optional<CorrectedCsvWriter> corrected;
  if (!files.corrected.empty()) {
    std::array<bool, kPlotColumnCount> present{};
    for (int c = 0; c < kPlotColumnCount; ++c) present[c] = plots.has_column(static_cast<PlotColumn>(c));
    corrected.emplace(files.corrected, present, config.pipeline.estimation.time_bias);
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
        as_measured.time_corrected_s = record.plot.time_s;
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
