// One plot group of an aircraft (network_filter.hpp): at most one plot per
// radar, all extrapolated to the time t₀ of the first one with the track
// velocity; its information about the biases of the member radars and the
// aircraft's delay, with the unknown position eliminated, in closed form.
//
// Reference ("the paper"): A. Soto Jaramillo et al., "On-line Bias Estimation
// of Secondary Radar Networks for ATC", §4 eqs (5)–(8), (29)–(34), (44). With
// two members the group is the paper's measurement pair and its information
// is that of eqs (7)–(8) weighted as eq. (34).
//
// Model of member k, corrected at the current estimate (measurement_model.hpp)
// and extrapolated to t₀:  y_k = g_k + v_k·(t₀ − t_k) ≈ x + A_k θ + n_k,
//   A_k θ = J_k δr_k + j_k δb,  Cov(n_k) = R_k (eq. 31) + q_k·I  (extrapolation),
// x the unknown position at t₀. Generalised least squares (eq. 29) with x
// eliminated, W_k = Cov(n_k)⁻¹, B = Σ W_k A_k, U = (Σ W_k)⁻¹:
//   F = Σ A_kᵀ W_k A_k − Bᵀ U B,   e = Σ A_kᵀ W_k y_k − Bᵀ U Σ W_k y_k.
// Flush() adds F(n) − F(c), e(n) − e(c) — the information of members c..n−1
// given members 0..c−1 (the chain rule: the innovations of those members
// against the fusion of the earlier ones) — so a group can straddle blocks,
// and every plot's information is counted once. O(1) per plot, O(n²) per flush.
//
// A reference member (AddReference: an ADS-B position at t₀) is a member with
// no biases and no delay, A_k = 0, its own noise: it takes part in the fusion
// (x is then no longer free, and the radars' information becomes absolute)
// and contributes nothing of its own to the bias blocks. It is counted like a
// plot (chain rule): added after members already flushed, it adds exactly its
// information given theirs. A group of one plot and a reference says what a
// radar with no partner learns from ADS-B.
// Time-stamp bias (estimation.time_bias): member k's plot, stamped t_k + Δt_k,
// shows the aircraft where it was at t_k − Δt_k ≈ p(t_k) − v·Δt_k; with the
// member extrapolated from its corrected time t_k − Δt̂_k (the caller's
// shift), y_k ≈ x − v·δΔt_k: A_k gains the column j_t = −v (v the velocity the
// member is extrapolated with; SetTimeColumn). The block then needs time
// columns (NetworkBlock::time_offset() > 0); without them (or with every
// j_t zero, the default) Flush is the 3-term code alone.
#pragma once

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/types.hpp"

#include <array>

namespace ssrbias {

/// A new plot against the group so far (for the χ² gate and the transponder
/// filter): z = y − x̂ ≈ Σ H_k δr + h δb + ε, Cov(ε) = R (noise only).
struct GroupPrediction {
  Vec2 z = Vec2::Zero();
  Vec2 h = Vec2::Zero();
  Mat2 R = Mat2::Zero();
};

class PlotGroup {
 public:
  void Clear() {
    m_ = 0;
    has_time_ = false;
  }
  /// Adds a member: L linearised at the current estimate, shift = v·(t₀ − t),
  /// q the extrapolation variance to t₀ (per axis). For the gate (Gate):
  /// the radar's bias covariance P and the filter's offset d = x̂ − lin.
  void Add(RadarIndex radar, const Linearised& L, const Vec2& shift, double q, const Mat3& P = Mat3::Zero(),
           const Vec3& d = Vec3::Zero());
  /// A reference position y at t₀ with per-axis variance var (ADS-B):
  /// a member without biases (kReferenceMember as its radar).
  void AddReference(const Vec2& y, double var);
  /// The reference against the fusion of the members (for its gate: Gate
  /// with J = 0, P = 0, d = 0).
  [[nodiscard]] GroupPrediction PredictReference(const Vec2& y, double var) const;
  /// A plot of a radar not in the group against the fusion of the members.
  [[nodiscard]] GroupPrediction Predict(const Linearised& L, const Vec2& shift, double q) const;
  /// χ² statistic of that prediction against the filter: the new radar's
  /// (P, d) and the members' (given to Add), each radar's marginal only (the
  /// cross-covariances between radars are left out: O(1) per plot), the
  /// delay's variance. +inf when the covariance is not positive definite.
  [[nodiscard]] double Gate(const GroupPrediction& p, const Mat23& J, const Mat3& P, const Vec3& d,
                            double delay_var) const;
  /// Adds F(n) − F(counted), e(n) − e(counted) to the block, the delay in
  /// `slot` (-1: no delay column). counted ≤ size().
  void Flush(int counted, int slot, NetworkBlock* block) const;

  [[nodiscard]] int size() const { return m_; }
  /// Radar index of a reference member.
  static constexpr RadarIndex kReferenceMember = -1;
  [[nodiscard]] bool HasReference() const { return Has(kReferenceMember); }
  [[nodiscard]] const Vec2& time_column(int k) const { return jt_[k]; }
  [[nodiscard]] RadarIndex radar(int k) const { return radar_[k]; }
  [[nodiscard]] bool Has(RadarIndex r) const {
    for (int k = 0; k < m_; ++k)
      if (radar_[k] == r) return true;
    return false;
  }
  /// Member k's time-bias column j_t = −v (time_bias on; zero otherwise).
  void SetTimeColumn(int k, const Vec2& jt) {
    jt_[k] = jt;
    has_time_ = true;
  }
  /// The fused position x̂ of all members at t₀ (m ≥ 1).
  [[nodiscard]] Vec2 Position() const { return U_ * Wy_; }
  /// Every radar member's derivatives (J, j, and its radar noise, R ↦ T R Tᵀ,
  /// the extrapolation's q·I as it was) moved to the point x at t₀ (MoveOf:
  /// where the Jacobians are taken),
  /// from where they are (the member's own position when added); the
  /// fusion follows. The gate's sums (P, d of each member) stay as added.
  void MoveDerivativesTo(const Vec2& x);
  /// ∂x̂/∂δr_k of the fusion of all members (2×3).
  [[nodiscard]] Mat23 Sensitivity(int k) const { return U_ * (W_[k] * J_[k]); }
  [[nodiscard]] const Mat23& J(int k) const { return J_[k]; }

 private:
  /// The fusion of the first c members, U_c = (Σ W_k)⁻¹, Σ W_k y_k and
  /// Σ W_k j_k (zero for c < 2: F(0) = F(1) = 0).
  struct Fusion {
    Mat2 U = Mat2::Zero();
    Vec2 Wy = Vec2::Zero();
    Vec2 Wjb = Vec2::Zero();
  };
  /// The steps of Flush.
  [[nodiscard]] bool Degenerate() const;
  [[nodiscard]] Fusion FusionOfFirst(int c) const;
  void FlushDelay(int c, const Fusion& fc, NetworkBlock::Slot* sl) const;
  void FlushTime(int c, const Fusion& fc, NetworkBlock::Slot* sl, NetworkBlock* block) const;
  void CountInnovations(int c, NetworkBlock* block) const;
  int m_ = 0;
  std::array<RadarIndex, kMaxGroupRadars> radar_{};
  std::array<Mat23, kMaxGroupRadars> J_{};
  std::array<Vec2, kMaxGroupRadars> jb_{};
  std::array<Vec2, kMaxGroupRadars> y_{};
  std::array<Mat2, kMaxGroupRadars> W_{};
  std::array<Vec2, kMaxGroupRadars> jt_{};
  std::array<Vec2, kMaxGroupRadars> at_{};  ///< where J_, jb_, W_ are taken, at t₀
  std::array<double, kMaxGroupRadars> q_{};  ///< the extrapolation variance in W_
  bool has_time_ = false;
  Mat2 Wsum_ = Mat2::Zero();  ///< Σ W_k
  Mat2 U_ = Mat2::Zero();     ///< (Σ W_k)⁻¹: covariance of the fused position
  Vec2 Wy_ = Vec2::Zero();    ///< Σ W_k y_k
  Vec2 Wjb_ = Vec2::Zero();   ///< Σ W_k j_k
  Mat2 M_ = Mat2::Zero();     ///< Σ (W_k J_k) P_k (W_k J_k)ᵀ   (gate)
  Vec2 Wjd_ = Vec2::Zero();   ///< Σ W_k J_k d_k                (gate)
};

}  // namespace ssrbias
