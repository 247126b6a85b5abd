// Plot/track merge in data time (time_merge.hpp).
#include "ssrbias/io/time_merge.hpp"

#include <utility>

namespace ssrbias::io {

TimeMerge::TimeMerge(PlotCsvReader* plots, TrackCsvReader* tracks, Horizon horizon)
    : plots_(plots), tracks_(tracks), horizon_(std::move(horizon)) {
  have_track_ = tracks_ != nullptr && tracks_->Next(&track_);
}

TimeMerge::Kind TimeMerge::Next() {
  if (track_delivered_) {
    track_delivered_ = false;
    have_track_ = tracks_->Next(&track_);
  }
  if (!plot_pending_) {
    if (!plots_->Next(&plot_)) return Kind::kEnd;
    if (plot_.forward_only) return Kind::kPlot;  // no usable time: it does not move the tracks
    plot_pending_ = true;
  }
  if (have_track_ && track_.track.time_s <= (horizon_ ? horizon_(plot_.plot) : plot_.plot.time_s)) {
    track_delivered_ = true;
    return Kind::kTrack;
  }
  plot_pending_ = false;
  return Kind::kPlot;
}

}  // namespace ssrbias::io
