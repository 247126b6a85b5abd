// The per-radar observability guard of a network block (docs/design.md
// "Observability"): a radar's block updates its estimate only with enough
// measurements and a well-conditioned information of its three biases given
// the other radars' and with the delays eliminated, Λ_rr − Σ_slots
// λ_rb λ_rbᵀ / (λ_bb + prior). O(slots · radars per slot); the block-alone
// solve is not needed. The single-transponder rule: a radar whose fixed
// transponders alone leave ΔR and K inseparable passes with K constrained to
// 0 ± fixed_transponder_range_gain_sigma (the publication applies the
// constraint, publication.hpp).
#pragma once

#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class ObservabilityGuard {
 public:
  explicit ObservabilityGuard(const EstimationOptions& e) : e_(e) {}

  /// Each radar's information in the block given the others', delays
  /// eliminated with their priors (slot_prior_info, by slot).
  [[nodiscard]] static std::vector<Mat3> ReducedInformation(const NetworkBlock& b,
                                                            const std::vector<double>& slot_prior_info);
  /// The information with K's prior of the single-transponder rule is well
  /// conditioned.
  [[nodiscard]] bool ObservableWithRangeGainPrior(Mat3 info) const;
  /// A radar with `count` measurements and this reduced information (and
  /// fixed-transponder plots in the block, or not) passes.
  [[nodiscard]] bool Observable(const Mat3& reduced, int count, bool has_fixed_transponder_plots) const;
  /// The guard over a block: updated[r] = 1 for each radar with measurements
  /// that passes. Returns the number of radars with measurements refused.
  int Judge(const NetworkBlock& b, const std::vector<double>& slot_prior_info,
            const std::vector<int>& radar_ft_plots, std::vector<char>* updated) const;

 private:
  const EstimationOptions& e_;
};

}  // namespace ssrbias
