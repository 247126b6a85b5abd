// ssrbias-replay --dds, the waiting-for-the-outputs side (replay_outputs.hpp).
#include "replay_outputs.hpp"

#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/status_counters.hpp"
#include "ssrbias/io/text.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <mutex>

namespace ssrbias::dds::replay {

io::RecordingFiles InputsOf(const ReplayDdsOptions& options) {
  return {options.plots, options.tracks, options.adsb, options.asterix};
}

io::OutputFiles OutputsOf(const ReplayDdsOptions& options) {
  io::OutputFiles f;
  f.summary = options.summary;
  f.estimates = options.estimates;
  f.corrected = options.corrected;
  return f;
}

io::Summary SummaryFromStatus(const msg::ServiceStatus& fin, const PipelineOptions& options) {
  const std::vector<RadarSite>& radars = options.network.radars;
  io::Summary summary;
  // The daemon's pipeline has the replay's config: the time bias is judged
  // observed against the same prior as offline (io::MakeSummary).
  summary.time_bias_prior_sigma_s = options.estimation.time_bias_prior_sigma_s;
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
  summary.counters = CountersFromStatus(fin);
  for (std::size_t r = 0; r < radars.size(); ++r) {
    RadarHealth h;
    if (r < fin.radar_consistency().size()) h.consistency = fin.radar_consistency()[r];
    if (r < fin.radar_bias_jumps().size()) h.jumps = fin.radar_bias_jumps()[r];
    if (r < fin.radar_last_bias_jump_s().size()) h.last_jump_s = fin.radar_last_bias_jump_s()[r];
    if (r < fin.radar_plots_served_by_track().size()) h.plots_served_by_track = fin.radar_plots_served_by_track()[r];
    summary.health.push_back(h);
  }
  return summary;
}

void StreamOutputs::SetBaseline(const msg::ServiceStatus& first) {
  blocks_before_ = first.blocks();
  adsb_invalid_before_ = first.adsb_invalid();
}

bool StreamOutputs::AwaitFinalStatus(msg::ServiceStatus* fin) {
  if (!rec_->WaitFor(Ms(options_.finish_timeout_s), stop_, [&] { return rec_->end().has_value(); })) {
    if (stop_ != nullptr && stop_->load()) return false;
    throw NoDaemonError("ssrbiasd did not finish stream " + fmt::format("{:08x}", result_->stream) + " within " +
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
  result_->corrected_expected = fin->stream_plots_out();
  result_->blocks_expected = fin->blocks() - blocks_before_;
  result_->daemon_gaps = fin->stream_gaps();
  result_->daemon_dropped = fin->dropped_queue_full();
  return true;
}

bool StreamOutputs::AwaitOutputs(const msg::ServiceStatus& fin) {
  return rec_->WaitFor(Ms(options_.finish_timeout_s), stop_, [&] {
    return rec_->received() >= fin.stream_plots_out() &&
           rec_->CompleteBlocks(blocks_before_, fin.blocks()) >= fin.blocks() - blocks_before_;
  });
}

void StreamOutputs::Write(const msg::ServiceStatus& fin, bool all, const io::RecordingSource& source,
                          const std::vector<std::uint64_t>& plot_seq, io::OutputSet* outputs) {
  std::lock_guard<std::mutex> lock(rec_->mutex());  // listeners may still run (stragglers)
  CountOutputs(fin, all);
  WriteEstimates(fin, outputs);
  WriteCorrected(plot_seq, outputs);
  outputs->Close();
  WriteSummary(fin, source, *outputs);
}

void StreamOutputs::CountOutputs(const msg::ServiceStatus& fin, bool all) {
  result_->corrected_received = rec_->received();
  result_->corrected_duplicates = rec_->duplicates();
  result_->estimates_received = rec_->CompleteBlocks(blocks_before_, fin.blocks());
  result_->estimates_missing = result_->blocks_expected - result_->estimates_received;
  result_->complete = all && result_->corrected_duplicates == 0 && fin.stream_gaps() == 0 &&
                      result_->corrected_received == result_->corrected_expected;
}

// The estimates file, as offline: every block of this stream with every radar's estimate.
void StreamOutputs::WriteEstimates(const msg::ServiceStatus& fin, io::OutputSet* outputs) const {
  if (!outputs->has_estimates()) return;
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
    if (complete) outputs->Block(report);
  }
}

// Second pass over the input, through the same source: the same plots in
// the same order, so the rows carry the text as read (or decoded) and the
// as-measured rows, exactly like the offline writer's.
void StreamOutputs::WriteCorrected(const std::vector<std::uint64_t>& plot_seq, io::OutputSet* outputs) const {
  if (!outputs->has_corrected_csv()) return;
  AircraftRegistry again;
  io::RecordingOptions o;
  o.plots_only = true;
  io::NeedsOf(OutputsOf(options_), &o);
  const std::unique_ptr<io::RecordingSource> pass = io::OpenRecording(options_.config, InputsOf(options_), &again, o);
  const auto& slots = rec_->corrected();
  std::size_t i = 0;
  for (io::RecordingSource::Kind kind; (kind = pass->Next()) != io::RecordingSource::Kind::kEnd;) {
    const std::uint64_t s = i < plot_seq.size() ? plot_seq[i] : 0;
    ++i;
    if (kind == io::RecordingSource::Kind::kAsMeasured) {
      outputs->AsMeasured(*pass);
      continue;
    }
    if (s == 0 || s >= slots.size() || !slots[s].has) continue;  // not published, or lost
    CorrectedPlot out = slots[s].out;
    out.plot = pass->plot().plot;
    outputs->Plot(*pass, out);
  }
}

void StreamOutputs::WriteSummary(const msg::ServiceStatus& fin, const io::RecordingSource& source,
                                 const io::OutputSet& outputs) const {
  if (options_.summary.empty()) return;
  io::Summary summary = SummaryFromStatus(fin, options_.config.pipeline);
  summary.plot_file = result_->plot_file;
  summary.track_file = result_->track_file;
  AddAdsb(fin, source, &summary);
  outputs.WriteSummary(summary);
}

// The "adsb" block, as the offline run writes it (io::AddAdsbSummary) when
// it had ADS-B (--adsb, or CAT021 in the recording): the daemon's ADS-B
// section of its final status, and what this side refused before the wire.
void StreamOutputs::AddAdsb(const msg::ServiceStatus& fin, const io::RecordingSource& source,
                            io::Summary* summary) const {
  if (!source.has_adsb()) return;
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
                                  static_cast<std::int64_t>(result_->adsb_not_published) + source.adsb_refused();
  summary->adsb_file = source.adsb_stats();
}

}  // namespace ssrbias::dds::replay
