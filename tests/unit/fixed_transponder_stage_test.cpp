// The fixed-transponder stage (fixed_transponder_stage.hpp), through the
// pipeline: site monitors as absolute measurements, both modes (paper end of §4).
#include "ssrbias/core/fixed_transponder_stage.hpp"

#include "test_network.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ssrbias {
namespace {

using test::FourRadar;
using test::ScenarioRun;

// Fixed transponders: R3 sees no traffic, only site monitors.
test::TestScenario WithMonitors(int monitors, std::uint64_t seed) {
  test::TestScenario sc = FourRadar(true, seed, 10, 0.0);
  sc.options.network.radars.resize(3);
  sc.truth.resize(3);
  RadarSite& r3 = sc.options.network.radars[2];
  r3.x_m = 900000.0;  // alone, far east
  r3.y_m = 0.0;
  r3.max_range_m = 200000.0;
  const Vec2 site(r3.x_m, r3.y_m);
  const Vec2 where[2] = {Vec2(30000.0, 10000.0), Vec2(-70000.0, -40000.0)};
  for (int f = 0; f < monitors; ++f) {
    FixedTransponderSite ft;
    ft.id = std::string("FT") += std::to_string(f + 1);
    ft.identity = std::string("mode_s:3CFF0") += std::to_string(f + 1);
    ft.x_m = site.x() + where[f].x();
    ft.y_m = site.y() + where[f].y();
    ft.sigma_delay_m = 1.0;
    sc.options.network.fixed_transponders.push_back(ft);
    sc.aircraft.push_back({Vec2(ft.x_m, ft.y_m), Vec2::Zero(), 0.0});
  }
  test::Generate(&sc, true, seed);
  return sc;
}

ScenarioRun RunWithIdentities(const test::TestScenario& sc, const PipelineOptions& o) {
  Pipeline p(o);
  // Aircraft indices as the plots carry them; the monitors' identities last.
  const int n_traffic = static_cast<int>(sc.aircraft.size() - o.network.fixed_transponders.size());
  for (int a = 0; a < n_traffic; ++a) p.aircraft().Intern(std::string("track:") += std::to_string(1000 + a));
  for (const auto& ft : o.network.fixed_transponders) p.aircraft().Intern(ft.identity);
  ScenarioRun r;
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  return r;
}

class FixedTransponders : public ::testing::TestWithParam<FixedTransponderMode> {};

// Paper end of §4: "if only one transponder is used, it is impossible to
// discriminate between ΔR and K". Detected, and published with K = 0 ± σ_K:
// ΔR then carries the range offset at the monitor, with σ ≈ ρ·σ_K.
TEST_P(FixedTransponders, OneMonitorConstrainsTheRangeGain) {
  const test::TestScenario sc = WithMonitors(1, 21);
  PipelineOptions o = sc.options;
  o.estimation.fixed_transponder_mode = GetParam();
  const ScenarioRun r = RunWithIdentities(sc, o);
  EXPECT_GT(r.counters.fixed_transponder_plots, 100);
  const BlockReport& last = r.blocks.back();
  const RadarEstimate& e = last.radars[2];
  ASSERT_EQ(e.status, EstimateStatus::kValid);
  EXPECT_TRUE(last.radar_reports[2].range_gain_constrained);
  const double sk = o.estimation.fixed_transponder_range_gain_sigma;
  EXPECT_LT(std::abs(e.bias.range_gain), 3.0 * sk);
  EXPECT_LT(std::sqrt(e.covariance(1, 1)), 1.01 * sk);
  // What is observed is ΔR + K·ρ at the monitor's range ρ, and Δθ.
  const auto& ft = o.network.fixed_transponders[0];
  const RadarSite& s = o.network.radars[2];
  const double rho = std::hypot(ft.x_m - s.x_m, ft.y_m - s.y_m);
  const RadarBias& t = sc.truth[2];
  const double seen = e.bias.range_bias_m + e.bias.range_gain * rho, truth = t.range_bias_m + t.range_gain * rho;
  EXPECT_LT(std::abs(seen - truth), 10.0);
  EXPECT_LT(std::abs(e.bias.azimuth_bias_rad - t.azimuth_bias_rad), 4.0 * std::sqrt(e.covariance(2, 2)));
  EXPECT_GT(std::sqrt(e.covariance(0, 0)), 0.5 * rho * sk);  // honest: K's uncertainty is in ΔR's σ
  // The traffic radars are not constrained.
  EXPECT_FALSE(last.radar_reports[0].range_gain_constrained);
}

TEST_P(FixedTransponders, TwoMonitorsSeparateRangeBiasAndGain) {
  const test::TestScenario sc = WithMonitors(2, 22);
  PipelineOptions o = sc.options;
  o.estimation.fixed_transponder_mode = GetParam();
  const ScenarioRun r = RunWithIdentities(sc, o);
  const BlockReport& last = r.blocks.back();
  const RadarEstimate& e = last.radars[2];
  ASSERT_EQ(e.status, EstimateStatus::kValid);
  EXPECT_FALSE(last.radar_reports[2].range_gain_constrained);
  const Vec3 err = e.bias.vec() - sc.truth[2].vec();
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(e.covariance(k, k))) << k;
}

INSTANTIATE_TEST_SUITE_P(Modes, FixedTransponders,
                         ::testing::Values(FixedTransponderMode::kCentralised, FixedTransponderMode::kDistributed),
                         [](const auto& i) { return std::string(ToString(i.param)); });

}  // namespace
}  // namespace ssrbias
