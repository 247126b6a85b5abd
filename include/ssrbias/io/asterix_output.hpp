// What ssrbias sends as ASTERIX (docs/design.md `--asterix-out`): CAT063 sensor
// status per radar per block carrying the estimated biases, and the corrected
// plots as CAT048. Values here; bytes by asterix_encode.hpp.
#pragma once

#include "ssrbias/core/types.hpp"
#include "ssrbias/io/asterix.hpp"

#include <cmath>
#include <string>

namespace ssrbias::io::asterix {

/// CAT063 record of one radar's estimate: I063/010 `system` (the SDPS
/// identity ssrbias reports under), /030 time of day of `time_s` (taken
/// modulo 24 h), /050 the radar's sac/sic, /080 SRG = K and SRB = ΔR, /081
/// Δθ (degrees), /070 Δt when `time_bias_s` is finite. Conventions: see
/// Cat063Status. false with *error set when the radar has no sac/sic.
[[nodiscard]] bool SensorStatusOf(const RadarSite& site, const RadarEstimate& estimate, double time_s,
                                  DataSource system, double time_bias_s, Cat063Status* out, std::string* error);

/// The input report with I048/040 replaced by the corrected range and
/// azimuth (R = (R_m − ΔR)/(1 + K) − b, θ = θ_m − Δθ), everything else kept.
[[nodiscard]] Cat048Report CorrectedReport(const Cat048Report& input, const CorrectedPlot& corrected);

}  // namespace ssrbias::io::asterix
