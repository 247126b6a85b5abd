// The per-radar observability guard of a network block (observability_guard.hpp).
#include "ssrbias/core/observability_guard.hpp"

#include "ssrbias/core/fixed_transponder.hpp"

namespace ssrbias {

std::vector<Mat3> ObservabilityGuard::ReducedInformation(const NetworkBlock& b,
                                                         const std::vector<double>& slot_prior_info) {
  const int n = b.radars();
  std::vector<Mat3> reduced(n, Mat3::Zero());
  for (int r = 0; r < n; ++r) reduced[r] = b.Lrr.block<3, 3>(3 * r, 3 * r);
  for (int sidx : b.touched) {
    const NetworkBlock::Slot& sl = b.slots[sidx];
    const double d = sl.lbb + slot_prior_info[sidx];
    if (!(d > 0.0)) continue;
    for (int k = 0; k < sl.lrb.n; ++k) reduced[sl.lrb.radar[k]].noalias() -= sl.lrb.v[k] * sl.lrb.v[k].transpose() / d;
  }
  return reduced;
}

bool ObservabilityGuard::ObservableWithRangeGainPrior(Mat3 info) const {
  const double sk = e_.fixed_transponder_range_gain_sigma;
  info(kRangeGain, kRangeGain) += 1.0 / (sk * sk);
  return ScaledConditionNumber3(info) < e_.max_condition_number;
}

bool ObservabilityGuard::Observable(const Mat3& reduced, int count, bool has_fixed_transponder_plots) const {
  if (count < e_.min_pairs_per_block) return false;
  if (ScaledConditionNumber3(reduced) < e_.max_condition_number) return true;
  return has_fixed_transponder_plots && ObservableWithRangeGainPrior(reduced);
}

int ObservabilityGuard::Judge(const NetworkBlock& b, const std::vector<double>& slot_prior_info,
                              const std::vector<int>& radar_ft_plots, std::vector<char>* updated) const {
  const std::vector<Mat3> reduced = ReducedInformation(b, slot_prior_info);
  int refused = 0;
  for (int r = 0; r < b.radars(); ++r) {
    const int cnt = b.count(r);
    if (cnt == 0) continue;
    if (Observable(reduced[r], cnt, radar_ft_plots[r] > 0)) {
      (*updated)[r] = 1;
    } else {
      ++refused;
    }
  }
  return refused;
}

}  // namespace ssrbias
