// Validation of the core options: each message names the field (as its
// configuration key), the value and the rule (ceres-solver style).
#include "ssrbias/core/options.hpp"

#include "ssrbias/core/radar_set.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

namespace ssrbias {

const char* ToString(Estimator e) {
  switch (e) {
    case Estimator::kLse: return "lse";
    case Estimator::kMse: return "mse";
    case Estimator::kEkf: return "ekf";
  }
  return "?";
}
const char* ToString(Combination c) { return c == Combination::kMean ? "mean" : "bayes"; }
const char* ToString(PairSelection p) {
  switch (p) {
    case PairSelection::kAll: return "all";
    case PairSelection::kDisjoint: return "disjoint";
    case PairSelection::kAdjacent: return "adjacent";
  }
  return "?";
}

const char* ToString(OwnKinematics k) {
  switch (k) {
    case OwnKinematics::kImm: return "imm";
    case OwnKinematics::kCv: return "cv";
  }
  return "?";
}

const char* ToString(Coupling c) {
  switch (c) {
    case Coupling::kAuto: return "auto";
    case Coupling::kNetwork: return "network";
    case Coupling::kPair: return "pair";
  }
  return "?";
}
const char* ToString(FixedTransponderMode m) {
  return m == FixedTransponderMode::kCentralised ? "centralised" : "distributed";
}

namespace {
// Text people read: whole numbers as integers ("100000", not "1e+05"),
// others in the shortest form that reads back as `v` ("1e-09", "0.001").
std::string Shortest(double v) {
  char buf[64];
  const bool whole = std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 1e15;
  const auto [end, ec] = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                               : std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;  // 64 bytes hold any double in either form
  return std::string(buf, end);
}
}  // namespace

std::string Range::Rule() const {
  return std::string("must be in ") + (lo_open ? "(" : "[") + Shortest(lo) + ", " + Shortest(hi) + "]";
}

std::string EstimationOptions::PairRobustnessNote() const {
  if (UsesNetworkFilter() || (robust_loss == RobustLoss::kNone && !jump_detection)) return {};
  const std::string jump = jump_detection ? "; the bias-jump detection and the consistency figure run in the network "
                                            "coupling only (README \"Robustness\")"
                                          : " (README \"Robustness\")";
  if (scheme == 4 && estimator != Estimator::kLse && robust_loss == RobustLoss::kHuber)
    return "estimation: the pair couplings (scheme 4, pair filters, estimator " + std::string(ToString(estimator)) +
           ") have the plot screen, the chi2 gate of each pair against the current estimate and the Huber loss "
           "(huber_k " + (std::ostringstream() << huber_k).str() + ", cold start as IRLS)" + jump;
  return "estimation: the robust loss runs in the network coupling and the scheme-4 pair couplings with estimator "
         "mse or ekf; this configuration (scheme " + std::to_string(scheme) + ", estimator " + ToString(estimator) +
         ", pair filters) has the plot screen and the chi2 gate alone" + jump;
}

bool EstimationOptions::UsesNetworkFilter() const {
  if (scheme != 4) return false;
  switch (coupling) {
    case Coupling::kNetwork: return true;
    case Coupling::kPair: return false;
    case Coupling::kAuto: return estimator == Estimator::kMse && pairs == PairSelection::kAll;
  }
  return false;
}

namespace {

template <class T>
bool Fail(std::string* error, const std::string& key, T value, const char* rule) {
  if (error != nullptr) {
    std::ostringstream os;
    os.precision(10);
    os << key << " = " << value << ": " << rule;
    *error = os.str();
  }
  return false;
}

bool InRange(std::string* err, const std::string& key, double v, const Range& range) {
  return range.Contains(v) ? true : Fail(err, key, v, range.Rule().c_str());
}

}  // namespace

bool EstimationOptions::Validate(std::string* error) const {
  const std::string p = "estimation.";
  if (!InRange(error, p + "block_period_s", block_period_s, limits::kBlockPeriodS)) return false;
  if (scheme < 1 || scheme > 4) return Fail(error, p + "scheme", scheme, "must be 1, 2, 3 or 4 (paper §6)");
  if (!InRange(error, p + "pair_max_gap_s", pair_max_gap_s, limits::kPairMaxGapS)) return false;
  if (!InRange(error, p + "gate_chi2", gate_chi2, limits::kGateChi2)) return false;
  if (min_pairs_per_block < 1) return Fail(error, p + "min_pairs_per_block", min_pairs_per_block, "must be >= 1");
  if (!InRange(error, p + "max_condition_number", max_condition_number, limits::kMaxConditionNumber)) return false;
  if (!InRange(error, p + "track_velocity_sigma_mps", track_velocity_sigma_mps, limits::kTrackVelocitySigmaMps)) return false;
  if (!InRange(error, p + "manoeuvre_sigma_mps2", manoeuvre_sigma_mps2, limits::kManoeuvreSigmaMps2)) return false;
  if (!InRange(error, p + "transponder_prior_sigma_m", transponder_prior_sigma_m, limits::kTransponderPriorSigmaM)) return false;
  if (!InRange(error, p + "prior_sigma_range_bias_m", prior_sigma_range_bias_m, limits::kPriorSigmaRangeBiasM)) return false;
  if (!InRange(error, p + "prior_sigma_range_gain", prior_sigma_range_gain, limits::kPriorSigmaRangeGain)) return false;
  if (!InRange(error, p + "prior_sigma_azimuth_deg", prior_sigma_azimuth_deg, limits::kPriorSigmaAzimuthDeg)) return false;
  if (!InRange(error, p + "process_noise_range_bias_m", process_noise_range_bias_m, limits::kNoiseRangeBiasM)) return false;
  if (!InRange(error, p + "process_noise_range_gain", process_noise_range_gain, limits::kNoiseRangeGain)) return false;
  if (!InRange(error, p + "process_noise_azimuth_deg", process_noise_azimuth_deg, limits::kNoiseAzimuthDeg)) return false;
  if (!InRange(error, p + "ekf_plant_noise_range_bias_m", ekf_plant_noise_range_bias_m, limits::kNoiseRangeBiasM)) return false;
  if (!InRange(error, p + "ekf_plant_noise_range_gain", ekf_plant_noise_range_gain, limits::kNoiseRangeGain)) return false;
  if (!InRange(error, p + "ekf_plant_noise_azimuth_deg", ekf_plant_noise_azimuth_deg, limits::kNoiseAzimuthDeg)) return false;
  if (!InRange(error, p + "aircraft_timeout_s", aircraft_timeout_s, limits::kAircraftTimeoutS)) return false;
  if (bootstrap_iterations < 0 || bootstrap_iterations > 50)
    return Fail(error, p + "bootstrap_iterations", bootstrap_iterations, "must be 0..50");
  if (stale_after_blocks < 1) return Fail(error, p + "stale_after_blocks", stale_after_blocks, "must be >= 1");
  if (!InRange(error, p + "clock_window_s", clock_window_s, limits::kClockWindowS)) return false;
  if (!(late_tolerance_s >= 0.0 && late_tolerance_s <= clock_window_s))
    return Fail(error, p + "late_tolerance_s", late_tolerance_s, "must be in [0, clock_window_s]");
  if (!InRange(error, p + "fixed_transponder_range_gain_sigma", fixed_transponder_range_gain_sigma, limits::kFixedRangeGainSigma)) return false;
  if (!InRange(error, p + "plot_check_chi2", plot_check_chi2, limits::kPlotCheckChi2)) return false;
  if (!InRange(error, p + "plot_check_floor_m", plot_check_floor_m, limits::kPlotCheckFloorM)) return false;
  if (!InRange(error, p + "identity_window_s", identity_window_s, limits::kIdentityWindowS)) return false;
  if (!InRange(error, p + "huber_k", huber_k, limits::kHuberK)) return false;
  if (!InRange(error, p + "jump_threshold", jump_threshold, limits::kJumpThreshold)) return false;
  if (!InRange(error, p + "jump_inflation", jump_inflation, limits::kJumpInflation)) return false;
  if (consistency_blocks < 1 || consistency_blocks > 1000)
    return Fail(error, p + "consistency_blocks", consistency_blocks, "must be in [1, 1000]");
  if (!InRange(error, p + "time_bias_prior_sigma_s", time_bias_prior_sigma_s, limits::kTimeBiasPriorSigmaS)) return false;
  if (time_bias && !UsesNetworkFilter())
    return Fail(error, p + "time_bias", "true",
                "needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all)");
  if (coupling == Coupling::kNetwork) {
    if (scheme != 4) return Fail(error, p + "coupling", "network", "applies to scheme 4 only");
    if (estimator != Estimator::kMse)
      return Fail(error, p + "coupling", "network",
                  "needs estimator mse (the joint filter works on information sums; lse and ekf run with coupling pair)");
    if (pairs != PairSelection::kAll)
      return Fail(error, p + "coupling", "network", "needs pairs all (disjoint and adjacent are pair-wise by definition)");
  }
  return true;
}

bool TransponderOptions::Validate(std::string* error) const {
  if (!InRange(error, "transponder.prior_sigma_m", prior_sigma_m, limits::kTransponderSigmaM)) return false;
  if (!InRange(error, "transponder.apply_below_sigma_m", apply_below_sigma_m, limits::kApplyBelowSigmaM)) return false;
  return true;
}

RadarIndex NetworkOptions::Find(const std::string& id) const {
  for (std::size_t i = 0; i < radars.size(); ++i)
    if (radars[i].id == id) return static_cast<RadarIndex>(i);
  return -1;
}

bool NetworkOptions::Validate(std::string* error) const {
  if (radars.empty()) return Fail(error, "radars", "[]", "at least one radar is required");
  if (radars.size() > static_cast<std::size_t>(kMaxRadars))
    return Fail(error, "radars", radars.size(), ("at most " + std::to_string(kMaxRadars) + " radars per service").c_str());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < radars.size(); ++i) {
    const RadarSite& r = radars[i];
    const std::string k = "radars[" + std::to_string(i) + "].";
    if (r.id.empty()) return Fail(error, k + "id", "\"\"", "must not be empty");
    if (!ids.insert(r.id).second) return Fail(error, k + "id", r.id, "duplicate radar id");
    if (!InRange(error, k + "position.x_m", r.x_m, limits::kPlaneCoordinateM)) return false;
    if (!InRange(error, k + "position.y_m", r.y_m, limits::kPlaneCoordinateM)) return false;
    if (!InRange(error, k + "sigma_range_m", r.sigma_range_m, limits::kSigmaRangeM)) return false;
    if (!InRange(error, k + "sigma_azimuth_deg", r.sigma_azimuth_rad * kRadToDeg, limits::kSigmaAzimuthDeg)) return false;
    if (!InRange(error, k + "max_range_m", r.max_range_m, limits::kMaxRangeM)) return false;
    if (!InRange(error, k + "scan_period_s", r.scan_period_s, limits::kScanPeriodS)) return false;
    if (r.sac < -1 || r.sac > 255) return Fail(error, k + "sac", r.sac, "must be 0..255");
    if (r.sic < -1 || r.sic > 255) return Fail(error, k + "sic", r.sic, "must be 0..255");
  }
  std::set<std::string> ft_ids, ft_identities;
  for (std::size_t i = 0; i < fixed_transponders.size(); ++i) {
    const FixedTransponderSite& f = fixed_transponders[i];
    const std::string k = "fixed_transponders[" + std::to_string(i) + "].";
    if (f.id.empty()) return Fail(error, k + "id", "\"\"", "must not be empty");
    if (!ft_ids.insert(f.id).second) return Fail(error, k + "id", f.id, "duplicate fixed transponder id");
    if (f.identity.empty()) return Fail(error, k + "identity", "\"\"", "must not be empty (mode_s, mode_3a or track_id)");
    if (!ft_identities.insert(f.identity).second)
      return Fail(error, k + "identity", f.identity, "duplicate fixed transponder identity");
    if (!InRange(error, k + "position.x_m", f.x_m, limits::kPlaneCoordinateM)) return false;
    if (!InRange(error, k + "position.y_m", f.y_m, limits::kPlaneCoordinateM)) return false;
    if (!InRange(error, k + "delay_m", f.delay_m, limits::kFixedDelayM)) return false;
    if (!InRange(error, k + "sigma_delay_m", f.sigma_delay_m, limits::kFixedSigmaDelayM)) return false;
    if (!InRange(error, k + "sigma_position_m", f.sigma_position_m, limits::kFixedSigmaPositionM)) return false;
  }
  return true;
}

bool PipelineOptions::Validate(std::string* error) const {
  if (!(network.Validate(error) && estimation.Validate(error) && transponder.Validate(error))) return false;
  if (adsb.min_nacp < 1 || adsb.min_nacp > 11) return Fail(error, "adsb.min_nacp", adsb.min_nacp, "must be in [1, 11]");
  if (adsb.min_nic < 0 || adsb.min_nic > 11) return Fail(error, "adsb.min_nic", adsb.min_nic, "must be in [0, 11]");
  if (adsb.assumed_nacp < -1 || adsb.assumed_nacp > 11)
    return Fail(error, "adsb.assumed_nacp", adsb.assumed_nacp, "must be in [-1, 11]");
  if (adsb.bad_min_plots < 2) return Fail(error, "adsb.bad_min_plots", adsb.bad_min_plots, "must be at least 2");
  if (!(InRange(error, "adsb.max_gap_s", adsb.max_gap_s, limits::kAdsbMaxGapS) &&
        InRange(error, "adsb.bad_chi2_per_dof", adsb.bad_chi2_per_dof, limits::kAdsbBadChi2PerDof) &&
        InRange(error, "adsb.bad_delay_sigmas", adsb.bad_delay_sigmas, limits::kAdsbBadDelaySigmas) &&
        InRange(error, "adsb.judge_window_s", adsb.judge_window_s, limits::kAdsbJudgeWindowS)))
    return false;
  if (!network.fixed_transponders.empty() &&
      estimation.fixed_transponder_mode == FixedTransponderMode::kCentralised && !estimation.UsesNetworkFilter())
    return Fail(error, "estimation.fixed_transponder_mode", "centralised",
                "needs the network filter (scheme 4, coupling network or auto with estimator mse and pairs all); "
                "use distributed");
  return true;
}

}  // namespace ssrbias
