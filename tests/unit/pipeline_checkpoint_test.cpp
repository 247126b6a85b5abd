// The pipeline's checkpoint (pipeline_checkpoint.cpp): what a resume keeps,
// what it refuses, and how it falls back when the full state does not fit.
#include "ssrbias/core/pipeline.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ssrbias {
namespace {

// A restart loses nothing estimated: the second half of the data, resumed
// from a checkpoint taken at the half, starts with the corrections at once
// and ends consistent with the truth and at least as certain as before.
TEST(Pipeline, ResumeFromACheckpointKeepsTheEstimates) {
  test::TestScenario sc = test::PaperLike(true, 51, 50.0);
  std::vector<Plot> first, second;
  for (const auto& p : sc.plots) (p.time_s < 300.0 ? first : second).push_back(p);
  PipelineCheckpoint cp;
  {
    Pipeline p(sc.options);
    // The test scenario's aircraft are not named: name them in index order.
    for (std::size_t a = 0; a < sc.aircraft.size(); ++a) p.aircraft().Intern(std::to_string(a));
    std::size_t ti = 0;
    for (const auto& pl : first) {
      while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
      (void)p.Process(pl, nullptr);
    }
    cp = p.Checkpoint();  // as the daemon writes it after block 4
  }
  ASSERT_EQ(cp.radars.size(), 2u);
  ASSERT_EQ(cp.blocks, 4);
  ASSERT_FALSE(cp.transponders.empty());
  Pipeline p(sc.options);
  for (std::size_t a = 0; a < sc.aircraft.size(); ++a) p.aircraft().Intern(std::to_string(a));
  for (auto& t : cp.transponders) EXPECT_NE(p.aircraft().Find(t.aircraft), kNoAircraft) << t.aircraft;
  std::string error;
  ASSERT_TRUE(p.Resume(cp, &error)) << error;
  EXPECT_EQ(p.radar_estimate(0).bias.vec(), cp.radars[0].estimate.bias.vec());
  std::vector<BlockReport> blocks;
  std::size_t ti = 0;
  bool first_plot = true;
  for (const auto& pl : second) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    CorrectedPlot c;
    ASSERT_EQ(p.Process(pl, &c), Reject::kNone);
    if (first_plot) {  // corrected with the checkpointed biases at once (or the block this plot closed)
      const RadarBias& b = p.has_reports() ? p.radar_estimate(pl.radar).bias : cp.radars[pl.radar].estimate.bias;
      EXPECT_NEAR(c.azimuth_corrected_rad, WrapTwoPi(pl.azimuth_rad - b.azimuth_bias_rad), 1e-15);
      first_plot = false;
    }
    for (auto& b : p.TakeReports()) blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) blocks.push_back(std::move(b));
  ASSERT_FALSE(blocks.empty());
  EXPECT_EQ(blocks.front().block, 4);  // block numbering goes on
  for (int r = 0; r < 2; ++r) {
    const RadarEstimate& e = p.radar_estimate(r);
    EXPECT_EQ(e.status, EstimateStatus::kValid);
    const Vec3 err = e.bias.vec() - sc.truth[r].vec();
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(std::abs(err[k]), 4.0 * std::sqrt(e.covariance(k, k))) << r << "," << k;
      EXPECT_LT(e.covariance(k, k), cp.radars[r].estimate.covariance(k, k)) << r << "," << k;
    }
  }
}

TEST(Pipeline, ResumeIsRefusedAfterDataOrWithABadCovariance) {
  test::TestScenario sc = test::PaperLike(true, 52);
  PipelineCheckpoint cp;
  cp.radars.push_back({"R1", RadarEstimate{}});
  cp.radars[0].estimate.status = EstimateStatus::kValid;
  cp.radars[0].estimate.covariance = Mat3::Identity() * -1.0;
  std::string error;
  {
    Pipeline p(sc.options);
    EXPECT_FALSE(p.Resume(cp, &error));
    EXPECT_NE(error.find("radar R1"), std::string::npos) << error;
  }
  {
    Pipeline p(sc.options);
    (void)p.Process(sc.plots[0], nullptr);
    cp.radars[0].estimate.covariance = Mat3::Identity();
    EXPECT_FALSE(p.Resume(cp, &error));
    EXPECT_EQ(error, "resume must come before the first plot");
  }
}

// A checkpoint whose estimate would make the correction of a finite plot
// infinite (K = −1 divides by zero) or meaningless is refused, not resumed
// (found by tests/fuzz/checkpoint_fuzz.cpp).
TEST(Pipeline, ResumeRefusesAnEstimateNoCorrectionCanUse) {
  test::TestScenario sc = test::PaperLike(true, 52);
  const auto refused = [&](const RadarBias& b, double delay_m, double delay_sigma_m) {
    PipelineCheckpoint cp;
    cp.radars.push_back({"R1", RadarEstimate{}});
    cp.radars[0].estimate.status = EstimateStatus::kValid;
    cp.radars[0].estimate.covariance = Mat3::Identity();
    cp.radars[0].estimate.bias = b;
    cp.transponders.push_back({"mode_s:3C4A21", TransponderEstimate{delay_m, delay_sigma_m, 1, 1}});
    Pipeline p(sc.options);
    std::string error;
    return !p.Resume(cp, &error) && !error.empty();
  };
  EXPECT_FALSE(refused({100.0, 3e-4, 0.001}, 50.0, 5.0));
  EXPECT_TRUE(refused({-400.0, -1.0, -0.0003}, 0.0, 1.0));  // the fuzzer's input
  EXPECT_TRUE(refused({1e300, 0.0, 0.0}, 0.0, 1.0));
  EXPECT_TRUE(refused({0.0, 0.0, 1e10}, 0.0, 1.0));
  EXPECT_TRUE(refused({0.0, 0.0, 0.0}, 1.7e308, 1.0));
  EXPECT_TRUE(refused({0.0, 0.0, 0.0}, 0.0, 1e200));  // σ² = inf
}

// The full state depends on the bank kind: a pair-coupling checkpoint does not
// fit a network-coupling pipeline, which then resumes from the published
// estimates (the corrections at once) and says why; the same checkpoint
// into the pipeline it came from restores the full state.
TEST(PipelineCheckpoint, AStateOfTheOtherBankFallsBackToTheEstimates) {
  test::TestScenario sc = test::PaperLike(true, 53);
  PipelineOptions pair = sc.options, net = sc.options;
  pair.estimation.coupling = Coupling::kPair;
  net.estimation.coupling = Coupling::kNetwork;
  PipelineCheckpoint cp;
  {
    Pipeline p(pair);
    std::size_t ti = 0;
    for (const auto& pl : sc.plots) {
      if (pl.time_s >= 300.0) break;
      while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
      (void)p.Process(pl, nullptr);
    }
    cp = p.Checkpoint();
  }
  ASSERT_FALSE(cp.state.empty());
  std::string error;
  {
    Pipeline p(net);
    ASSERT_TRUE(p.Resume(cp, &error)) << error;
    EXPECT_FALSE(p.resumed_full_state());
    // The configuration the state depends on (the bank kind among it) is checked first.
    EXPECT_NE(p.resume_note().find("pipeline section does not fit"), std::string::npos) << p.resume_note();
    for (int r = 0; r < 2; ++r) EXPECT_EQ(p.radar_estimate(r).bias.vec(), cp.radars[r].estimate.bias.vec());
    EXPECT_EQ(p.blocks_fired(), cp.blocks);
  }
  {
    Pipeline p(pair);
    ASSERT_TRUE(p.Resume(cp, &error)) << error;
    EXPECT_TRUE(p.resumed_full_state());
    EXPECT_TRUE(p.resume_note().empty()) << p.resume_note();
  }
}

}  // namespace
}  // namespace ssrbias
