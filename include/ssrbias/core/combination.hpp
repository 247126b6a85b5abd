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

/// Combines the estimates of one radar from several pairs (schemes 1–3 and
/// scheme 4 with coupling pair; the network coupling needs no combination).
/// The pairs share plots — a plot of radar r serves every pair of r that
/// sees its aircraft — so their errors are correlated with a correlation the
/// pair estimates do not carry. The rules are the conservative ones:
///  - mean:  x = average, P = average of the P (no √n gain claimed);
///  - bayes: information-weighted mean, P = n·(Σ P⁻¹)⁻¹: covariance
///           intersection with equal weights ωᵢ = 1/n, consistent whatever
///           the correlation between the n pair estimates.
/// Measured (README, tools/compare_schemes.sh): with scheme 4 (pair) on four
/// radars the combined σ is conservative (NEES 1.7 for 3), and the combined
/// estimate is 1.1–1.5× the network bound; the joint network filter reaches
/// the bound with NEES 3.0. Schemes 1–3 are over-confident (NEES 5.4) for a
/// reason outside the combination: their block estimates re-use each
/// aircraft's delay prior in every block.
/// Returns false when there is nothing to combine.
bool Combine(const std::vector<Contribution>& in, Combination rule, Vec3* x, Mat3* P);

}  // namespace ssrbias
