// Fixed transponders (paper end of §4); see header.
#include "ssrbias/core/fixed_transponder.hpp"

#include "ssrbias/core/arrow_solver.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace ssrbias {

void FixedTransponderSample(RadarIndex radar, const Linearised& L, const FixedTransponderSite& site, int slot,
                            NetSample* s) {
  s->m = 1;
  s->radar[0] = radar;
  s->H[0] = L.J;
  s->z = L.g - Vec2(site.x_m, site.y_m);
  s->h = L.jb;
  s->R = L.Rn;
  s->R.diagonal().array() += site.sigma_position_m * site.sigma_position_m;
  s->slot = slot;
}

double ScaledConditionNumber3(const Mat3& I) {
  Vec3 d = I.diagonal();
  if (!((d.array() > 0.0).all()) || !d.allFinite()) return std::numeric_limits<double>::infinity();
  d = d.cwiseSqrt().cwiseInverse();
  const Mat3 N = d.asDiagonal() * I * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat3> es(N, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues()[0], hi = es.eigenvalues()[2];
  if (!(lo > 0.0)) return std::numeric_limits<double>::infinity();
  return hi / lo;
}

void ConstrainRangeGain(double sigma_k, Vec3* x, Mat3* P) {
  // Kalman update with H = e_K, R = σ_K², measurement 0 (covariance form: P
  // is finite even along the unobservable direction, thanks to the weak prior).
  const Vec3 pk = P->col(kRangeGain);
  const double S = (*P)(kRangeGain, kRangeGain) + sigma_k * sigma_k;
  *x -= pk * ((*x)[kRangeGain] / S);
  *P -= pk * pk.transpose() / S;
  Symmetrise(*P);
}

bool FuseIndependent(const Vec3& xa, const Mat3& Pa, const Vec3& xb, const Mat3& Pb, Vec3* x, Mat3* P) {
  // Covariance form, x = xa + Pa (Pa + Pb)⁻¹ (xb − xa): stays exact when one
  // of the two is diffuse along some direction.
  const Mat3 S = Pa + Pb;
  Eigen::LDLT<Mat3> ldlt(S);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) return false;
  const Mat3 G = ldlt.solve(Pa).transpose();  // Pa S⁻¹ (S symmetric)
  *x = xa + G * (xb - xa);
  *P = Pa - G * Pa;
  Symmetrise(*P);
  return x->allFinite() && P->allFinite();
}

}  // namespace ssrbias
