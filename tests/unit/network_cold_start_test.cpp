// The network filter's cold start (network_cold_start.hpp) on recorded plot
// groups of exact measurements: Gauss–Newton from zero biases recovers the
// injected biases exactly where one linearisation step does not, and a
// garbled member is left out by the block's own solution.
#include "ssrbias/core/network_cold_start.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/projection.hpp"
#include "test_network.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ssrbias {
namespace {

struct ColdStartFixture {
  explicit ColdStartFixture(int iterations)
      : sc(test::FourRadar(false, 81, 1, 0.0)), options(Options(sc.options, iterations)), proj(options.network.radars),
        ctx(options, &proj) {}
  static PipelineOptions Options(PipelineOptions o, int iterations) {
    o.estimation.bootstrap_iterations = iterations;
    return o;
  }
  // An aircraft at p seen by every radar at once (no extrapolation): the
  // measurements its true position gives with the injected biases.
  BootGroup Group(const Vec2& p) const {
    BootGroup g;
    for (int r = 0; r < ctx.n_radars; ++r) {
      double R, az;
      proj.Measure(r, p, kNaN, &R, &az);
      GroupMember m;
      m.plot.radar = r;
      m.plot.t = 100.0;
      ApplyBias(R, az, sc.truth[r], 0.0, &m.plot.range_m, &m.plot.azimuth_rad);
      g.members.push_back(m);
    }
    return g;
  }
  void Record(NetworkColdStart* cs, int groups) const {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-150e3, 150e3);
    for (int k = 0; k < groups; ++k) cs->Record(Group(Vec2(u(rng), u(rng))));
  }
  Eigen::VectorXd Diffuse() const {
    Eigen::VectorXd d(3 * ctx.n_radars);
    for (int r = 0; r < ctx.n_radars; ++r) d.segment<3>(3 * r) = ctx.radar_prior_info;
    return d;
  }
  // Largest relative error of the twelve biases at x.
  double Error(const Eigen::VectorXd& x) const {
    double e = 0.0;
    for (int r = 0; r < ctx.n_radars; ++r) e = std::max(e, test::RelErr(RadarBias::FromVec(x.segment<3>(3 * r)), sc.truth[r]));
    return e;
  }
  test::TestScenario sc;
  PipelineOptions options;
  FlatProjection proj;
  PipelineContext ctx;
};

TEST(NetworkColdStart, RecoversTheExactBiasesOnNoiselessData) {
  ColdStartFixture f(5);
  NetworkColdStart cs(f.ctx);
  f.Record(&cs, 60);
  EXPECT_EQ(cs.size(), 60u);
  NetworkBlock block(f.ctx.n_radars);
  Eigen::VectorXd lin = Eigen::VectorXd::Zero(3 * f.ctx.n_radars);
  (void)cs.Replay(lin, &block);  // at zero biases the gate may leave members out
  EXPECT_GT(block.samples(), 0);
  int regated = -1;
  ASSERT_TRUE(cs.Solve({}, f.Diffuse(), &block, &lin, &regated));
  EXPECT_EQ(regated, 0);
  EXPECT_LT(f.Error(lin), 1e-9);
  // *block is the information at the solution: it asks for no further step.
  Eigen::VectorXd delta;
  Eigen::MatrixXd cov;
  ASSERT_TRUE(SolveNetworkBlock(block, {}, f.Diffuse(), &delta, &cov));
  for (Eigen::Index k = 0; k < delta.size(); ++k) EXPECT_LT(std::abs(delta[k]), 1e-6 * std::sqrt(cov(k, k))) << k;
}

// One iteration: the step from zero biases keeps the second-order error of
// the measurement model that the iterations remove.
TEST(NetworkColdStart, OneStepKeepsALinearisationError) {
  ColdStartFixture f(1);
  NetworkColdStart cs(f.ctx);
  f.Record(&cs, 60);
  NetworkBlock block(f.ctx.n_radars);
  Eigen::VectorXd lin = Eigen::VectorXd::Zero(3 * f.ctx.n_radars);
  (void)cs.Replay(lin, &block);
  int regated = 0;
  ASSERT_TRUE(cs.Solve({}, f.Diffuse(), &block, &lin, &regated));
  EXPECT_GT(f.Error(lin), 1e-7);
  EXPECT_LT(f.Error(lin), 0.2);
}

// A garbled range (+3 km) in a group joined against the wide prior: the
// robust loss leaves it out at the block's own solution, the rest stays exact.
TEST(NetworkColdStart, AGarbledMemberIsLeftOutByTheBlocksOwnSolution) {
  ColdStartFixture f(5);
  NetworkColdStart cs(f.ctx);
  f.Record(&cs, 60);
  BootGroup bad = f.Group(Vec2(20e3, -30e3));
  bad.members.back().plot.range_m += 3000.0;
  cs.Record(bad);
  NetworkBlock block(f.ctx.n_radars);
  Eigen::VectorXd lin = Eigen::VectorXd::Zero(3 * f.ctx.n_radars);
  (void)cs.Replay(lin, &block);
  int regated = 0;
  ASSERT_TRUE(cs.Solve({}, f.Diffuse(), &block, &lin, &regated));
  EXPECT_EQ(regated, 1);
  EXPECT_LT(f.Error(lin), 1e-9);
  // Released after the first block: nothing left to replay.
  cs.Clear(true);
  EXPECT_TRUE(cs.empty());
}

}  // namespace
}  // namespace ssrbias
