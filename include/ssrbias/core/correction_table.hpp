// The published, read-only table of current corrections (STYLE 9: estimating
// apart from applying). The publication stage writes it at the end of a
// block; the correction path and the estimators' linearisation read it.
// Estimates of block k correct the plots of block k+1 (paper §3, §6).
#pragma once

#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

struct CorrectionTable {
  explicit CorrectionTable(int n_radars) : bias(n_radars), estimate(n_radars), estimated(n_radars, 0) {}

  std::vector<RadarBias> bias;          ///< current correction of each radar (the linearisation point)
  std::vector<RadarEstimate> estimate;  ///< as last published (status, covariance)
  std::vector<char> estimated;          ///< published at least once

  [[nodiscard]] int size() const { return static_cast<int>(bias.size()); }
};

}  // namespace ssrbias
