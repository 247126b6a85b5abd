// The publication stage: at the end of a block, each radar's candidate
// estimate (from the block bank, fused with the distributed fixed-transponder
// estimate) becomes the published estimate and the next block's correction
// (paper §3, §6: the estimates of block k correct the plots of block k+1),
// behind two guards:
//  - observability: the first publication only in a block that passed the
//    radar's guard, the information well conditioned and every σ below the
//    configured (weak) prior; with fixed transponders but no separable ΔR/K,
//    K constrained to 0 ± fixed_transponder_range_gain_sigma;
//  - staleness: a radar without data for stale_after_blocks blocks keeps its
//    estimate, marked stale (outage).
#pragma once

#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/correction_table.hpp"
#include "ssrbias/core/pipeline_context.hpp"

#include <vector>

namespace ssrbias {

struct RadarReport;

class Publication {
 public:
  explicit Publication(const PipelineContext& ctx) : ctx_(ctx), table_(ctx.n_radars), constrained_(ctx.n_radars, 0) {}

  /// The table the correction path and the estimators read.
  [[nodiscard]] const CorrectionTable& table() const { return table_; }

  /// Publish one block. `finishing`: the partial block at the end of the data
  /// (too few pairs there is no sign of an outage). `ft_plots[r]`: fixed-
  /// transponder plots radar r has seen since the start.
  template <class FtPlots>
  void Publish(const std::vector<Candidate>& cand, const std::vector<Candidate>& ft_cand,
               const std::vector<char>& updated, const BlockTally& tally, FtPlots&& ft_plots, bool finishing,
               std::vector<RadarReport>* reports) {
    for (int r = 0; r < ctx_.n_radars; ++r) PublishRadar(r, cand[r], ft_cand[r], updated[r], tally, ft_plots(r), finishing, reports);
  }

  /// Warm restart: radar r publishes `e` at once (the corrections apply).
  void Restore(RadarIndex r, const RadarEstimate& e);
  /// Checkpoint (state_stream.hpp): the table as published and the guards'
  /// state (staleness count, constrained K), every radar.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  void PublishRadar(RadarIndex r, Candidate c, const Candidate& ftc, bool updated, const BlockTally& tally,
                    std::int64_t ft_plots, bool finishing, std::vector<RadarReport>* reports);

  const PipelineContext& ctx_;
  CorrectionTable table_;
  std::vector<char> constrained_;  ///< the published estimate has K constrained
};

}  // namespace ssrbias
