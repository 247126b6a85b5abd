// The publication stage (publication.hpp).
#include "ssrbias/core/publication.hpp"

#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/observability_guard.hpp"
#include "ssrbias/core/reports.hpp"
#include "ssrbias/core/state_stream.hpp"

namespace ssrbias {

void Publication::PublishRadar(RadarIndex r, Candidate c, const Candidate& ftc, bool updated, const BlockTally& tally,
                               std::int64_t ft_plots, bool finishing, std::vector<RadarReport>* reports) {
  const auto& e = ctx_.options.estimation;
  RadarEstimate& est = table_.estimate[r];
  est.pairs_in_block = tally.radar_samples[r];
  RadarReport& rr = (*reports)[r];
  rr.samples = tally.radar_samples[r];
  rr.fixed_transponder_plots = tally.radar_ft_plots[r];
  // Time-stamp bias (network filter, time_bias on): always the joint
  // filter's, published with the radar's biases.
  if (c.has_time && c.have) {
    est.has_time_bias = true;
    est.time_bias_s = c.time_bias_s;
    est.time_bias_var = c.time_var;
    est.relative_time_bias_var = c.time_rel_var;
    est.common_time_bias_var = c.time_common_var;
  }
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
      if (ObservabilityGuard(e).ObservableWithRangeGainPrior(c.info)) {
        ConstrainRangeGain(e.fixed_transponder_range_gain_sigma, &c.x, &c.P);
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

void Publication::Save(StateOut* out) const {
  out->PutInt(ctx_.n_radars);
  for (int r = 0; r < ctx_.n_radars; ++r) {
    const RadarEstimate& e = table_.estimate[r];
    out->PutMatrix(table_.bias[r].vec());
    out->PutMatrix(e.bias.vec());
    out->PutMatrix(e.covariance);
    out->PutInt(static_cast<int>(e.status));
    out->PutInt(e.pairs_in_block);
    out->PutInt(e.blocks_without_data);
    out->PutInt(table_.estimated[r]);
    out->PutInt(constrained_[r]);
  }
}

bool Publication::Load(StateIn* in) {
  if (in->GetInt(0, 1 << 20) != ctx_.n_radars) return false;
  CorrectionTable t(ctx_.n_radars);
  std::vector<char> constrained(ctx_.n_radars, 0);
  for (int r = 0; r < ctx_.n_radars; ++r) {
    RadarEstimate& e = t.estimate[r];
    Vec3 b, eb;
    in->GetFinite(b);
    in->GetFinite(eb);
    in->GetFinite(e.covariance);
    t.bias[r] = RadarBias::FromVec(b);
    e.bias = RadarBias::FromVec(eb);
    e.status = static_cast<EstimateStatus>(in->GetInt(0, static_cast<int>(EstimateStatus::kStale)));
    e.pairs_in_block = static_cast<int>(in->GetInt(0, 1ll << 31));
    e.blocks_without_data = static_cast<int>(in->GetInt(0, 1ll << 31));
    t.estimated[r] = static_cast<char>(in->GetBool());
    constrained[r] = static_cast<char>(in->GetBool());
  }
  if (!in->ok()) return false;
  table_ = std::move(t);
  constrained_ = std::move(constrained);
  return true;
}

}  // namespace ssrbias
