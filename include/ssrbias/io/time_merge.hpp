// The plot and track files in data-time order: the merge rule of the CSV
// recording source (recording_source.hpp), which the offline run
// (io::RunOffline) and the DDS replay (dds::RunReplayOverDds) both read, so
// that they deliver the same sequence.
//
// A track whose time is <= the next plot's time comes before that plot
// (stable: equal times keep file order, tracks first); tracks later than the
// last plot are not delivered. A forward-only record (a line the reader
// could parse but not use, PlotCsvReader::SetForwardInvalid) is returned as
// soon as it is read: its time says nothing. The readers are advanced lazily, one record
// per Next(), in the order the offline run has always read them (the track
// reader one record ahead), so aircraft identities are interned in the same
// order by both.
#pragma once

#include "ssrbias/io/csv_reader.hpp"

#include <functional>

namespace ssrbias::io {

class TimeMerge {
 public:
  enum class Kind { kEnd, kPlot, kTrack };

  /// The time up to which tracks go in before a plot; default its own time.
  using Horizon = std::function<TimeS(const Plot&)>;

  /// `tracks` may be null (no track file). Reads the first track at once.
  /// `horizon`: the recording source passes its network clock's
  /// (TrackHorizonClock, NetworkClock::TrackHorizon), so that a plot with a
  /// wild time stamp cannot pull the whole track file in ahead of it.
  TimeMerge(PlotCsvReader* plots, TrackCsvReader* tracks, Horizon horizon = {});

  /// The next record: plot() after kPlot, track() after kTrack; kEnd once
  /// the plots are exhausted (check the readers' read_error() then).
  [[nodiscard]] Kind Next();

  [[nodiscard]] const PlotRecord& plot() const { return plot_; }
  [[nodiscard]] const TrackRecord& track() const { return track_; }

 private:
  PlotCsvReader* plots_;
  TrackCsvReader* tracks_;
  PlotRecord plot_;
  TrackRecord track_;
  bool have_track_ = false;       ///< track_ holds the next undelivered track
  bool track_delivered_ = false;  ///< track_ was returned: read the next one first
  bool plot_pending_ = false;     ///< plot_ read but not yet returned
  Horizon horizon_;
};

}  // namespace ssrbias::io
