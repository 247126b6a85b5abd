// Options of the estimation core: plain structs with documented defaults and
// a Validate() whose messages name the field and the rule it breaks
// (ceres-solver's Solver::Options style). Config parsing (io) fills them; the
// core never sees YAML.
#pragma once

#include "ssrbias/core/types.hpp"

#include <string>
#include <vector>

namespace ssrbias {

/// Block estimator (paper §4): LSE eq. (27), MSE eq. (34), EKF eqs. (35)–(39).
enum class Estimator { kLse, kMse, kEkf };
/// Per-radar combination of pairwise estimates (paper §5).
enum class Combination { kMean, kBayes };
/// Which radar pairs are formed (paper §5): all combinations (default),
/// disjoint pairs, or each radar with an adjacent one.
enum class PairSelection { kAll, kDisjoint, kAdjacent };

const char* ToString(Estimator e);
const char* ToString(Combination c);
const char* ToString(PairSelection p);

struct EstimationOptions {
  /// T: a block fires every block_period_s of data time (paper §3).
  double block_period_s = 60.0;
  Estimator estimator = Estimator::kMse;
  /// Paper §6 scheme 1..4; 4 = coupled per-pair time filtering then combination.
  int scheme = 4;
  Combination combination = Combination::kBayes;
  PairSelection pairs = PairSelection::kAll;

  /// Largest time between the two plots of a pair; 0 = the larger of the two
  /// radars' scan periods (DESIGN).
  double pair_max_gap_s = 0.0;
  /// χ² gate (2 dof) on a pair difference against its predicted covariance.
  /// 18.42 = 0.9999 quantile: keeps the statistics intact, rejects outliers.
  double gate_chi2 = 18.42;
  /// A pair contributes to a block only with at least this many measurement pairs.
  int min_pairs_per_block = 10;
  /// …and when the condition number of its scaled information matrix is below this.
  double max_condition_number = 1e5;

  /// σ of the tracker's velocity (m/s, each axis): adds σ_v²·Δt² to R_j (eq. 31).
  double track_velocity_sigma_mps = 2.0;
  /// σ of the unmodelled acceleration (m/s²) during the extrapolation (the
  /// pair builder already uses the acceleration seen in the track feed):
  /// adds (σ_a·Δt²/2)² to R_j.
  double manoeuvre_sigma_mps2 = 0.5;

  /// Estimate each aircraft's transponder delay jointly as a nuisance parameter
  /// (DESIGN "what the paper leaves open"): one aircraft's delay cannot then
  /// poison the radar biases. false = the paper's assumption (delay as noise).
  bool transponder_nuisance = true;
  /// Prior σ of a transponder delay (m), zero mean.
  double transponder_prior_sigma_m = 30.0;

  /// Prior σ of the radar biases (weak; makes the first blocks well-posed and
  /// sizes the χ² gate before anything is estimated).
  double prior_sigma_range_bias_m = 1000.0;
  double prior_sigma_range_gain = 5e-3;
  double prior_sigma_azimuth_deg = 1.0;

  /// Random-walk process noise of the radar biases, per √s (default 0: constant
  /// biases). Lets the time filter follow slowly drifting biases.
  double process_noise_range_bias_m = 0.0;
  double process_noise_range_gain = 0.0;
  double process_noise_azimuth_deg = 0.0;

  /// EKF only: plant noise added per measurement pair (eq. 35 with ν_k ≠ 0),
  /// same units as the process noise, per pair.
  double ekf_plant_noise_range_bias_m = 0.0;
  double ekf_plant_noise_range_gain = 0.0;
  double ekf_plant_noise_azimuth_deg = 0.0;

  /// Gauss–Newton iterations over the first observable block of each radar
  /// pair (cold start, linearised at zero biases); 0 = the paper's one-shot
  /// linearisation. Later blocks are differential and need none.
  int bootstrap_iterations = 5;

  /// An aircraft unseen this long is marginalised out of the filters.
  double aircraft_timeout_s = 600.0;
  /// A radar with no pairs for this many blocks is reported stale.
  int stale_after_blocks = 3;

  [[nodiscard]] bool Validate(std::string* error) const;
};

struct TransponderOptions {
  /// Run the per-aircraft transponder-bias EKF (paper §7) and apply its estimate.
  bool enabled = true;
  /// Prior σ of a delay (m) when the EKF starts an aircraft.
  double prior_sigma_m = 30.0;
  /// Only apply a transponder correction once its σ is below this (m).
  double apply_below_sigma_m = 1e9;

  [[nodiscard]] bool Validate(std::string* error) const;
};

struct NetworkOptions {
  std::vector<RadarSite> radars;
  [[nodiscard]] bool Validate(std::string* error) const;
  /// Index of a radar id, -1 if unknown.
  [[nodiscard]] RadarIndex Find(const std::string& id) const;
};

struct PipelineOptions {
  NetworkOptions network;
  EstimationOptions estimation;
  TransponderOptions transponder;
  [[nodiscard]] bool Validate(std::string* error) const;
};

}  // namespace ssrbias
