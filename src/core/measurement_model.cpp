// Paper eqs (1)–(2), (5)–(21); see measurement_model.hpp for the derivation.
#include "ssrbias/core/measurement_model.hpp"

#include <cmath>

namespace ssrbias {

double WrapTwoPi(double a) {
  constexpr double kTwoPi = 2.0 * kPi;
  if (a >= 0.0 && a < kTwoPi) return a;
  a = std::fmod(a, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  if (a >= kTwoPi) a -= kTwoPi;  // fmod of a tiny negative can round up to 2π
  return a;
}

void CorrectMeasurement(double range_m, double azimuth_rad, const RadarBias& bias,
                        double transponder_bias_m, double* range_corrected_m,
                        double* azimuth_corrected_rad) {
  *range_corrected_m = (range_m - bias.range_bias_m) / (1.0 + bias.range_gain) - transponder_bias_m;
  *azimuth_corrected_rad = WrapTwoPi(azimuth_rad - bias.azimuth_bias_rad);
}

void ApplyBias(double range_m, double azimuth_rad, const RadarBias& bias,
               double transponder_bias_m, double* range_measured_m, double* azimuth_measured_rad) {
  // eq. (1) without noise: R_m = (1+K)(R + b) + ΔR is what the correction inverts;
  // docs/design.md writes R_m = (1+K)R + ΔR + b. The two differ by K·b (≈ 0.02 m for
  // b = 50 m, K = 3e-4); we keep docs/design.md's form for the forward model and
  // correct exactly with its inverse below.
  *range_measured_m = (1.0 + bias.range_gain) * range_m + bias.range_bias_m + transponder_bias_m;
  *azimuth_measured_rad = WrapTwoPi(azimuth_rad + bias.azimuth_bias_rad);
}

Linearised Linearise(const PlaneProjection& projection, const RadarSite& site, RadarIndex radar,
                     double range_m, double azimuth_rad, double height_m, const RadarBias& bias,
                     double transponder_bias_m) {
  Linearised L;
  CorrectMeasurement(range_m, azimuth_rad, bias, transponder_bias_m, &L.range_corrected_m,
                     &L.azimuth_corrected_rad);
  const Projected P = projection.Project(radar, L.range_corrected_m, L.azimuth_corrected_rad, height_m);
  const double inv = 1.0 / (1.0 + bias.range_gain);
  L.g = P.p;
  L.J.col(kRangeBias) = inv * P.dp_drange;                                          // eqs (12), (17)
  L.J.col(kRangeGain) = (L.range_corrected_m + transponder_bias_m) * inv * P.dp_drange;  // eqs (13), (18)
  L.J.col(kAzimuthBias) = P.dp_dazimuth;                                            // eqs (14), (19)
  L.jb = P.dp_drange;                                                               // eq. (44)
  // eq. (31), one radar's share: F diag(σ_R², σ_θ²) Fᵀ with F = [∂g/∂n_R, ∂g/∂n_θ].
  const Vec2 fr = inv * P.dp_drange;
  const Vec2 ft = P.dp_dazimuth;
  const double sr2 = site.sigma_range_m * site.sigma_range_m;
  const double st2 = site.sigma_azimuth_rad * site.sigma_azimuth_rad;
  L.Rn = sr2 * fr * fr.transpose() + st2 * ft * ft.transpose();
  return L;
}

}  // namespace ssrbias
