// Measurement model of the paper, eqs (1)–(2), and its linearisation
// eqs (5)–(21), in the ATC convention of docs/design.md.
//
// Correction (inverse of eqs 1–2) with the current estimate r̂ = (ΔR̂, K̂, Δθ̂)
// and a transponder delay b̂:
//     R_c = (R_m − ΔR̂)/(1 + K̂) − b̂,   θ_c = θ_m − Δθ̂,   g = P(R_c, θ_c)
// where P is the plane projection (flat: eqs 9–11). Differential estimation
// (paper, end of §4.3): the residual of a pair is linear in the increment
// δ = r − r̂ with the Jacobian
//     J = −∂g/∂r̂ = [ ∂P/∂R /(1+K̂) ,  (R_c + b̂)/(1+K̂)·∂P/∂R ,  ∂P/∂θ ]
// (columns ΔR, K, Δθ: eqs 12–14/17–19 evaluated at the corrected point), and
// −∂g/∂b̂ = ∂P/∂R for the delay (eq. 44). The noise Jacobian F (eqs 15–16,
// 20–21, errata in docs/design.md) is [ ∂P/∂R /(1+K̂) , ∂P/∂θ ].
#pragma once

#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

namespace ssrbias {

/// A plot corrected with a bias estimate and linearised there.
struct Linearised {
  Vec2 g;       ///< corrected plane position
  Mat23 J;      ///< −∂g/∂(ΔR̂, K̂, Δθ̂)
  Vec2 jb;      ///< −∂g/∂b̂
  Mat2 Rn;      ///< covariance of the plane position from the radar noise: F Σ Fᵀ (eq. 31)
  double range_corrected_m;
  double azimuth_corrected_rad;
};

/// Corrected range and azimuth (docs/design.md "Conventions"); azimuth wrapped to [0, 2π).
void CorrectMeasurement(double range_m, double azimuth_rad, const RadarBias& bias,
                        double transponder_bias_m, double* range_corrected_m,
                        double* azimuth_corrected_rad);

/// Inverse of CorrectMeasurement: the measurement a true (R, θ) produces (eqs 1–2).
void ApplyBias(double range_m, double azimuth_rad, const RadarBias& bias,
               double transponder_bias_m, double* range_measured_m, double* azimuth_measured_rad);

/// Correct and linearise one plot.
Linearised Linearise(const PlaneProjection& projection, const RadarSite& site, RadarIndex radar,
                     double range_m, double azimuth_rad, double height_m, const RadarBias& bias,
                     double transponder_bias_m);

/// Where the Jacobians are taken (docs/method.md): a plot's derivatives
/// taken at its own noisy azimuth turn with that noise, and their product
/// with the same noise does not average out (errors in variables): it moves
/// a pair's delay direction by ≈ (R₁ + R₂)σ_θ²/α², α the angle of the two
/// lines of sight, metres on traffic far from a short baseline. At the
/// aircraft's fused position from a group's members, which is uncorrelated
/// with the residuals it leaves, they carry no such product.
///
/// The move of a plot's derivatives to the plane point d away from its
/// corrected position, to first order in d: d maps to a range and an
/// azimuth step (δR, δθ) through the local derivatives F = [∂P/∂R ∂P/∂θ];
/// at the point every derivative is T = Rot(δθ)·F·diag(1, s)·F⁻¹ times the
/// plot's (the lines of sight turned by δθ, the azimuth derivative scaled
/// by s = 1 + δR·|∂P/∂R|/|∂P/∂θ|), and the range gain's column is taken at
/// range R_c + b + δR. Identity when F is singular.
struct DerivativeMove {
  Mat2 T = Mat2::Identity();
  double range_step_m = 0.0;  ///< δR
};
[[nodiscard]] DerivativeMove MoveOf(const Mat23& J, const Vec2& jb, const Vec2& d);
/// J and jb moved (the range gain's column from the range bias's).
void MoveDerivatives(const DerivativeMove& m, Mat23* J, Vec2* jb);

/// A linearised plot with its Jacobians and noise (Rn ↦ T Rn Tᵀ) moved to
/// the plane point `at` (g, range_corrected_m and azimuth_corrected_rad stay
/// the plot's).
void MoveLinearisation(const Vec2& at, Linearised* L);

/// Wrap an angle to [0, 2π).
double WrapTwoPi(double a);

}  // namespace ssrbias
