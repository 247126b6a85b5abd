// The publication stage (publication.hpp).
#include "ssrbias/core/publication.hpp"

#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/pipeline.hpp"

namespace ssrbias {

void Publication::PublishRadar(RadarIndex r, Candidate c, const Candidate& ftc, bool updated, const BlockTally& tally,
                               std::int64_t ft_plots, bool finishing, std::vector<RadarReport>* reports) {
  const auto& e = ctx_.options.estimation;
  RadarEstimate& est = table_.estimate[r];
  est.pairs_in_block = tally.radar_samples[r];
  RadarReport& rr = (*reports)[r];
  rr.samples = tally.radar_samples[r];
  rr.fixed_transponder_plots = tally.radar_ft_plots[r];
  // The traffic (or network) estimate, fused with the distributed
  // fixed-transponder estimate.
  if (ftc.have) {
    if (c.have) {
      Candidate f;
      f.have = FuseIndependent(c.x, c.P, ftc.x, ftc.P, &f.x, &f.P);
      f.info = c.info + ftc.info;
      if (f.have) c = f;
    } else {
      c = ftc;
    }
  }
  bool publish = false;
  bool constrained = false;
  // First publication only in a block that passed the radar's guard.
  if (c.have && (table_.estimated[r] || updated)) {
    if (ScaledConditionNumber3(c.info) < e.max_condition_number && ctx_.WithinPrior(c.P)) {
      publish = true;
    } else if (ft_plots >= e.min_pairs_per_block) {
      // Single-transponder rule: ΔR and K not separable, K constrained.
      Mat3 ic = c.info;
      const double sk = e.fixed_transponder_range_gain_sigma;
      ic(kRangeGain, kRangeGain) += 1.0 / (sk * sk);
      if (ScaledConditionNumber3(ic) < e.max_condition_number) {
        ConstrainRangeGain(sk, &c.x, &c.P);
        publish = constrained = ctx_.WithinPrior(c.P);
      }
    }
  }
  if (publish) {
    table_.bias[r] = RadarBias::FromVec(c.x);
    est.bias = table_.bias[r];
    est.covariance = c.P;
    table_.estimated[r] = 1;
    constrained_[r] = constrained;
  }
  rr.range_gain_constrained = table_.estimated[r] && constrained_[r];
  if (!table_.estimated[r]) {
    est.status = EstimateStatus::kNoEstimate;
  } else if (updated) {
    est.status = EstimateStatus::kValid;
    est.blocks_without_data = 0;
  } else if (finishing && est.status == EstimateStatus::kValid) {
    // The partial block at the end of the data is short by construction:
    // too few pairs there is no sign of an outage, so a valid radar stays valid.
  } else {
    est.blocks_without_data++;
    est.status = est.blocks_without_data >= e.stale_after_blocks ? EstimateStatus::kStale
                                                                 : EstimateStatus::kUnobservable;
  }
}

void Publication::Restore(RadarIndex r, const RadarEstimate& e) {
  table_.bias[r] = e.bias;
  table_.estimate[r] = e;
  table_.estimate[r].pairs_in_block = 0;
  table_.estimated[r] = 1;
}

}  // namespace ssrbias
