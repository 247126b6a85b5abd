// The correction path (the applying half, STYLE 9): a plot, the published
// correction table and the transponder delay → the corrected plot
// (docs/design.md "Conventions": R = (R_m − ΔR)/(1 + K) − b, θ = θ_m − Δθ), placed
// in the system plane. Reads; never estimates, never waits.
#pragma once

#include "ssrbias/core/correction_table.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/pipeline_context.hpp"

namespace ssrbias {

class Corrector {
 public:
  Corrector(const PipelineContext& ctx, const CorrectionTable& table) : ctx_(ctx), table_(table) {}

  /// Corrects with the current table; false when the projection found no
  /// point at that height (Projected::reachable).
  bool Apply(const Plot& plot, double transponder_bias_m, double height_m, HeightSource height_source,
             CorrectedPlot* out) const {
    out->status = PlotStatus::kCorrected;
    out->height_source = height_source;
    out->plot = plot;
    CorrectMeasurement(plot.range_m, plot.azimuth_rad, table_.bias[plot.radar], transponder_bias_m,
                       &out->range_corrected_m, &out->azimuth_corrected_rad);
    const Projected P = ctx_.projection->Project(plot.radar, out->range_corrected_m, out->azimuth_corrected_rad, height_m);
    out->x_m = P.p.x();
    out->y_m = P.p.y();
    out->transponder_bias_m = transponder_bias_m;
    out->time_corrected_s = plot.time_s - TimeBias(plot.radar);
    return P.reachable;
  }

  /// The Δt a plot of radar r is corrected with (docs/design.md: t = t_m − Δt), from
  /// the same table as its range and azimuth: 0 with estimation.time_bias off
  /// or before the radar's first Δt.
  [[nodiscard]] double TimeBias(RadarIndex r) const {
    const RadarEstimate& e = table_.estimate[r];
    return ctx_.options.estimation.time_bias && e.has_time_bias ? e.time_bias_s : 0.0;
  }

  /// Forwarded as measured: no correction; the position is the measured
  /// one's where the radar and values allow it, NaN otherwise.
  void PassThrough(const Plot& plot, PlotStatus status, CorrectedPlot* out) const {
    out->plot = plot;
    out->status = status;
    out->height_source = HeightSource::kDefault;
    out->range_corrected_m = plot.range_m;
    out->azimuth_corrected_rad = plot.azimuth_rad;
    out->transponder_bias_m = 0.0;
    out->time_corrected_s = plot.time_s;
    out->x_m = out->y_m = kNaN;
    const bool placeable = plot.radar >= 0 && plot.radar < ctx_.n_radars && std::isfinite(plot.range_m) &&
                           std::isfinite(plot.azimuth_rad) && plot.range_m >= 0.0;
    if (placeable) {
      const Projected P = ctx_.projection->Project(plot.radar, plot.range_m, plot.azimuth_rad, kNaN);
      out->x_m = P.p.x();
      out->y_m = P.p.y();
    }
  }

 private:
  const PipelineContext& ctx_;
  const CorrectionTable& table_;
};

}  // namespace ssrbias
