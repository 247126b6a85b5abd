// Paper §5: per-radar combination of pairwise estimates (the "mean value of
// the group of bias estimations" and the "optimal Bayesian combination"); see
// header for the rule used with correlated pair estimates.
#include "ssrbias/core/combination.hpp"

#include "ssrbias/core/arrow_solver.hpp"

namespace ssrbias {

bool Combine(const std::vector<Contribution>& in, Combination rule, Vec3* x, Mat3* P) {
  if (in.empty()) return false;
  if (in.size() == 1) {
    *x = in[0].x;
    *P = in[0].P;
    return true;
  }
  const double n = static_cast<double>(in.size());
  if (rule == Combination::kMean) {
    x->setZero();
    P->setZero();
    for (const auto& c : in) {
      *x += c.x;
      *P += c.P;
    }
    *x /= n;
    *P /= n;
    return true;
  }
  Mat3 I = Mat3::Zero();
  Vec3 v = Vec3::Zero();
  for (const auto& c : in) {
    Mat3 Pi;
    if (!InvertSpd3(c.P, &Pi)) continue;
    I += Pi;
    v += Pi * c.x;
  }
  Mat3 C;
  if (!InvertSpd3(I, &C)) return false;
  *x = C * v;
  // Covariance intersection with equal weights ωᵢ = 1/n: P = (Σ ωᵢ Pᵢ⁻¹)⁻¹,
  // consistent whatever the correlation between the pair estimates.
  *P = n * C;
  return true;
}

}  // namespace ssrbias
