// What every stage of the pipeline reads and none owns: the options, the
// plane projection, and the priors and noises derived from the options once
// (paper §4–§6). Immutable after construction.
#pragma once

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/radar_set.hpp"
#include "ssrbias/core/types.hpp"

#include <cmath>
#include <limits>

namespace ssrbias {

/// A plot as the estimation path keeps it (radar units: m, rad; height from
/// Mode C or its fallback, NaN for the projection's default).
struct StoredPlot {
  RadarIndex radar = -1;
  TimeS t = 0.0;
  double range_m = 0.0, azimuth_rad = 0.0, height_m = kNaN;
  RadarSet used;  ///< radar k in it: already paired with radar k (pair builder)
};

struct PipelineContext {
  PipelineContext(const PipelineOptions& o, const PlaneProjection* p);

  const PipelineOptions& options;
  const PlaneProjection* projection;
  int n_radars = 0;
  /// The filters start diffuse (σ ×1000 of the configured prior): the prior
  /// must not pull the estimate; the configured σ sizes the χ² gate until a
  /// pair has its first estimate.
  Mat6 prior_info;       ///< filters' initial information (diffuse)
  Mat6 gate_prior_info;  ///< configured prior
  Mat6 gate_prior_cov;
  Vec3 radar_prior_info = Vec3::Zero();  ///< diagonal of prior_info for one radar
  double slot_prior_info = 0.0;          ///< 1/σ_b² of a delay (nuisance prior)
  Vec6 q_per_s = Vec6::Zero();           ///< time-filter process noise per second (pair order)
  Vec6 plant = Vec6::Zero();             ///< EKF plant noise (eq. 37)

  [[nodiscard]] const RadarSite& site(RadarIndex r) const { return options.network.radars[r]; }
  [[nodiscard]] const EstimationOptions& estimation() const { return options.estimation; }
  /// σ_b² of the delay prior.
  [[nodiscard]] double PriorDelayVariance() const {
    return options.estimation.transponder_prior_sigma_m * options.estimation.transponder_prior_sigma_m;
  }
  /// Correct and linearise a kept plot at radar biases `bias` and delay b_lin.
  [[nodiscard]] Linearised LinearisePlot(const StoredPlot& p, const RadarBias& bias, double b_lin) const {
    return Linearise(*projection, site(p.radar), p.radar, p.range_m, p.azimuth_rad, p.height_m, bias, b_lin);
  }
  /// Extrapolation error over dt (per axis): the velocity error, and the
  /// unmodelled part of the acceleration (turn onsets) over dt²/2.
  [[nodiscard]] double ExtrapolationVariance(double var_v, double dt) const {
    const double am = options.estimation.manoeuvre_sigma_mps2 * 0.5 * dt * dt;
    return var_v * dt * dt + am * am;
  }
  /// χ² of a 2-D innovation ν with covariance S (+inf when S is not positive definite).
  [[nodiscard]] static double Chi2(const Vec2& nu, const Mat2& S) {
    const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    if (!(det > 0.0 && S(0, 0) > 0.0)) return std::numeric_limits<double>::infinity();  // S positive definite
    return (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
  }
  /// χ² gate on a 2-D innovation ν with covariance S.
  [[nodiscard]] bool WithinGate(const Vec2& nu, const Mat2& S) const { return Chi2(nu, S) <= options.estimation.gate_chi2; }
  /// Weight of an innovation with this χ² (full covariance) under the robust
  /// loss: Huber, k/√χ² beyond k σ; 1 without a robust loss. The network and
  /// the pair banks inflate the innovation's noise by 1/w, so the information
  /// (and the σ reported) is the weighted one.
  [[nodiscard]] double RobustWeight(double chi2) const {
    if (options.estimation.robust_loss != EstimationOptions::RobustLoss::kHuber) return 1.0;
    const double k = options.estimation.huber_k;
    return chi2 > k * k ? k / std::sqrt(chi2) : 1.0;
  }
  /// Observed at all: the posterior σ of every term below the configured
  /// (weak) prior σ. A radar's marginal can be well-conditioned and still
  /// carry nothing but the other radars' weak priors.
  [[nodiscard]] bool WithinPrior(const Mat3& P) const {
    for (int k = 0; k < 3; ++k)
      if (!(P(k, k) < gate_prior_cov(k, k))) return false;
    return true;
  }
};

}  // namespace ssrbias
