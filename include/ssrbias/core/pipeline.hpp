// The whole per-plot pipeline of ssrbias (docs/design.md "Data flow"): a thin facade
// over the stages, each a class with its own state in its own file:
//
//   plot ─▶ PlotIntake (plot_intake.hpp: validation, counted rejections)
//        ─▶ AircraftTable (aircraft_table.hpp: Mode C fallback, kinematics)
//        ─▶ Corrector (corrector.hpp: the applying half — reads the
//           CorrectionTable and the TransponderDelays) ─▶ corrected plot
//        ─▶ FixedTransponderStage (fixed_transponder_stage.hpp) or
//           BlockBank (block_bank.hpp: PairFilterBank for schemes 1–3 and
//           scheme 4 coupling pair, NetworkFilterBank for scheme 4 coupling
//           network — the estimating half)
//   every T s of data time (BlockClock, block_clock.hpp):
//           BlockBank::Fire ─▶ Publication (publication.hpp: fusion,
//           observability and staleness guards) ─▶ the next CorrectionTable
//           ─▶ BlockReport, queued for TakeReports().
//
// A block's results leave the core as values: the caller publishes and
// checkpoints after Process returns, so the correction of a plot never waits
// for them. One Pipeline instance is owned by one thread. No exceptions on the
// per-plot path; the constructor throws std::invalid_argument on invalid options.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/reports.hpp"
#include "ssrbias/core/types.hpp"

#include <array>
#include <string>
#include <memory>
#include <vector>

namespace ssrbias {

class AdsbStage;

// struct Counters: core/counters.hpp (the counter table); PairReport,
// RadarReport, BlockReport, RadarHealth: core/reports.hpp.

/// What a restart must not lose (docs/design.md `state.checkpoint`): the whole state
/// the pipeline carries from one block to the next, taken at a block
/// boundary — the joint filter's biases with their full covariance (every
/// cross-radar block), each aircraft's delay state with its coupling to the
/// radar biases, the pair filters' 6×6 states, the §7 transponder EKFs, the
/// aircraft kinematics and the clocks (`state`, one section per stage, in
/// the registry's aircraft numbering `aircraft`). A restart from it at the
/// boundary continues exactly as the uninterrupted run. The published
/// estimates (`radars`, `transponders`) are there too, readable and for a
/// checkpoint without `state` (an older version, or a configuration the
/// state does not fit): that one is resumed conservatively (see Resume).
struct PipelineCheckpoint {
  std::int64_t blocks = 0;  ///< blocks fired before the checkpoint
  TimeS data_time = 0.0;    ///< data time of the last block
  struct Radar {
    std::string id;
    RadarEstimate estimate;
  };
  std::vector<Radar> radars;
  struct Transponder {
    std::string aircraft;
    TransponderEstimate estimate;
  };
  std::vector<Transponder> transponders;
  /// Aircraft identities in registry index order (the numbering of `state`).
  std::vector<std::string> aircraft;
  /// One stage's state (state_stream.hpp): name and numbers.
  struct Section {
    std::string name;
    std::vector<double> values;
  };
  std::vector<Section> state;  ///< empty: estimates only
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineOptions& options);
  /// With another plane projection (e.g. WGS-84 from the geo layer); the
  /// default is the paper's flat projection from the radars' x_m, y_m.
  Pipeline(const PipelineOptions& options, std::shared_ptr<const PlaneProjection> projection);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Process one plot: may first fire the blocks that its time closes (their
  /// reports are queued, see TakeReports); then corrects it (written to *out
  /// when accepted) and feeds the estimators. Returns Reject::kNone when
  /// accepted, otherwise the reason (counted).
  [[nodiscard]] Reject Process(const Plot& plot, CorrectedPlot* out);

  /// Overload (the service sheds estimation, never correction): the plot is
  /// corrected with the current corrections and kept out of estimation — no
  /// stage's state changes and no block fires — with status kShed; a plot
  /// whose values cannot be corrected leaves as measured, as from Process.
  /// Counted in plots_in and plots_shed (or the reject reason).
  [[nodiscard]] Reject Shed(const Plot& plot, CorrectedPlot* out);

  /// Merging a track feed with the plots by time: the tracks with time ≤ this
  /// go in before `plot`. The plot's time when it is on the network's clock;
  /// otherwise the earlier of the network's time and the plot's, so that a
  /// wild time stamp cannot pull the whole track feed in early.
  [[nodiscard]] TimeS TrackHorizon(const Plot& plot) const;

  /// Latest tracker velocity of an aircraft. Returns false (counted) when not finite.
  /// An ADS-B report (adsb.hpp), in data-time order with the plots (a
  /// report may come up to adsb.max_gap_s ahead of the plots it serves).
  /// Matched by Mode S address (Plot::mode_s); with coupling network it
  /// joins the joint filter once the aircraft's avionics are judged good
  /// (adsb_stage.hpp).
  AdsbTracks::Add OnAdsb(const AdsbReport& report);
  /// The ADS-B stage: counters, and the reference beside the filter.
  [[nodiscard]] const AdsbStage& adsb() const;
  /// The ADS-B judge run now (at the end of a run, for the summary).
  void JudgeAdsb();

  bool OnTrack(const TrackState& track);

  /// End of data: fires the block in progress if it holds any data.
  void Finish();

  /// The state to write after a block (see PipelineCheckpoint): the state
  /// as of the last block boundary. The first call turns on keeping that
  /// boundary state (a copy taken when a block fires, on the block path,
  /// never per plot); before the first boundary after it, the state as it
  /// is now (before data: exact; mid-block: without the block's
  /// accumulated information — a restart from it has less information,
  /// never more).
  [[nodiscard]] PipelineCheckpoint Checkpoint() const;
  /// Warm restart, before the first plot. With the full state (`state`) of
  /// the same configuration (radars in the same order, scheme, estimator,
  /// block period, aircraft numbering consistent with the registry): every
  /// stage continues where the checkpoint left it — at a boundary, exactly
  /// the uninterrupted run. Otherwise (no state: an older file; or a state
  /// that does not fit, resumed_note() says why) conservatively from the
  /// published estimates: the corrections apply at once, the filters start
  /// afresh as at a first start (a prior built from per-radar marginals
  /// would drop the correlations and count each live aircraft's delay prior
  /// twice: more certain than the uninterrupted run). False (*error says
  /// why) when called after data or with a malformed checkpoint; the
  /// pipeline is then unchanged.
  bool Resume(const PipelineCheckpoint& checkpoint, std::string* error);
  /// The last Resume restored the full state.
  [[nodiscard]] bool resumed_full_state() const;
  /// Why the last Resume fell back to the estimates (empty otherwise).
  [[nodiscard]] const std::string& resume_note() const;

  /// The reports of the blocks fired since the last call, oldest first
  /// (moved out; empty, without allocating, when none fired).
  [[nodiscard]] std::vector<BlockReport> TakeReports();
  /// Blocks fired and not yet taken.
  [[nodiscard]] bool has_reports() const;

  [[nodiscard]] const PipelineOptions& options() const;
  [[nodiscard]] AircraftRegistry& aircraft();
  [[nodiscard]] const AircraftRegistry& aircraft() const;
  [[nodiscard]] const Counters& counters() const;
  [[nodiscard]] const RadarEstimate& radar_estimate(RadarIndex r) const;
  /// Consistency figure and bias jumps of each radar (config order).
  [[nodiscard]] const std::vector<RadarHealth>& radar_health() const;
  /// Transponder estimate of an aircraft (zero/unknown when never updated).
  [[nodiscard]] TransponderEstimate transponder(AircraftIndex a) const;
  [[nodiscard]] std::int64_t blocks_fired() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ssrbias
