// ssrbias-replay --dds, the publishing side (replay.hpp): what a
// RecordingSource yields, in its order (the offline run's), numbered 1, 2,
// 3, ... under the stream id, paced at --speed, the plots in per-radar
// batches, each new aircraft identity announced before the next sample, and
// at most `window` samples beyond what the daemon has processed.
//
// The samples go to a Wire: the replay's DDS writers (replay.cpp), or a
// test's capture. No Fast DDS header here: the rules are unit-tested without
// a participant.
#pragma once

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/types.hpp"
#include "ssrbias/dds/replay.hpp"
#include "ssrbias/io/recording_source.hpp"

#include "ssrbias_msgs.h"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <vector>

namespace ssrbias::dds::replay {

/// Where the published samples go, and what the daemon says it has processed.
class Wire {
 public:
  virtual ~Wire() = default;
  virtual void Plot(std::size_t radar, msg::Plot* sample) = 0;
  virtual void Batch(std::size_t radar, msg::PlotBatch* sample) = 0;
  virtual void Track(msg::TrackState* sample) = 0;
  virtual void Adsb(msg::AdsbReport* sample) = 0;
  virtual void Control(msg::StreamControl* sample) = 0;
  /// The daemon has processed every seq up to `seq` (its last status).
  [[nodiscard]] virtual bool Processed(std::uint64_t seq) = 0;
  /// Waits (≤ timeout_s seconds, or until stopped) for Processed(seq); false if not.
  [[nodiscard]] virtual bool AwaitProcessed(std::uint64_t seq, double timeout_s) = 0;
};

/// The options' batch rules: throws io::ConfigError for a --batch outside
/// 0..256, a --batch-span that is not finite, or one that would hold a batch
/// for more than 1 s of wall time at --speed (the daemon gives a missing
/// sample up after 2 s).
void CheckBatching(const ReplayDdsOptions& options);

/// The batches' data-time span: options.batch_span_s, or its default (0.5 s
/// when paced, none at speed 0).
[[nodiscard]] double BatchSpan(const ReplayDdsOptions& options);

/// Sleeps until data time t is due at `speed` × real time, in slices so that
/// a stop is seen at once, never longer than 10 s for one sample: a wild time
/// stamp (one line an hour ahead) is sent without waiting and the pacing goes
/// on; two such samples in a row are a real gap in the recording, and the
/// pacing restarts from the second.
class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  Pacer(double speed, const std::atomic<bool>* stop) : speed_(speed), stop_(stop) {}
  void WaitUntilDue(TimeS t);

 private:
  void Sleep(double seconds) const;

  double speed_;
  const std::atomic<bool>* stop_;
  bool paced_ = false;
  bool ahead_ = false;  // the previous sample was beyond the pause cap
  TimeS t0_ = 0.0;
  Clock::time_point wall0_;
};

class Publisher {
 public:
  /// `aircraft`: the registry `source` interns into; `result` gets the
  /// published counts and the input files' statistics.
  Publisher(const ReplayDdsOptions& options, std::uint32_t stream, io::RecordingSource* source,
            const AircraftRegistry& aircraft, Wire* wire, const std::atomic<bool>* stop, ReplayDdsResult* result);

  /// Every record of the source (until stopped).
  void Run();
  /// Writes the pending batches (before the end of the stream).
  void FlushBatches();

  /// The last seq published.
  [[nodiscard]] std::uint64_t last_seq() const { return seq_; }
  /// The seq of the i-th plot record (0: not published), for the corrected
  /// file's second pass.
  [[nodiscard]] const std::vector<std::uint64_t>& plot_seq() const { return plot_seq_; }

 private:
  [[nodiscard]] bool stopped() const { return stop_ != nullptr && stop_->load(); }
  [[nodiscard]] bool batching() const { return options_.batch > 0; }
  /// What every sample does before it goes: close the batches it is not
  /// within the span of, wait until it is due and within the window, and
  /// announce the identities read so far.
  void Prepare(TimeS t);
  void AwaitWindow();
  void Announce();
  void FlushBatch(std::size_t r);
  void FlushBatchesBefore(TimeS t);
  void AddToBatch(std::size_t r, const msg::Plot& m);
  void PublishPlot(const io::PlotRecord& record);
  void PublishTrack(const io::TrackRecord& track);
  void PublishAdsb(const io::AdsbRecord& in);

  // A radar's batch in the making: written when full, when the data time has
  // moved the span past its first plot, before a flow-control wait and at the end.
  struct Pending {
    msg::PlotBatch msg;
    TimeS first_s = 0.0;
  };

  const ReplayDdsOptions& options_;
  const std::vector<RadarSite>& radars_;
  io::RecordingSource* source_;
  const AircraftRegistry& aircraft_;
  Wire* wire_;
  const std::atomic<bool>* stop_;
  ReplayDdsResult* result_;
  const std::uint32_t stream_;
  const double span_s_;
  Pacer pacer_;
  std::uint64_t seq_ = 0;
  std::vector<std::uint64_t> plot_seq_;
  std::vector<Pending> pending_;  // per radar, when batching
  std::size_t announced_ = 0;
  msg::Plot pm_;
  msg::TrackState tm_;
  msg::AdsbReport am_;
  msg::StreamControl intern_;
};

}  // namespace ssrbias::dds::replay
