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

DerivativeMove MoveOf(const Mat23& J, const Vec2& jb, const Vec2& d) {
  DerivativeMove m;
  const Vec2 a = jb, b = J.col(kAzimuthBias);  // ∂P/∂R, ∂P/∂θ
  const double det = a.x() * b.y() - a.y() * b.x();
  if (!(std::abs(det) > 0.0)) return m;  // b ≠ 0 with it
  Mat2 Finv;
  Finv << b.y(), -b.x(), -a.y(), a.x();
  Finv /= det;
  const Vec2 step = Finv * d;  // (δR, δθ)
  if (!step.allFinite()) return m;
  const double c = std::cos(step.y()), s = std::sin(step.y());
  Mat2 rot;  // azimuth clockwise from north: u(θ + δθ) = rot·u(θ)
  rot << c, s, -s, c;
  Mat2 FS;  // F·diag(1, s)
  FS.col(0) = a;
  FS.col(1) = (1.0 + step.x() * std::sqrt(a.squaredNorm() / b.squaredNorm())) * b;
  m.T = rot * FS * Finv;
  m.range_step_m = step.x();
  return m;
}

void MoveDerivatives(const DerivativeMove& m, Mat23* J, Vec2* jb) {
  const double r0 = J->col(kRangeGain).dot(J->col(kRangeBias)) / J->col(kRangeBias).squaredNorm();  // R_c + b
  J->col(kRangeBias) = m.T * J->col(kRangeBias);
  J->col(kRangeGain) = (r0 + m.range_step_m) * J->col(kRangeBias);
  J->col(kAzimuthBias) = m.T * J->col(kAzimuthBias);
  *jb = m.T * *jb;
}

void MoveLinearisation(const Vec2& at, Linearised* L) {
  const DerivativeMove m = MoveOf(L->J, L->jb, at - L->g);
  MoveDerivatives(m, &L->J, &L->jb);
  L->Rn = m.T * L->Rn * m.T.transpose();
}

}  // namespace ssrbias
