// Per-radar combination of pairwise estimates (paper §5, "combinations of
// all the available estimations"): mean or Bayesian (information-weighted).
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

struct Contribution {
  Vec3 x;
  Mat3 P;
};

/// Combines the estimates of one radar from several pairs. The pairs share
/// plots, so their errors are correlated; the rules stay conservative:
///  - mean:  x = average, P = average of the P (no √n gain claimed);
///  - bayes: information-weighted mean; P = (Σ P⁻¹)⁻¹ inflated by the number
///           of contributions n (covariance-intersection style bound with
///           equal weights would be n·(Σ P⁻¹)⁻¹ — we use that), so correlated
///           pair estimates are not counted as independent.
/// Returns false when there is nothing to combine.
bool Combine(const std::vector<Contribution>& in, Combination rule, Vec3* x, Mat3* P);

}  // namespace ssrbias
