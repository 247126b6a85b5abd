// The DDS replay's publishing side (replay_publisher.hpp), without a
// participant: the samples go to a capture wire that processes each seq as
// it is written (an instant daemon). What the replay over DDS relies on: one
// sequence 1..n in the source's order, identities announced before the
// samples that need them, per-radar batches closed when full or when a wild
// time stamp leaves their span, the pending batches written before a
// flow-control wait, a wild stamp not waited for by the pacing, and the batch
// options refused with their messages.
#include "ssrbias/dds/replay_publisher.hpp"

#include "two_radars.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ssrbias::dds::replay {
namespace {

namespace fs = std::filesystem;

/// One sample as written: its kind, seq, radar (plots) and data time.
struct Sent {
  char kind = '?';  // p plot, t track, a ADS-B, c control
  std::uint64_t seq = 0;
  std::size_t radar = 0;
  double time_s = 0.0;
  std::string identity;  // controls: the announced identity
  std::size_t batch = 0;  // plots: the index of the write that carried it
};

class CaptureWire final : public Wire {
 public:
  void Plot(std::size_t radar, msg::Plot* s) override { Add({'p', s->seq(), radar, s->time_s(), "", ++writes_}); }
  void Batch(std::size_t radar, msg::PlotBatch* b) override {
    ++writes_;
    batch_sizes.push_back(b->plots().size());
    for (const msg::Plot& s : b->plots()) Add({'p', s.seq(), radar, s.time_s(), "", writes_});
  }
  void Track(msg::TrackState* s) override { Add({'t', s->seq(), 0, s->time_s(), "", ++writes_}); }
  void Adsb(msg::AdsbReport* s) override { Add({'a', s->seq(), 0, s->time_s(), "", ++writes_}); }
  void Control(msg::StreamControl* s) override {
    Add({'c', s->seq(), 0, 0.0, s->identity().to_string(), ++writes_});
  }
  bool Processed(std::uint64_t seq) override { return stalled ? false : processed_ >= seq; }
  bool AwaitProcessed(std::uint64_t seq, double) override {
    ++waits;
    return Processed(seq);
  }

  std::vector<Sent> sent;
  std::vector<std::size_t> batch_sizes;
  int waits = 0;
  bool stalled = false;  // a daemon that processes nothing

 private:
  void Add(const Sent& s) {
    sent.push_back(s);
    processed_ = std::max(processed_, s.seq);
  }
  std::uint64_t processed_ = 0;
  std::size_t writes_ = 0;
};

class ReplayPublisherTest : public ::testing::Test {
 protected:
  ReplayPublisherTest() {
    dir_ = fs::temp_directory_path() / ("ssrbias_replay_publisher_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    options_.config.path = (dir_ / "config.yaml").string();
    options_.config.pipeline.network = test::TwoRadarNetwork();
    options_.speed = 0.0;
    options_.plots = (dir_ / "plots.csv").string();
  }
  ~ReplayPublisherTest() override { fs::remove_all(dir_); }

  void WriteFile(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }

  /// Publishes options_'s recording through a fresh source, as the replay does.
  void Publish(CaptureWire* wire) {
    CheckBatching(options_);
    AircraftRegistry aircraft;
    io::RecordingOptions o;
    o.number_text = true;
    const auto source = io::OpenRecording(options_.config, {options_.plots, options_.tracks, "", ""}, &aircraft, o);
    Publisher publisher(options_, 0x1234, source.get(), aircraft, wire, nullptr, &result_);
    publisher.Run();
    publisher.FlushBatches();
    last_seq_ = publisher.last_seq();
    plot_seq_ = publisher.plot_seq();
    names_.clear();
    for (std::size_t a = 0; a < aircraft.size(); ++a) names_.push_back(aircraft.Name(static_cast<AircraftIndex>(a)));
  }

  /// The kinds and times of the records the source yields, in its order.
  std::vector<std::pair<char, double>> SourceOrder() const {
    AircraftRegistry aircraft;
    const auto source = io::OpenRecording(options_.config, {options_.plots, options_.tracks, "", ""}, &aircraft, {});
    std::vector<std::pair<char, double>> order;
    for (io::RecordingSource::Kind k; (k = source->Next()) != io::RecordingSource::Kind::kEnd;) {
      if (k == io::RecordingSource::Kind::kPlot) order.emplace_back('p', source->plot().plot.time_s);
      if (k == io::RecordingSource::Kind::kTrack) order.emplace_back('t', source->track().track.time_s);
    }
    return order;
  }

  fs::path dir_;
  ReplayDdsOptions options_;
  ReplayDdsResult result_;
  std::uint64_t last_seq_ = 0;
  std::vector<std::uint64_t> plot_seq_;
  std::vector<std::string> names_;
};

TEST_F(ReplayPublisherTest, OneSequenceInTheSourcesOrderWithEachIdentityAnnouncedBeforeItsFirstSample) {
  WriteFile("plots.csv",
            "time_s,radar,range_m,azimuth_deg,track_id\n"
            "1.0,R1,100000,10,11\n1.5,R2,120000,200,12\n2.0,R1,100100,10.1,11\n"
            "2.5,R2,120100,200.1,13\n3.0,R1,100200,10.2,12\n");
  WriteFile("tracks.csv", "time_s,track_id,vx_mps,vy_mps\n1.2,11,200,0\n2.2,12,0,200\n");
  options_.tracks = (dir_ / "tracks.csv").string();
  options_.batch = 0;
  CaptureWire wire;
  Publish(&wire);

  // Written in seq order, 1..n without a hole (single samples).
  ASSERT_FALSE(wire.sent.empty());
  for (std::size_t i = 0; i < wire.sent.size(); ++i) EXPECT_EQ(wire.sent[i].seq, i + 1) << i;
  EXPECT_EQ(last_seq_, wire.sent.size());
  // The data samples in the source's order (the offline run's).
  std::vector<std::pair<char, double>> data;
  for (const Sent& s : wire.sent) {
    if (s.kind != 'c') data.emplace_back(s.kind, s.time_s);
  }
  EXPECT_EQ(data, SourceOrder());
  EXPECT_EQ(result_.plots_published, 5u);
  EXPECT_EQ(result_.tracks_published, 2u);
  // Every identity the readers interned, announced once, in the registry's order.
  std::vector<std::string> announced;
  for (const Sent& s : wire.sent) {
    if (s.kind == 'c') announced.push_back(s.identity);
  }
  EXPECT_EQ(announced, names_);
  ASSERT_GE(names_.size(), 3u);
  // The first plot's identity goes before the first plot.
  EXPECT_EQ(wire.sent.front().kind, 'c');
  // Each plot record's seq, for the corrected file's second pass.
  ASSERT_EQ(plot_seq_.size(), 5u);
  std::vector<std::uint64_t> plot_seqs;
  for (const Sent& s : wire.sent) {
    if (s.kind == 'p') plot_seqs.push_back(s.seq);
  }
  EXPECT_EQ(plot_seq_, plot_seqs);
}

TEST_F(ReplayPublisherTest, ABatchClosesWhenFullOrWhenAWildStampLeavesItsSpan) {
  // R1: 1.0 1.1 1.2, R2: 1.3, a wild R1 stamp an hour ahead, then R1 1.4 ... 1.8.
  WriteFile("plots.csv",
            "time_s,radar,range_m,azimuth_deg\n"
            "1.0,R1,100000,10\n1.1,R1,100000,10\n1.2,R1,100000,10\n1.3,R2,100000,10\n"
            "3601.0,R1,100000,10\n"
            "1.4,R1,100000,10\n1.5,R1,100000,10\n1.6,R1,100000,10\n1.7,R1,100000,10\n1.8,R1,100000,10\n");
  options_.batch = 4;
  options_.batch_span_s = 1.0;
  CaptureWire wire;
  Publish(&wire);

  // The wild stamp closes both open batches and sits in one of its own;
  // the next ordinary time closes it; four plots fill a batch.
  EXPECT_EQ(wire.batch_sizes, (std::vector<std::size_t>{3, 1, 1, 4, 1}));
  EXPECT_EQ(result_.batches_published, 5u);
  std::vector<std::uint64_t> seqs;
  for (const Sent& s : wire.sent) seqs.push_back(s.seq);
  std::sort(seqs.begin(), seqs.end());
  for (std::size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i + 1);
}

TEST_F(ReplayPublisherTest, ThePendingBatchesAreWrittenBeforeAFlowControlWait) {
  std::string plots = "time_s,radar,range_m,azimuth_deg\n";
  for (int i = 0; i < 40; ++i) plots += std::to_string(1.0 + 0.1 * i) + (i % 2 ? ",R2" : ",R1") + ",100000,10\n";
  WriteFile("plots.csv", plots);
  options_.batch = 256;  // never full here: only the wait writes them
  options_.window = 5;
  CaptureWire wire;
  Publish(&wire);  // would throw NoDaemonError had a wait come with the batches unwritten
  EXPECT_GT(wire.waits, 0);
  EXPECT_EQ(result_.plots_published, 40u);
  for (const std::size_t n : wire.batch_sizes) EXPECT_LE(n, options_.window + 1);
}

TEST_F(ReplayPublisherTest, ADaemonThatStopsProcessingIsNamed) {
  std::string plots = "time_s,radar,range_m,azimuth_deg\n";
  for (int i = 0; i < 10; ++i) plots += std::to_string(1.0 + 0.1 * i) + ",R1,100000,10\n";
  WriteFile("plots.csv", plots);
  options_.batch = 0;
  options_.window = 3;
  options_.finish_timeout_s = 7.0;
  CaptureWire wire;
  wire.stalled = true;
  try {
    Publish(&wire);
    FAIL() << "no NoDaemonError";
  } catch (const NoDaemonError& e) {
    EXPECT_STREQ(e.what(), "ssrbiasd stopped processing (no progress for 7 s at seq 4)");
  }
}

double SecondsSince(Pacer::Clock::time_point t) {
  return std::chrono::duration<double>(Pacer::Clock::now() - t).count();
}

// At 100x, 1 s of data is 10 ms of wall time. The lower bounds are the sharp
// ones (a sleep lasts at least its time); the upper bounds only catch a
// 36-s wait for a wild stamp.
TEST(ReplayPacer, AWildStampIsSentAtOnceAndTwoInARowRestartThePacing) {
  Pacer pacer(100.0, nullptr);
  const auto start = Pacer::Clock::now();
  pacer.WaitUntilDue(0.0);
  pacer.WaitUntilDue(3600.0);  // an hour ahead: 36 s of wall time, beyond the 10-s cap: not waited for
  EXPECT_LT(SecondsSince(start), 5.0);
  pacer.WaitUntilDue(5.0);  // the pacing goes on from data time 0: due 50 ms after the start
  EXPECT_GE(SecondsSince(start), 0.05);
  EXPECT_LT(SecondsSince(start), 5.0);
  pacer.WaitUntilDue(7200.0);  // beyond the cap once more: sent at once...
  const auto gap = Pacer::Clock::now();
  pacer.WaitUntilDue(7201.0);  // ...and again: a real gap, the pacing restarts here
  pacer.WaitUntilDue(7206.0);  // due 50 ms after the restart
  EXPECT_GE(SecondsSince(gap), 0.05);
  EXPECT_LT(SecondsSince(start), 5.0);
}

TEST(ReplayPacer, AStopEndsTheWaitAtOnce) {
  const std::atomic<bool> stop{true};
  Pacer pacer(1.0, &stop);
  const auto start = Pacer::Clock::now();
  pacer.WaitUntilDue(0.0);
  pacer.WaitUntilDue(5.0);  // due in 5 s
  EXPECT_LT(SecondsSince(start), 1.0);
}

TEST(ReplayBatching, EachBadBatchOptionIsRefusedWithItsMessage) {
  const auto message = [](int batch, double span, double speed) {
    ReplayDdsOptions o;
    o.batch = batch;
    o.batch_span_s = span;
    o.speed = speed;
    try {
      CheckBatching(o);
    } catch (const io::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(257, -1.0, 1.0), "--batch 257: must be 0..256 (0 = single plots)");
  EXPECT_EQ(message(-1, -1.0, 1.0), "--batch -1: must be 0..256 (0 = single plots)");
  EXPECT_EQ(message(8, std::numeric_limits<double>::infinity(), 1.0),
            "--batch-span inf: must be finite (>= 0; negative = the default)");
  EXPECT_EQ(message(8, 3.0, 2.0),
            "--batch-span 3 at --speed 2: a batch would wait 1.5 s of wall time, more than 1 s (the daemon gives a "
            "missing sample up after 2 s)");
  EXPECT_EQ(message(0, 3.0, 2.0), "");    // single plots: no batch waits
  EXPECT_EQ(message(8, 3.0, 0.0), "");    // full speed: no wall time to wait
  EXPECT_EQ(message(8, -1.0, 1.0), "");   // the default span, 0.5 s
  EXPECT_EQ(message(256, 1.0, 1.0), "");  // exactly 1 s
}

}  // namespace
}  // namespace ssrbias::dds::replay
