// Every rejection of the core options, with its message.
#include "ssrbias/core/options.hpp"

#include <gtest/gtest.h>

#include <functional>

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
        Rejection{"empty_id", [](auto& o) { o.network.radars[0].id = ""; }, "radars[0].id = \"\": must not be empty"},
        Rejection{"sigma_range", [](auto& o) { o.network.radars[0].sigma_range_m = 0; },
                  "radars[0].sigma_range_m = 0: must be a finite number > 0"},
        Rejection{"sigma_azimuth", [](auto& o) { o.network.radars[0].sigma_azimuth_rad = -1e-3; },
                  "radars[0].sigma_azimuth_deg = -0.05729577951: must be a finite number > 0"},
        Rejection{"max_range", [](auto& o) { o.network.radars[0].max_range_m = std::nan(""); },
                  "radars[0].max_range_m = nan: must be a finite number > 0"},
        Rejection{"scan", [](auto& o) { o.network.radars[0].scan_period_s = 0; },
                  "radars[0].scan_period_s = 0: must be a finite number > 0"},
        Rejection{"sac", [](auto& o) { o.network.radars[0].sac = 300; }, "radars[0].sac = 300: must be 0..255"},
        Rejection{"sic", [](auto& o) { o.network.radars[0].sic = -7; }, "radars[0].sic = -7: must be 0..255"},
        Rejection{"position", [](auto& o) { o.network.radars[0].x_m = std::numeric_limits<double>::infinity(); },
                  "radars[0].position = inf: must be finite"},
        Rejection{"block", [](auto& o) { o.estimation.block_period_s = -5; },
                  "estimation.block_period_s = -5: must be a finite number > 0"},
        Rejection{"scheme", [](auto& o) { o.estimation.scheme = 5; }, "estimation.scheme = 5: must be 1, 2, 3 or 4 (paper §6)"},
        Rejection{"gap", [](auto& o) { o.estimation.pair_max_gap_s = -1; },
                  "estimation.pair_max_gap_s = -1: must be a finite number >= 0"},
        Rejection{"gate", [](auto& o) { o.estimation.gate_chi2 = 0; }, "estimation.gate_chi2 = 0: must be a finite number > 0"},
        Rejection{"min_pairs", [](auto& o) { o.estimation.min_pairs_per_block = 0; },
                  "estimation.min_pairs_per_block = 0: must be >= 1"},
        Rejection{"cond", [](auto& o) { o.estimation.max_condition_number = 0.5; },
                  "estimation.max_condition_number = 0.5: must be a finite number > 1"},
        Rejection{"track_sigma", [](auto& o) { o.estimation.track_velocity_sigma_mps = -1; },
                  "estimation.track_velocity_sigma_mps = -1: must be a finite number >= 0"},
        Rejection{"tp_prior", [](auto& o) { o.estimation.transponder_prior_sigma_m = 0; },
                  "estimation.transponder_prior_sigma_m = 0: must be a finite number > 0"},
        Rejection{"prior_r", [](auto& o) { o.estimation.prior_sigma_range_bias_m = 0; },
                  "estimation.prior_sigma_range_bias_m = 0: must be a finite number > 0"},
        Rejection{"prior_k", [](auto& o) { o.estimation.prior_sigma_range_gain = -1; },
                  "estimation.prior_sigma_range_gain = -1: must be a finite number > 0"},
        Rejection{"prior_a", [](auto& o) { o.estimation.prior_sigma_azimuth_deg = 0; },
                  "estimation.prior_sigma_azimuth_deg = 0: must be a finite number > 0"},
        Rejection{"q_r", [](auto& o) { o.estimation.process_noise_range_bias_m = -1; },
                  "estimation.process_noise_range_bias_m = -1: must be a finite number >= 0"},
        Rejection{"q_k", [](auto& o) { o.estimation.process_noise_range_gain = -1; },
                  "estimation.process_noise_range_gain = -1: must be a finite number >= 0"},
        Rejection{"q_a", [](auto& o) { o.estimation.process_noise_azimuth_deg = -1; },
                  "estimation.process_noise_azimuth_deg = -1: must be a finite number >= 0"},
        Rejection{"ekf_r", [](auto& o) { o.estimation.ekf_plant_noise_range_bias_m = -1; },
                  "estimation.ekf_plant_noise_range_bias_m = -1: must be a finite number >= 0"},
        Rejection{"ekf_k", [](auto& o) { o.estimation.ekf_plant_noise_range_gain = -1; },
                  "estimation.ekf_plant_noise_range_gain = -1: must be a finite number >= 0"},
        Rejection{"ekf_a", [](auto& o) { o.estimation.ekf_plant_noise_azimuth_deg = -1; },
                  "estimation.ekf_plant_noise_azimuth_deg = -1: must be a finite number >= 0"},
        Rejection{"timeout", [](auto& o) { o.estimation.aircraft_timeout_s = 0; },
                  "estimation.aircraft_timeout_s = 0: must be a finite number > 0"},
        Rejection{"stale", [](auto& o) { o.estimation.stale_after_blocks = 0; },
                  "estimation.stale_after_blocks = 0: must be >= 1"},
        Rejection{"tp_sigma", [](auto& o) { o.transponder.prior_sigma_m = 0; },
                  "transponder.prior_sigma_m = 0: must be a finite number > 0"},
        Rejection{"tp_apply", [](auto& o) { o.transponder.apply_below_sigma_m = -1; },
                  "transponder.apply_below_sigma_m = -1: must be a finite number > 0"}),
    [](const auto& info) { return std::string(info.param.name); });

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
                  "estimation.fixed_transponder_range_gain_sigma = 0: must be a finite number > 0"},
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
                  "fixed_transponders[0].position = 1000: must be finite"},
        Rejection{"ft_delay", [](auto& o) { o.network.fixed_transponders[0].delay_m = std::nan(""); },
                  "fixed_transponders[0].delay_m = nan: must be finite"},
        Rejection{"ft_sigma_delay", [](auto& o) { o.network.fixed_transponders[0].sigma_delay_m = 0; },
                  "fixed_transponders[0].sigma_delay_m = 0: must be a finite number > 0"},
        Rejection{"ft_sigma_position", [](auto& o) { o.network.fixed_transponders[0].sigma_position_m = -1; },
                  "fixed_transponders[0].sigma_position_m = -1: must be a finite number >= 0"}),
    [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace ssrbias::network_options
