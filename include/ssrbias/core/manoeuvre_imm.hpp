// The service's own kinematics of one aircraft for the pair builder's
// extrapolation when there is no (recent) tracker velocity: an
// interacting multiple model (IMM, Blom & Bar-Shalom) on the radar-corrected
// plots of every radar that sees the aircraft. State x = [p; v; a] (2-D
// position, velocity, acceleration in the system plane), three
// constant-acceleration modes (white jerk, Wiener-process acceleration):
//
//   0 steady              — jerk σ 0.1 m/s³: straight and level (a ≈ 0), or
//                           a steady along-track acceleration (take-off 1–2
//                           m/s², approach deceleration) held without lag;
//   1 manoeuvre           — jerk σ 0.5 m/s³: standard-rate turns (the
//                           centripetal acceleration ω·V turns at ω: jerk
//                           ω²·V ≈ 0.4 m/s³);
//   2 manoeuvre onset     — jerk σ 4 m/s³ (a turn or an acceleration
//                           starting or stopping).
//
// (A true constant-velocity mode, a ≡ 0, was tried: mixed with the others at
// every plot it pulls the acceleration estimate to zero and the extrapolation
// lags a steady 1.5 m/s² acceleration by a·τ — 6 m/s over a 4 s pair,
// noiseless — which is the bias this model is for.)
//
// A constant-velocity filter lags accelerating and turning aircraft; that lag
// is an extrapolation error correlated with the geometry, i.e. a bias of the
// radars. The acceleration state removes the lag of steady
// manoeuvres; the onset mode's probability says when the estimate is not to
// be trusted (the pair builder then leaves the plot out, counted).
//
// Measurement: the corrected plot position with its full 2×2 covariance
// (σ_R along the line of sight, R·σ_θ across). Fixed-size Eigen, no
// allocation per plot. MeanVelocity is the velocity at the middle of an
// interval, which under constant acceleration is exactly the mean velocity
// over it (what a pair's extrapolation needs), with its covariance over the
// mixture of the modes (their spread included).
#pragma once

#include "ssrbias/core/types.hpp"

#include <array>

namespace ssrbias {

class StateOut;
class StateIn;

class ManoeuvreImm {
 public:
  static constexpr int kModes = 3;
  using Vec6d = Eigen::Matrix<double, 6, 1>;
  using Mat6d = Eigen::Matrix<double, 6, 6>;

  /// One position measurement at t (z, its covariance R). A plot older than
  /// the last update is ignored (the filter does not run backwards).
  void Update(TimeS t, const Vec2& z, const Mat2& R);

  /// Updates so far (0: nothing yet).
  [[nodiscard]] int updates() const { return n_; }
  [[nodiscard]] TimeS time() const { return t_; }
  /// Mean velocity over an interval centred on t_mid and its 2×2 covariance
  /// (mixture of the modes, predicted from the last update).
  void MeanVelocity(TimeS t_mid, Vec2* v, Mat2* cov) const;
  /// Predicted position at t and its covariance (for a per-plot innovation
  /// check, and the extrapolation of a position).
  void Predict(TimeS t, Vec2* pos, Mat2* cov) const;
  /// Mode probabilities after the last update.
  [[nodiscard]] double mode_probability(int m) const { return mu_[m]; }
  /// Normalised innovation squared of the last update (χ² with 2 dof if
  /// the model holds).
  [[nodiscard]] double last_nis() const { return nis_; }
  /// Starts from a constant-velocity state (e.g. an older checkpoint's).
  void Seed(TimeS t, const Vec2& p, const Vec2& v, const Mat2& var_p, const Mat2& var_v, int n);

  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  void Combined(Vec6d* x, Mat6d* P) const;

  int n_ = 0;
  TimeS t_ = 0.0;
  std::array<Vec6d, kModes> x_{};
  std::array<Mat6d, kModes> P_{};
  std::array<double, kModes> mu_{0.8, 0.15, 0.05};
  double nis_ = 0.0;
  // Every P_ exactly equal to its transpose (after an update; not after a
  // seed or a checkpoint's load): the mixing forms half of each and mirrors.
  // Not saved: a loaded filter's first update forms them whole.
  bool symmetric_ = false;
};

}  // namespace ssrbias
