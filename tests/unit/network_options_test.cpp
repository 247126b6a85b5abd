// The options added for radar networks and fixed transponders: defaults,
// the coupling rule, and every rejection with its message.
#include "ssrbias/core/options.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace ssrbias {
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
}  // namespace ssrbias
