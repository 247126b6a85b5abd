// The plot screen: a plot is checked where its faults are
// cheapest to see, before it is paired.
//
//  - Against its own aircraft's kinematic state (AircraftTable::
//    PredictPosition): the χ² (2 dof) of the corrected position against the
//    predicted one, S = P_pred + R_plot + floor²·I. A reflection (another
//    azimuth), a garbled range or a plot carrying another aircraft's
//    identity lands kilometres from where its aircraft is.
//  - At most one plot per aircraft per radar per scan (half the radar's scan
//    period) enters estimation: a split plot or a duplicate is not a second
//    measurement.
// A refused plot is still corrected and forwarded; it only stays out of
// estimation and out of the kinematic state (counted). Several refusals in a
// row for one aircraft mean the state is wrong, not the plots: it is
// forgotten and restarted from the next plot.
#pragma once

#include "ssrbias/core/aircraft_table.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class StateOut;
class StateIn;

class PlotScreen {
 public:
  enum class Verdict { kUse, kKinematicOutlier, kSameScan };

  PlotScreen(const PipelineContext& ctx, AircraftTable& aircraft) : ctx_(ctx), aircraft_(aircraft) {}

  void Ensure(std::size_t n_aircraft);
  /// The plot of aircraft a (corrected position p) may enter estimation.
  [[nodiscard]] Verdict Judge(AircraftIndex a, const Plot& plot, const Vec2& p);

  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  static constexpr int kRestartAfter = 3;  ///< refusals in a row that restart the kinematic state
  const PipelineContext& ctx_;
  AircraftTable& aircraft_;
  std::vector<double> last_used_;  ///< [aircraft · n_radars + radar]: time of the last plot used (NaN: none)
  std::vector<int> refused_;       ///< per aircraft: kinematic refusals in a row
};

}  // namespace ssrbias
