// Which radar pairs the network forms (paper §5) and how far apart in time
// two plots of one aircraft may be to be paired: one home for both rules,
// used by the pipeline's block banks and by the Cramér–Rao bounds.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

/// Largest time between two plots of one aircraft that may be paired (or
/// grouped): `estimation.pair_max_gap_s` when set, else the longer of the two
/// radars' scan periods (one scan of each: the most recent plot of the other
/// radar is at most one of its scans old).
double PairMaxGapS(const EstimationOptions& e, const RadarSite& a, const RadarSite& b);

/// One radar pair of the network.
struct RadarPair {
  RadarIndex i = -1, j = -1;        ///< i < j
  bool for_i = true, for_j = true;  ///< the pair estimates radar i / radar j (adjacent selection: only the first)
  double max_gap_s = 0.0;           ///< PairMaxGapS of the two radars
};

/// The pairs formed by `estimation.pairs` (all overlapping, disjoint, or
/// adjacent), with an N×N index; two radars overlap when their coverages
/// (max_range_m) intersect.
class RadarPairs {
 public:
  explicit RadarPairs(const PipelineOptions& options);
  [[nodiscard]] int size() const { return static_cast<int>(pairs_.size()); }
  [[nodiscard]] const RadarPair& operator[](int k) const { return pairs_[k]; }
  /// Index of the pair of radars a and b (either order), -1 when not formed.
  [[nodiscard]] int Index(RadarIndex a, RadarIndex b) const { return index_[a * n_ + b]; }
  [[nodiscard]] const std::vector<RadarPair>& all() const { return pairs_; }

 private:
  int n_ = 0;
  std::vector<RadarPair> pairs_;
  std::vector<int> index_;
};

}  // namespace ssrbias
