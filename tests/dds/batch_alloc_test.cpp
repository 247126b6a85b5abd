// The daemon's batch path allocates nothing per plot in steady state (docs/design.md:
// the per-plot path is allocation-free), exercised without a DDS participant:
// the steps ssrbiasd runs for a PlotBatch sample, in its order —
//   CDR → msg::PlotBatch (the listener's take into its reused sample),
//   InputQueue::PushEach of the batch's plots (one lock), PopAll,
//   FromMsg → Pipeline::Process → ToMsg(CorrectedPlot) appended to the
//   pending CorrectedPlotBatch, CDR of the batch when it is written.
// Counted with a replaced global operator new, armed over whole batches; a
// plot that closes a block (the block path may allocate) is discounted, as in
// tests/unit/network_alloc_test.cpp. Its own executable: the replacement
// must not reach the other tests. Fast DDS's own write/take machinery is not
// in it (it has its own pools, sized by the QoS profiles).
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/dds/input_queue.hpp"
#include "ssrbias/dds/mapping.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include "../unit/test_scenario.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <variant>
#include <vector>

#include "../common/counting_new.hpp"

namespace ssrbias::dds {
namespace {

// As ssrbiasd's InputEvent (src/dds/service.cpp).
struct Event {
  std::variant<msg::Plot, msg::TrackState, msg::StreamControl> sample;
  RadarIndex radar = -1;
  std::chrono::steady_clock::time_point received{};
};

class BatchPath : public ::testing::TestWithParam<int> {};

TEST_P(BatchPath, SteadyStateAllocatesNothingPerPlot) {
  const std::size_t batch_size = static_cast<std::size_t>(GetParam());
  test::TestScenario sc = test::PaperLike(true, 5);
  for (int k = 0; k < 20; ++k) {  // 30 aircraft in all
    sc.aircraft.push_back({Vec2(20000.0 + 7000.0 * k, 60000.0 - 5000.0 * k), Vec2(150.0 - 9 * k, 40.0 + 5 * k), 0.0});
  }
  sc.duration_s = 900.0;
  test::Generate(&sc, true, 21);
  const NetworkOptions& net = sc.options.network;
  Pipeline pipeline(sc.options);

  // Per radar, the wire batches a front-end would send, CDR-encoded.
  msg::PlotBatchPubSubType batch_type;
  msg::CorrectedPlotBatchPubSubType corrected_type;
  // Payloads of the types' bound, as Fast DDS's pools preallocate them.
  eprosima::fastrtps::rtps::SerializedPayload_t in_payload(batch_type.m_typeSize);
  eprosima::fastrtps::rtps::SerializedPayload_t out_payload(corrected_type.m_typeSize);

  InputQueue<Event> queue(32768, net.radars.size() + 1);
  msg::PlotBatch wire;                 // what the front-end writes
  msg::PlotBatch sample;               // the listener's reused sample
  wire.plots().reserve(256);
  sample.plots().reserve(256);
  std::vector<Event> popped;
  popped.reserve(32768);
  Event event;
  msg::CorrectedPlotBatch out;
  out.plots().reserve(256);
  msg::CorrectedPlot corrected_msg;
  CorrectedPlot corrected;
  Plot plot;
  std::size_t ti = 0;
  long plots = 0, batches = 0, written = 0;
  long allocations = 0;

  // One batch of radar r through the daemon's steps.
  auto run_batch = [&](RadarIndex r, bool steady) {  // `wire` holds the batch
    in_payload.length = 0;
    ASSERT_TRUE(batch_type.serialize(&wire, &in_payload));
    g_counting = steady;
    ASSERT_TRUE(batch_type.deserialize(&in_payload, &sample));
    const auto& ps = sample.plots();
    const auto now = std::chrono::steady_clock::now();
    ASSERT_EQ(queue.PushEach(ps.size(), static_cast<std::size_t>(r),
                             [&](std::size_t i) {
                               event.radar = r;
                               event.sample = ps[i];
                               event.received = now;
                               return event;
                             }),
              ps.size());
    queue.PopAll(&popped, now);
    for (const Event& e : popped) {
      const msg::Plot& m = std::get<msg::Plot>(e.sample);
      const double t = m.time_s();
      g_counting = false;  // the track feed is not the plot path
      while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= t) pipeline.OnTrack(sc.tracks[ti++]);
      g_counting = steady;
      const long a0 = g_allocations.load();
      const std::int64_t blocks = pipeline.blocks_fired();
      ASSERT_EQ(FromMsg(m, e.radar, net, &pipeline.aircraft(), &plot), EdgeError::kNone);
      (void)pipeline.Process(plot, &corrected);
      if (pipeline.blocks_fired() != blocks) g_allocations = a0;  // this plot ran the block path
      ToMsg(corrected, m, &corrected_msg);
      out.plots().push_back(corrected_msg);
      if (out.plots().size() >= 256) {
        out_payload.length = 0;
        ASSERT_TRUE(corrected_type.serialize(&out, &out_payload));
        out.plots().clear();
        ++written;
      }
      if (steady) ++plots;
    }
    // The end of the loop pass: the pending corrected batch goes out.
    if (!out.plots().empty()) {
      out_payload.length = 0;
      ASSERT_TRUE(corrected_type.serialize(&out, &out_payload));
      out.plots().clear();
      ++written;
    }
    g_counting = false;
    if (steady) ++batches;
  };

  // The plots in time order into per-radar batches, as a front-end sends
  // them: a radar's batch goes when it holds batch_size plots or spans more
  // than 2 s of data time (the daemon then sees each radar's plots in bursts).
  std::vector<msg::PlotBatch> pending(net.radars.size());
  std::vector<double> first(net.radars.size(), 0.0);
  for (auto& b : pending) b.plots().reserve(256);
  auto send = [&](std::size_t r) {
    if (pending[r].plots().empty()) return;
    wire.plots() = pending[r].plots();
    pending[r].plots().clear();
    run_batch(static_cast<RadarIndex>(r), first[r] > 200.0);  // every aircraft seen, first blocks done
  };
  for (const Plot& p : sc.plots) {
    for (std::size_t r = 0; r < pending.size(); ++r) {
      if (!pending[r].plots().empty() && p.time_s - first[r] > 2.0) send(r);
    }
    const auto r = static_cast<std::size_t>(p.radar);
    msg::Plot m;
    const std::string track = "T" + std::to_string(p.aircraft);
    ASSERT_EQ(ToMsg(p, net.radars[r].id, Identity{track, "", ""}, &m), EdgeError::kNone);
    m.stream(0);
    m.seq(0);
    if (pending[r].plots().empty()) first[r] = p.time_s;
    pending[r].plots().push_back(m);
    if (pending[r].plots().size() >= batch_size) send(r);
  }
  for (std::size_t r = 0; r < pending.size(); ++r) send(r);
  allocations = g_allocations.load();
  pipeline.Finish();
  EXPECT_GT(plots, 3000);
  EXPECT_GT(batches, 20);
  EXPECT_GT(written, batches - 1);
  EXPECT_EQ(allocations, 0) << plots << " plots in " << batches << " batches of at most " << batch_size;
  EXPECT_EQ(pipeline.radar_estimate(0).status, EstimateStatus::kValid);
}

INSTANTIATE_TEST_SUITE_P(Sizes, BatchPath, ::testing::Values(1, 64, 256));

}  // namespace
}  // namespace ssrbias::dds
