// ServiceStatus fill (status_publisher.hpp), without a participant: every
// counter comes from the pipeline or the service's counter table, and the
// end-of-stream estimates are the pipeline's; the DDS replay reads that final
// status back as the offline run's summary (replay_outputs.hpp).
#include "ssrbias/dds/status_publisher.hpp"

#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/io/summary.hpp"

#include "../../src/dds/replay_outputs.hpp"  // the replay's internal part
#include "../unit/test_scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

namespace ssrbias::dds {
namespace {

class StatusFillTest : public ::testing::Test {
 protected:
  StatusFillTest() {
    cfg_.pipeline = sc_.options;
    for (std::size_t a = 0; a < sc_.aircraft.size(); ++a) pipeline_.aircraft().Intern(std::to_string(a));
    std::size_t ti = 0;
    for (const auto& pl : sc_.plots) {
      while (ti < sc_.tracks.size() && sc_.tracks[ti].time_s <= pl.time_s) pipeline_.OnTrack(sc_.tracks[ti++]);
      (void)pipeline_.Process(pl, nullptr);
    }
    Plot bad = sc_.plots.front();
    bad.range_m = -1.0;  // one rejection, so the reasons are not all zero
    (void)pipeline_.Process(bad, nullptr);
    side_.stream = 0xabcd;
    side_.last_seq = 11;
    side_.stream_plots_out = 12;
    side_.stream_gaps = 13;
    metrics_.service_counters().Set(ops::ServiceCounter::dropped_queue_full, 15);
    metrics_.service_counters().Set(ops::ServiceCounter::invalid_samples, 16);
    metrics_.service_counters().Set(ops::ServiceCounter::sequence_gaps, 17);
    metrics_.service_counters().Set(ops::ServiceCounter::replay_refused, 18);
    metrics_.service_counters().Set(ops::ServiceCounter::adsb_in, 19);
    metrics_.service_counters().Set(ops::ServiceCounter::adsb_invalid, 20);
    for (int i = 0; i < 14; ++i) metrics_.PlotOut(1);
    side_.replay_mode = true;
    side_.last_block_time = 123.5;
  }

  test::TestScenario sc_ = test::PaperLike(true, 51, 50.0);
  io::ServiceConfig cfg_;
  Pipeline pipeline_{sc_.options};
  ops::Metrics metrics_{MetricsOptionsFor(sc_.options)};
  ServiceSide side_;

  static ops::MetricsOptions MetricsOptionsFor(const PipelineOptions& o) {
    ops::MetricsOptions m;
    for (const RadarSite& r : o.network.radars) m.radars.push_back(r.id);
    m.reject_reasons = {"not_finite"};
    return m;
  }
};

TEST_F(StatusFillTest, CountersComeFromThePipelineAndTheServiceTable) {
  msg::ServiceStatus s;
  StatusPublisher::FillCounters(side_, pipeline_, metrics_, &s);
  const Counters& n = pipeline_.counters();
  ASSERT_GT(n.blocks, 0);
  ASSERT_GT(n.plots_rejected(), 0);
  EXPECT_EQ(s.stream(), 0xabcdu);
  EXPECT_EQ(s.last_seq(), 11u);
  EXPECT_EQ(s.stream_plots_out(), 12);
  EXPECT_EQ(s.stream_gaps(), 13);
  EXPECT_EQ(s.plots_out(), 14);
  EXPECT_EQ(s.dropped_queue_full(), 15);
  EXPECT_EQ(s.invalid_samples(), 16);
  EXPECT_EQ(s.replay_refused(), 18);
  EXPECT_EQ(s.adsb_in(), 19);
  EXPECT_EQ(s.adsb_invalid(), 20);
  EXPECT_EQ(s.sequence_gaps(), 17);
  EXPECT_TRUE(s.replay_mode());
  EXPECT_EQ(s.plots_in(), n.plots_in);
  EXPECT_EQ(s.plots_accepted(), n.plots_accepted);
  EXPECT_EQ(s.plots_rejected(), n.plots_rejected());
  EXPECT_EQ(s.tracks_in(), n.tracks_in);
  EXPECT_EQ(s.pairs(), n.pairs);
  EXPECT_EQ(s.pairs_gated(), n.pairs_gated);
  EXPECT_EQ(s.blocks(), n.blocks);
  EXPECT_EQ(s.plots_shed(), n.plots_shed);
  EXPECT_EQ(std::vector<std::int64_t>(s.rejected().begin(), s.rejected().end()),
            std::vector<std::int64_t>(n.rejected.begin(), n.rejected.end()));
  EXPECT_EQ(s.radar_consistency().size(), 2u);
  ASSERT_EQ(s.radar_last_bias_jump_s().size(), 2u);
  for (std::size_t r = 0; r < 2; ++r) {
    const double want = pipeline_.radar_health()[r].last_jump_s;
    const double got = s.radar_last_bias_jump_s()[r];
    EXPECT_TRUE(got == want || (std::isnan(got) && std::isnan(want))) << "radar " << r;
  }
  EXPECT_FALSE(s.end_of_stream());
  EXPECT_TRUE(s.radars().empty());  // the estimates only at the end of a stream
}

TEST_F(StatusFillTest, TheFinalStatusCarriesThePipelinesEstimates) {
  std::atomic<bool> stopping{false};
  LogRateLimiter limiter;
  CheckedWriter writer(&stopping, &limiter);
  StatusPublisher publisher(cfg_, &writer);
  msg::ServiceStatus s;
  publisher.FillEstimates(side_, pipeline_, &s);
  ASSERT_EQ(s.radars().size(), 2u);
  for (RadarIndex r = 0; r < 2; ++r) {
    std::int64_t block = -1;
    const RadarEstimate back = FromMsg(s.radars()[static_cast<std::size_t>(r)], &block);
    EXPECT_EQ(back.bias.vec(), pipeline_.radar_estimate(r).bias.vec());
    EXPECT_EQ(block, pipeline_.blocks_fired() - 1);
    EXPECT_EQ(s.radars()[static_cast<std::size_t>(r)].time_s(), 123.5);
    EXPECT_EQ(s.radars()[static_cast<std::size_t>(r)].radar(), sc_.options.network.radars[static_cast<std::size_t>(r)].id);
  }
  ASSERT_EQ(s.transponders().size(), pipeline_.aircraft().size());
  for (std::size_t a = 0; a < s.transponders().size(); ++a) {
    const TransponderEstimate t = pipeline_.transponder(static_cast<AircraftIndex>(a));
    EXPECT_EQ(s.transponders()[a].aircraft(), std::to_string(a));
    EXPECT_EQ(s.transponders()[a].bias_m(), t.bias_m);
    EXPECT_EQ(s.transponders()[a].plots(), t.plots);
  }
}

// What ServiceStatus does not carry (no IDL field): the common part of the
// time-bias σ, and what it judges. (Nor the time of the last bias jump,
// equal here only because no jump fires.)
bool NotOnTheWire(const std::string& key) {
  return key == "sigma_common_time_bias_s" || key == "common_time_bias_observable";
}

// Same shape and values; numbers to 1e-12 relative (the covariance travels in degrees).
void ExpectSameJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>();
    EXPECT_NEAR(x, b.get<double>(), 1e-12 * std::max(1.0, std::abs(x))) << where;
    return;
  }
  ASSERT_EQ(a.type(), b.type()) << where;
  if (a.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (auto it = a.begin(); it != a.end(); ++it) {
      ASSERT_TRUE(b.contains(it.key())) << where << "/" << it.key();
      if (!NotOnTheWire(it.key())) ExpectSameJson(it.value(), b[it.key()], where + "/" + it.key());
    }
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << where;
    for (std::size_t i = 0; i < a.size(); ++i) ExpectSameJson(a[i], b[i], where + "/" + std::to_string(i));
  } else {
    EXPECT_EQ(a, b) << where;
  }
}

TEST_F(StatusFillTest, TheFinalStatusReadsBackAsTheOfflineSummary) {
  cfg_.pipeline.estimation.time_bias = true;
  cfg_.pipeline.estimation.time_bias_prior_sigma_s = 0.05;  // not the default: the prior is the config's
  Pipeline pipeline(cfg_.pipeline);
  for (std::size_t a = 0; a < sc_.aircraft.size(); ++a) pipeline.aircraft().Intern("aircraft " + std::to_string(a));
  for (const auto& pl : sc_.plots) (void)pipeline.Process(pl, nullptr);
  std::atomic<bool> stopping{false};
  LogRateLimiter limiter;
  CheckedWriter writer(&stopping, &limiter);
  StatusPublisher publisher(cfg_, &writer);
  msg::ServiceStatus s;
  StatusPublisher::FillCounters(side_, pipeline, metrics_, &s);
  publisher.FillEstimates(side_, pipeline, &s);
  const io::Summary back = replay::SummaryFromStatus(s, cfg_.pipeline);
  ASSERT_FALSE(back.transponders.empty());
  ASSERT_GT(back.counters.blocks, 0);
  ExpectSameJson(nlohmann::json::parse(io::SummaryToJson(io::MakeSummary(pipeline))),
                 nlohmann::json::parse(io::SummaryToJson(back)), "");
}

}  // namespace
}  // namespace ssrbias::dds
