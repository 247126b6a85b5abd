// The correction path (the applying half, STYLE 9): a plot, the published
// correction table and the transponder delay → the corrected plot
// (DESIGN "Conventions": R = (R_m − ΔR)/(1 + K) − b, θ = θ_m − Δθ), placed
// in the system plane. Reads; never estimates, never waits.
#pragma once

#include "ssrbias/core/correction_table.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/pipeline_context.hpp"

namespace ssrbias {

class Corrector {
 public:
  Corrector(const PipelineContext& ctx, const CorrectionTable& table) : ctx_(ctx), table_(table) {}

  void Apply(const Plot& plot, double transponder_bias_m, double height_m, HeightSource height_source,
             CorrectedPlot* out) const {
    out->height_source = height_source;
    out->plot = plot;
    CorrectMeasurement(plot.range_m, plot.azimuth_rad, table_.bias[plot.radar], transponder_bias_m,
                       &out->range_corrected_m, &out->azimuth_corrected_rad);
    const Projected P = ctx_.projection->Project(plot.radar, out->range_corrected_m, out->azimuth_corrected_rad, height_m);
    out->x_m = P.p.x();
    out->y_m = P.p.y();
    out->transponder_bias_m = transponder_bias_m;
  }

 private:
  const PipelineContext& ctx_;
  const CorrectionTable& table_;
};

}  // namespace ssrbias
