// Plot groups of the network filter (plot_group.hpp): closed-form information.
#include "ssrbias/core/plot_group.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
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


// A plot group's information, flushed in two parts (as when a block fires
// in the middle of the group), equals the dense generalised least squares of
// the whole group with its unknown position eliminated (the closed form of
// network_cramer_rao.hpp): each plot is counted once, whatever the number of
// radars and wherever the block boundary falls.
TEST(PlotGroup, FlushedInPartsCarriesTheGroupInformation) {
  const test::TestScenario sc = FourRadar(false, 6);
  FlatProjection proj(sc.options.network.radars);
  const Vec2 p(30000.0, -20000.0), v(150.0, -90.0);
  const double times[4] = {0.0, 1.3, 2.1, 3.7};
  const double q_per_s2 = 4.0;  // extrapolation variance per s²
  std::array<Linearised, 4> L;
  Eigen::VectorXd y(8);
  for (int k = 0; k < 4; ++k) {
    double R, A;
    proj.Measure(k, p + v * times[k], kNaN, &R, &A);
    L[k] = Linearise(proj, sc.options.network.radars[k], k, R + 7.0 * k, A, kNaN, RadarBias{}, 0.0);
    y.segment<2>(2 * k) = L[k].g - v * times[k];
  }
  NetworkBlock block(4);
  block.EnsureSlots(1);
  PlotGroup g;
  for (int k = 0; k < 4; ++k) {
    g.Add(k, L[k], -v * times[k], q_per_s2 * times[k] * times[k]);
    if (k == 1) g.Flush(0, 0, &block);  // a block fires after the second plot
  }
  g.Flush(2, 0, &block);
  block.Complete();
  EXPECT_EQ(block.count(0), 3);
  EXPECT_EQ(block.count(3), 1);
  // Dense: y = E x₀ + A θ + n, θ = (12 biases, delay), GLS with x₀ eliminated.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(8, 13), C = Eigen::MatrixXd::Zero(8, 8), E(8, 2);
  for (int k = 0; k < 4; ++k) {
    A.block<2, 3>(2 * k, 3 * k) = L[k].J;
    A.block<2, 1>(2 * k, 12) = L[k].jb;
    C.block<2, 2>(2 * k, 2 * k) = L[k].Rn + q_per_s2 * times[k] * times[k] * Mat2::Identity();
    E.block<2, 2>(2 * k, 0) = Mat2::Identity();
  }
  const Eigen::MatrixXd Ci = C.inverse();
  const Eigen::MatrixXd G = Ci - Ci * E * (E.transpose() * Ci * E).inverse() * E.transpose() * Ci;
  const Eigen::MatrixXd F = A.transpose() * G * A;
  const Eigen::VectorXd e = A.transpose() * G * y;
  for (int a = 0; a < 12; ++a) {
    for (int b = 0; b < 12; ++b) {
      const double scale = std::sqrt(F(a, a) * F(b, b));
      EXPECT_NEAR(block.Lrr(a, b), F(a, b), 1e-9 * scale) << a << "," << b;
    }
    EXPECT_NEAR(block.er[a], e[a], 1e-8 * std::sqrt(F(a, a) * (y.transpose() * G * y)(0, 0)));
    const double sb = std::sqrt(F(a, a) * F(12, 12));
    EXPECT_NEAR(block.slots[0].lrb.v[block.slots[0].lrb.Find(a / 3)][a % 3], F(a, 12), 1e-9 * sb);
  }
  EXPECT_NEAR(block.slots[0].lbb, F(12, 12), 1e-9 * F(12, 12));
}

}  // namespace
}  // namespace ssrbias
