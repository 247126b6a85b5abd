// Solving the arrow-structured normal equations of a radar pair with
// per-aircraft delay nuisances by Schur complement:
//   [ Λ_rr  Λ_rb ] [δr]   [ν_r]
//   [ Λ_br  D    ] [δb] = [ν_b],   D diagonal,
//   S = Λ_rr − Σ_s λ_s λ_sᵀ / d_s,  δr = S⁻¹(ν_r − Σ_s λ_s ν_s / d_s),
//   δb_s = (ν_s − λ_sᵀ δr)/d_s,     Cov(δr) = S⁻¹.
// Cost O(slots) + one 6×6 factorisation.
#pragma once

#include "ssrbias/core/types.hpp"

namespace ssrbias {

/// Condition number of S after symmetric diagonal scaling (so that ΔR in
/// metres, K and Δθ in radians are comparable); +inf when not positive definite.
double ScaledConditionNumber(const Mat6& S);

/// Inverse of a symmetric positive definite 6×6 via LDLT; false if not SPD.
bool InvertSpd(const Mat6& S, Mat6* inverse);
bool InvertSpd3(const Mat3& S, Mat3* inverse);

/// Forces exact symmetry (P = (P + Pᵀ)/2).
template <class M>
void Symmetrise(M& m) {
  m = (0.5 * (m + m.transpose())).eval();
}

}  // namespace ssrbias
