#include "ssrbias/io/summary.hpp"

#include "ssrbias/io/text.hpp"

#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

namespace ssrbias::io {
namespace {

// Keys in the order written (readers do not depend on it; people do).
using Json = nlohmann::ordered_json;

// JSON has no NaN/inf: null, so the file stays parseable.
Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

double Sigma(const Mat3& P, int i) { return std::sqrt(std::max(P(i, i), 0.0)); }

Json RadarJson(const RadarEstimate& e, const RadarHealth& h, double time_bias_prior_sigma_s) {
  Json j;
  j["range_bias_m"] = Number(e.bias.range_bias_m);
  j["range_gain"] = Number(e.bias.range_gain);
  j["azimuth_bias_deg"] = Number(e.bias.azimuth_bias_rad * kRadToDeg);
  j["sigma_range_bias_m"] = Number(Sigma(e.covariance, kRangeBias));
  j["sigma_range_gain"] = Number(Sigma(e.covariance, kRangeGain));
  j["sigma_azimuth_bias_deg"] = Number(Sigma(e.covariance, kAzimuthBias) * kRadToDeg);
  if (e.has_time_bias) {  // estimation.time_bias (docs/design.md "Time-stamp bias")
    j["time_bias_s"] = Number(e.time_bias_s);
    j["sigma_time_bias_s"] = Number(std::sqrt(std::max(e.time_bias_var, 0.0)));
    // Only Δt − (network mean) is observable from radar pairs; the mean is the prior's.
    j["sigma_relative_time_bias_s"] = Number(std::sqrt(std::max(e.relative_time_bias_var, 0.0)));
    j["sigma_common_time_bias_s"] = Number(std::sqrt(std::max(e.common_time_bias_var, 0.0)));
    // Observed at all: the data brought the σ below half the common prior's
    // (relative: not for a radar whose aircraft all fly one way, or with no
    // partner; common: only with an absolute time reference, ADS-B).
    const double half2 = 0.25 * time_bias_prior_sigma_s * time_bias_prior_sigma_s;
    j["relative_time_bias_observable"] = e.relative_time_bias_var < half2;
    j["common_time_bias_observable"] = e.common_time_bias_var < half2;
  }
  j["status"] = ToString(e.status);
  j["consistency"] = Number(h.consistency);
  j["bias_jumps"] = h.jumps;
  j["last_bias_jump_s"] = Number(h.last_jump_s);
  j["plots_served_by_track"] = h.plots_served_by_track;
  return j;
}

// The ADS-B reference: an independent absolute estimate beside the pairs'
// (core/adsb.hpp); ΔR carries the fleet-mean delay, as every SSR range does.
Json AdsbJson(const Summary& s) {
  Json radars = Json::object();
  for (std::size_t i = 0; i < s.adsb.size() && i < s.radars.size(); ++i) {
    const AdsbRadarEstimate& e = s.adsb[i];
    Json r;
    r["observable"] = e.observable;
    r["plots"] = e.plots;
    r["aircraft"] = e.aircraft;
    if (e.observable) {
      r["range_bias_m"] = Number(e.bias.range_bias_m);
      r["range_gain"] = Number(e.bias.range_gain);
      r["azimuth_bias_deg"] = Number(e.bias.azimuth_bias_rad * kRadToDeg);
      r["sigma_range_bias_m"] = Number(std::sqrt(e.covariance(0, 0)));
      r["sigma_range_gain"] = Number(std::sqrt(e.covariance(1, 1)));
      r["sigma_azimuth_bias_deg"] = Number(std::sqrt(e.covariance(2, 2)) * kRadToDeg);
    }
    radars[s.radars[i].id] = std::move(r);
  }
  const auto file_skipped = static_cast<std::int64_t>(s.adsb_file.total_skipped());
  Json counts;
  counts["reports"] = s.adsb_reports + file_skipped + s.adsb_reports_refused;
  counts["reports_used"] = s.adsb_reports;
  counts["reports_refused"] = s.adsb_reports_refused + file_skipped;
  counts["plots_matched"] = s.adsb_stats.plots_matched;
  counts["plots_unmatched"] = s.adsb_stats.plots_unmatched;
  counts["aircraft_excluded"] = s.adsb_stats.aircraft_excluded;
  counts["plots_excluded"] = s.adsb_stats.plots_excluded;
  // In the joint filter: reference members of plot groups (adsb_stage.hpp).
  Json in_filter;
  in_filter["enabled"] = s.adsb_in_filter;
  in_filter["members"] = s.adsb_filter.members;
  in_filter["members_gated"] = s.adsb_filter.members_gated;
  in_filter["probation"] = s.adsb_filter.probation;
  in_filter["excluded"] = s.adsb_filter.excluded;
  return Json{{"radars", std::move(radars)}, {"counts", std::move(counts)}, {"in_filter", std::move(in_filter)}};
}

// "counts": every entry of the counter table (core/counters.hpp) under its
// summary key, then the refusals with the reader's skipped lines.
Json CountsJson(const Summary& s) {
  Counters c = s.counters;
  const auto reader_skipped = static_cast<std::int64_t>(s.plot_file.total_skipped());
  const auto track_skipped = static_cast<std::int64_t>(s.track_file.total_skipped());
  c.plots_in += reader_skipped;  // every plot data line / plot offered
  c.tracks_in += track_skipped;
  c.tracks_rejected += track_skipped;
  Json counts;
  for (const CounterInfo& k : kCounterTable) counts[k.summary_key] = c.*k.member;
  counts["rejected"] = c.plots_rejected() + reader_skipped;
  // Reasons from the reader and from the core share names (not_finite, ...):
  // merge them so each reason has one count.
  std::map<std::string, std::int64_t> reasons;
  for (int e = 0; e < static_cast<int>(LineError::kCount); ++e) {
    if (static_cast<LineError>(e) == LineError::kMissingTrackId) continue;  // tracks only
    reasons[ToString(static_cast<LineError>(e))] += static_cast<std::int64_t>(s.plot_file.skipped[e]);
  }
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) {
    reasons[ToString(static_cast<Reject>(r))] += c.rejected[r];
  }
  counts["rejected_by_reason"] = reasons;
  return counts;
}

}  // namespace

void AddAdsbSummary(const Pipeline& pipeline, const ReadStats& adsb_file, Summary* s) {
  const AdsbStage& a = pipeline.adsb();
  s->has_adsb = true;
  s->adsb = a.reference().estimates();
  s->adsb_stats = a.reference().stats();
  s->adsb_reports = a.counters().reports;
  s->adsb_reports_refused = a.counters().reports_refused;
  s->adsb_file = adsb_file;
  s->adsb_filter = a.counters();
  s->adsb_in_filter = a.enabled_in_filter();
}

Summary MakeSummary(const Pipeline& pipeline, const ReadStats& plot_file, const ReadStats& track_file) {
  Summary s;
  s.time_bias_prior_sigma_s = pipeline.options().estimation.time_bias_prior_sigma_s;
  const auto& radars = pipeline.options().network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    s.radars.push_back({radars[r].id, pipeline.radar_estimate(static_cast<RadarIndex>(r))});
  }
  const AircraftRegistry& aircraft = pipeline.aircraft();
  for (std::size_t a = 0; a < aircraft.size(); ++a) {
    const TransponderEstimate t = pipeline.transponder(static_cast<AircraftIndex>(a));
    if (t.updates > 0) s.transponders.push_back({aircraft.Name(static_cast<AircraftIndex>(a)), t});
  }
  std::sort(s.transponders.begin(), s.transponders.end(),
            [](const Summary::Transponder& x, const Summary::Transponder& y) { return x.aircraft < y.aircraft; });
  s.counters = pipeline.counters();
  s.health = pipeline.radar_health();
  s.plot_file = plot_file;
  s.track_file = track_file;
  return s;
}

std::string SummaryToJson(const Summary& s) {
  Json radars = Json::object();
  for (std::size_t i = 0; i < s.radars.size(); ++i) {
    const RadarHealth h = i < s.health.size() ? s.health[i] : RadarHealth{};
    radars[s.radars[i].id] = RadarJson(s.radars[i].estimate, h, s.time_bias_prior_sigma_s);
  }
  Json transponders = Json::object();
  for (const Summary::Transponder& t : s.transponders) {
    transponders[t.aircraft] = Json{{"bias_m", Number(t.estimate.bias_m)},
                                    {"sigma_m", Number(t.estimate.sigma_m)},
                                    {"plots", t.estimate.plots},
                                    {"updates", t.estimate.updates}};
  }
  Json j;
  j["radars"] = std::move(radars);
  j["transponders"] = std::move(transponders);
  if (s.has_adsb) j["adsb"] = AdsbJson(s);
  j["counts"] = CountsJson(s);
  // Invalid UTF-8 in an identity is replaced, never thrown on.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError(path + ": cannot write: " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int saved = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw IoError(path + ": write error: " + std::strerror(written ? errno : saved));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot write: " + std::strerror(e));
  }
}

void CheckWritable(const std::string& path) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError(path + ": cannot write: " + std::strerror(errno));
  std::fclose(f);
  std::remove(tmp.c_str());
}

void WriteSummaryJson(const std::string& path, const Summary& summary) {
  WriteFileAtomically(path, SummaryToJson(summary));
}

}  // namespace ssrbias::io
