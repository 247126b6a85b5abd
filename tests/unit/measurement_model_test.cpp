// Measurement model (eqs 1–2), correction and the Jacobians (12)–(21), (44)
// against central finite differences.
#include "ssrbias/core/measurement_model.hpp"

#include <gtest/gtest.h>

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
