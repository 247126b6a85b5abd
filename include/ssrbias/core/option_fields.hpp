// The numeric options of the core as rows: configuration key (within its
// section), member and range (limits::). One row per option is the one home
// of its key and its rule: Validate() checks every row, and the config
// loader (io, src/io/config_*.cpp) builds its key table from the same rows,
// so the parser, the writer, the comparison and the configuration reference
// (docs/reference/configuration.md) cannot state another name or range.
#pragma once

#include "ssrbias/core/options.hpp"

#include <array>

namespace ssrbias::fields {

/// A numeric option of struct S: its key, its member, its range.
template <class S, class T>
struct Field {
  const char* key;
  T S::*member;
  Range range;
};
template <class S>
using Real = Field<S, double>;
template <class S>
using Integer = Field<S, int>;

// ---- radars[] (RadarSite). sigma_azimuth_deg is stored in radians: its
// row is io's (config_sites.cpp), its range limits::kSigmaAzimuthDeg.
namespace radar {
using R = RadarSite;
inline constexpr Real<R> kX{"x_m", &R::x_m, limits::kPlaneCoordinateM};  ///< under position
inline constexpr Real<R> kY{"y_m", &R::y_m, limits::kPlaneCoordinateM};  ///< under position
inline constexpr Real<R> kSigmaRange{"sigma_range_m", &R::sigma_range_m, limits::kSigmaRangeM};
inline constexpr Real<R> kMaxRange{"max_range_m", &R::max_range_m, limits::kMaxRangeM};
inline constexpr Real<R> kScanPeriod{"scan_period_s", &R::scan_period_s, limits::kScanPeriodS};
inline constexpr Integer<R> kSac{"sac", &R::sac, limits::kAsterixSacSic};  ///< -1 = not configured
inline constexpr Integer<R> kSic{"sic", &R::sic, limits::kAsterixSacSic};  ///< -1 = not configured
inline constexpr std::array kReals{kSigmaRange, kMaxRange, kScanPeriod};
inline constexpr std::array kPosition{kX, kY};
}  // namespace radar

// ---- fixed_transponders[] (FixedTransponderSite).
namespace fixed {
using F = FixedTransponderSite;
inline constexpr Real<F> kX{"x_m", &F::x_m, limits::kPlaneCoordinateM};  ///< under position
inline constexpr Real<F> kY{"y_m", &F::y_m, limits::kPlaneCoordinateM};  ///< under position
inline constexpr Real<F> kDelay{"delay_m", &F::delay_m, limits::kFixedDelayM};
inline constexpr Real<F> kSigmaDelay{"sigma_delay_m", &F::sigma_delay_m, limits::kFixedSigmaDelayM};
inline constexpr Real<F> kSigmaPosition{"sigma_position_m", &F::sigma_position_m, limits::kFixedSigmaPositionM};
inline constexpr std::array kReals{kDelay, kSigmaDelay, kSigmaPosition};
inline constexpr std::array kPosition{kX, kY};
}  // namespace fixed

// ---- estimation (EstimationOptions).
namespace estimation {
using E = EstimationOptions;
inline constexpr Real<E> kBlockPeriod{"block_period_s", &E::block_period_s, limits::kBlockPeriodS};
inline constexpr Integer<E> kScheme{"scheme", &E::scheme, limits::kScheme};
inline constexpr Real<E> kPairMaxGap{"pair_max_gap_s", &E::pair_max_gap_s, limits::kPairMaxGapS};
inline constexpr Real<E> kGateChi2{"gate_chi2", &E::gate_chi2, limits::kGateChi2};
inline constexpr Integer<E> kMinPairs{"min_pairs_per_block", &E::min_pairs_per_block, limits::kMinPairsPerBlock};
inline constexpr Real<E> kMaxCondition{"max_condition_number", &E::max_condition_number,
                                       limits::kMaxConditionNumber};
inline constexpr Real<E> kTrackVelocitySigma{"track_velocity_sigma_mps", &E::track_velocity_sigma_mps,
                                             limits::kTrackVelocitySigmaMps};
inline constexpr Real<E> kManoeuvreSigma{"manoeuvre_sigma_mps2", &E::manoeuvre_sigma_mps2,
                                         limits::kManoeuvreSigmaMps2};
inline constexpr Real<E> kTransponderPriorSigma{"transponder_prior_sigma_m", &E::transponder_prior_sigma_m,
                                                limits::kTransponderPriorSigmaM};
inline constexpr Real<E> kTimeBiasPriorSigma{"time_bias_prior_sigma_s", &E::time_bias_prior_sigma_s,
                                             limits::kTimeBiasPriorSigmaS};
inline constexpr Real<E> kPriorRangeBias{"prior_sigma_range_bias_m", &E::prior_sigma_range_bias_m,
                                         limits::kPriorSigmaRangeBiasM};
inline constexpr Real<E> kPriorRangeGain{"prior_sigma_range_gain", &E::prior_sigma_range_gain,
                                         limits::kPriorSigmaRangeGain};
inline constexpr Real<E> kPriorAzimuth{"prior_sigma_azimuth_deg", &E::prior_sigma_azimuth_deg,
                                       limits::kPriorSigmaAzimuthDeg};
inline constexpr Real<E> kNoiseRangeBias{"process_noise_range_bias_m", &E::process_noise_range_bias_m,
                                         limits::kNoiseRangeBiasM};
inline constexpr Real<E> kNoiseRangeGain{"process_noise_range_gain", &E::process_noise_range_gain,
                                         limits::kNoiseRangeGain};
inline constexpr Real<E> kNoiseAzimuth{"process_noise_azimuth_deg", &E::process_noise_azimuth_deg,
                                       limits::kNoiseAzimuthDeg};
inline constexpr Real<E> kPlantRangeBias{"ekf_plant_noise_range_bias_m", &E::ekf_plant_noise_range_bias_m,
                                         limits::kNoiseRangeBiasM};
inline constexpr Real<E> kPlantRangeGain{"ekf_plant_noise_range_gain", &E::ekf_plant_noise_range_gain,
                                         limits::kNoiseRangeGain};
inline constexpr Real<E> kPlantAzimuth{"ekf_plant_noise_azimuth_deg", &E::ekf_plant_noise_azimuth_deg,
                                       limits::kNoiseAzimuthDeg};
inline constexpr Integer<E> kBootstrap{"bootstrap_iterations", &E::bootstrap_iterations,
                                       limits::kBootstrapIterations};
inline constexpr Real<E> kAircraftTimeout{"aircraft_timeout_s", &E::aircraft_timeout_s, limits::kAircraftTimeoutS};
inline constexpr Integer<E> kStaleAfter{"stale_after_blocks", &E::stale_after_blocks, limits::kStaleAfterBlocks};
inline constexpr Real<E> kClockWindow{"clock_window_s", &E::clock_window_s, limits::kClockWindowS};
/// Validate() also bounds it by clock_window_s.
inline constexpr Real<E> kLateTolerance{"late_tolerance_s", &E::late_tolerance_s, limits::kLateToleranceS};
inline constexpr Real<E> kFixedGainSigma{"fixed_transponder_range_gain_sigma",
                                         &E::fixed_transponder_range_gain_sigma, limits::kFixedRangeGainSigma};
inline constexpr Real<E> kPlotCheckChi2{"plot_check_chi2", &E::plot_check_chi2, limits::kPlotCheckChi2};
inline constexpr Real<E> kPlotCheckFloor{"plot_check_floor_m", &E::plot_check_floor_m, limits::kPlotCheckFloorM};
inline constexpr Real<E> kIdentityWindow{"identity_window_s", &E::identity_window_s, limits::kIdentityWindowS};
inline constexpr Real<E> kHuberK{"huber_k", &E::huber_k, limits::kHuberK};
inline constexpr Real<E> kJumpThreshold{"jump_threshold", &E::jump_threshold, limits::kJumpThreshold};
inline constexpr Real<E> kJumpInflation{"jump_inflation", &E::jump_inflation, limits::kJumpInflation};
inline constexpr Integer<E> kConsistencyBlocks{"consistency_blocks", &E::consistency_blocks,
                                               limits::kConsistencyBlocks};
inline constexpr std::array kReals{
    kBlockPeriod,    kPairMaxGap,      kGateChi2,       kMaxCondition,   kTrackVelocitySigma, kManoeuvreSigma,
    kTransponderPriorSigma, kTimeBiasPriorSigma, kPriorRangeBias, kPriorRangeGain, kPriorAzimuth,
    kNoiseRangeBias, kNoiseRangeGain,  kNoiseAzimuth,   kPlantRangeBias, kPlantRangeGain,     kPlantAzimuth,
    kAircraftTimeout, kClockWindow,    kLateTolerance,  kFixedGainSigma, kPlotCheckChi2,      kPlotCheckFloor,
    kIdentityWindow, kHuberK,          kJumpThreshold,  kJumpInflation};
inline constexpr std::array kIntegers{kScheme, kMinPairs, kBootstrap, kStaleAfter, kConsistencyBlocks};
}  // namespace estimation

// ---- transponder (TransponderOptions).
namespace transponder {
using T = TransponderOptions;
inline constexpr Real<T> kPriorSigma{"prior_sigma_m", &T::prior_sigma_m, limits::kTransponderSigmaM};
inline constexpr Real<T> kApplyBelow{"apply_below_sigma_m", &T::apply_below_sigma_m, limits::kApplyBelowSigmaM};
inline constexpr std::array kReals{kPriorSigma, kApplyBelow};
}  // namespace transponder

// ---- adsb (AdsbOptions).
namespace adsb {
using A = AdsbOptions;
inline constexpr Integer<A> kMinNacp{"min_nacp", &A::min_nacp, limits::kAdsbMinNacp};
inline constexpr Integer<A> kMinNic{"min_nic", &A::min_nic, limits::kAdsbMinNic};
inline constexpr Integer<A> kAssumedNacp{"assumed_nacp", &A::assumed_nacp, limits::kAdsbAssumedNacp};
inline constexpr Real<A> kMaxGap{"max_gap_s", &A::max_gap_s, limits::kAdsbMaxGapS};
inline constexpr Real<A> kBadChi2{"bad_chi2_per_dof", &A::bad_chi2_per_dof, limits::kAdsbBadChi2PerDof};
inline constexpr Integer<A> kBadMinPlots{"bad_min_plots", &A::bad_min_plots, limits::kAdsbBadMinPlots};
inline constexpr Real<A> kBadDelaySigmas{"bad_delay_sigmas", &A::bad_delay_sigmas, limits::kAdsbBadDelaySigmas};
inline constexpr Real<A> kJudgeWindow{"judge_window_s", &A::judge_window_s, limits::kAdsbJudgeWindowS};
inline constexpr Real<A> kErrorTau{"error_tau_s", &A::error_tau_s, limits::kAdsbErrorTauS};
inline constexpr std::array kReals{kMaxGap, kBadChi2, kBadDelaySigmas, kJudgeWindow, kErrorTau};
inline constexpr std::array kIntegers{kMinNacp, kMinNic, kAssumedNacp, kBadMinPlots};
}  // namespace adsb

}  // namespace ssrbias::fields
