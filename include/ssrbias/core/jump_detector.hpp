// Bias-jump detection and the consistency figure of the network filter
// (docs/design.md "Health"). Each block, per radar: the block alone against
// the filter's prediction, ν = x̂_block − x̂ with S = P_block + P (block and
// prediction independent). χ²(3)/3 = νᵀS⁻¹ν/3 is the radar's normalised
// innovation statistic (NIS) of the block, ≈ 1 when the model fits; its
// mean over the last consistency_blocks blocks is the consistency figure.
// A step in the radar's biases makes ν the step (the block sees the new
// biases, the prediction the old ones): a one-sided CUSUM on χ² − (3 + 3)
// over the blocks raises the alarm past jump_threshold, and the jump is
// sized (Size) so that the filter can take the new biases at once.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/types.hpp"

#include <cstddef>
#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

class JumpDetector {
 public:
  /// A detected jump: the radar and what its covariance's diagonal gets.
  struct Jump {
    RadarIndex radar = -1;
    Vec3 add = Vec3::Zero();
  };
  /// What one radar's block innovation gave.
  struct Verdict {
    bool tested = false;  ///< S invertible and χ² finite (else nothing changed)
    double nis = kNaN;
    double consistency = kNaN;
    bool jump = false;
    Jump size;  ///< when jump
  };

  explicit JumpDetector(const EstimationOptions& e);

  /// Room for n radars (their histories start empty).
  void Ensure(int n_radars);
  /// Radar r's innovation ν with covariance S at this block.
  [[nodiscard]] Verdict Test(RadarIndex r, const Vec3& nu, const Mat3& S);
  /// The jump as the alarm block sees it (ν, S): which terms jumped and by
  /// how much their variances grow.
  [[nodiscard]] static Jump Size(RadarIndex r, const Vec3& nu, const Mat3& S);

  /// Checkpoint (state_stream.hpp): each radar's CUSUM and recent NIS values.
  void Save(StateOut* out) const;
  bool Load(StateIn* in, int n_radars);

 private:
  struct Health {
    double cusum = 0.0;
    std::vector<double> recent;  ///< last consistency_blocks NIS values, oldest first
  };
  std::size_t window_;
  bool detect_;
  double threshold_;
  std::vector<Health> health_;
};

}  // namespace ssrbias
