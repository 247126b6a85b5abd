// Time-stamp biases in the network filter bank (estimation.time_bias,
// docs/design.md "Time-stamp bias"). A plot stamped t by a radar whose clock
// is Δt late was measured at t − Δt: the members of a plot group are
// extrapolated from their corrected times, so member k moves by
// v_k·(Δt̂_k − Δt̂₀) against member 0; the ADS-B reference (GNSS time, no time
// bias of its own) is taken at member 0's stamp and moved back by −v₀·Δt̂₀.
// Against the reference, member 0's −v·δΔt₀ is seen whole: with ADS-B the
// network-common time bias is observable.
//
// The gate adds the time biases' uncertainty along the track, v vᵀ (σ²_r +
// σ²_r0), with each radar's Δt variance: the configured prior before the
// first block, then that of Δt minus the network mean (the common part
// cancels within a group).
#pragma once

#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class TimeBiasShift {
 public:
  /// Off: no shifts, no gate terms.
  TimeBiasShift() = default;
  /// On, for n radars with the configured prior σ of a Δt.
  TimeBiasShift(int n_radars, double prior_sigma_s);

  /// Member k's shift v_k·(Δt̂_k − Δt̂₀).
  [[nodiscard]] static Vec2 Member(const Vec2& v, double dt_k, double dt_0) { return v * (dt_k - dt_0); }
  /// The ADS-B reference moved from member 0's stamp to its corrected time.
  [[nodiscard]] static Vec2 Reference(const Vec2& v0, double dt_0) { return -v0 * dt_0; }

  /// The gate's covariance R of a plot of radar r joining a group whose first
  /// plot is radar r0's, both extrapolated with v.
  void InflateGate(const Vec2& v, RadarIndex r, RadarIndex r0, Mat2* R) const {
    R->noalias() += v * v.transpose() * (gate_var_[r] + gate_var_[r0]);
  }

  /// Each radar's candidate time bias from the joint filter's means and the
  /// covariance Ptt of the N time biases: the marginal (its σ holds the
  /// prior's network-common part, which no pair observes), the σ of Δt
  /// relative to the network mean (the observable part) and that of the
  /// mean. The network mean is over the radars with an estimate
  /// (estimated[r]; all of them while none has one): a radar that sends no
  /// plots has no time information, and in the mean it would hide what the
  /// others' data (ADS-B: their absolute Δt) say. The gate takes the
  /// relative variances from here on.
  void SetCandidates(const Eigen::Ref<const Eigen::VectorXd>& mean, const Eigen::MatrixXd& Ptt,
                     const std::vector<char>& estimated, std::vector<Candidate>* cand);

  [[nodiscard]] double gate_variance(RadarIndex r) const { return gate_var_[r]; }

 private:
  std::vector<double> gate_var_;
};

}  // namespace ssrbias
