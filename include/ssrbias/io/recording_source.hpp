// One recording in the one processing order, and the one set of output files:
// what the offline run (io::RunOffline) processes and what the DDS replay
// (dds::RunReplayOverDds) publishes, so that their outputs are equal by
// construction (docs/design.md "Command lines").
//
// A RecordingSource yields the records of a recording, pull-style:
//  - CSV (plots + optional tracks + optional ADS-B): plots and tracks merged
//    by data time (io::TimeMerge) up to the horizon of the network clock
//    (NetworkClock::TrackHorizon), which the source keeps itself — a mirror
//    of the core's clock, made of the core's PlotIntake and NetworkClock and
//    fed with every plot it yields, so it equals the clock of a pipeline that
//    processes those plots in that order (TrackHorizonClock). ADS-B reports
//    are read ahead of the plots by adsb.max_gap_s: before each plot of
//    finite time t, the reports up to t + max_gap_s; the rest after the last
//    plot. Lines the reader could parse but the pipeline cannot use come out
//    as kAsMeasured (PlotCsvReader::SetForwardInvalid).
//  - ASTERIX (CAT048 plots, CAT062 tracks, CAT021 ADS-B; with keep_bytes
//    every data block of another category, whole, before its records):
//    recording order, except that from the first CAT021 report on, plots,
//    tracks, forwarded records and passed blocks wait in the delay line (io/asterix_delay.hpp) until the
//    recording has passed their time by adsb.max_gap_s. SIM/TST reports come
//    out as kAsMeasured.
// OutputSet holds the estimates CSV, the corrected CSV, the summary and the
// ASTERIX output, all opened (and checked) before the first record.
#pragma once

#include "ssrbias/core/network_clock.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/plot_intake.hpp"
#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/asterix_out.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/io/csv_writer.hpp"
#include "ssrbias/io/summary.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace ssrbias::io {

/// The input files of a run: CSV (`plots`, `tracks`, `adsb`) or `asterix`.
struct RecordingFiles {
  std::string plots;    ///< required unless `asterix`
  std::string tracks;   ///< "" = none
  std::string adsb;     ///< "" = none (CSV only: with `asterix`, its CAT021)
  std::string asterix;  ///< an ASTERIX recording instead of plots/tracks
};

struct RecordingOptions {
  IssueCallback on_issue;  ///< every skipped line or record
  /// wgs84 ADS-B positions → system plane (CSV lat_deg,lon_deg files;
  /// CAT021). Empty: CAT021 is not placed (counted), CSV needs x_m,y_m.
  GeodeticToPlane geodetic_to_plane;
  /// ASTERIX: CAT021 reports handed over geodetic, unplaced (the DDS replay
  /// puts them on the wire; the daemon places them).
  bool adsb_geodetic_only = false;
  /// ASTERIX: keep each record's bytes (bytes()), hand CAT048 records that
  /// are no plot over as kForward and every data block of another category
  /// as kPassBlock (the ASTERIX output needs all three).
  bool keep_bytes = false;
  /// ASTERIX: the number texts of the plots (the corrected CSV writes them).
  bool number_text = false;
  /// Plots only: no tracks, no ADS-B (a second pass for the corrected rows,
  /// whose order is the plots' order whatever the rest).
  bool plots_only = false;
};

struct RecordingProgress {
  std::uint64_t bytes_read = 0;
  std::uint64_t bytes_total = 0;  ///< 0 when unknown
  std::uint64_t plots = 0;        ///< plot lines read so far
};

/// The network clock of a pipeline that processes the plots given to
/// Observe in that order, built of the core's own classes: the time merge's
/// horizon (NetworkClock::TrackHorizon) without a pipeline. A plot enters the
/// clock exactly when it passes PlotIntake::CheckFields, as in
/// Pipeline::Process.
class TrackHorizonClock {
 public:
  explicit TrackHorizonClock(const PipelineOptions& options)
      : options_(options), ctx_(options_, nullptr), intake_(ctx_), clock_(ctx_) {}
  TrackHorizonClock(const TrackHorizonClock&) = delete;
  TrackHorizonClock& operator=(const TrackHorizonClock&) = delete;

  void Observe(const Plot& plot) {
    if (intake_.CheckFields(plot) == Reject::kNone) (void)clock_.Judge(plot.radar, plot.time_s);
  }
  [[nodiscard]] TimeS Horizon(const Plot& plot) const { return clock_.TrackHorizon(plot.time_s); }

 private:
  PipelineOptions options_;
  PipelineContext ctx_;
  PlotIntake intake_;
  NetworkClock clock_;
};

class RecordingSource {
 public:
  enum class Kind {
    kEnd,         ///< no more records (check CheckReadErrors())
    kPlot,        ///< plot(): for the pipeline
    kAsMeasured,  ///< plot(): leaves as measured, status as_measured_status()
    kForward,     ///< bytes(): an ASTERIX record that is no plot, copied out unchanged
    kPassBlock,   ///< bytes(): an ASTERIX data block not corrected here (keep_bytes), passed through whole
    kTrack,       ///< track()
    kAdsb,        ///< adsb()
  };

  virtual ~RecordingSource() = default;

  [[nodiscard]] virtual Kind Next() = 0;

  // The record Next() returned; valid until the next Next().
  [[nodiscard]] const PlotRecord& plot() const { return *plot_; }
  [[nodiscard]] const TrackRecord& track() const { return *track_; }
  [[nodiscard]] const AdsbRecord& adsb() const { return *adsb_; }
  /// ASTERIX with keep_bytes: the record's bytes; empty otherwise.
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return bytes_; }
  /// The corrected CSV's status of a kAsMeasured plot.
  [[nodiscard]] virtual std::string_view as_measured_status() const = 0;

  [[nodiscard]] virtual bool is_asterix() const = 0;
  /// The plot columns the input has (the corrected CSV writes those).
  [[nodiscard]] virtual std::array<bool, kPlotColumnCount> columns() const = 0;
  /// For messages: the plot input's name and the track input's.
  [[nodiscard]] virtual const std::string& plot_name() const = 0;
  [[nodiscard]] virtual const std::string& track_name() const = 0;
  /// Throws IoError if an input stopped on a read error.
  virtual void CheckReadErrors() const = 0;
  [[nodiscard]] virtual ReadStats plot_stats() const = 0;
  [[nodiscard]] virtual ReadStats track_stats() const = 0;
  [[nodiscard]] virtual RecordingProgress progress() const = 0;
  /// The run had an ADS-B source (an ADS-B file, or CAT021 records so far).
  [[nodiscard]] virtual bool has_adsb() const = 0;
  /// The ADS-B file's line counts (CSV; zero for ASTERIX).
  [[nodiscard]] virtual ReadStats adsb_stats() const { return {}; }
  /// ADS-B records this side refused before any pipeline saw them (CAT021
  /// records that gave no report).
  [[nodiscard]] virtual std::int64_t adsb_refused() const { return 0; }
  [[nodiscard]] virtual asterix::DecodeStats asterix_decode() const { return {}; }
  [[nodiscard]] virtual AsterixFeedStats asterix_feed() const { return {}; }

 protected:
  const PlotRecord* plot_ = nullptr;
  const TrackRecord* track_ = nullptr;
  const AdsbRecord* adsb_ = nullptr;
  std::span<const std::uint8_t> bytes_;
};

/// The source for `files` (CSV or ASTERIX). Identities are interned into
/// `aircraft` as the records are read. Throws IoError (unusable input),
/// ConfigError (ADS-B with adsb.enabled false).
std::unique_ptr<RecordingSource> OpenRecording(const ServiceConfig& config, const RecordingFiles& files,
                                               AircraftRegistry* aircraft, const RecordingOptions& options);

/// The output files of a run; "" = not written.
struct OutputFiles {
  std::string summary;
  std::string estimates;
  std::string corrected;
  std::string asterix_out;             ///< CAT048 + CAT063 (asterix_out.hpp)
  asterix::DataSource asterix_system{};  ///< its I063/010
};

/// What RecordingOptions the outputs need of the source (bytes, number texts).
void NeedsOf(const OutputFiles& outputs, RecordingOptions* options);

/// The one output set. Every file is opened at construction (a bad path
/// fails before the first record): the corrected CSV with the source's
/// columns; --asterix-out only with every radar's sac/sic.
class OutputSet {
 public:
  /// Throws IoError (unwritable path), ConfigError (asterix_out without sac/sic).
  OutputSet(const ServiceConfig& config, const OutputFiles& files, const RecordingSource& source);

  /// The corrected plot is wanted (corrected CSV or ASTERIX output).
  [[nodiscard]] bool wants_corrected() const { return corrected_.has_value() || asterix_out_.has_value(); }
  [[nodiscard]] bool has_corrected_csv() const { return corrected_.has_value(); }
  [[nodiscard]] bool has_estimates() const { return estimates_.has_value(); }

  void Block(const BlockReport& report);
  /// The source's current kPlot, corrected as `out`.
  void Plot(const RecordingSource& source, const CorrectedPlot& out);
  /// The source's current kAsMeasured plot.
  void AsMeasured(const RecordingSource& source);
  /// The source's current kForward record.
  void Forward(const RecordingSource& source);
  /// The source's current kPassBlock block.
  void PassBlock(const RecordingSource& source);
  /// Closes the files (the summary is written on its own: WriteSummary).
  void Close();
  void WriteSummary(const Summary& summary) const;
  [[nodiscard]] asterix::OutputStats asterix_out_stats();

 private:
  std::string summary_;
  std::optional<EstimatesCsvWriter> estimates_;
  std::optional<CorrectedCsvWriter> corrected_;
  std::optional<asterix::OutputRecording> asterix_out_;
};

}  // namespace ssrbias::io
