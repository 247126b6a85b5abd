// Measurement model (eqs 1–2), correction and the Jacobians (12)–(21), (44)
// against central finite differences.
#include "ssrbias/core/measurement_model.hpp"

#include "ssrbias/core/plot_group.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace ssrbias {
namespace {

struct Case {
  double range_m, azimuth_deg;
};

class JacobianTest : public ::testing::TestWithParam<Case> {};

TEST_P(JacobianTest, MatchesFiniteDifferences) {
  const Case c = GetParam();
  RadarSite site;
  site.id = "R";
  site.x_m = 1000.0;
  site.y_m = -2000.0;
  FlatProjection proj({site});
  const RadarBias b0{80.0, 2.5e-4, 0.03 * kDegToRad};
  const double delay = 35.0;
  const Linearised L = Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad, kNaN, b0, delay);
  // J = −∂g/∂r̂: perturb the estimate r̂ and the delay b̂.
  const double steps[3] = {1e-2, 1e-8, 1e-8};
  for (int k = 0; k < 3; ++k) {
    Vec3 plus = b0.vec(), minus = b0.vec();
    plus[k] += steps[k];
    minus[k] -= steps[k];
    const Vec2 gp = Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad, kNaN, RadarBias::FromVec(plus), delay).g;
    const Vec2 gm = Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad, kNaN, RadarBias::FromVec(minus), delay).g;
    const Vec2 fd = -(gp - gm) / (2.0 * steps[k]);
    EXPECT_NEAR((fd - L.J.col(k)).norm() / L.J.col(k).norm(), 0.0, 1e-6) << "column " << k;
  }
  const Vec2 gp = Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad, kNaN, b0, delay + 0.01).g;
  const Vec2 gm = Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad, kNaN, b0, delay - 0.01).g;
  EXPECT_NEAR(((-(gp - gm) / 0.02) - L.jb).norm(), 0.0, 1e-7);

  // Noise Jacobian F (eqs 15–16, 20–21): derivative of g w.r.t. the measured
  // range and azimuth; Rn = F Σ Fᵀ.
  const double hR = 1e-2, hA = 1e-8;
  const Vec2 fr = (Linearise(proj, site, 0, c.range_m + hR, c.azimuth_deg * kDegToRad, kNaN, b0, delay).g -
                   Linearise(proj, site, 0, c.range_m - hR, c.azimuth_deg * kDegToRad, kNaN, b0, delay).g) / (2 * hR);
  const Vec2 fa = (Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad + hA, kNaN, b0, delay).g -
                   Linearise(proj, site, 0, c.range_m, c.azimuth_deg * kDegToRad - hA, kNaN, b0, delay).g) / (2 * hA);
  const Mat2 Rn = site.sigma_range_m * site.sigma_range_m * fr * fr.transpose() +
                  site.sigma_azimuth_rad * site.sigma_azimuth_rad * fa * fa.transpose();
  EXPECT_NEAR((Rn - L.Rn).norm() / L.Rn.norm(), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Coverage, JacobianTest,
                         ::testing::Values(Case{5000.0, 0.0}, Case{120000.0, 45.0}, Case{250000.0, 91.0},
                                           Case{300000.0, 180.0}, Case{470000.0, 269.5}, Case{60000.0, 359.9}));

// MoveLinearisation keeps the plot's own corrected position and takes J, jb
// and Rn of the point `at`: those of a plot measured there, to first order.
TEST(MeasurementModel, MovedLinearisationTakesTheDerivativesOfThePoint) {
  RadarSite site;
  site.x_m = 1000.0;
  site.y_m = -2000.0;
  FlatProjection proj({site});
  const RadarBias b{80.0, 2.5e-4, 0.03 * kDegToRad};
  const double delay = 35.0;
  for (const Case c : {Case{5000.0, 10.0}, Case{120000.0, 45.0}, Case{300000.0, 181.0}, Case{60000.0, 359.95}}) {
    const double az = c.azimuth_deg * kDegToRad;
    const Linearised L = Linearise(proj, site, 0, c.range_m, az, kNaN, b, delay);
    // At the plot itself: the ordinary linearisation.
    Linearised same = L;
    MoveLinearisation(L.g, &same);
    EXPECT_LE((same.J - L.J).norm(), 1e-9 * L.J.norm());
    EXPECT_LE((same.Rn - L.Rn).norm(), 1e-9 * L.Rn.norm());
    // 150 m and 0.1° away (wrapping through north for the last case).
    const Linearised there = Linearise(proj, site, 0, c.range_m + 150.0, az + 0.1 * kDegToRad, kNaN, b, delay);
    Linearised at = L;
    MoveLinearisation(there.g, &at);
    EXPECT_EQ(at.g, L.g);
    EXPECT_EQ(at.range_corrected_m, L.range_corrected_m);
    EXPECT_EQ(at.azimuth_corrected_rad, L.azimuth_corrected_rad);
    // First order in the step: the derivatives land within a few per cent
    // (|at − g|/R) of the way from the plot's to the point's.
    for (int k = 0; k < 3; ++k)
      EXPECT_LE((at.J.col(k) - there.J.col(k)).norm(), 0.05 * (L.J.col(k) - there.J.col(k)).norm())
          << c.range_m << " column " << k;
    EXPECT_LE((at.jb - there.jb).norm(), 0.05 * (L.jb - there.jb).norm());
    EXPECT_LE((at.Rn - there.Rn).norm(), 0.05 * (L.Rn - there.Rn).norm());
  }
}

// Errors in variables: a delay (the direction jb₂ − jb₁ along which a pair
// sees it) estimated from many noisy pairs of an aircraft 180 km from two
// radars 40 km apart. With the Jacobians and the noise taken at each plot's
// own noisy azimuth the estimate is biased: both turn with that plot's
// noise, and their product with the noise does not average out (here by
// tens of metres, of the order of (R₁ + R₂)σ_θ²/α², α the angle between the
// two lines of sight). At the pair's fused position they do not.
TEST(MeasurementModel, JacobiansAtTheFusedPositionCarryNoErrorsInVariablesBias) {
  RadarSite s1, s2;
  s1.x_m = -20000.0;
  s2.x_m = 20000.0;
  for (RadarSite* s : {&s1, &s2}) {
    s->sigma_range_m = 20.0;
    s->sigma_azimuth_rad = 0.1 * kDegToRad;
  }
  const std::vector<RadarSite> sites{s1, s2};
  FlatProjection proj(sites);
  const Vec2 x(0.0, 180000.0);
  double r[2], a[2];
  for (int i = 0; i < 2; ++i) proj.Measure(i, x, kNaN, &r[i], &a[i]);
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> n(0.0, 1.0);
  constexpr int kDraws = 1000000;
  double sum_measured = 0.0, sum_fused = 0.0, sum2 = 0.0;
  const RadarBias zero{};
  for (int d = 0; d < kDraws; ++d) {
    double rm[2], am[2];
    Linearised L[2];
    for (int i = 0; i < 2; ++i) {
      rm[i] = r[i] + sites[i].sigma_range_m * n(rng);
      am[i] = a[i] + sites[i].sigma_azimuth_rad * n(rng);
      L[i] = Linearise(proj, sites[i], i, rm[i], am[i], kNaN, zero, 0.0);
    }
    // s = hᵀW z / hᵀW h, z = g₂ − g₁, h = jb₂ − jb₁, W = (Rn₁ + Rn₂)⁻¹.
    const auto estimate = [](const Linearised& l1, const Linearised& l2) {
      const Vec2 z = l2.g - l1.g, h = l2.jb - l1.jb;
      const Mat2 W = (l1.Rn + l2.Rn).inverse();
      return h.dot(W * z) / h.dot(W * h);
    };
    const double sm = estimate(L[0], L[1]);
    PlotGroup g;
    g.Add(0, L[0], Vec2::Zero(), 0.0);
    g.Add(1, L[1], Vec2::Zero(), 0.0);
    const Vec2 at = g.Position();
    Linearised M[2] = {L[0], L[1]};
    for (Linearised& l : M) MoveLinearisation(at, &l);
    const double sf = estimate(M[0], M[1]);
    sum_measured += sm;
    sum_fused += sf;
    sum2 += sf * sf;
  }
  const double mean_measured = sum_measured / kDraws, mean_fused = sum_fused / kDraws;
  const double se = std::sqrt(sum2 / kDraws - mean_fused * mean_fused) / std::sqrt(double(kDraws));
  std::printf("delay estimate over %d pairs: Jacobians at the plots %+.2f m, at the fused position %+.2f m (se %.2f)\n",
              kDraws, mean_measured, mean_fused, se);
  EXPECT_GT(std::abs(mean_measured), 8.0 * se) << "the scenario must show the bias";
  EXPECT_LE(std::abs(mean_fused), 4.0 * se) << "measured-azimuth mean " << mean_measured;
}

TEST(MeasurementModel, AtcAzimuthConvention) {
  RadarSite site;
  site.x_m = 10.0;
  site.y_m = 20.0;
  FlatProjection proj({site});
  // 90° clockwise from north is east: +x.
  const Projected p = proj.Project(0, 1000.0, 90.0 * kDegToRad, kNaN);
  EXPECT_NEAR(p.p.x(), 1010.0, 1e-9);
  EXPECT_NEAR(p.p.y(), 20.0, 1e-9);
  double R, az;
  proj.Measure(0, Vec2(10.0, 1020.0), kNaN, &R, &az);  // due north
  EXPECT_NEAR(R, 1000.0, 1e-9);
  EXPECT_NEAR(az, 0.0, 1e-12);
  proj.Measure(0, Vec2(10.0 - 1000.0, 20.0), kNaN, &R, &az);  // due west
  EXPECT_NEAR(az * kRadToDeg, 270.0, 1e-9);
}

TEST(MeasurementModel, CorrectionInvertsTheModel) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uR(1000.0, 470000.0), uA(0.0, 2 * kPi);
  for (int i = 0; i < 1000; ++i) {
    const double R = uR(rng), az = uA(rng);
    const RadarBias b{std::uniform_real_distribution<double>(-300, 300)(rng),
                      std::uniform_real_distribution<double>(-1e-3, 1e-3)(rng),
                      std::uniform_real_distribution<double>(-0.2, 0.2)(rng) * kDegToRad};
    // Eq. (1) as docs/design.md writes it, R_m = (1+K)R + ΔR + b; its exact inverse
    // uses the delay in corrected-range units, b/(1+K).
    const double delay = std::uniform_real_distribution<double>(-100, 100)(rng);
    double Rm, azm, Rc, azc;
    ApplyBias(R, az, b, delay, &Rm, &azm);
    EXPECT_GE(azm, 0.0);
    EXPECT_LT(azm, 2 * kPi);
    CorrectMeasurement(Rm, azm, b, delay / (1.0 + b.range_gain), &Rc, &azc);
    EXPECT_NEAR(Rc, R, 1e-8 * R);
    EXPECT_NEAR(std::remainder(azc - az, 2 * kPi), 0.0, 1e-12);
    // With b = 0 the docs/design.md correction is exact.
    ApplyBias(R, az, b, 0.0, &Rm, &azm);
    CorrectMeasurement(Rm, azm, b, 0.0, &Rc, &azc);
    EXPECT_NEAR(Rc, R, 1e-8 * R);
  }
}

TEST(MeasurementModel, CorrectionSignConvention) {
  // A radar that measures 100 m long has ΔR = +100: the correction subtracts it.
  double Rc, azc;
  CorrectMeasurement(10100.0, 0.5, RadarBias{100.0, 0.0, 0.01}, 0.0, &Rc, &azc);
  EXPECT_DOUBLE_EQ(Rc, 10000.0);
  EXPECT_DOUBLE_EQ(azc, 0.49);
}

TEST(MeasurementModel, WrapTwoPi) {
  EXPECT_DOUBLE_EQ(WrapTwoPi(-0.1), 2 * kPi - 0.1);
  EXPECT_DOUBLE_EQ(WrapTwoPi(2 * kPi + 0.25), 0.25);
  EXPECT_GE(WrapTwoPi(-1e-18), 0.0);
  EXPECT_LT(WrapTwoPi(-1e-18), 2 * kPi);
}

}  // namespace
}  // namespace ssrbias
