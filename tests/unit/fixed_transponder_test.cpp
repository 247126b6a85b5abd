// Fixed-transponder algebra (fixed_transponder.hpp).
#include "ssrbias/core/fixed_transponder.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;
using test::RelErr;
using test::RunScenario;
using test::ScenarioRun;

TEST(FixedTransponderRule, ConstraintConditionsOnZeroGain) {
  Vec3 x(110.0, 2e-4, 1e-3);
  Mat3 P;
  P << 2.5e9, -5e3, 0.0, -5e3, 1e-2, 0.0, 0.0, 0.0, 1e-8;  // ΔR and K anticorrelated: ΔR + ρK known
  ConstrainRangeGain(1e-4, &x, &P);
  EXPECT_NEAR(x[kRangeGain], 2e-4 * 1e-8 / (1e-2 + 1e-8), 1e-12);
  EXPECT_LT(P(1, 1), 1e-8);
  EXPECT_NEAR(P(2, 2), 1e-8, 1e-20);
  EXPECT_LT(ScaledConditionNumber3(Mat3::Identity()), 1.0 + 1e-12);
  Mat3 singular = Mat3::Zero();
  singular(0, 0) = 1.0;
  EXPECT_FALSE(ScaledConditionNumber3(singular) < 1e300);
}

}  // namespace
}  // namespace ssrbias
