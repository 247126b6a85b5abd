// The correction path (corrector.hpp): docs/design.md's convention
// R = (R_m − ΔR)/(1 + K) − b, θ = θ_m − Δθ (wrapped), the inverse of ApplyBias.
#include "ssrbias/core/corrector.hpp"

#include "ssrbias/core/projection.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <random>

namespace ssrbias {
namespace {

struct CorrectorTest : ::testing::Test {
  PipelineOptions options = test::TwoRadarOptions();
  FlatProjection proj{options.network.radars};
  PipelineContext ctx{options, &proj};
  CorrectionTable table{2};
  Corrector corrector{ctx, table};
};

TEST_F(CorrectorTest, ConventionOfDesign) {
  table.bias[1] = RadarBias{100.0, 3e-4, 0.002};
  Plot p;
  p.radar = 1;
  p.time_s = 5.0;
  p.range_m = 150000.0;
  p.azimuth_rad = 1.2;
  p.seq = 77;
  CorrectedPlot out;
  corrector.Apply(p, 40.0, kNaN, HeightSource::kDefault, &out);
  EXPECT_NEAR(out.range_corrected_m, (150000.0 - 100.0) / (1.0 + 3e-4) - 40.0, 1e-9);
  EXPECT_NEAR(out.azimuth_corrected_rad, 1.2 - 0.002, 1e-15);
  EXPECT_EQ(out.transponder_bias_m, 40.0);
  EXPECT_EQ(out.plot.seq, 77u);
  EXPECT_EQ(out.plot.range_m, 150000.0);  // the input plot is kept as measured
  EXPECT_EQ(out.height_source, HeightSource::kDefault);
  // Placed in the system plane from radar 2's site.
  const Vec2 expect = Vec2(200000.0, 0.0) + out.range_corrected_m * Vec2(std::sin(out.azimuth_corrected_rad),
                                                                         std::cos(out.azimuth_corrected_rad));
  EXPECT_NEAR(out.x_m, expect.x(), 1e-6);
  EXPECT_NEAR(out.y_m, expect.y(), 1e-6);
}

TEST_F(CorrectorTest, AzimuthIsWrappedToZeroTwoPi) {
  table.bias[0] = RadarBias{0.0, 0.0, 0.002};
  Plot p;
  p.radar = 0;
  p.range_m = 1000.0;
  p.azimuth_rad = 0.001;
  CorrectedPlot out;
  corrector.Apply(p, 0.0, kNaN, HeightSource::kModeC, &out);
  EXPECT_NEAR(out.azimuth_corrected_rad, 2.0 * kPi - 0.001, 1e-12);
  table.bias[0] = RadarBias{0.0, 0.0, -0.002};
  p.azimuth_rad = 2.0 * kPi - 0.001;
  corrector.Apply(p, 0.0, kNaN, HeightSource::kModeC, &out);
  EXPECT_NEAR(out.azimuth_corrected_rad, 0.001, 1e-12);
  EXPECT_EQ(out.height_source, HeightSource::kModeC);
}

// Correcting what ApplyBias produced gives back the true range and azimuth.
TEST_F(CorrectorTest, InvertsApplyBias) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> ur(1000.0, 400000.0), ua(0.0, 2.0 * kPi), ub(-200.0, 200.0),
      uk(-5e-4, 5e-4), ut(-0.01, 0.01), ud(0.0, 80.0);
  for (int k = 0; k < 200; ++k) {
    const RadarIndex r = k % 2;
    table.bias[r] = RadarBias{ub(rng), uk(rng), ut(rng)};
    const double R = ur(rng), az = ua(rng), b = ud(rng);
    Plot p;
    p.radar = r;
    ApplyBias(R, az, table.bias[r], b, &p.range_m, &p.azimuth_rad);
    CorrectedPlot out;
    corrector.Apply(p, b, kNaN, HeightSource::kDefault, &out);
    // docs/design.md's forward model R_m = (1+K)R + ΔR + b is inverted up to K·b.
    EXPECT_NEAR(out.range_corrected_m, R, std::abs(table.bias[r].range_gain * b) + 1e-8 * R);
    EXPECT_NEAR(std::remainder(out.azimuth_corrected_rad - az, 2.0 * kPi), 0.0, 1e-12);
    double R2, az2;
    proj.Measure(r, Vec2(out.x_m, out.y_m), kNaN, &R2, &az2);
    EXPECT_NEAR(R2, out.range_corrected_m, 1e-6);
  }
}

}  // namespace
}  // namespace ssrbias
