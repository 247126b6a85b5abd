// Three-state time filter of one radar's biases (ΔR, K, Δθ), fed with
// per-block estimates of the total biases: the "time filtering" box of the
// paper's schemes 1–3 (§6, Figs 2–4). Information form, diffuse start,
// random-walk process noise:
//   predict  P ← P + Q·dt
//   update   Y ← Y + C⁻¹,  x ← Y⁻¹ (Y_old x + C⁻¹ m)     (m: measured totals, C its covariance)
// Reference ("the paper"): A. Soto Jaramillo et al., "On-line Bias Estimation
// of Secondary Radar Networks for ATC", §4.3 (the EKF of eqs 35–39 with a
// block estimate as measurement) and §6.
#pragma once

#include "ssrbias/core/types.hpp"

namespace ssrbias {

class StateOut;
class StateIn;

class RadarFilter {
 public:
  /// prior_info: diagonal prior information (weak) about the biases, zero mean.
  explicit RadarFilter(const Vec3& prior_info = Vec3::Constant(1e-12));
  void Predict(const Vec3& q_per_s, double dt);
  /// Returns false (and changes nothing) when C is not positive definite.
  bool Update(const Vec3& m, const Mat3& C);
  [[nodiscard]] const Vec3& x() const { return x_; }
  [[nodiscard]] const Mat3& P() const { return P_; }
  [[nodiscard]] bool initialised() const { return updates_ > 0; }
  [[nodiscard]] int updates() const { return updates_; }
  /// Warm restart from a checkpointed estimate (x, P): the prior becomes it.
  void Resume(const Vec3& x, const Mat3& P);
  /// Checkpoint (state_stream.hpp): x, Y, P and the update count as they are.
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  Vec3 x_ = Vec3::Zero();
  Mat3 Y_;
  Mat3 P_;
  int updates_ = 0;
};

}  // namespace ssrbias
