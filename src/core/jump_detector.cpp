// Bias-jump detection and the consistency figure (jump_detector.hpp).
#include "ssrbias/core/jump_detector.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace ssrbias {

JumpDetector::JumpDetector(const EstimationOptions& e)
    : window_(static_cast<std::size_t>(e.consistency_blocks)), detect_(e.jump_detection), threshold_(e.jump_threshold) {}

void JumpDetector::Ensure(int n_radars) {
  if (health_.size() != static_cast<std::size_t>(n_radars)) health_.assign(n_radars, Health{});
}

JumpDetector::Verdict JumpDetector::Test(RadarIndex r, const Vec3& nu, const Mat3& S) {
  Verdict v;
  Mat3 Si;
  if (!InvertSpd3(S, &Si)) return v;
  const double chi2 = nu.dot(Si * nu);
  if (!std::isfinite(chi2)) return v;
  v.tested = true;
  Health& h = health_[r];
  h.recent.push_back(chi2 / 3.0);
  if (h.recent.size() > window_) h.recent.erase(h.recent.begin(), h.recent.end() - static_cast<std::ptrdiff_t>(window_));
  double mean = 0.0;
  for (double x : h.recent) mean += x / static_cast<double>(h.recent.size());
  v.nis = chi2 / 3.0;
  v.consistency = mean;
  if (!detect_) return v;
  h.cusum = std::max(0.0, h.cusum + chi2 - 6.0);
  if (h.cusum > threshold_) {
    v.jump = true;
    h.cusum = 0.0;
    v.size = Size(r, nu, S);
  }
  return v;
}

// The terms that jumped are taken greedily, each time the one whose freeing
// best explains ν (leaves the smallest χ² of ν on the terms not taken — a ΔR
// step, whose block estimate is correlated with K's, is explained by ΔR, not
// K), until what is left is consistent with no jump (at most the 3σ quantile
// of its dof: 9 for one term, 11.8 for two); the first always is — unless
// several terms explain ν alone (then all of them are taken). Each taken term
// is loosened by ν_k² + S_kk (a conservative estimate of the step's square:
// E[ν²] = step² + S); the others keep their information.
JumpDetector::Jump JumpDetector::Size(RadarIndex r, const Vec3& nu, const Mat3& S) {
  // χ² of ν on the terms whose bit is clear in `taken`.
  auto rest = [&](unsigned taken) {
    int idx[3], m = 0;
    for (int k = 0; k < 3; ++k)
      if (!(taken & (1u << k))) idx[m++] = k;
    if (m == 0) return 0.0;
    if (m == 1) return nu[idx[0]] * nu[idx[0]] / S(idx[0], idx[0]);
    if (m == 2) {
      const double a = S(idx[0], idx[0]), b = S(idx[0], idx[1]), c = S(idx[1], idx[1]);
      const double x = nu[idx[0]], y = nu[idx[1]];
      return (c * x * x - 2.0 * b * x * y + a * y * y) / (a * c - b * b);
    }
    Mat3 Si;
    return InvertSpd3(S, &Si) ? nu.dot(Si * nu) : 0.0;
  };
  Jump j;
  j.radar = r;
  unsigned taken = 0;
  // Ambiguous (more than one term alone explains ν, e.g. a ΔR step seen as
  // a K step by a block whose two estimates are strongly correlated): all
  // of them are loosened — losing some information, not taking a wrong term.
  for (int k = 0; k < 3; ++k)
    if (rest(1u << k) <= 11.83) taken |= 1u << k;
  if (std::popcount(taken) >= 2) {
    for (int k = 0; k < 3; ++k)
      if (taken & (1u << k)) j.add[k] = nu[k] * nu[k] + S(k, k);
    return j;
  }
  taken = 0;
  for (int m = 3; m > 0; --m) {
    int best = -1;
    double best_rest = 0.0;
    for (int k = 0; k < 3; ++k) {
      if (taken & (1u << k)) continue;
      const double c = rest(taken | (1u << k));
      if (best < 0 || c < best_rest) {
        best = k;
        best_rest = c;
      }
    }
    taken |= 1u << best;
    j.add[best] = nu[best] * nu[best] + S(best, best);
    if (!(best_rest > (m - 1 == 1 ? 9.0 : 11.83))) break;  // m − 1 terms left (none: 0)
  }
  return j;
}

void JumpDetector::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(health_.size()));
  for (const Health& h : health_) {
    out->Put(h.cusum);
    out->PutInt(static_cast<std::int64_t>(h.recent.size()));
    for (double x : h.recent) out->Put(x);
  }
}

bool JumpDetector::Load(StateIn* in, int n_radars) {
  const auto n_health = static_cast<std::size_t>(in->GetInt(0, n_radars));
  if (!in->ok()) return false;
  health_.assign(n_health, Health{});
  for (Health& h : health_) {
    h.cusum = in->Get();
    const auto m = static_cast<std::size_t>(in->GetInt(0, 1000));
    if (!in->ok() || !(h.cusum >= 0.0)) return false;
    h.recent.resize(m);
    for (double& x : h.recent) x = in->Get();
  }
  return true;
}

}  // namespace ssrbias
