// Priors and noises derived once from the options (pipeline_context.hpp).
#include "ssrbias/core/pipeline_context.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/estimators.hpp"

namespace ssrbias {

namespace {
constexpr double kDiffuse = 1e-6;  // filter prior information = configured × this
}  // namespace

PipelineContext::PipelineContext(const PipelineOptions& o, const PlaneProjection* p)
    : options(o), projection(p), n_radars(static_cast<int>(o.network.radars.size())) {
  const auto& e = o.estimation;
  gate_prior_info = PairPriorInformation(e);
  prior_info = gate_prior_info * kDiffuse;
  InvertSpd(gate_prior_info, &gate_prior_cov);
  radar_prior_info = prior_info.diagonal().head<3>();
  slot_prior_info = 1.0 / (e.transponder_prior_sigma_m * e.transponder_prior_sigma_m);
  const double ta = e.process_noise_azimuth_deg * kDegToRad;
  q_per_s << e.process_noise_range_bias_m * e.process_noise_range_bias_m,
      e.process_noise_range_gain * e.process_noise_range_gain, ta * ta,
      e.process_noise_range_bias_m * e.process_noise_range_bias_m,
      e.process_noise_range_gain * e.process_noise_range_gain, ta * ta;
  plant = EkfPlantNoise(e);
}

}  // namespace ssrbias
