// ssrbias-replay --dds, the waiting-for-the-outputs side (replay.hpp): the
// daemon's counts before the stream, its final status for the stream, the
// corrected plots and estimates it sent (replay_recording.hpp), and the files
// written from them through the offline run's io::OutputSet, as the offline
// run writes them. No Fast DDS header: the listeners that fill the Recording
// are replay.cpp's.
#pragma once

#include "replay_recording.hpp"

#include "ssrbias/dds/replay.hpp"
#include "ssrbias/io/recording_source.hpp"
#include "ssrbias/io/summary.hpp"

#include "ssrbias_msgs.h"

#include <atomic>
#include <cstdint>
#include <vector>

namespace ssrbias::dds::replay {

/// The replay's input and output files, as the offline run's.
[[nodiscard]] io::RecordingFiles InputsOf(const ReplayDdsOptions& options);
[[nodiscard]] io::OutputFiles OutputsOf(const ReplayDdsOptions& options);

/// The final status's estimates, counters and radar health as the offline
/// run's summary (io::MakeSummary) has them: the radars in config order, the
/// transponders with updates sorted by identity, the time-bias prior of
/// `options`. (The status carries no time of the last bias jump.)
[[nodiscard]] io::Summary SummaryFromStatus(const msg::ServiceStatus& fin, const PipelineOptions& options);

class StreamOutputs {
 public:
  StreamOutputs(const ReplayDdsOptions& options, Recording* rec, const std::atomic<bool>* stop,
                ReplayDdsResult* result)
      : options_(options), rec_(rec), stop_(stop), result_(result) {}

  /// The daemon's counts before this stream, from its status before the
  /// first sample (under the recording's mutex).
  void SetBaseline(const msg::ServiceStatus& first);
  /// The daemon's final status for this stream, and what it says is to come.
  /// false when stopped while waiting; throws NoDaemonError after the finish timeout.
  bool AwaitFinalStatus(msg::ServiceStatus* fin);
  /// Waits (≤ the finish timeout) for every output `fin` announces (they
  /// travel on other topics than the status). true: all arrived.
  bool AwaitOutputs(const msg::ServiceStatus& fin);
  /// Counts what arrived into the result, then writes the files (estimates,
  /// corrected rows through a second pass over the input, summary) and closes
  /// `outputs`. `plot_seq`: the seq of each plot record (Publisher::plot_seq).
  void Write(const msg::ServiceStatus& fin, bool all, const io::RecordingSource& source,
             const std::vector<std::uint64_t>& plot_seq, io::OutputSet* outputs);

 private:
  // Under rec_->mutex().
  void CountOutputs(const msg::ServiceStatus& fin, bool all);
  void WriteEstimates(const msg::ServiceStatus& fin, io::OutputSet* outputs) const;
  void WriteCorrected(const std::vector<std::uint64_t>& plot_seq, io::OutputSet* outputs) const;
  void WriteSummary(const msg::ServiceStatus& fin, const io::RecordingSource& source,
                    const io::OutputSet& outputs) const;
  void AddAdsb(const msg::ServiceStatus& fin, const io::RecordingSource& source, io::Summary* summary) const;

  const ReplayDdsOptions& options_;
  Recording* rec_;
  const std::atomic<bool>* stop_;
  ReplayDdsResult* result_;
  std::int64_t blocks_before_ = 0;
  std::int64_t adsb_invalid_before_ = 0;  // the daemon's edge refusals before this stream (all-time counter)
};

}  // namespace ssrbias::dds::replay
