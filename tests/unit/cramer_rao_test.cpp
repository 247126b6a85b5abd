// The pair-wise Cramér–Rao bound (cramer_rao.hpp): a direct information
// computation on a tiny case, the pairing rule, and more data → smaller bound.
#include "ssrbias/core/cramer_rao.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace ssrbias {
namespace {

struct Tiny {
  PipelineOptions o = test::TwoRadarOptions();
  std::vector<RadarBias> truth{RadarBias{100.0, 2e-4, 1e-3}, RadarBias{-50.0, -1e-4, -5e-4}};
  std::vector<Plot> plots;
  std::vector<TrackState> tracks;
  Vec2 p0{90000.0, 60000.0}, v{150.0, -80.0};

  Plot At(RadarIndex r, double t) const {
    const FlatProjection proj(o.network.radars);
    double R, az;
    proj.Measure(r, p0 + v * t, kNaN, &R, &az);
    Plot p;
    p.time_s = t;
    p.radar = r;
    p.aircraft = 0;
    ApplyBias(R, az, truth[r], 0.0, &p.range_m, &p.azimuth_rad);
    return p;
  }
  Tiny() {
    TrackState t;
    t.aircraft = 0;
    t.vx_mps = v.x();
    t.vy_mps = v.y();
    tracks.push_back(t);
  }
};

// One measurement pair: I = Hᵀ R⁻¹ H with H = [−J_i  J_j] at the true biases,
// R = R_i + R_j + σ_v²·dt²·I; with the delay as a nuisance, its Schur
// complement with the prior N(0, σ_b²).
TEST(CramerRao, OnePairIsItsOwnInformation) {
  for (bool nuisance : {false, true}) {
    Tiny c;
    c.o.estimation.transponder_nuisance = nuisance;
    c.plots = {c.At(0, 1.0), c.At(1, 2.5)};
    const CramerRaoResult crb = CramerRaoBound(c.o, c.truth, c.plots, c.tracks);
    EXPECT_EQ(crb.pairs, 1);
    EXPECT_FALSE(crb.ok());  // rank 2 out of 6: no bound
    const FlatProjection proj(c.o.network.radars);
    const auto& rs = c.o.network.radars;
    const Linearised Li = Linearise(proj, rs[0], 0, c.plots[0].range_m, c.plots[0].azimuth_rad, kNaN, c.truth[0], 0.0);
    const Linearised Lj = Linearise(proj, rs[1], 1, c.plots[1].range_m, c.plots[1].azimuth_rad, kNaN, c.truth[1], 0.0);
    Mat26 H;
    H << -Li.J, Lj.J;
    const double sv = c.o.estimation.track_velocity_sigma_mps;
    const Mat2 R = Li.Rn + Lj.Rn + sv * sv * 1.5 * 1.5 * Mat2::Identity();
    const Mat2 W = R.inverse();
    Mat6 I = H.transpose() * W * H;
    if (nuisance) {
      const Vec2 h = Lj.jb - Li.jb;
      const Vec6 l = H.transpose() * W * h;
      I -= l * l.transpose() / (h.dot(W * h) + 1.0 / 900.0);
    }
    ASSERT_EQ(crb.information.rows(), 6);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        EXPECT_NEAR(crb.information(a, b), I(a, b), 1e-9 * std::sqrt(I(a, a) * I(b, b)) + 1e-300) << a << "," << b;
  }
}

// Each plot once per radar pair (eq. 32), within the gap, with a velocity.
TEST(CramerRao, PairingRule) {
  Tiny c;
  c.plots = {c.At(0, 1.0), c.At(1, 2.0), c.At(0, 3.0)};
  EXPECT_EQ(CramerRaoBound(c.o, c.truth, c.plots, c.tracks).pairs, 1);
  c.plots = {c.At(0, 1.0), c.At(1, 6.0)};  // beyond the 4 s scan period
  EXPECT_EQ(CramerRaoBound(c.o, c.truth, c.plots, c.tracks).pairs, 0);
  c.plots = {c.At(0, 40.0), c.At(1, 41.0)};  // track state 40 s old: no velocity
  EXPECT_EQ(CramerRaoBound(c.o, c.truth, c.plots, c.tracks).pairs, 0);
}

// More data, smaller bound, for every term of both radars; the nuisance
// delays make it larger (docs/design.md: judge against the bound of the model you estimate).
TEST(CramerRao, BoundShrinksWithMoreDataAndGrowsWithNuisanceDelays) {
  const test::TestScenario sc = test::PaperLike(false, 51);
  std::vector<Plot> half;
  for (const Plot& p : sc.plots)
    if (p.time_s < 300.0) half.push_back(p);
  const CramerRaoResult all = CramerRaoBound(sc.options, sc.truth, sc.plots, sc.tracks);
  const CramerRaoResult part = CramerRaoBound(sc.options, sc.truth, half, sc.tracks);
  PipelineOptions no_nuisance = sc.options;
  no_nuisance.estimation.transponder_nuisance = false;
  const CramerRaoResult white = CramerRaoBound(no_nuisance, sc.truth, sc.plots, sc.tracks);
  ASSERT_TRUE(all.ok());
  ASSERT_TRUE(part.ok());
  ASSERT_TRUE(white.ok());
  EXPECT_GT(all.pairs, part.pairs);
  EXPECT_EQ(all.pairs, white.pairs);
  for (int k = 0; k < 6; ++k) {
    EXPECT_LT(all.covariance(k, k), part.covariance(k, k)) << k;
    EXPECT_LE(white.covariance(k, k), all.covariance(k, k)) << k;
  }
  EXPECT_LT(white.covariance(0, 0), all.covariance(0, 0));  // ΔR pays most for the delays
  EXPECT_LT(white.covariance(3, 3), all.covariance(3, 3));
  EXPECT_EQ(all.Radar(1), (all.covariance.block<3, 3>(3, 3)));
}

}  // namespace
}  // namespace ssrbias
