// Block accumulator of one radar pair, in information form (paper §4.1–4.2):
//   Σ Hⱼᵀ Rⱼ⁻¹ Hⱼ and Σ Hⱼᵀ Rⱼ⁻¹ xⱼ  (eq. 34)     — MSE
//   Σ Hⱼᵀ Hⱼ, Σ Hⱼᵀ xⱼ (eq. 27) and Σ Hⱼᵀ Rⱼ Hⱼ   — LSE and its covariance
// over the pair's six biases r = (ΔR_i, K_i, Δθ_i, ΔR_j, K_j, Δθ_j), plus one
// transponder-delay nuisance column per aircraft (docs/design.md: delays as nuisance
// parameters). The sums have an "arrow" structure — each measurement pair
// touches r and one delay — so they are kept as a dense 6×6 block and, per
// aircraft slot, a 6-vector and two scalars. Memory is O(1) per pair plus
// O(1) per aircraft slot; no plot is stored.
#pragma once

#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

/// One measurement pair, linearised (eqs 7–8, 22–23, 44):
///   z = g_j − g_i ≈ H δr + h δb + ε,   Cov(ε) = R.
struct PairSample {
  Vec2 z;
  Mat26 H;   ///< [−J_i  J_j]
  Vec2 h;    ///< u_j − u_i  (transponder column, eq. 44)
  Mat2 R;    ///< eq. (31) + extrapolation error of the velocity
  int slot = -1;  ///< aircraft slot in the pair filter (-1: none)
};

/// Information of one aircraft slot (the arrow's column for its delay).
struct SlotInfo {
  Vec6 lrb = Vec6::Zero();  ///< Σ Hᵀ W h
  double lbb = 0.0;         ///< Σ hᵀ W h
  double eb = 0.0;          ///< Σ hᵀ W z
  void Clear() { lrb.setZero(); lbb = 0.0; eb = 0.0; }
};

/// Arrow-structured information (weighted or unweighted).
struct ArrowInfo {
  Mat6 Lrr = Mat6::Zero();  ///< Σ Hᵀ W H
  Vec6 er = Vec6::Zero();   ///< Σ Hᵀ W z
  std::vector<SlotInfo> slots;
  std::vector<int> touched;  ///< slots with data, in first-touch order
  std::vector<char> is_touched;

  void EnsureSlots(std::size_t n);
  void Clear();
  /// Adds one sample with weight W (2×2, symmetric).
  void Add(const PairSample& s, const Mat2& W);
};

class BlockAccumulator {
 public:
  enum class Mode { kWeighted, kUnweighted };
  explicit BlockAccumulator(Mode mode = Mode::kWeighted) : mode_(mode) {}

  void Add(const PairSample& s);
  void Clear();
  void EnsureSlots(std::size_t n);

  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] int count() const { return count_; }
  /// Weighted (MSE): W = R⁻¹. Unweighted (LSE): W = I.
  [[nodiscard]] const ArrowInfo& info() const { return info_; }
  /// LSE only: Σ Hᵀ R H in the same arrow layout (the "sandwich" meat).
  [[nodiscard]] const ArrowInfo& meat() const { return meat_; }
  /// Σ tr(Rⱼ)/2: LSE scales its unweighted sums by the mean noise power.
  [[nodiscard]] double sum_half_trace_R() const { return sum_half_trace_R_; }

 private:
  Mode mode_;
  ArrowInfo info_;
  ArrowInfo meat_;
  int count_ = 0;
  double sum_half_trace_R_ = 0.0;
};

}  // namespace ssrbias
