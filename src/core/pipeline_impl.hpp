// The pipeline facade's state (pipeline.hpp): the stages in construction
// order, shared by the per-plot and block path (pipeline.cpp) and the
// checkpoint (pipeline_checkpoint.cpp). Internal to the core.
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/aircraft_table.hpp"
#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/block_clock.hpp"
#include "ssrbias/core/corrector.hpp"
#include "ssrbias/core/fixed_transponder_stage.hpp"
#include "ssrbias/core/identity_check.hpp"
#include "ssrbias/core/network_clock.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/plot_intake.hpp"
#include "ssrbias/core/plot_screen.hpp"
#include "ssrbias/core/publication.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/transponder_delays.hpp"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ssrbias {

class StateOut;

struct Pipeline::Impl {
  Impl(const PipelineOptions& o, std::shared_ptr<const PlaneProjection> custom);
  static std::unique_ptr<BlockBank> MakeBank(const BankEnvironment& env);

  // Per plot (pipeline.cpp).
  Reject Process(const Plot& input, CorrectedPlot* out);
  Reject Shed(const Plot& input, CorrectedPlot* out);
  Reject Admit(const Plot& plot, CorrectedPlot* o);
  Plot Linked(const Plot& in);
  bool IdentityConflict(const Plot& plot, CorrectedPlot* o);
  Reject Count(Reject r);
  static PlotStatus StatusOf(Reject r);
  void Correct(const Plot& plot, int ft, CorrectedPlot* o, double* height);
  void CorrectOnly(const Plot& plot, PlotStatus status, CorrectedPlot* o);
  bool Place(const Plot& plot, int ft, CorrectedPlot* o, double* height, double* mode_c_used);
  void NewEpoch();
  void EnsureAircraft(AircraftIndex a);
  bool OnTrack(const TrackState& t);

  // Block path (pipeline.cpp).
  void AdvanceBlocks(TimeS t);
  void FireBlock(TimeS close_time, double dt);
  void Finish();
  [[nodiscard]] double TransponderVariance(AircraftIndex a) const;

  // Checkpoint (pipeline_checkpoint.cpp).
  [[nodiscard]] const char* BankSection() const;
  void PutConfiguration(StateOut* out) const;
  [[nodiscard]] PipelineCheckpoint Capture() const;
  [[nodiscard]] PipelineCheckpoint Checkpoint() const;
  [[nodiscard]] bool have_boundary() const { return !boundary.state.empty(); }
  bool LoadState(const PipelineCheckpoint& cp, std::string* why);
  bool ResumeEstimates(const PipelineCheckpoint& cp, std::string* error);

  // Declaration order is construction order: each stage after what it reads.
  PipelineOptions options;
  FlatProjection flat;
  std::shared_ptr<const PlaneProjection> projection;  ///< null: the flat one
  PipelineContext ctx;
  RadarPairs pairs;
  AircraftRegistry registry;
  Counters counters;
  PlotIntake intake;
  AircraftTable aircraft;
  PlotScreen screen{ctx, aircraft};
  IdentityCheck identity{options.estimation.identity_window_s};
  TransponderDelays transponders;
  Publication publication;
  Corrector corrector;
  BlockTally tally;
  AdsbStage adsb;
  const bool adsb_on = options.adsb.enabled;  ///< the run's switch (AdsbOptions::enabled), never the data
  BankEnvironment env;
  std::unique_ptr<BlockBank> bank;
  FixedTransponderStage fixed;
  NetworkClock clock;
  BlockClock clock_blocks;
  TimeS data_time = -std::numeric_limits<double>::infinity();  ///< latest accepted plot time (segment)
  bool finishing = false;  ///< FireBlock called by Finish() for the partial last block
  std::vector<BlockReport> reports;  ///< fired, not yet taken
  std::vector<RadarHealth> health = std::vector<RadarHealth>(static_cast<std::size_t>(ctx.n_radars));
  mutable bool keep_boundary = false;  ///< Checkpoint() was called: keep the boundary state
  PipelineCheckpoint boundary;         ///< the state at the last block boundary
  bool full_state = false;             ///< the last Resume restored the full state
  std::string resume_note;             ///< why it did not
  CorrectedPlot scratch;             ///< the corrected plot when the caller wants none
};

}  // namespace ssrbias
