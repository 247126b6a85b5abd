// Fixed transponders (site monitors at surveyed positions, paper end of §4):
// a plot of one is an absolute measurement of its radar's biases,
//   z = g − p_surveyed ≈ J δr + j δb + n,   Cov = R (eq. 31) + σ_pos²·I,
// with the transponder's delay b a nuisance (prior: its calibration).
//  - centralised: these samples enter the network information with the
//    traffic's (NetworkFilter, one delay slot per fixed transponder);
//  - distributed: a separate per-radar estimator (a one-radar NetworkFilter)
//    whose result is fused with the traffic estimate (FuseIndependent).
// With a single fixed transponder the range measurement sees ΔR + K·ρ only
// (ρ its range): ΔR and K are not separable. The publication rule then adds
// the constraint K = 0 ± σ_K (ConstrainRangeGain) instead of publishing the
// arbitrary split that a weak prior would give.
#pragma once

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

namespace ssrbias {

/// The sample of one plot of a fixed transponder, linearised in L (corrected
/// with the radar's current biases and the transponder's current delay).
void FixedTransponderSample(RadarIndex radar, const Linearised& L, const FixedTransponderSite& site, int slot,
                            NetSample* s);

/// Scaled condition number of a 3×3 information matrix (+inf if not SPD).
double ScaledConditionNumber3(const Mat3& I);

/// Posterior (x, P) conditioned on the pseudo-measurement K = 0 ± sigma_k.
void ConstrainRangeGain(double sigma_k, Vec3* x, Mat3* P);

/// Fusion of two independent estimates of the same biases (information sum).
/// Returns false when the sum is not positive definite.
bool FuseIndependent(const Vec3& xa, const Mat3& Pa, const Vec3& xb, const Mat3& Pb, Vec3* x, Mat3* P);

}  // namespace ssrbias
