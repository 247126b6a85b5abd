// ASTERIX output values (see ssrbias/io/asterix_output.hpp).
#include "ssrbias/io/asterix_output.hpp"

namespace ssrbias::io::asterix {

bool SensorStatusOf(const RadarSite& site, const RadarEstimate& estimate, double time_s, DataSource system,
                    double time_bias_s, Cat063Status* out, std::string* error) {
  if (site.sac < 0 || site.sac > 255 || site.sic < 0 || site.sic > 255) {
    if (error != nullptr) *error = "radar " + site.id + " has no sac/sic: no CAT063 for it";
    return false;
  }
  *out = Cat063Status{};
  out->source = system;
  out->time_of_day_s = time_s - kSecondsPerDay * std::floor(time_s / kSecondsPerDay);
  out->sensor = DataSource{static_cast<std::uint8_t>(site.sac), static_cast<std::uint8_t>(site.sic)};
  out->range_gain = estimate.bias.range_gain;
  out->range_bias_m = estimate.bias.range_bias_m;
  out->azimuth_bias_deg = estimate.bias.azimuth_bias_rad * kRadToDeg;
  if (std::isfinite(time_bias_s)) out->time_bias_s = time_bias_s;
  return true;
}

Cat048Report CorrectedReport(const Cat048Report& input, const CorrectedPlot& corrected) {
  Cat048Report out = input;
  out.range_m = corrected.range_corrected_m;
  double az = corrected.azimuth_corrected_rad * kRadToDeg;
  az -= 360.0 * std::floor(az / 360.0);
  out.azimuth_deg = az;
  return out;
}

}  // namespace ssrbias::io::asterix
