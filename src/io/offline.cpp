#include "ssrbias/io/offline.hpp"

#include "ssrbias/io/text.hpp"

#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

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

// The run's processing loop: what the source yields, in its order, through
// the pipeline into the output set.
class OfflineRun {
 public:
  OfflineRun(const ServiceConfig& config, const OfflineHooks& hooks, Pipeline* pipeline, RecordingSource* source,
             OutputSet* outputs)
      : hooks_(hooks),
        radars_(config.pipeline.network.radars),
        pipeline_(pipeline),
        source_(source),
        outputs_(outputs),
        last_time_(radars_.size(), -std::numeric_limits<double>::infinity()) {}

  void Run() {
    for (RecordingSource::Kind kind; (kind = source_->Next()) != RecordingSource::Kind::kEnd;) {
      switch (kind) {
        case RecordingSource::Kind::kPlot: OnPlot(); break;
        case RecordingSource::Kind::kAsMeasured: outputs_->AsMeasured(*source_); break;
        case RecordingSource::Kind::kForward: outputs_->Forward(*source_); continue;
        case RecordingSource::Kind::kPassBlock: outputs_->PassBlock(*source_); continue;
        case RecordingSource::Kind::kTrack: OnTrack(); continue;
        case RecordingSource::Kind::kAdsb: (void)pipeline_->OnAdsb(source_->adsb().report); continue;  // refusals counted by the core
        case RecordingSource::Kind::kEnd: continue;
      }
      if (hooks_.on_progress && ++plots_ >= next_progress_) {  // every 65536 plot lines
        next_progress_ = plots_ + 65536;
        hooks_.on_progress(source_->progress());
      }
    }
    source_->CheckReadErrors();
    pipeline_->Finish();
    WriteBlocks();
  }

 private:
  // Block reports come back as values after Process/Finish.
  void WriteBlocks() {
    if (!pipeline_->has_reports()) return;
    for (const BlockReport& report : pipeline_->TakeReports()) outputs_->Block(report);
  }

  void OnTrack() {
    const TrackRecord& track = source_->track();
    if (pipeline_->OnTrack(track.track) || !hooks_.on_issue) return;  // counted by the core
    LineIssue issue;
    issue.file = source_->track_name();
    issue.line = track.line;
    issue.reason = "track_refused";
    issue.message = issue.file + ":" + std::to_string(track.line) + ": track refused by the pipeline";
    hooks_.on_issue(issue);
  }

  void OnPlot() {
    const PlotRecord& record = source_->plot();
    const Reject r = pipeline_->Process(record.plot, outputs_->wants_corrected() ? &out_ : nullptr);
    WriteBlocks();
    outputs_->Plot(*source_, out_);
    if (r == Reject::kNone) {
      last_time_[record.plot.radar] = record.plot.time_s;
    } else if (hooks_.on_issue && !source_->is_asterix()) {  // a recording has no line numbers
      LineIssue issue;
      issue.file = source_->plot_name();
      issue.line = record.line;
      issue.reason = ToString(r);
      issue.message = DescribeReject(r, record, issue.file, radars_[record.plot.radar], last_time_[record.plot.radar]);
      hooks_.on_issue(issue);
    }
  }

  const OfflineHooks& hooks_;
  const std::vector<RadarSite>& radars_;
  Pipeline* pipeline_;
  RecordingSource* source_;
  OutputSet* outputs_;
  CorrectedPlot out_;
  // Last accepted time per radar, only to word the time-backwards message.
  std::vector<double> last_time_;
  std::uint64_t plots_ = 0, next_progress_ = 65536;
};

std::unique_ptr<Pipeline> MakePipeline(const ServiceConfig& config, const OfflineFiles& files,
                                       std::shared_ptr<const PlaneProjection> projection) {
  if (config.system.projection == Projection::kWgs84 && !projection) {
    // The core's default is the flat projection from x_m, y_m: meaningless
    // for slant ranges from geodetic sites.
    throw ConfigError(config.path + ": system.projection = wgs84: this program was built without the geo layer "
                      "(no WGS-84 projection)");
  }
  // The ADS-B stage runs only when the run has an ADS-B source (a run
  // switch, never inferred from the data): a plots-only replay spends
  // nothing per plot on it, with the same results.
  PipelineOptions options = config.pipeline;
  options.adsb.enabled = config.pipeline.adsb.enabled && (!files.adsb.empty() || !files.asterix.empty());
  try {
    return projection ? std::make_unique<Pipeline>(options, std::move(projection)) : std::make_unique<Pipeline>(options);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(config.path + ": " + e.what());
  }
}

RecordingFiles InputsOf(const OfflineFiles& files) { return {files.plots, files.tracks, files.adsb, files.asterix}; }

OutputFiles OutputsOf(const OfflineFiles& files) {
  return {files.summary, files.estimates, files.corrected, files.asterix_out, files.asterix_system};
}

}  // namespace

OfflineResult RunOffline(const ServiceConfig& config, const OfflineFiles& files, const OfflineHooks& hooks,
                         std::shared_ptr<const PlaneProjection> projection) {
  const auto started = std::chrono::steady_clock::now();
  const std::unique_ptr<Pipeline> pipeline = MakePipeline(config, files, std::move(projection));
  // Inputs first (a missing column is the likelier mistake), then outputs.
  RecordingOptions options;
  options.on_issue = hooks.on_issue;
  options.geodetic_to_plane = hooks.geodetic_to_plane;
  NeedsOf(OutputsOf(files), &options);
  const std::unique_ptr<RecordingSource> source = OpenRecording(config, InputsOf(files), &pipeline->aircraft(), options);
  OutputSet outputs(config, OutputsOf(files), *source);
  OfflineRun(config, hooks, pipeline.get(), source.get(), &outputs).Run();
  outputs.Close();

  OfflineResult result;
  result.asterix_out = outputs.asterix_out_stats();
  result.asterix_decode = source->asterix_decode();
  result.asterix_feed = source->asterix_feed();
  result.summary = MakeSummary(*pipeline, source->plot_stats(), source->track_stats());
  if (source->has_adsb()) {
    pipeline->JudgeAdsb();
    AddAdsbSummary(*pipeline, source->adsb_stats(), &result.summary);
    result.summary.adsb_reports_refused += source->adsb_refused();
  }
  outputs.WriteSummary(result.summary);
  if (hooks.on_progress) hooks.on_progress(source->progress());
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace ssrbias::io
