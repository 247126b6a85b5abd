// The bias-jump detector and consistency figure (jump_detector.hpp), fed
// block innovations directly: quiet on noise, alarmed by a step, sized on
// the terms that jumped, and carried across a checkpoint.
#include "ssrbias/core/jump_detector.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ssrbias {
namespace {

// A block's innovation covariance: σ_ΔR 5 m, σ_K 2e-5, σ_Δθ 1e-4 rad, ΔR
// and K correlated as a block over a narrow range interval makes them.
Mat3 BlockS() {
  const Vec3 sd(5.0, 2e-5, 1e-4);
  Mat3 C = Mat3::Identity();
  C(0, 1) = C(1, 0) = 0.6;
  return sd.asDiagonal() * C * sd.asDiagonal();
}

Vec3 Draw(const Mat3& S, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const Mat3 Lc = S.llt().matrixL();
  return Lc * Vec3(n01(rng), n01(rng), n01(rng));
}

JumpDetector Ready(const EstimationOptions& e, int radars) {
  JumpDetector d(e);
  d.Ensure(radars);
  return d;
}

TEST(JumpDetector, QuietOnNoiseAndItsConsistencyNearOne) {
  JumpDetector d = Ready(EstimationOptions{}, 2);
  const Mat3 S = BlockS();
  std::mt19937_64 rng(17);
  double nis_sum = 0.0;
  const int blocks = 2000;
  for (int b = 0; b < blocks; ++b) {
    const JumpDetector::Verdict v = d.Test(1, Draw(S, rng), S);
    ASSERT_TRUE(v.tested);
    EXPECT_FALSE(v.jump) << "block " << b;
    nis_sum += v.nis;
  }
  EXPECT_NEAR(nis_sum / blocks, 1.0, 0.1);  // E[χ²(3)/3] = 1
}

TEST(JumpDetector, ConsistencyIsTheMeanOfTheLastWindow) {
  EstimationOptions e;
  e.consistency_blocks = 3;
  e.jump_detection = false;
  JumpDetector d = Ready(e, 1);
  const Mat3 S = Mat3::Identity();
  const double nis[] = {1.0, 2.0, 3.0, 4.0};  // χ²/3 of ν = (√(3x), 0, 0)
  JumpDetector::Verdict v;
  for (double x : nis) v = d.Test(0, Vec3(std::sqrt(3.0 * x), 0.0, 0.0), S);
  EXPECT_NEAR(v.nis, 4.0, 1e-12);
  EXPECT_NEAR(v.consistency, 3.0, 1e-12);  // (2 + 3 + 4)/3
  EXPECT_FALSE(v.jump);
}

// A 60 m step of ΔR (12σ): the CUSUM on χ² − 6 passes 30 at the first block,
// and the sizing loosens ΔR alone, by ν² + S.
TEST(JumpDetector, FiresOnAStepOfKnownSizeAndSizesIt) {
  EstimationOptions e;
  JumpDetector d = Ready(e, 3);
  const Mat3 S = BlockS();
  std::mt19937_64 rng(5);
  for (int b = 0; b < 20; ++b) ASSERT_FALSE(d.Test(2, Draw(S, rng), S).jump);
  const Vec3 step(60.0, 0.0, 0.0);
  const Vec3 nu = step + Draw(S, rng);
  const JumpDetector::Verdict v = d.Test(2, nu, S);
  ASSERT_TRUE(v.jump);
  EXPECT_EQ(v.size.radar, 2);
  EXPECT_DOUBLE_EQ(v.size.add[0], nu[0] * nu[0] + S(0, 0));
  EXPECT_EQ(v.size.add[1], 0.0);
  EXPECT_EQ(v.size.add[2], 0.0);
  // The alarm resets the CUSUM: the step absorbed, noise is quiet again.
  for (int b = 0; b < 20; ++b) EXPECT_FALSE(d.Test(2, Draw(S, rng), S).jump);
  // Off: the same step is measured (NIS) but raises nothing.
  e.jump_detection = false;
  JumpDetector off = Ready(e, 3);
  const JumpDetector::Verdict q = off.Test(2, nu, S);
  EXPECT_TRUE(q.tested);
  EXPECT_FALSE(q.jump);
  EXPECT_DOUBLE_EQ(q.nis, v.nis);
}

// A step in two uncorrelated terms: both are taken.
TEST(JumpDetector, SizesEveryTermThatJumped) {
  const Mat3 S = Vec3(25.0, 4e-10, 1e-8).asDiagonal();
  const Vec3 nu(0.0, 2e-4, 1e-3);  // K 10σ, Δθ 10σ
  const JumpDetector::Jump j = JumpDetector::Size(0, nu, S);
  EXPECT_EQ(j.add[0], 0.0);
  EXPECT_DOUBLE_EQ(j.add[1], nu[1] * nu[1] + S(1, 1));
  EXPECT_DOUBLE_EQ(j.add[2], nu[2] * nu[2] + S(2, 2));
}

TEST(JumpDetector, RefusesWhatItCannotTest) {
  JumpDetector d = Ready(EstimationOptions{}, 1);
  EXPECT_FALSE(d.Test(0, Vec3::Ones(), Mat3::Zero()).tested);  // S not invertible
  EXPECT_FALSE(d.Test(0, Vec3(kNaN, 0.0, 0.0), Mat3::Identity()).tested);
}

// Saved mid-run and loaded, the detector continues exactly: same NIS window,
// same CUSUM (the alarm comes at the same block).
TEST(JumpDetector, CheckpointContinuesExactly) {
  EstimationOptions e;
  JumpDetector a = Ready(e, 2);
  const Mat3 S = BlockS();
  std::mt19937_64 rng(9);
  for (int b = 0; b < 7; ++b) (void)a.Test(0, Draw(S, rng) + Vec3(12.0, 0.0, 0.0), S);
  std::vector<double> state;
  StateOut out(&state, 2);
  a.Save(&out);
  JumpDetector b(e);
  StateIn in(state, 2);
  ASSERT_TRUE(b.Load(&in, 2));
  EXPECT_TRUE(in.done());
  for (int k = 0; k < 10; ++k) {
    const Vec3 nu = Draw(S, rng) + Vec3(12.0, 0.0, 0.0);
    const JumpDetector::Verdict va = a.Test(0, nu, S), vb = b.Test(0, nu, S);
    EXPECT_EQ(va.jump, vb.jump);
    EXPECT_EQ(va.consistency, vb.consistency);
  }
  // More radars than the network has: refused.
  StateIn wrong(state, 1);
  JumpDetector c(e);
  EXPECT_FALSE(c.Load(&wrong, 1));
}

}  // namespace
}  // namespace ssrbias
