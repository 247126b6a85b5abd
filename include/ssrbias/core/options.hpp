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
/// How scheme 4 couples the radars in its time filter:
///  - network: one joint filter over the 3N biases of the network and one
///    delay per aircraft, fed with plot groups whose reuse of a plot in
///    several radar pairs is accounted for exactly (see network_filter.hpp);
///  - pair: the paper's Fig. 5 literally, one coupled 6-state filter per radar
///    pair, then the per-radar combination;
///  - auto: network when it applies (estimator mse, pairs all), else pair.
enum class Coupling { kAuto, kNetwork, kPair };
/// The service's own aircraft kinematics (used without a recent tracker velocity).
enum class OwnKinematics { kImm, kCv };
/// How fixed-transponder (site monitor) plots are used (paper end of §4):
/// centralised = extra measurements in the network information; distributed =
/// a separate per-radar estimator whose result is combined with the traffic's.
enum class FixedTransponderMode { kCentralised, kDistributed };

const char* ToString(Estimator e);
const char* ToString(Combination c);
const char* ToString(PairSelection p);
const char* ToString(Coupling c);
const char* ToString(OwnKinematics k);
const char* ToString(FixedTransponderMode m);

/// The sensible values of a numeric option: [lo, hi], or (lo, hi] with
/// lo_open; an integer option has whole bounds and the same wording. Each
/// limit below is the one home of its rule: the option's row in
/// core/option_fields.hpp pairs it with its configuration key, Validate()
/// checks it there and the config loader (io) takes the key, the rule and
/// the reference text from the same row.
/// Bounds are physical (an SSR scans in seconds, sees at most a few hundred
/// km) and keep every product the filters form finite: a σ² or a q²·T with T
/// up to a day cannot overflow or vanish.
struct Range {
  double lo;
  double hi;
  bool lo_open = false;
  /// false for NaN and ±inf.
  [[nodiscard]] bool Contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  /// "must be in [1, 86400]" ("(0, 1000000000]" with lo_open).
  [[nodiscard]] std::string Rule() const;
};

namespace limits {
// Geodetic positions (system.origin, wgs84 radar and fixed-transponder sites).
inline constexpr Range kLatitudeDeg{-90.0, 90.0};
inline constexpr Range kLongitudeDeg{-180.0, 180.0};
inline constexpr Range kSiteHeightM{-1000.0, 10000.0};      ///< antenna height above the ellipsoid
inline constexpr Range kDefaultHeightM{-1000.0, 100000.0};  ///< height of a plot without Mode C
// Radar sites (RadarSite, radars[] in the config).
inline constexpr Range kPlaneCoordinateM{-1e7, 1e7};     ///< x_m, y_m: within 10,000 km of the origin
inline constexpr Range kSigmaRangeM{0.1, 10000.0};       ///< SSR range noise is 10–100 m
inline constexpr Range kSigmaAzimuthDeg{1e-5, 10.0};     ///< SSR azimuth noise is 0.02–0.2°
inline constexpr Range kMaxRangeM{1000.0, 1e6};          ///< 256 NM = 474 km for an en-route SSR
inline constexpr Range kScanPeriodS{0.5, 60.0};          ///< 4–12 s for an SSR
inline constexpr Range kAsterixSacSic{0.0, 255.0};       ///< integer; -1 in RadarSite = not configured
// Fixed transponders (site monitors).
inline constexpr Range kFixedDelayM{-10000.0, 10000.0};
inline constexpr Range kFixedSigmaDelayM{1e-3, 10000.0};
inline constexpr Range kFixedSigmaPositionM{0.0, 10000.0};
// Estimation options.
inline constexpr Range kAdsbMaxGapS{0.1, 60.0};          ///< ADS-B reports come every 0.5–1 s
inline constexpr Range kAdsbBadChi2PerDof{1.0, 1e6};     ///< χ²/dof that flags bad avionics
inline constexpr Range kAdsbBadDelaySigmas{1.0, 1e6};
inline constexpr Range kAdsbJudgeWindowS{60.0, 1e8};
inline constexpr Range kAdsbMinNacp{1.0, 11.0};          ///< integer
inline constexpr Range kAdsbMinNic{0.0, 11.0};           ///< integer; 0 = not checked
inline constexpr Range kAdsbAssumedNacp{-1.0, 11.0};     ///< integer; -1 = reports without NACp left out
inline constexpr Range kAdsbBadMinPlots{2.0, 1e6};       ///< integer
inline constexpr Range kAdsbErrorTauS{0.0, 3600.0};      ///< GNSS errors wander over minutes; 0 = white
inline constexpr Range kBlockPeriodS{1.0, 86400.0};      ///< at least a scan's worth, at most a day
inline constexpr Range kScheme{1.0, 4.0};                ///< integer: paper §6 schemes 1..4
inline constexpr Range kMinPairsPerBlock{1.0, 1e9};      ///< integer
inline constexpr Range kBootstrapIterations{0.0, 50.0};  ///< integer
inline constexpr Range kStaleAfterBlocks{1.0, 1e9};      ///< integer
inline constexpr Range kPairMaxGapS{0.0, 600.0};         ///< 0 = the larger scan period
inline constexpr Range kGateChi2{1.0, 1e4};              ///< χ²(2): 1 ≈ 39%, 1e4 = no gate at all
inline constexpr Range kMaxConditionNumber{1.0, 1e15, true};  ///< above 1e15 double precision has no digit left
inline constexpr Range kTrackVelocitySigmaMps{0.0, 100.0};
inline constexpr Range kManoeuvreSigmaMps2{0.0, 100.0};  ///< 10 g
inline constexpr Range kTransponderPriorSigmaM{1e-3, 10000.0};
inline constexpr Range kPriorSigmaRangeBiasM{1e-3, 1e5};
inline constexpr Range kPriorSigmaRangeGain{1e-9, 0.1};
inline constexpr Range kPriorSigmaAzimuthDeg{1e-6, 10.0};
/// Random walks per √s (process noise) and per pair (EKF plant noise):
/// 100 m/√s is 29 km over a day, already meaningless; q²·86400 stays finite.
inline constexpr Range kNoiseRangeBiasM{0.0, 100.0};
inline constexpr Range kNoiseRangeGain{0.0, 1e-2};
inline constexpr Range kNoiseAzimuthDeg{0.0, 1.0};
inline constexpr Range kAircraftTimeoutS{1.0, 86400.0};
inline constexpr Range kClockWindowS{10.0, 86400.0};     ///< clock_window_s
/// late_tolerance_s: [0, 86400] on its own; Validate() also bounds it by clock_window_s.
inline constexpr Range kLateToleranceS{0.0, 86400.0};
inline constexpr Range kFixedRangeGainSigma{1e-9, 0.1};
// Robustness to faulty plots (the plot screen, the Huber loss, the jump detection).
inline constexpr Range kPlotCheckChi2{0.0, 1e6};          ///< 0 = no per-plot check
inline constexpr Range kPlotCheckFloorM{0.0, 100000.0};
inline constexpr Range kIdentityWindowS{1.0, 86400.0};    ///< identity_window_s
inline constexpr Range kHuberK{0.5, 100.0};               ///< in σ of the innovation
inline constexpr Range kJumpThreshold{1.0, 1e6};
inline constexpr Range kJumpInflation{1.0, 1e6};
inline constexpr Range kConsistencyBlocks{1.0, 1000.0};   ///< integer
// Transponder options.
inline constexpr Range kTransponderSigmaM{1e-3, 10000.0};
inline constexpr Range kApplyBelowSigmaM{0.0, 1e9, true};  ///< 1e9 (the default) = always apply
/// Prior σ of a radar's time-stamp bias (s): 1 ms .. 10 s.
inline constexpr Range kTimeBiasPriorSigmaS{1e-3, 10.0};
}  // namespace limits

struct EstimationOptions {
  /// T: a block fires every block_period_s of data time (paper §3).
  double block_period_s = 60.0;
  Estimator estimator = Estimator::kMse;
  /// Paper §6 scheme 1..4 (Figs 2–5): 1 = combination of totals then time
  /// filtering, 2 = combination of differential corrections then time
  /// filtering, 3 = uncoupled per-pair time filtering then combination,
  /// 4 = coupled time filtering (then combination; see `coupling`).
  int scheme = 4;
  /// Per-radar combination of the pair estimates (schemes 1–3 and scheme 4
  /// with coupling pair). The network coupling needs none: its per-radar
  /// result is the marginal of one joint posterior.
  Combination combination = Combination::kBayes;
  PairSelection pairs = PairSelection::kAll;
  /// Scheme 4 only: see Coupling.
  Coupling coupling = Coupling::kAuto;

  /// Largest time between the two plots of a pair; 0 = the larger of the two
  /// radars' scan periods (docs/design.md).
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
  /// The own kinematics without a tracker feed (aircraft_table.hpp): imm =
  /// interacting multiple model (constant-acceleration modes: steady, manoeuvre,
  /// manoeuvre onset) on all radars' corrected plots, pairs of manoeuvring
  /// aircraft left out (Counters::pairs_manoeuvre); cv = the constant-
  /// velocity filter of earlier versions (lags accelerating and turning
  /// aircraft: biased on terminal traffic).
  OwnKinematics own_kinematics = OwnKinematics::kImm;
  /// imm: leave out the pairs whose extrapolation the own model does not
  /// trust (AircraftTable::Judge); false = every pair in, with the imm's
  /// variance (for measuring what the exclusions cost).
  bool manoeuvre_exclusion = true;

  /// Estimate each aircraft's transponder delay jointly as a nuisance parameter
  /// (docs/design.md "what the paper leaves open"): one aircraft's delay cannot then
  /// poison the radar biases. false = the paper's assumption (delay as noise).
  bool transponder_nuisance = true;
  /// Prior σ of a transponder delay (m), zero mean.
  double transponder_prior_sigma_m = 30.0;

  /// Time-stamp bias (docs/design.md "Time-stamp bias"): a fourth term per radar,
  /// t_m = t + Δt, in the joint network filter only. Radar pairs observe the
  /// differences of the Δt (aircraft flying in different directions); the
  /// network-common Δt is not observable from pairs (every plot moves by
  /// −v·Δt along its track and the group differences cancel it): it stays
  /// at its prior N(0, time_bias_prior_sigma_s²) — the σ of the network mean
  /// of the Δt; each Δt is otherwise diffuse — and is reported as such.
  bool time_bias = false;
  double time_bias_prior_sigma_s = 0.1;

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

  /// Time rules (docs/design.md "Data flow", network_clock.hpp). A plot more than
  /// this far (s) from the network's current data time is a clock outlier:
  /// forwarded with the current corrections, kept out of estimation, and it
  /// never moves the block clock; the network's clock moves to a new epoch
  /// only when most active radars have gone there.
  double clock_window_s = 120.0;
  /// A plot this much (s) earlier than its radar's previous plot is still
  /// used (queues reorder); earlier than that it is time_backwards.
  double late_tolerance_s = 1.0;

  /// Fixed transponders (NetworkOptions::fixed_transponders): how they enter.
  FixedTransponderMode fixed_transponder_mode = FixedTransponderMode::kCentralised;
  /// With a single fixed transponder (and no traffic) ΔR and K of a radar are
  /// not separable (paper end of §4): the estimate is then published with K
  /// constrained to 0 ± this σ, so that ΔR carries the range offset seen at
  /// the transponder with an honest σ. 1e-4 ≈ 47 m at 474 km, the order of
  /// the tropospheric range-gain errors.
  double fixed_transponder_range_gain_sigma = 1e-4;

  // ---- Robustness to faulty plots (README "Robustness").
  /// Per-plot check against the aircraft's own kinematic state (before any
  /// pairing): χ² (2 dof) of the plot's corrected position against the
  /// predicted position with covariance P_pred + R_plot + floor²·I; a plot
  /// beyond it (a reflection, a garbled range, another aircraft's identity)
  /// is corrected and forwarded but kept out of estimation (counted:
  /// plots_kinematic_outlier). 0 = no check. 40 ≈ 6.3σ.
  double plot_check_chi2 = 40.0;
  /// σ (m, per axis) added to the check for what the kinematic state does
  /// not model: the radars' uncorrected biases before the first estimate,
  /// turn onsets.
  double plot_check_floor_m = 300.0;
  /// At most one plot per aircraft per radar per scan (half a scan period)
  /// enters estimation; the others (split plots) are corrected and forwarded
  /// (counted: plots_same_scan).
  bool one_plot_per_scan = true;
  /// Identity consistency between Mode S address, Mode 3/A code and track
  /// number (identity_check.hpp): a plot whose identity contradicts what
  /// its aircraft's consistent plots established (a tracker swap, an
  /// address under two live tracks, an ambiguous Mode 3/A code) is
  /// corrected and forwarded with status identity_conflict, kept out of
  /// estimation (counted: plots_identity_conflict).
  bool identity_check = true;
  /// What the identity check learnt is forgotten when not confirmed for
  /// this long (s): a live binding, a duplicate squawk, lasts as long as
  /// plots confirm it, plus this.
  double identity_window_s = 60.0;
  /// Robust loss of the plot-group innovations in the block solve: huber
  /// (weight min(1, k/√χ²) of each new member's innovation against the
  /// group and the current estimate, full covariance; the cold-start block
  /// iterated as IRLS) or none (least squares).
  enum class RobustLoss { kNone, kHuber };
  RobustLoss robust_loss = RobustLoss::kHuber;
  double huber_k = 3.0;
  /// Bias-jump detection per radar (CUSUM of the block's normalised
  /// innovation statistic); on detection the radar's covariance is inflated
  /// by jump_inflation so the filter re-converges in a few blocks.
  bool jump_detection = true;
  double jump_threshold = 30.0;
  double jump_inflation = 1e4;
  /// On alarm, size the inflation from the jump the alarm block estimated:
  /// only the terms whose jump is significant (beyond 3σ of the jump
  /// estimate) are inflated, by the estimate² plus its variance, and before
  /// the alarm block's update, so that block already takes the new bias;
  /// the other terms keep their information. false: every term by
  /// jump_inflation after the update (earlier versions).
  bool jump_sized = true;
  /// The per-radar consistency figure averages this many recent blocks.
  int consistency_blocks = 10;

  /// true when scheme 4 runs the joint network filter (Coupling).
  [[nodiscard]] bool UsesNetworkFilter() const;
  /// One line for the start-up log on what the pair filters' configuration
  /// has of the robust machinery (empty with the network filter, or when no
  /// robust option is on): the pair couplings of scheme 4 (MSE, EKF) have the
  /// χ² gate and the Huber loss, not the bias-jump detection; schemes 1–3
  /// and LSE the plot screen and the gate.
  [[nodiscard]] std::string PairRobustnessNote() const;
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

/// A fixed transponder (site monitor, "parrot") at a surveyed position. Its
/// plots are recognised by their aircraft identity.
struct FixedTransponderSite {
  std::string id;        ///< name in messages and reports
  /// Aircraft identity of its plots, as AircraftIdentity() builds it
  /// ("mode_s:3C0F01", "mode_3a:7776" or "track:…").
  std::string identity;
  double x_m = 0.0;      ///< surveyed position, system plane
  double y_m = 0.0;
  double height_m = kNaN;  ///< antenna height (m above the ellipsoid; NaN = unknown)
  /// Calibrated transponder delay (range offset, m) and its σ: the delay is
  /// estimated as a nuisance with this prior, shared by every radar that sees
  /// the transponder (a wrong calibration must not be counted once per plot).
  double delay_m = 0.0;
  double sigma_delay_m = 1.0;
  /// σ of the surveyed position (m, each axis), added to the plot noise.
  double sigma_position_m = 0.0;
};

struct NetworkOptions {
  std::vector<RadarSite> radars;
  std::vector<FixedTransponderSite> fixed_transponders;
  [[nodiscard]] bool Validate(std::string* error) const;
  /// Index of a radar id, -1 if unknown.
  [[nodiscard]] RadarIndex Find(const std::string& id) const;
};

/// ADS-B as an absolute reference (adsb.hpp; config section `adsb:`).
struct AdsbOptions {
  /// The ADS-B stage runs: plots' Mode S addresses are stored and
  /// matched, reports go into the store. Off, a plot never reaches the stage
  /// (no address store, lookup or queue per plot) and every report is
  /// refused (AdsbTracks::Add::kOff, counted). A run switch, never inferred
  /// from the data: the offline replay turns it on only for an ADS-B source
  /// (`--adsb`, or `--asterix` for its CAT021), the daemon whenever it is on
  /// (it then subscribes to dds.adsb_topic). With no reports the results
  /// are the same either way (tests: AdsbStageSwitch).
  bool enabled = true;
  int min_nacp = 7;          ///< EPU < 185 m (0.1 NM); lower NACp is left out (counted)
  int min_nic = 0;           ///< NIC below it: left out (counted); 0 = not checked
  int assumed_nacp = -1;     ///< for reports without NACp (-1: they are left out)
  double max_gap_s = 3.0;    ///< bracketing reports farther apart: no interpolation
  double transponder_sigma_m = 30.0;  ///< σ_b of the delay prior (the pipeline's)
  double bad_chi2_per_dof = 4.0;      ///< bad avionics: residual χ²/dof above this
  int bad_min_plots = 10;             ///< ... judged only with this many plots
  double bad_delay_sigmas = 5.0;      ///< ... or |b̂| above this many σ_b
  /// ADS-B positions join the joint network filter's plot groups (coupling
  /// network): false keeps ADS-B a reference beside the filter only.
  bool in_filter = true;
  /// The judge forgets an aircraft not seen for this long (its sums, its
  /// verdict): bounded memory in a service that runs for months; a
  /// returning aircraft is judged again.
  double judge_window_s = 21600.0;
  /// Assumed correlation time τ (s) of each aircraft's ADS-B position error,
  /// a first-order Gauss–Markov process: the filter counts a report only for
  /// what it adds to the aircraft's previous one (AdsbCorrelationInflation,
  /// adsb.hpp). It should be at least the true τ (then the σ stays honest);
  /// 0 takes the errors as white. GNSS errors correlate over minutes.
  double error_tau_s = 300.0;

  [[nodiscard]] bool Validate(std::string* error) const;
};

struct PipelineOptions {
  NetworkOptions network;
  EstimationOptions estimation;
  TransponderOptions transponder;
  AdsbOptions adsb;
  [[nodiscard]] bool Validate(std::string* error) const;
};

}  // namespace ssrbias
