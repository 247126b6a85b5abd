// The summary JSON (docs/design.md "Files"): final radar and transponder
// estimates and the run's counts, written with nlohmann::json in the design's shape:
//   {"radars": {...}, "transponders": {...}, "counts": {...}}
// Interface units (m, degrees); σ = sqrt of the covariance diagonal.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <string>
#include <vector>

namespace ssrbias::io {

struct Summary {
  struct Radar {
    std::string id;
    RadarEstimate estimate;
  };
  struct Transponder {
    std::string aircraft;  ///< registry identity, e.g. "track:1234"
    TransponderEstimate estimate;
  };
  std::vector<Radar> radars;              ///< config order
  std::vector<RadarHealth> health;        ///< parallel to radars (empty: unknown)
  std::vector<Transponder> transponders;  ///< sorted by identity
  Counters counters;                      ///< the pipeline's
  ReadStats plot_file;                    ///< lines the plot reader skipped (none when not read from a file)
  ReadStats track_file;
  /// ADS-B reference (--adsb): per radar in config order; written only when has_adsb.
  bool has_adsb = false;
  std::vector<AdsbRadarEstimate> adsb;
  AdsbStats adsb_stats;
  std::int64_t adsb_reports = 0;           ///< reports accepted
  std::int64_t adsb_reports_refused = 0;   ///< poor/no quality, out of order (the reader's skipped lines apart)
  ReadStats adsb_file;
  AdsbCounters adsb_filter;  ///< ADS-B in the joint filter (adsb_stage.hpp)
  bool adsb_in_filter = false;
  /// estimation.time_bias_prior_sigma_s: a time-bias σ below half of it was
  /// observed (relative: from radar pairs; common: only with ADS-B).
  double time_bias_prior_sigma_s = 0.1;
};

/// Final state of a pipeline; transponders = every aircraft with updates > 0.
Summary MakeSummary(const Pipeline& pipeline, const ReadStats& plot_file = {}, const ReadStats& track_file = {});

/// The pipeline's ADS-B (its reference beside the filter, its counters in
/// the filter) into s; adsb_file: what the report reader skipped.
void AddAdsbSummary(const Pipeline& pipeline, const ReadStats& adsb_file, Summary* s);

/// The JSON text. counts: every entry of the counter table
/// (core/counters.hpp) under its summary key — plots and tracks with the
/// lines the readers skipped — then rejected (reader + pipeline) and
/// rejected_by_reason (every reason, zeros included, so the shape never changes).
std::string SummaryToJson(const Summary& summary);

/// Writes the JSON atomically (temporary file + rename). Throws IoError.
void WriteSummaryJson(const std::string& path, const Summary& summary);

/// Writes any text file atomically (temporary file + rename). Throws IoError.
void WriteFileAtomically(const std::string& path, const std::string& text);

/// Throws IoError if WriteFileAtomically(path, ...) could not succeed (the
/// directory is not writable), without touching `path`: lets a long run fail
/// at start rather than at the end.
void CheckWritable(const std::string& path);

}  // namespace ssrbias::io
