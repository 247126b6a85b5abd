#include "ssrbias/core/types.hpp"

namespace ssrbias {

const char* ToString(Reject r) {
  switch (r) {
    case Reject::kNone: return "accepted";
    case Reject::kNotFinite: return "not_finite";
    case Reject::kUnknownRadar: return "unknown_radar";
    case Reject::kNegativeRange: return "negative_range";
    case Reject::kAzimuthOutOfRange: return "azimuth_out_of_range";
    case Reject::kTimeBackwards: return "time_backwards";
    case Reject::kBeyondMaxRange: return "beyond_max_range";
    case Reject::kClockOutlier: return "clock_outlier";
    case Reject::kDuplicate: return "duplicate";
    case Reject::kCount: break;
  }
  return "unknown";
}

const char* ToString(PlotStatus s) {
  switch (s) {
    case PlotStatus::kCorrected: return "corrected";
    case PlotStatus::kModeCImplausible: return "mode_c_implausible";
    case PlotStatus::kClockOutlier: return "clock_outlier";
    case PlotStatus::kTimeBackwards: return "time_backwards";
    case PlotStatus::kDuplicate: return "duplicate";
    case PlotStatus::kShed: return "shed";
    case PlotStatus::kNotFinite: return "not_finite";
    case PlotStatus::kUnknownRadar: return "unknown_radar";
    case PlotStatus::kNegativeRange: return "negative_range";
    case PlotStatus::kAzimuthOutOfRange: return "azimuth_out_of_range";
    case PlotStatus::kBeyondMaxRange: return "beyond_max_range";
    case PlotStatus::kIdentityConflict: return "identity_conflict";
    case PlotStatus::kCount: break;
  }
  return "unknown";
}

const char* ToString(HeightSource s) {
  switch (s) {
    case HeightSource::kModeC: return "mode_c";
    case HeightSource::kLastModeC: return "last_mode_c";
    case HeightSource::kDefault: return "default";
  }
  return "unknown";
}

const char* ToString(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kNoEstimate: return "no_estimate";
    case EstimateStatus::kValid: return "valid";
    case EstimateStatus::kUnobservable: return "unobservable";
    case EstimateStatus::kStale: return "stale";
  }
  return "unknown";
}

}  // namespace ssrbias
