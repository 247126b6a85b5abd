#include "ssrbias/io/summary.hpp"

#include "ssrbias/io/text.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

namespace ssrbias::io {
namespace {

// JSON has no NaN/inf: write null so the file stays parseable.
void Number(std::string* out, double v) {
  if (!std::isfinite(v)) {
    out->append("null");
    return;
  }
  AppendDouble(out, v);
}

void String(std::string* out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  out->push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out->append("\\\""); break;
      case '\\': out->append("\\\\"); break;
      case '\n': out->append("\\n"); break;
      case '\r': out->append("\\r"); break;
      case '\t': out->append("\\t"); break;
      default:
        if (c < 0x20) {
          out->append("\\u00");
          out->push_back(kHex[c >> 4]);
          out->push_back(kHex[c & 0xf]);
        } else {
          out->push_back(ch);
        }
    }
  }
  out->push_back('"');
}

void Key(std::string* out, std::string_view key) {
  String(out, key);
  out->append(": ");
}

double Sigma(const Mat3& P, int i) { return std::sqrt(std::max(P(i, i), 0.0)); }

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
  std::string j;
  j.reserve(1024 + 128 * s.transponders.size());
  j += "{\n  \"radars\": {";
  for (std::size_t i = 0; i < s.radars.size(); ++i) {
    const RadarEstimate& e = s.radars[i].estimate;
    j += i ? ",\n    " : "\n    ";
    Key(&j, s.radars[i].id);
    j += "{\"range_bias_m\": ";
    Number(&j, e.bias.range_bias_m);
    j += ", \"range_gain\": ";
    Number(&j, e.bias.range_gain);
    j += ", \"azimuth_bias_deg\": ";
    Number(&j, e.bias.azimuth_bias_rad * kRadToDeg);
    j += ",\n     \"sigma_range_bias_m\": ";
    Number(&j, Sigma(e.covariance, kRangeBias));
    j += ", \"sigma_range_gain\": ";
    Number(&j, Sigma(e.covariance, kRangeGain));
    j += ", \"sigma_azimuth_bias_deg\": ";
    Number(&j, Sigma(e.covariance, kAzimuthBias) * kRadToDeg);
    if (e.has_time_bias) {  // estimation.time_bias (DESIGN "Time-stamp bias")
      j += ",\n     \"time_bias_s\": ";
      Number(&j, e.time_bias_s);
      j += ", \"sigma_time_bias_s\": ";
      Number(&j, std::sqrt(std::max(e.time_bias_var, 0.0)));
      // Only Δt − (network mean) is observable from radar pairs; the mean is the prior's.
      j += ", \"sigma_relative_time_bias_s\": ";
      Number(&j, std::sqrt(std::max(e.relative_time_bias_var, 0.0)));
      j += ", \"sigma_common_time_bias_s\": ";
      Number(&j, std::sqrt(std::max(e.common_time_bias_var, 0.0)));
      // Observed at all: the data brought the σ below half the common prior's
      // (relative: not for a radar whose aircraft all fly one way, or with no
      // partner; common: only with an absolute time reference, ADS-B).
      const double half2 = 0.25 * s.time_bias_prior_sigma_s * s.time_bias_prior_sigma_s;
      j += ", \"relative_time_bias_observable\": ";
      j += e.relative_time_bias_var < half2 ? "true" : "false";
      j += ", \"common_time_bias_observable\": ";
      j += e.common_time_bias_var < half2 ? "true" : "false";
    }
    j += ",\n     \"status\": ";
    String(&j, ToString(e.status));
    const RadarHealth h = i < s.health.size() ? s.health[i] : RadarHealth{};
    j += ", \"consistency\": ";
    Number(&j, h.consistency);
    j += ", \"bias_jumps\": ";
    AppendInt(&j, h.jumps);
    j += ", \"last_bias_jump_s\": ";
    Number(&j, h.last_jump_s);
    j += ", \"plots_served_by_track\": ";
    AppendInt(&j, h.plots_served_by_track);
    j += "}";
  }
  j += s.radars.empty() ? "},\n" : "\n  },\n";

  j += "  \"transponders\": {";
  for (std::size_t i = 0; i < s.transponders.size(); ++i) {
    const TransponderEstimate& t = s.transponders[i].estimate;
    j += i ? ",\n    " : "\n    ";
    Key(&j, s.transponders[i].aircraft);
    j += "{\"bias_m\": ";
    Number(&j, t.bias_m);
    j += ", \"sigma_m\": ";
    Number(&j, t.sigma_m);
    j += ", \"plots\": ";
    AppendInt(&j, t.plots);
    j += ", \"updates\": ";
    AppendInt(&j, t.updates);
    j += "}";
  }
  j += s.transponders.empty() ? "},\n" : "\n  },\n";

  if (s.has_adsb) {
    // The ADS-B reference: an independent absolute estimate beside the pairs'
    // (core/adsb.hpp); ΔR carries the fleet-mean delay, as every SSR range does.
    j += "  \"adsb\": {\"radars\": {";
    for (std::size_t i = 0; i < s.adsb.size() && i < s.radars.size(); ++i) {
      const AdsbRadarEstimate& e = s.adsb[i];
      j += i ? ",\n    " : "\n    ";
      Key(&j, s.radars[i].id);
      j += "{\"observable\": ";
      j += e.observable ? "true" : "false";
      j += ", \"plots\": ";
      AppendInt(&j, e.plots);
      j += ", \"aircraft\": ";
      AppendInt(&j, e.aircraft);
      if (e.observable) {
        j += ",\n     \"range_bias_m\": ";
        Number(&j, e.bias.range_bias_m);
        j += ", \"range_gain\": ";
        Number(&j, e.bias.range_gain);
        j += ", \"azimuth_bias_deg\": ";
        Number(&j, e.bias.azimuth_bias_rad * kRadToDeg);
        j += ",\n     \"sigma_range_bias_m\": ";
        Number(&j, std::sqrt(e.covariance(0, 0)));
        j += ", \"sigma_range_gain\": ";
        Number(&j, std::sqrt(e.covariance(1, 1)));
        j += ", \"sigma_azimuth_bias_deg\": ";
        Number(&j, std::sqrt(e.covariance(2, 2)) * kRadToDeg);
      }
      j += "}";
    }
    j += s.adsb.empty() ? "},\n" : "\n  },\n";
    j += "   \"counts\": {\"reports\": ";
    AppendInt(&j, s.adsb_reports + static_cast<std::int64_t>(s.adsb_file.total_skipped()) + s.adsb_reports_refused);
    j += ", \"reports_used\": ";
    AppendInt(&j, s.adsb_reports);
    j += ", \"reports_refused\": ";
    AppendInt(&j, s.adsb_reports_refused + static_cast<std::int64_t>(s.adsb_file.total_skipped()));
    j += ", \"plots_matched\": ";
    AppendInt(&j, s.adsb_stats.plots_matched);
    j += ", \"plots_unmatched\": ";
    AppendInt(&j, s.adsb_stats.plots_unmatched);
    j += ", \"aircraft_excluded\": ";
    AppendInt(&j, s.adsb_stats.aircraft_excluded);
    j += ", \"plots_excluded\": ";
    AppendInt(&j, s.adsb_stats.plots_excluded);
    j += "},\n";
    // In the joint filter: reference members of plot groups (adsb_stage.hpp).
    j += "   \"in_filter\": {\"enabled\": ";
    j += s.adsb_in_filter ? "true" : "false";
    j += ", \"members\": ";
    AppendInt(&j, s.adsb_filter.members);
    j += ", \"members_gated\": ";
    AppendInt(&j, s.adsb_filter.members_gated);
    j += ", \"probation\": ";
    AppendInt(&j, s.adsb_filter.probation);
    j += ", \"excluded\": ";
    AppendInt(&j, s.adsb_filter.excluded);
    j += "}},\n";
  }

  // Reasons from the reader and from the core share names (not_finite, ...):
  // merge them so each reason has one count.
  std::map<std::string, std::int64_t> reasons;
  for (int e = 0; e < static_cast<int>(LineError::kCount); ++e) {
    if (static_cast<LineError>(e) == LineError::kMissingTrackId) continue;  // tracks only
    reasons[ToString(static_cast<LineError>(e))] += static_cast<std::int64_t>(s.plot_file.skipped[e]);
  }
  for (int r = 1; r < static_cast<int>(Reject::kCount); ++r) {
    reasons[ToString(static_cast<Reject>(r))] += s.counters.rejected[r];
  }
  const Counters& c = s.counters;
  const auto reader_skipped = static_cast<std::int64_t>(s.plot_file.total_skipped());
  const auto track_skipped = static_cast<std::int64_t>(s.track_file.total_skipped());
  const auto count = [&j](const char* key, std::int64_t v) {
    Key(&j, key);
    AppendInt(&j, v);
    j += ",";
  };
  j += "  \"counts\": {";
  count("plots", c.plots_in + reader_skipped);
  j += ' ';
  count("pairs", c.pairs);
  j += ' ';
  count("blocks", c.blocks);
  j += ' ';
  count("rejected", c.plots_rejected() + reader_skipped);
  j += "\n             ";
  count("accepted", c.plots_accepted);
  j += ' ';
  count("tracks", c.tracks_in + track_skipped);
  j += ' ';
  count("tracks_rejected", c.tracks_rejected + track_skipped);
  j += ' ';
  count("pairs_gated", c.pairs_gated);
  j += ' ';
  count("pairs_no_velocity", c.pairs_no_velocity);
  j += ' ';
  count("blocks_unobservable", c.blocks_unobservable);
  j += "\n             ";
  count("plots_kinematic_outlier", c.plots_kinematic_outlier);
  j += ' ';
  count("plots_same_scan", c.plots_same_scan);
  j += ' ';
  count("plots_identity_conflict", c.plots_identity_conflict);
  j += ' ';
  count("identity_swap", c.identity_swap);
  j += ' ';
  count("identity_address_two_tracks", c.identity_address_two_tracks);
  j += ' ';
  count("identity_ambiguous_code", c.identity_ambiguous_code);
  j += ' ';
  count("pairs_downweighted", c.pairs_downweighted);
  j += ' ';
  count("bias_jumps", c.bias_jumps);
  j += ' ';
  count("pairs_manoeuvre", c.pairs_manoeuvre);
  j += "\n             \"rejected_by_reason\": {";
  bool first = true;
  for (const auto& [name, n] : reasons) {
    if (!first) j += ", ";
    first = false;
    Key(&j, name);
    AppendInt(&j, n);
  }
  j += "}}\n}\n";
  return j;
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
