// Time filter of one radar pair across blocks: the coupled six-state filter
// of the paper's scheme 4 (§6, Fig. 5), in information form, extended with
// one transponder-delay state per aircraft (docs/design.md: delays as nuisance
// parameters, prior N(0, σ_b²)). The information keeps the arrow structure
// of the block sums (each measurement touches r and one delay), so the
// filter is exact for constant biases at O(aircraft) per block:
//   prediction  Λ_rr ← Λ_rr − S + (S⁻¹ + Q)⁻¹           (random-walk drift)
//   update      Λ ← Λ + Λ_k,  x ← x + Λ⁻¹ (η_k − Λ_k (x − x_lin))
// The prediction adds Q to the marginal of r and keeps each delay's
// conditional on r (exact when Q = 0; see docs/design.md note in README).
// An aircraft no longer seen is marginalised out exactly (Λ_rr −= λλᵀ/d).
#pragma once

#include "ssrbias/core/block_accumulator.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

class PairFilter {
 public:
  PairFilter(RadarIndex i, RadarIndex j, const Mat6& prior_information, double slot_prior_information);

  [[nodiscard]] RadarIndex radar_i() const { return i_; }
  [[nodiscard]] RadarIndex radar_j() const { return j_; }

  /// A new aircraft slot, delay prior N(0, σ_b²). Returns the slot index.
  int AddSlot(AircraftIndex aircraft);
  /// Marginalises a slot out (exact) and frees it.
  void RemoveSlot(int slot);
  [[nodiscard]] std::size_t slot_capacity() const { return slots_.size(); }
  [[nodiscard]] AircraftIndex slot_aircraft(int slot) const { return slots_[slot].aircraft; }

  /// Random-walk process noise: adds q_per_s·dt to the marginal covariance of r.
  void Predict(const Vec6& q_per_s, double dt);
  /// Update with a block's arrow information, linearised at r = lin_r and the
  /// slots' current delays.
  void UpdateArrow(const ArrowInfo& block, const Vec6& lin_r);
  /// Update with an r-only pseudo-measurement (LSE/EKF block estimates):
  /// info, info_vec = info·δ̂ with δ̂ relative to lin_r.
  void UpdatePseudo(const Mat6& info, const Vec6& info_vec, const Vec6& lin_r);

  [[nodiscard]] const Vec6& x() const { return x_; }
  /// Marginal covariance of the six radar biases (delays marginalised).
  [[nodiscard]] const Mat6& P() const { return P_; }
  [[nodiscard]] double slot_bias(int slot) const { return slots_[slot].b; }
  /// Marginal σ² of a delay, radar-bias uncertainty included.
  [[nodiscard]] double slot_variance(int slot) const;
  [[nodiscard]] bool initialised() const { return updates_ > 0; }
  [[nodiscard]] int updates() const { return updates_; }

  /// Direct state access for checkpoints (restores what Save wrote).
  struct Slot {
    AircraftIndex aircraft = kNoAircraft;
    double b = 0.0;
    Vec6 lrb = Vec6::Zero();
    double lbb = 0.0;
    bool used = false;
  };
  [[nodiscard]] const Mat6& information_rr() const { return Lrr_; }
  [[nodiscard]] const std::vector<Slot>& slots() const { return slots_; }
  void Restore(const Vec6& x, const Mat6& Lrr, std::vector<Slot> slots, int updates);
  /// Checkpoint (state_stream.hpp): x, Λ_rr, S and P as they are, every slot
  /// (aircraft, delay, coupling) and the free list in its order, so that a
  /// restart continues bit for bit. Load: false (unchanged) when it does not fit.
  void Save(StateOut* out) const;
  bool Load(StateIn* in, AircraftIndex n_aircraft);

 private:
  /// x ← x + Λ⁻¹ν with ν_b given for the slots in touched (zero elsewhere).
  void Solve(const Vec6& nu_r, const std::vector<int>& touched);
  void Refresh();  ///< recomputes S and P from the information

  RadarIndex i_, j_;
  double slot_prior_;
  Vec6 x_ = Vec6::Zero();
  Mat6 Lrr_;
  Mat6 S_;  ///< Schur complement (marginal information of r)
  Mat6 P_;  ///< S⁻¹
  std::vector<Slot> slots_;
  std::vector<int> free_;
  std::vector<double> nu_b_;  ///< scratch: ν of each slot during an update
  int updates_ = 0;
};

}  // namespace ssrbias
