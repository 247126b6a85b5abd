// Block estimators of one radar pair (paper §4): each estimates the increment
// δr of the pair's six biases over the current totals (differential
// estimation, end of §4.3), with per-aircraft delays as nuisance parameters
// (prior N(0, σ_b²)).
//   LSE  eq. (27): unweighted; covariance by the sandwich (HᵀH)⁻¹HᵀRH(HᵀH)⁻¹.
//   MSE  eq. (34): weighted by Rⱼ⁻¹ (eq. 31 + extrapolation error).
//   EKF  eqs. (35)–(39): recursive, one measurement pair at a time, optional
//        plant noise; equals MSE when the plant noise is zero (same prior).
#pragma once

#include "ssrbias/core/block_accumulator.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace ssrbias {

/// A block's estimate, and what it contributes to the pair's time filter.
struct BlockEstimate {
  bool observable = false;
  const char* reason = "no data";  ///< why not observable
  int pairs = 0;
  double condition = 0.0;   ///< scaled condition number of the block information
  Vec6 delta = Vec6::Zero();  ///< block estimate of δr
  Mat6 cov = Mat6::Zero();    ///< its covariance
  /// true: the time filter takes the block's full arrow information (MSE and
  /// EKF: delays carried across blocks); false: the r-only pseudo-measurement
  /// below (LSE: its covariance is a sandwich, not an information).
  bool use_arrow = false;
  Mat6 info = Mat6::Zero();     ///< pseudo-measurement information (data only)
  Vec6 info_vec = Vec6::Zero();  ///< info · δ
};

/// Prior information matrix of the six biases from the options' prior σ.
Mat6 PairPriorInformation(const EstimationOptions& o);
/// Per-measurement plant noise of the EKF (diagonal, internal units).
Vec6 EkfPlantNoise(const EstimationOptions& o);

/// The cold starts' stop rule (Gauss–Newton over a first block, in the pair
/// and the network banks): the step is negligible against the block's own σ.
template <class Step, class Cov>
[[nodiscard]] bool NegligibleStep(const Step& step, const Cov& cov) {
  bool small = true;
  for (Eigen::Index k = 0; k < step.size(); ++k)
    small = small && std::abs(step[k]) < 1e-9 * std::sqrt(cov(k, k)) + 1e-15;
  return small;
}

/// MSE, eq. (34), with delay nuisance (Schur complement over the slots).
/// prior_rr: information of a prior on δr (zero matrix for the pure eq. 34).
BlockEstimate SolveMse(const BlockAccumulator& acc, const Mat6& prior_rr, double slot_prior_info,
                       const EstimationOptions& o);
/// LSE, eq. (27), sums scaled by the mean noise power so the delay prior has
/// a meaning; covariance from the sandwich.
BlockEstimate SolveLse(const BlockAccumulator& acc, double slot_prior_info,
                       const EstimationOptions& o);

/// EKF eqs (35)–(39) over the block's measurement pairs, state
/// [δr (6); δb of each aircraft slot met in the block].
class SequentialEkf {
 public:
  /// P0r: prior covariance of δr; sigma_b2: prior variance of each delay;
  /// plant: per-measurement plant-noise variances (eq. 35).
  void Reset(const Mat6& P0r, double sigma_b2, const Vec6& plant);
  void EnsureSlots(std::size_t n);
  void Add(const PairSample& s);
  /// The block estimate; also fills arrow() with the block's data
  /// information over [δr; δb] (posterior information minus the prior's,
  /// exact without plant noise), so the time filter carries the delays
  /// across blocks exactly as with MSE.
  [[nodiscard]] BlockEstimate Result(const EstimationOptions& o);
  [[nodiscard]] const ArrowInfo& arrow() const { return arrow_; }
  [[nodiscard]] int count() const { return count_; }

 private:
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  int n_ = 6;
  std::vector<int> index_of_slot_;
  std::vector<int> slots_in_state_;
  Mat6 P0r_ = Mat6::Identity();
  double sigma_b2_ = 900.0;
  Vec6 plant_ = Vec6::Zero();
  int count_ = 0;
  ArrowInfo arrow_;
};

/// Observability guard shared by the estimators: enough pairs and a
/// well-conditioned (scaled) information matrix.
void CheckObservability(const Mat6& S, int pairs, const EstimationOptions& o, BlockEstimate* e);

}  // namespace ssrbias
