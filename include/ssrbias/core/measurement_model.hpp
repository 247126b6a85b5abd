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

/// Wrap an angle to [0, 2π).
double WrapTwoPi(double a);

}  // namespace ssrbias
