// Cramér–Rao bound of the network's radar biases for a recorded or simulated
// plot stream (the yardstick of the Monte Carlo tests and of the scheme
// comparison). It is computed independently of the estimator: pairs are
// formed by the docs/design.md rule (latest plot of every other radar within the gap,
// each plot once per radar pair), Jacobians are taken at the TRUE biases,
// and the information is summed jointly over the 3N radar-bias parameters.
// With transponder_nuisance, each aircraft's delay is a nuisance parameter
// with its Gaussian prior N(0, σ_b²) — the Bayesian bound of the model the
// estimator uses (docs/design.md "judge accuracy against the bound of the model you
// estimate") — marginalised by Schur complement.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

#include <Eigen/Core>
#include <vector>

namespace ssrbias {

struct CramerRaoResult {
  Eigen::MatrixXd information;  ///< 3N×3N (network bound with time_bias: 4N, time biases at 3N + r), delays marginalised
  Eigen::MatrixXd covariance;   ///< its inverse (the bound); empty if singular
  int pairs = 0;
  [[nodiscard]] bool ok() const { return covariance.size() > 0; }
  /// Bound of radar r's three biases.
  [[nodiscard]] Mat3 Radar(RadarIndex r) const { return covariance.block<3, 3>(3 * r, 3 * r); }
};

/// plots: time-ordered; tracks: time-ordered velocities (a pair needs a track
/// state of its aircraft within 30 s, as in the pipeline). projection: the
/// plane projection the service uses (nullptr = the paper's flat one); plot
/// heights come from Mode C as in the pipeline.
CramerRaoResult CramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                               const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                               const PlaneProjection* projection = nullptr);

}  // namespace ssrbias
