// Every rejection of the core options, with its message.
#include "ssrbias/core/options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

namespace ssrbias {
namespace {

PipelineOptions Valid() {
  PipelineOptions o;
  RadarSite r;
  r.id = "R1";
  o.network.radars = {r};
  return o;
}

struct Rejection {
  const char* name;
  std::function<void(PipelineOptions&)> mutate;
  const char* message;
};

class OptionsRejection : public ::testing::TestWithParam<Rejection> {};

TEST_P(OptionsRejection, NamesFieldValueAndRule) {
  PipelineOptions o = Valid();
  std::string error;
  ASSERT_TRUE(o.Validate(&error)) << error;
  GetParam().mutate(o);
  EXPECT_FALSE(o.Validate(&error));
  EXPECT_EQ(error, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    All, OptionsRejection,
    ::testing::Values(
        Rejection{"no_radars", [](auto& o) { o.network.radars.clear(); }, "radars = []: at least one radar is required"},
        Rejection{"duplicate_id", [](auto& o) { o.network.radars.push_back(o.network.radars[0]); },
                  "radars[1].id = R1: duplicate radar id"},
        Rejection{"too_many_radars",
                  [](auto& o) {
                    o.network.radars.resize(129, o.network.radars[0]);
                    for (std::size_t i = 0; i < o.network.radars.size(); ++i) o.network.radars[i].id = std::string(1, 'R') += std::to_string(i);
                  },
                  "radars = 129: at most 128 radars per service"},
        Rejection{"empty_id", [](auto& o) { o.network.radars[0].id = ""; }, "radars[0].id = \"\": must not be empty"},
        Rejection{"sigma_range", [](auto& o) { o.network.radars[0].sigma_range_m = 0; },
                  "radars[0].sigma_range_m = 0: must be in [0.1, 10000]"},
        Rejection{"sigma_azimuth", [](auto& o) { o.network.radars[0].sigma_azimuth_rad = -1e-3; },
                  "radars[0].sigma_azimuth_deg = -0.05729577951: must be in [1e-05, 10]"},
        Rejection{"max_range", [](auto& o) { o.network.radars[0].max_range_m = std::nan(""); },
                  "radars[0].max_range_m = nan: must be in [1000, 1000000]"},
        Rejection{"scan", [](auto& o) { o.network.radars[0].scan_period_s = 0; },
                  "radars[0].scan_period_s = 0: must be in [0.5, 60]"},
        Rejection{"sac", [](auto& o) { o.network.radars[0].sac = 300; }, "radars[0].sac = 300: must be in [0, 255]"},
        Rejection{"sic", [](auto& o) { o.network.radars[0].sic = -7; }, "radars[0].sic = -7: must be in [0, 255]"},
        Rejection{"position", [](auto& o) { o.network.radars[0].x_m = std::numeric_limits<double>::infinity(); },
                  "radars[0].position.x_m = inf: must be in [-10000000, 10000000]"},
        Rejection{"block", [](auto& o) { o.estimation.block_period_s = -5; },
                  "estimation.block_period_s = -5: must be in [1, 86400]"},
        Rejection{"scheme", [](auto& o) { o.estimation.scheme = 5; }, "estimation.scheme = 5: must be in [1, 4]"},
        Rejection{"gap", [](auto& o) { o.estimation.pair_max_gap_s = -1; },
                  "estimation.pair_max_gap_s = -1: must be in [0, 600]"},
        Rejection{"gate", [](auto& o) { o.estimation.gate_chi2 = 0; }, "estimation.gate_chi2 = 0: must be in [1, 10000]"},
        Rejection{"min_pairs", [](auto& o) { o.estimation.min_pairs_per_block = 0; },
                  "estimation.min_pairs_per_block = 0: must be in [1, 1000000000]"},
        Rejection{"cond", [](auto& o) { o.estimation.max_condition_number = 0.5; },
                  "estimation.max_condition_number = 0.5: must be in (1, 1e+15]"},
        Rejection{"track_sigma", [](auto& o) { o.estimation.track_velocity_sigma_mps = -1; },
                  "estimation.track_velocity_sigma_mps = -1: must be in [0, 100]"},
        Rejection{"tp_prior", [](auto& o) { o.estimation.transponder_prior_sigma_m = 0; },
                  "estimation.transponder_prior_sigma_m = 0: must be in [0.001, 10000]"},
        Rejection{"prior_r", [](auto& o) { o.estimation.prior_sigma_range_bias_m = 0; },
                  "estimation.prior_sigma_range_bias_m = 0: must be in [0.001, 100000]"},
        Rejection{"prior_k", [](auto& o) { o.estimation.prior_sigma_range_gain = -1; },
                  "estimation.prior_sigma_range_gain = -1: must be in [1e-09, 0.1]"},
        Rejection{"prior_a", [](auto& o) { o.estimation.prior_sigma_azimuth_deg = 0; },
                  "estimation.prior_sigma_azimuth_deg = 0: must be in [1e-06, 10]"},
        Rejection{"q_r", [](auto& o) { o.estimation.process_noise_range_bias_m = -1; },
                  "estimation.process_noise_range_bias_m = -1: must be in [0, 100]"},
        Rejection{"q_k", [](auto& o) { o.estimation.process_noise_range_gain = -1; },
                  "estimation.process_noise_range_gain = -1: must be in [0, 0.01]"},
        Rejection{"q_a", [](auto& o) { o.estimation.process_noise_azimuth_deg = -1; },
                  "estimation.process_noise_azimuth_deg = -1: must be in [0, 1]"},
        Rejection{"ekf_r", [](auto& o) { o.estimation.ekf_plant_noise_range_bias_m = -1; },
                  "estimation.ekf_plant_noise_range_bias_m = -1: must be in [0, 100]"},
        Rejection{"ekf_k", [](auto& o) { o.estimation.ekf_plant_noise_range_gain = -1; },
                  "estimation.ekf_plant_noise_range_gain = -1: must be in [0, 0.01]"},
        Rejection{"ekf_a", [](auto& o) { o.estimation.ekf_plant_noise_azimuth_deg = -1; },
                  "estimation.ekf_plant_noise_azimuth_deg = -1: must be in [0, 1]"},
        Rejection{"timeout", [](auto& o) { o.estimation.aircraft_timeout_s = 0; },
                  "estimation.aircraft_timeout_s = 0: must be in [1, 86400]"},
        Rejection{"stale", [](auto& o) { o.estimation.stale_after_blocks = 0; },
                  "estimation.stale_after_blocks = 0: must be in [1, 1000000000]"},
        Rejection{"plot_check", [](auto& o) { o.estimation.plot_check_chi2 = -1; },
                  "estimation.plot_check_chi2 = -1: must be in [0, 1000000]"},
        Rejection{"plot_floor", [](auto& o) { o.estimation.plot_check_floor_m = kNaN; },
                  "estimation.plot_check_floor_m = nan: must be in [0, 100000]"},
        Rejection{"huber_k", [](auto& o) { o.estimation.huber_k = 0.1; },
                  "estimation.huber_k = 0.1: must be in [0.5, 100]"},
        Rejection{"jump_threshold", [](auto& o) { o.estimation.jump_threshold = 0.5; },
                  "estimation.jump_threshold = 0.5: must be in [1, 1000000]"},
        Rejection{"jump_inflation", [](auto& o) { o.estimation.jump_inflation = 0; },
                  "estimation.jump_inflation = 0: must be in [1, 1000000]"},
        Rejection{"consistency_blocks", [](auto& o) { o.estimation.consistency_blocks = 0; },
                  "estimation.consistency_blocks = 0: must be in [1, 1000]"},
        Rejection{"adsb_min_nacp", [](auto& o) { o.adsb.min_nacp = 12; }, "adsb.min_nacp = 12: must be in [1, 11]"},
        Rejection{"adsb_min_nic", [](auto& o) { o.adsb.min_nic = -1; }, "adsb.min_nic = -1: must be in [0, 11]"},
        Rejection{"adsb_assumed_nacp", [](auto& o) { o.adsb.assumed_nacp = 12; },
                  "adsb.assumed_nacp = 12: must be in [-1, 11]"},
        Rejection{"adsb_window", [](auto& o) { o.adsb.judge_window_s = 1; },
                  "adsb.judge_window_s = 1: must be in [60, 100000000]"},
        Rejection{"adsb_min_plots", [](auto& o) { o.adsb.bad_min_plots = 0; }, "adsb.bad_min_plots = 0: must be in [2, 1000000]"},
        Rejection{"adsb_gap", [](auto& o) { o.adsb.max_gap_s = kNaN; }, "adsb.max_gap_s = nan: must be in [0.1, 60]"},
        Rejection{"adsb_chi2", [](auto& o) { o.adsb.bad_chi2_per_dof = 0.5; },
                  "adsb.bad_chi2_per_dof = 0.5: must be in [1, 1000000]"},
        Rejection{"adsb_delay", [](auto& o) { o.adsb.bad_delay_sigmas = 1e7; },
                  "adsb.bad_delay_sigmas = 10000000: must be in [1, 1000000]"},
        Rejection{"adsb_error_tau", [](auto& o) { o.adsb.error_tau_s = -1; }, "adsb.error_tau_s = -1: must be in [0, 3600]"},
        Rejection{"tp_sigma", [](auto& o) { o.transponder.prior_sigma_m = 0; },
                  "transponder.prior_sigma_m = 0: must be in [0.001, 10000]"},
        // Values that used to be accepted and ran to nonsense.
        Rejection{"block_tiny", [](auto& o) { o.estimation.block_period_s = 1e-3; },
                  "estimation.block_period_s = 0.001: must be in [1, 86400]"},
        Rejection{"block_denormal", [](auto& o) { o.estimation.block_period_s = 1e-300; },
                  "estimation.block_period_s = 1e-300: must be in [1, 86400]"},
        Rejection{"block_over_a_day", [](auto& o) { o.estimation.block_period_s = 86401; },
                  "estimation.block_period_s = 86401: must be in [1, 86400]"},
        Rejection{"q_r_huge", [](auto& o) { o.estimation.process_noise_range_bias_m = 1e300; },
                  "estimation.process_noise_range_bias_m = 1e+300: must be in [0, 100]"},
        Rejection{"q_r_inf", [](auto& o) { o.estimation.process_noise_range_bias_m = HUGE_VAL; },
                  "estimation.process_noise_range_bias_m = inf: must be in [0, 100]"},
        Rejection{"gate_tiny", [](auto& o) { o.estimation.gate_chi2 = 1e-300; },
                  "estimation.gate_chi2 = 1e-300: must be in [1, 10000]"},
        Rejection{"gate_huge", [](auto& o) { o.estimation.gate_chi2 = 1e5; },
                  "estimation.gate_chi2 = 100000: must be in [1, 10000]"},
        Rejection{"cond_huge", [](auto& o) { o.estimation.max_condition_number = 1e300; },
                  "estimation.max_condition_number = 1e+300: must be in (1, 1e+15]"},
        Rejection{"sigma_range_huge", [](auto& o) { o.network.radars[0].sigma_range_m = 1e200; },
                  "radars[0].sigma_range_m = 1e+200: must be in [0.1, 10000]"},
        Rejection{"scan_too_long", [](auto& o) { o.network.radars[0].scan_period_s = 3600; },
                  "radars[0].scan_period_s = 3600: must be in [0.5, 60]"},
        Rejection{"max_range_huge", [](auto& o) { o.network.radars[0].max_range_m = 1e7; },
                  "radars[0].max_range_m = 10000000: must be in [1000, 1000000]"},
        Rejection{"position_y_far", [](auto& o) { o.network.radars[0].y_m = 2e7; },
                  "radars[0].position.y_m = 20000000: must be in [-10000000, 10000000]"},
        Rejection{"gain_prior_huge", [](auto& o) { o.estimation.prior_sigma_range_gain = 1; },
                  "estimation.prior_sigma_range_gain = 1: must be in [1e-09, 0.1]"},
        Rejection{"timeout_huge", [](auto& o) { o.estimation.aircraft_timeout_s = 1e300; },
                  "estimation.aircraft_timeout_s = 1e+300: must be in [1, 86400]"},
        Rejection{"fixed_delay_inf",
                  [](auto& o) {
                    o.network.fixed_transponders = {FixedTransponderSite{.id = std::string("P"),
                                                                         .identity = std::string("mode_3a:7776"),
                                                                         .delay_m = HUGE_VAL}};
                  },
                  "fixed_transponders[0].delay_m = inf: must be in [-10000, 10000]"},
        Rejection{"tp_apply", [](auto& o) { o.transponder.apply_below_sigma_m = -1; },
                  "transponder.apply_below_sigma_m = -1: must be in (0, 1000000000]"}),
    [](const auto& info) { return std::string(info.param.name); });

// The limits include every default, and Rule() says what Contains() checks.
TEST(Options, RangesAreConsistent) {
  EXPECT_EQ((Range{1.0, 86400.0}).Rule(), "must be in [1, 86400]");
  EXPECT_EQ((Range{0.0, 1e9, true}).Rule(), "must be in (0, 1000000000]");
  EXPECT_FALSE((Range{0.0, 1e9, true}).Contains(0.0));
  EXPECT_TRUE((Range{0.0, 1e9, true}).Contains(1e9));
  EXPECT_FALSE((Range{0.0, 1.0}).Contains(std::nan("")));
  EXPECT_FALSE((Range{-HUGE_VAL, HUGE_VAL}).Contains(std::nan("")));
  const EstimationOptions e;
  EXPECT_TRUE(limits::kBlockPeriodS.Contains(e.block_period_s));
  EXPECT_TRUE(limits::kGateChi2.Contains(e.gate_chi2));
  EXPECT_TRUE(limits::kMaxConditionNumber.Contains(e.max_condition_number));
  EXPECT_TRUE(limits::kPriorSigmaRangeGain.Contains(e.prior_sigma_range_gain));
  EXPECT_TRUE(limits::kApplyBelowSigmaM.Contains(TransponderOptions{}.apply_below_sigma_m));
  const RadarSite r;
  EXPECT_TRUE(limits::kSigmaAzimuthDeg.Contains(r.sigma_azimuth_rad * kRadToDeg));
  EXPECT_TRUE(limits::kMaxRangeM.Contains(r.max_range_m));
  // The largest process noise over a day stays finite (no overflow to inf).
  EXPECT_TRUE(std::isfinite(limits::kNoiseRangeBiasM.hi * limits::kNoiseRangeBiasM.hi * limits::kAircraftTimeoutS.hi));
}

TEST(Options, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(Valid().Validate(&error)) << error;
  EXPECT_EQ(Valid().network.Find("R1"), 0);
  EXPECT_EQ(Valid().network.Find("R9"), -1);
}

}  // namespace
}  // namespace ssrbias

// The options added for radar networks and fixed transponders: defaults,
// the coupling rule, and every rejection with its message.
namespace ssrbias::network_options {
namespace {

PipelineOptions Valid() {
  PipelineOptions o;
  RadarSite r;
  r.id = "R1";
  RadarSite q = r;
  q.id = "R2";
  q.x_m = 100000.0;
  o.network.radars = {r, q};
  return o;
}

FixedTransponderSite Monitor() {
  FixedTransponderSite f;
  f.id = "FT1";
  f.identity = "mode_s:3CFF01";
  f.x_m = 1000.0;
  return f;
}

TEST(NetworkOptions, DefaultsAndCoupling) {
  const PipelineOptions o = Valid();
  std::string error;
  EXPECT_TRUE(o.Validate(&error)) << error;
  EXPECT_EQ(o.estimation.scheme, 4);
  EXPECT_EQ(o.estimation.coupling, Coupling::kAuto);
  EXPECT_EQ(o.estimation.fixed_transponder_mode, FixedTransponderMode::kCentralised);
  EXPECT_TRUE(o.estimation.UsesNetworkFilter());  // mse, pairs all
  EstimationOptions e = o.estimation;
  e.estimator = Estimator::kEkf;
  EXPECT_FALSE(e.UsesNetworkFilter());  // auto: the per-pair bank
  e = o.estimation;
  e.pairs = PairSelection::kAdjacent;
  EXPECT_FALSE(e.UsesNetworkFilter());
  e = o.estimation;
  e.coupling = Coupling::kPair;
  EXPECT_FALSE(e.UsesNetworkFilter());
  for (int scheme = 1; scheme <= 3; ++scheme) {
    e = o.estimation;
    e.scheme = scheme;
    EXPECT_TRUE(e.Validate(&error)) << error;  // all four schemes are implemented
    EXPECT_FALSE(e.UsesNetworkFilter());
  }
  EXPECT_STREQ(ToString(Coupling::kNetwork), "network");
  EXPECT_STREQ(ToString(FixedTransponderMode::kDistributed), "distributed");
}

TEST(NetworkOptions, MonitorsAreValidInBothModes) {
  PipelineOptions o = Valid();
  o.network.fixed_transponders = {Monitor()};
  std::string error;
  EXPECT_TRUE(o.Validate(&error)) << error;
  o.estimation.fixed_transponder_mode = FixedTransponderMode::kDistributed;
  o.estimation.estimator = Estimator::kLse;
  EXPECT_TRUE(o.Validate(&error)) << error;
}

struct Rejection {
  const char* name;
  std::function<void(PipelineOptions&)> mutate;
  const char* message;
};

class NetworkOptionsRejection : public ::testing::TestWithParam<Rejection> {};

TEST_P(NetworkOptionsRejection, NamesFieldValueAndRule) {
  PipelineOptions o = Valid();
  o.network.fixed_transponders = {Monitor()};
  std::string error;
  ASSERT_TRUE(o.Validate(&error)) << error;
  GetParam().mutate(o);
  EXPECT_FALSE(o.Validate(&error));
  EXPECT_EQ(error, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    All, NetworkOptionsRejection,
    ::testing::Values(
        Rejection{"coupling_scheme",
                  [](auto& o) {
                    o.estimation.coupling = Coupling::kNetwork;
                    o.estimation.scheme = 2;
                  },
                  "estimation.coupling = network: applies to scheme 4 only"},
        Rejection{"coupling_estimator",
                  [](auto& o) {
                    o.estimation.coupling = Coupling::kNetwork;
                    o.estimation.estimator = Estimator::kEkf;
                  },
                  "estimation.coupling = network: needs estimator mse (the joint filter works on information "
                  "sums; lse and ekf run with coupling pair)"},
        Rejection{"coupling_pairs",
                  [](auto& o) {
                    o.estimation.coupling = Coupling::kNetwork;
                    o.estimation.pairs = PairSelection::kDisjoint;
                  },
                  "estimation.coupling = network: needs pairs all (disjoint and adjacent are pair-wise by definition)"},
        Rejection{"centralised_needs_network", [](auto& o) { o.estimation.coupling = Coupling::kPair; },
                  "estimation.fixed_transponder_mode = centralised: needs the network filter (scheme 4, coupling "
                  "network or auto with estimator mse and pairs all); use distributed"},
        Rejection{"gain_sigma", [](auto& o) { o.estimation.fixed_transponder_range_gain_sigma = 0; },
                  "estimation.fixed_transponder_range_gain_sigma = 0: must be in [1e-09, 0.1]"},
        Rejection{"ft_id", [](auto& o) { o.network.fixed_transponders[0].id = ""; },
                  "fixed_transponders[0].id = \"\": must not be empty"},
        Rejection{"ft_dup", [](auto& o) { o.network.fixed_transponders.push_back(o.network.fixed_transponders[0]); },
                  "fixed_transponders[1].id = FT1: duplicate fixed transponder id"},
        Rejection{"ft_dup_identity",
                  [](auto& o) {
                    o.network.fixed_transponders.push_back(o.network.fixed_transponders[0]);
                    o.network.fixed_transponders[1].id = "FT2";
                  },
                  "fixed_transponders[1].identity = mode_s:3CFF01: duplicate fixed transponder identity"},
        Rejection{"ft_identity", [](auto& o) { o.network.fixed_transponders[0].identity = ""; },
                  "fixed_transponders[0].identity = \"\": must not be empty (mode_s, mode_3a or track_id)"},
        Rejection{"ft_position", [](auto& o) { o.network.fixed_transponders[0].y_m = std::nan(""); },
                  "fixed_transponders[0].position.y_m = nan: must be in [-10000000, 10000000]"},
        Rejection{"ft_delay", [](auto& o) { o.network.fixed_transponders[0].delay_m = std::nan(""); },
                  "fixed_transponders[0].delay_m = nan: must be in [-10000, 10000]"},
        Rejection{"ft_sigma_delay", [](auto& o) { o.network.fixed_transponders[0].sigma_delay_m = 0; },
                  "fixed_transponders[0].sigma_delay_m = 0: must be in [0.001, 10000]"},
        Rejection{"ft_sigma_position", [](auto& o) { o.network.fixed_transponders[0].sigma_position_m = -1; },
                  "fixed_transponders[0].sigma_position_m = -1: must be in [0, 10000]"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace ssrbias::network_options
