// The time-bias shift of the network bank's plot groups (time_bias_shift.hpp):
// members land on their corrected times, the reference on member 0's, the
// gate widens along the track, and the candidates split each Δt's variance
// into the observable relative part and the network-common part.
#include "ssrbias/core/time_bias_shift.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

// An aircraft at p(t) = p0 + v t; radar k's clock is Δt_k late, so its plot
// stamped s was measured at s − Δt_k. Extrapolated to member 0's stamp s0
// with v (the group's shift v·(s0 − s)) and shifted by the time-bias shift,
// every member's position is p(s0 − Δt0): the group sees one point.
TEST(TimeBiasShift, MembersLandOnTheFirstMembersCorrectedTime) {
  const Vec2 p0(1000.0, -2000.0), v(200.0, -50.0);
  const auto pos = [&](double t) -> Vec2 { return p0 + v * t; };
  const double dt0 = 0.25, dt1 = -0.4, s0 = 100.0, s1 = 103.5;
  const Vec2 y0 = pos(s0 - dt0), y1 = pos(s1 - dt1);
  const Vec2 at0 = y1 + v * (s0 - s1) + TimeBiasShift::Member(v, dt1, dt0);
  EXPECT_NEAR((at0 - y0).norm(), 0.0, 1e-9);
  EXPECT_EQ(TimeBiasShift::Member(v, dt0, dt0), Vec2::Zero());  // member 0 itself
  // The reference (GNSS time) at the stamp s0, moved to the corrected time.
  const Vec2 ref = pos(s0) + TimeBiasShift::Reference(v, dt0);
  EXPECT_NEAR((ref - y0).norm(), 0.0, 1e-9);
}

TEST(TimeBiasShift, GateWidensAlongTheTrackOnly) {
  TimeBiasShift t(3, 0.1);
  const Vec2 v(100.0, 0.0);
  Mat2 R = Mat2::Identity();
  t.InflateGate(v, 0, 2, &R);
  EXPECT_DOUBLE_EQ(R(0, 0), 1.0 + 100.0 * 100.0 * (0.01 + 0.01));
  EXPECT_EQ(R(1, 1), 1.0);  // across the track: unchanged
  EXPECT_EQ(R(0, 1), 0.0);
}

// A purely common uncertainty (every Δt moves together) is not observable
// from pairs: its relative variance is zero and the gate drops it; an
// independent part stays, reduced by the mean's share.
TEST(TimeBiasShift, CandidatesSplitRelativeAndCommonVariance) {
  const int n = 4;
  const double c = 0.04, s = 1e-4;
  const Eigen::MatrixXd Ptt = Eigen::MatrixXd::Constant(n, n, c) + s * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd mean = Eigen::VectorXd::LinSpaced(n, -0.1, 0.2);
  TimeBiasShift t(n, 0.1);
  std::vector<Candidate> cand(n);
  t.SetCandidates(mean, Ptt, std::vector<char>(n, 1), &cand);
  for (int r = 0; r < n; ++r) {
    EXPECT_TRUE(cand[r].has_time);
    EXPECT_EQ(cand[r].time_bias_s, mean[r]);
    EXPECT_DOUBLE_EQ(cand[r].time_var, c + s);
    EXPECT_NEAR(cand[r].time_rel_var, s * (1.0 - 1.0 / n), 1e-15);
    EXPECT_NEAR(cand[r].time_common_var, c + s / n, 1e-15);
    EXPECT_EQ(t.gate_variance(r), cand[r].time_rel_var);  // the gate follows the relative part
  }
}

// The network mean is over the radars with an estimate: a radar with no
// time information (a huge variance of its own) leaves the others' relative
// and common variances what their data say; with none estimated yet, all.
TEST(TimeBiasShift, TheNetworkMeanIsOverTheRadarsWithAnEstimate) {
  const int n = 3;
  const double s = 1e-4, silent = 1e4;
  Eigen::MatrixXd Ptt = s * Eigen::MatrixXd::Identity(n, n);
  Ptt(2, 2) = silent;
  const Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  TimeBiasShift t(n, 0.1);
  std::vector<Candidate> cand(n);
  t.SetCandidates(mean, Ptt, {1, 1, 0}, &cand);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(cand[r].time_rel_var, s / 2.0, 1e-15);  // Δt_r − (Δt_0 + Δt_1)/2
    EXPECT_NEAR(cand[r].time_common_var, s / 2.0, 1e-15);
  }
  EXPECT_NEAR(cand[2].time_rel_var, silent + s / 2.0, 1e-9);  // the silent one against that mean
  // Nobody estimated yet: the mean of all three, the silent one's variance in it.
  t.SetCandidates(mean, Ptt, {0, 0, 0}, &cand);
  EXPECT_NEAR(cand[0].time_common_var, (2.0 * s + silent) / 9.0, 1e-12);
  EXPECT_NEAR(cand[0].time_rel_var, s * 4.0 / 9.0 + (s + silent) / 9.0, 1e-12);
}

}  // namespace
}  // namespace ssrbias
