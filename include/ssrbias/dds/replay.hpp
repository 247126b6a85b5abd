// ssrbias-replay --dds: a recorded plot file (and track file) published onto
// the per-radar topics at F× real time, and the daemon's outputs recorded back
// into the same summary / estimates / corrected files as the offline mode.
//
// What makes the files equal to the offline run's:
//  - the records are published in the order io::RecordingSource yields them,
//    the order io::RunOffline processes (one source for both, including the
//    track merge's horizon, the ADS-B read-ahead and the ASTERIX delay line),
//    numbered 1, 2, 3, ... (`seq`) under a random `stream` id; the daemon
//    processes them in seq order;
//  - the azimuth travels as the degrees read from the file, so the daemon's
//    deg → rad gives the reader's bits;
//  - after the last sample the replay sends END_OF_STREAM; the daemon then
//    runs Pipeline::Finish() (the last, partial block, as offline) and answers
//    with the final counters, radar and transponder estimates;
//  - the corrected file is written in file order from the plot text as read
//    (a second pass over the input through the same source, so the rows the
//    offline run writes as measured are there too), through the offline
//    run's io::OutputSet, the estimates file block by block.
// A replay-mode daemon (--mode replay) starts every stream from its starting
// state (a fresh pipeline, or the checkpoint it resumed at start-up), never
// from the previous stream's: each replay of a file equals the offline run
// when the daemon resumed nothing.
//
// Batches: with batch > 0 (the default) the plots go out as
// PlotBatch samples on ssr/plot_batches/<radar> — one batch per radar, each
// plot still numbered in the one merged sequence — and the corrected plots
// are recorded from tracker/corrected_plot_batches. A radar's batch is
// written when it holds `batch` plots, when the data time of the next sample
// is more than `batch_span_s` past its first plot (default 0.5 s when paced,
// none at speed 0; at --speed F a batch waits at most batch_span_s / F of
// wall time), before the replay waits for the
// daemon (flow control) and at the end. Tracks and the interning controls
// stay single samples. The daemon re-sequences the per-radar batches by seq,
// so the computation, and the files, are those of the single-plot replay.
// batch = 0 publishes one Plot per sample on ssr/plots/<radar> and records
// tracker/corrected_plots, as before (and as a simple client does).
//
// Flow control: the replay keeps at most `window` samples ahead of the seq
// the daemon reports as processed (ServiceStatus every 50 ms, and every 2048
// seqs it processes: reorder_capacity / 8), so even at
// speed 0 the daemon's input queue never overflows.
//
// No Fast DDS header here: apps/replay_dds.cpp needs none.
#pragma once

#include "ssrbias/io/adsb_csv.hpp"
#include "ssrbias/io/config.hpp"
#include "ssrbias/io/csv_reader.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace ssrbias::dds {

struct ReplayDdsOptions {
  io::ServiceConfig config;
  std::string plots;      ///< required unless `asterix`
  std::string tracks;     ///< "" = none
  /// An ASTERIX recording instead of plots/tracks (io::AsterixFeed): its
  /// CAT048 plots and CAT062 tracks are published in recording order, as the
  /// offline --asterix run processes them. SIM/TST reports, which offline
  /// keeps out of the pipeline, are not published (the corrected file shows
  /// them as measured, as offline).
  std::string asterix;
  /// ADS-B reports (io::AdsbCsvReader) published on dds.adsb_topic, geodetic,
  /// numbered in the same sequence: before each plot, the reports up to its
  /// time + AdsbOptions::max_gap_s (the offline run's read-ahead), the rest
  /// after the last plot. With `asterix`, its CAT021 records are published
  /// instead, in recording order.
  std::string adsb;
  /// lat_deg,lon_deg ADS-B files → plane (the reader checks them with it), and
  /// x_m,y_m files → geodetic for the wire: the plane of system.origin
  /// (apps/plane_projection.hpp). Empty: such files cannot be published.
  io::GeodeticToPlane geodetic_to_plane;
  std::function<bool(const Vec2& p, double* lat_deg, double* lon_deg)> plane_to_geodetic;
  std::string summary;    ///< outputs, "" = not written; any of them turns recording on
  std::string estimates;
  std::string corrected;
  /// F× real time in data time; 0 = as fast as the daemon takes it.
  double speed = 1.0;
  /// Plots per PlotBatch (1..256); 0 = one Plot sample per plot (the
  /// single-plot topics in and out).
  int batch = 256;
  /// Data-time span of a batch: it is written once the next sample is more
  /// than this past its first plot (seconds of data time, >= 0). Negative =
  /// the default: 0.5 s (a scan sector) when paced (speed > 0); none at
  /// speed 0, where no real time is emulated and the batches close when
  /// full, at a flow-control wait and at the end.
  double batch_span_s = -1.0;
  /// Samples in flight beyond the daemon's processed seq.
  std::uint64_t window = 8192;
  double match_timeout_s = 15.0;   ///< waiting for ssrbiasd's endpoints
  double settle_s = 0.5;           ///< after matching, for the daemon's side of discovery
  double finish_timeout_s = 60.0;  ///< END_OF_STREAM → all outputs received
  io::IssueCallback on_issue;      ///< bad input lines (as offline)
};

struct ReplayDdsResult {
  std::uint32_t stream = 0;
  std::uint64_t plots_published = 0;
  std::uint64_t tracks_published = 0;
  std::uint64_t adsb_published = 0;
  std::uint64_t adsb_not_published = 0;     ///< a plane-only report without plane_to_geodetic
  std::uint64_t plots_not_published = 0;
  std::uint64_t batches_published = 0;      ///< PlotBatch samples (batch > 0)    ///< --asterix: SIM/TST reports (offline keeps them out too)
  bool recorded = false;                    ///< outputs were recorded
  bool complete = false;                    ///< every expected output arrived
  std::int64_t corrected_received = 0;      ///< distinct seqs
  std::int64_t corrected_duplicates = 0;    ///< a seq received more than once
  std::int64_t corrected_expected = 0;      ///< the daemon's stream_plots_out
  std::int64_t blocks_expected = 0;
  std::int64_t estimates_received = 0;      ///< BiasEstimate samples of this stream's blocks
  std::int64_t estimates_missing = 0;
  std::int64_t daemon_gaps = 0;             ///< seqs the daemon never received
  std::int64_t daemon_dropped = 0;          ///< daemon input-queue drops (all time)
  io::ReadStats plot_file;
  io::ReadStats track_file;
  double publish_seconds = 0.0;
  /// First sample published → every output recorded (the whole loop; with
  /// outputs recorded, else 0).
  double loop_seconds = 0.0;
  double wall_seconds = 0.0;
};

/// No ssrbiasd answered on the configured domain within match_timeout_s, or
/// it stopped answering (a run-time failure, not bad input).
class NoDaemonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs the replay. Throws io::IoError (files), io::ConfigError, DdsError
/// (entities), NoDaemonError. `stop` (may be null) interrupts it: then
/// result.complete is false.
ReplayDdsResult RunReplayOverDds(const ReplayDdsOptions& options, const std::atomic<bool>* stop);

}  // namespace ssrbias::dds
