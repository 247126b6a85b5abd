// Scenario::Validate: every rule names the field as the scenario file does.
#include "ssrbias/sim/scenario.hpp"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>

namespace ssrbias::sim {
namespace {

// Builds "path = value: rule" and stores it in *error; always returns false.
template <typename T>
bool Fail(std::string* error, const std::string& path, const T& value, std::string_view rule) {
  if (error != nullptr) {
    std::ostringstream os;
    os.precision(12);
    os << path << " = " << value << ": " << rule;
    *error = os.str();
  }
  return false;
}

bool Finite(double v) { return std::isfinite(v); }

bool AllOf(std::string_view s, bool (*pred)(char)) {
  if (s.empty()) return false;
  for (char c : s) {
    if (!pred(c)) return false;
  }
  return true;
}
bool IsHex(char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; }
bool IsOctal(char c) { return c >= '0' && c <= '7'; }
bool IsTrackChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

// The run: times and the track feed.
bool CheckRun(const Scenario& s, std::string* error) {
  if (!Finite(s.start_time_s)) return Fail(error, "start_time_s", s.start_time_s, "must be finite");
  if (!(s.duration_s > 0.0) || !Finite(s.duration_s))
    return Fail(error, "duration_s", s.duration_s, "must be > 0 and finite");
  if (!(s.track_period_s > 0.0) || !Finite(s.track_period_s))
    return Fail(error, "track_period_s", s.track_period_s, "must be > 0");
  if (!(s.track_velocity_sigma_mps >= 0.0) || !Finite(s.track_velocity_sigma_mps))
    return Fail(error, "track_velocity_sigma_mps", s.track_velocity_sigma_mps, "must be >= 0");
  if (!(s.track_velocity_correlation_s >= 0.0) || !Finite(s.track_velocity_correlation_s))
    return Fail(error, "track_velocity_correlation_s", s.track_velocity_correlation_s, "must be >= 0");
  if (!(s.track_position_sigma_m >= 0.0) || !Finite(s.track_position_sigma_m))
    return Fail(error, "track_position_sigma_m", s.track_position_sigma_m, "must be >= 0");
  return true;
}

// One radar (i: its place in radars[]; ids: the ids before it).
bool CheckRadar(const SimRadar& r, std::size_t i, std::set<std::string>* ids, std::string* error) {
  const std::string p = "radars[" + std::to_string(i) + "].";
  if (r.site.id.empty()) return Fail(error, p + "id", "\"\"", "must not be empty");
  for (char c : r.site.id) {
    if (c == ',' || c == '"' || c == '\\' || std::isspace(static_cast<unsigned char>(c)))
      return Fail(error, p + "id", r.site.id, "must not contain ',', '\"', '\\' or spaces");
  }
  if (!ids->insert(r.site.id).second) return Fail(error, p + "id", r.site.id, "duplicate radar id");
  if (r.site.sac < -1 || r.site.sac > 255) return Fail(error, p + "sac", r.site.sac, "must be in [0, 255]");
  if (r.site.sic < -1 || r.site.sic > 255) return Fail(error, p + "sic", r.site.sic, "must be in [0, 255]");
  if ((r.site.sac < 0) != (r.site.sic < 0))
    return Fail(error, p + (r.site.sac < 0 ? "sac" : "sic"), "<missing>",
                "sac and sic go together (ASTERIX data source)");
  if (!Finite(r.site.x_m)) return Fail(error, p + "position.x_m", r.site.x_m, "must be finite");
  if (!Finite(r.site.y_m)) return Fail(error, p + "position.y_m", r.site.y_m, "must be finite");
  // The service needs σ > 0; noiseless plots come from noise.* instead.
  if (!(r.site.sigma_range_m > 0.0) || !Finite(r.site.sigma_range_m))
    return Fail(error, p + "sigma_range_m", r.site.sigma_range_m,
                "must be > 0 (for noiseless plots set noise.sigma_range_m: 0)");
  if (!(r.site.sigma_azimuth_rad > 0.0) || !(r.site.sigma_azimuth_rad < 10.0 * kDegToRad))
    return Fail(error, p + "sigma_azimuth_deg", r.site.sigma_azimuth_rad * kRadToDeg,
                "must be in (0, 10) (for noiseless plots set noise.sigma_azimuth_deg: 0)");
  if (r.noise_sigma_range_m && !(*r.noise_sigma_range_m >= 0.0 && Finite(*r.noise_sigma_range_m)))
    return Fail(error, p + "noise.sigma_range_m", *r.noise_sigma_range_m, "must be >= 0");
  if (r.noise_sigma_azimuth_rad &&
      !(*r.noise_sigma_azimuth_rad >= 0.0 && *r.noise_sigma_azimuth_rad < 10.0 * kDegToRad))
    return Fail(error, p + "noise.sigma_azimuth_deg", *r.noise_sigma_azimuth_rad * kRadToDeg,
                "must be in [0, 10)");
  if (!(r.site.max_range_m > 0.0) || !Finite(r.site.max_range_m))
    return Fail(error, p + "max_range_m", r.site.max_range_m, "must be > 0");
  if (!(r.site.scan_period_s > 0.0) || !Finite(r.site.scan_period_s))
    return Fail(error, p + "scan_period_s", r.site.scan_period_s, "must be > 0");
  if (!(r.min_range_m >= 0.0) || !(r.min_range_m < r.site.max_range_m))
    return Fail(error, p + "min_range_m", r.min_range_m, "must be in [0, max_range_m)");
  if (!(r.detection_probability > 0.0) || !(r.detection_probability <= 1.0))
    return Fail(error, p + "detection_probability", r.detection_probability, "must be in (0, 1]");
  if (!(std::abs(r.time_bias_s) <= 10.0))
    return Fail(error, p + "time_bias_s", r.time_bias_s, "must be within ±10 s");
  if (!(std::abs(r.bias.range_bias_m) <= 10000.0))
    return Fail(error, p + "bias.range_bias_m", r.bias.range_bias_m, "must be within ±10000");
  if (!(std::abs(r.bias.range_gain) < 0.01))
    return Fail(error, p + "bias.range_gain", r.bias.range_gain, "must be within ±0.01");
  if (!(std::abs(r.bias.azimuth_bias_rad) <= 5.0 * kDegToRad))
    return Fail(error, p + "bias.azimuth_bias_deg", r.bias.azimuth_bias_rad * kRadToDeg,
                "must be within ±5");
  if (r.antenna_phase && !(*r.antenna_phase >= 0.0 && *r.antenna_phase < 1.0))
    return Fail(error, p + "antenna_phase", *r.antenna_phase, "must be in [0, 1)");
  for (std::size_t k = 0; k < r.bias_steps.size(); ++k) {
    const SimRadar::BiasStep& st = r.bias_steps[k];
    const std::string q = p + "bias_steps[" + std::to_string(k) + "]";
    if (!Finite(st.time_s)) return Fail(error, q + ".time_s", st.time_s, "must be finite");
    if (!(std::abs(st.delta.range_bias_m) <= 10000.0))
      return Fail(error, q + ".range_bias_m", st.delta.range_bias_m, "must be within ±10000");
    if (!(std::abs(st.delta.range_gain) < 0.01))
      return Fail(error, q + ".range_gain", st.delta.range_gain, "must be within ±0.01");
    if (!(std::abs(st.delta.azimuth_bias_rad) <= 5.0 * kDegToRad))
      return Fail(error, q + ".azimuth_bias_deg", st.delta.azimuth_bias_rad * kRadToDeg, "must be within ±5");
  }
  for (std::size_t k = 0; k < r.outages.size(); ++k) {
    const Interval& o = r.outages[k];
    const std::string q = p + "outages[" + std::to_string(k) + "]";
    if (!Finite(o.start_s)) return Fail(error, q + ".start_s", o.start_s, "must be finite");
    if (!(o.end_s > o.start_s) || !Finite(o.end_s))
      return Fail(error, q + ".end_s", o.end_s, "must be finite and > start_s");
  }
  return true;
}

// One explicit aircraft: identity syntax, kinematics, legs.
bool CheckAircraft(const AircraftSpec& a, std::size_t i, std::string* error) {
  const std::string p = "aircraft[" + std::to_string(i) + "].";
  if (a.track_id.empty() && a.mode_s.empty() && a.mode_3a.empty())
    return Fail(error, p + "track_id", "\"\"", "an aircraft needs track_id, mode_s or mode_3a");
  if (!a.track_id.empty() && !AllOf(a.track_id, IsTrackChar))
    return Fail(error, p + "track_id", a.track_id, "must be letters, digits, '_' or '-'");
  if (!a.mode_s.empty() && (a.mode_s.size() != 6 || !AllOf(a.mode_s, IsHex)))
    return Fail(error, p + "mode_s", a.mode_s, "must be 6 hex digits");
  if (!a.mode_3a.empty() && (a.mode_3a.size() != 4 || !AllOf(a.mode_3a, IsOctal)))
    return Fail(error, p + "mode_3a", a.mode_3a, "must be 4 octal digits");
  if (!std::isnan(a.flight_level) && !(a.flight_level >= -15.0 && a.flight_level <= 1500.0))
    return Fail(error, p + "flight_level", a.flight_level, "must be in [-15, 1500]");
  if (!Finite(a.start_m.x())) return Fail(error, p + "start.x_m", a.start_m.x(), "must be finite");
  if (!Finite(a.start_m.y())) return Fail(error, p + "start.y_m", a.start_m.y(), "must be finite");
  if (!Finite(a.heading_rad)) return Fail(error, p + "heading_deg", a.heading_rad, "must be finite");
  if (!(a.speed_mps > 0.0 && a.speed_mps <= 1000.0))
    return Fail(error, p + "speed_mps", a.speed_mps, "must be in (0, 1000]");
  if (!(std::abs(a.transponder_bias_m) <= 10000.0))
    return Fail(error, p + "transponder_bias_m", a.transponder_bias_m, "must be within ±10000");
  if (!Finite(a.start_s)) return Fail(error, p + "start_s", a.start_s, "must be finite");
  if (!std::isnan(a.end_s) && !(a.end_s > a.start_s))
    return Fail(error, p + "end_s", a.end_s, "must be > start_s");
  double speed = a.speed_mps;
  for (std::size_t k = 0; k < a.legs.size(); ++k) {
    const Leg& l = a.legs[k];
    const std::string q = p + "legs[" + std::to_string(k) + "].";
    if (!(l.duration_s > 0.0) || !Finite(l.duration_s))
      return Fail(error, q + "duration_s", l.duration_s, "must be > 0");
    if (!(std::abs(l.turn_rate_rad_s) <= 10.0 * kDegToRad))
      return Fail(error, q + "turn_rate_deg_s", l.turn_rate_rad_s * kRadToDeg,
                  "must be within ±10");
    if (!(std::abs(l.acceleration_mps2) <= 10.0))
      return Fail(error, q + "acceleration_mps2", l.acceleration_mps2, "must be within ±10");
    if (!(std::abs(l.climb_rate_mps) <= 100.0))
      return Fail(error, q + "climb_rate_mps", l.climb_rate_mps, "must be within ±100");
    speed += l.acceleration_mps2 * l.duration_s;
    if (!(speed > 0.0 && speed <= 1000.0))
      return Fail(error, q + "acceleration_mps2", l.acceleration_mps2,
                  "leaves the speed outside (0, 1000] m/s at the end of the leg");
  }
  return true;
}

// Identities after the column filter must be unique (docs/design.md: track_id,
// else mode_s, else mode_3a), or two aircraft would be paired as one.
bool CheckIdentities(const Scenario& s, std::string* error) {
  std::set<std::string> identities;
  for (std::size_t i = 0; i < s.aircraft.size(); ++i) {
    const AircraftSpec& a = s.aircraft[i];
    const std::string p = "aircraft[" + std::to_string(i) + "].";
    std::string key, value;
    if (s.columns.track_id && !a.track_id.empty()) {
      key = "track_id", value = a.track_id;
    } else if (s.columns.mode_s && !a.mode_s.empty()) {
      key = "mode_s", value = a.mode_s;
      for (char& c : value) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    } else if (s.columns.mode_3a && !a.mode_3a.empty()) {
      key = "mode_3a", value = a.mode_3a;
    } else {
      return Fail(error, p + "track_id", "\"\"",
                  "no identity left after the columns filter (track_id, mode_s, mode_3a)");
    }
    if (!identities.insert(key + ":" + value).second)
      return Fail(error, p + key, value, "duplicate aircraft identity");
  }
  return true;
}

bool CheckRandom(const RandomAircraft& ra, std::string* error) {
  if (ra.count < 0 || ra.count > 1000000)
    return Fail(error, "random_aircraft.count", ra.count, "must be in [0, 1000000]");
  if (ra.count > 0) {
    if (!(ra.x_max_m > ra.x_min_m) || !Finite(ra.x_min_m) || !Finite(ra.x_max_m))
      return Fail(error, "random_aircraft.area.x_max_m", ra.x_max_m, "must be finite and > x_min_m");
    if (!(ra.y_max_m > ra.y_min_m) || !Finite(ra.y_min_m) || !Finite(ra.y_max_m))
      return Fail(error, "random_aircraft.area.y_max_m", ra.y_max_m, "must be finite and > y_min_m");
    if (!(ra.speed_min_mps > 0.0))
      return Fail(error, "random_aircraft.speed_mps[0]", ra.speed_min_mps, "must be > 0");
    if (!(ra.speed_max_mps >= ra.speed_min_mps && ra.speed_max_mps <= 1000.0))
      return Fail(error, "random_aircraft.speed_mps[1]", ra.speed_max_mps,
                  "must be in [speed_mps[0], 1000]");
    if (!(ra.flight_level_min >= -15.0))
      return Fail(error, "random_aircraft.flight_level[0]", ra.flight_level_min, "must be >= -15");
    if (!(ra.flight_level_max >= ra.flight_level_min && ra.flight_level_max <= 1500.0))
      return Fail(error, "random_aircraft.flight_level[1]", ra.flight_level_max,
                  "must be in [flight_level[0], 1500]");
    if (!(ra.mode_ac_fraction >= 0.0 && ra.mode_ac_fraction <= 1.0))
      return Fail(error, "random_aircraft.mode_ac_fraction", ra.mode_ac_fraction, "must be in [0, 1]");
    if (!(ra.transponder_sigma_m >= 0.0 && ra.transponder_sigma_m <= 1000.0))
      return Fail(error, "random_aircraft.transponder_sigma_m", ra.transponder_sigma_m,
                  "must be in [0, 1000]");
    if (!(ra.turn_rate_min_rad_s > 0.0))
      return Fail(error, "random_aircraft.turn_rate_deg_s[0]", ra.turn_rate_min_rad_s * kRadToDeg,
                  "must be > 0");
    if (!(ra.turn_rate_max_rad_s >= ra.turn_rate_min_rad_s &&
          ra.turn_rate_max_rad_s <= 10.0 * kDegToRad))
      return Fail(error, "random_aircraft.turn_rate_deg_s[1]", ra.turn_rate_max_rad_s * kRadToDeg,
                  "must be in [turn_rate_deg_s[0], 10]");
    if (ra.first_track_id < 0)
      return Fail(error, "random_aircraft.first_track_id", ra.first_track_id, "must be >= 0");
  }
  return true;
}

bool CheckTerminal(const TerminalArea& ta, std::string* error) {
  for (const auto& [key, n] : {std::pair{"departures", ta.departures}, std::pair{"arrivals", ta.arrivals},
                               std::pair{"holding", ta.holding}})
    if (n < 0 || n > 10000) return Fail(error, std::string("terminal_area.") + key, n, "must be in [0, 10000]");
  if (ta.count() > 0) {
    if (!Finite(ta.runway_m.x()) || !Finite(ta.runway_m.y()))
      return Fail(error, "terminal_area.runway", ta.runway_m.x(), "must be finite");
    if (!Finite(ta.runway_heading_rad))
      return Fail(error, "terminal_area.runway.heading_deg", ta.runway_heading_rad, "must be finite");
    if (!Finite(ta.hold_fix_m.x()) || !Finite(ta.hold_fix_m.y()))
      return Fail(error, "terminal_area.hold_fix", ta.hold_fix_m.x(), "must be finite");
    if (!(ta.interval_s > 0.0 && ta.interval_s <= 86400.0))
      return Fail(error, "terminal_area.interval_s", ta.interval_s, "must be in (0, 86400]");
    if (!(ta.accel_min_mps2 > 0.0))
      return Fail(error, "terminal_area.acceleration_mps2[0]", ta.accel_min_mps2, "must be > 0");
    if (!(ta.accel_max_mps2 >= ta.accel_min_mps2 && ta.accel_max_mps2 <= 5.0))
      return Fail(error, "terminal_area.acceleration_mps2[1]", ta.accel_max_mps2,
                  "must be in [acceleration_mps2[0], 5]");
    if (!(ta.turn_rate_rad_s >= 0.5 * kDegToRad && ta.turn_rate_rad_s <= 10.0 * kDegToRad))
      return Fail(error, "terminal_area.turn_rate_deg_s", ta.turn_rate_rad_s * kRadToDeg, "must be in [0.5, 10]");
    if (!(ta.arrival_radius_m >= 25000.0 && ta.arrival_radius_m <= 500000.0))
      return Fail(error, "terminal_area.arrival_radius_m", ta.arrival_radius_m, "must be in [25000, 500000]");
    if (ta.first_track_id < 0)
      return Fail(error, "terminal_area.first_track_id", ta.first_track_id, "must be >= 0");
  }
  return true;
}

bool CheckFaults(const FaultOptions& f, std::string* error) {
  auto rate = [&](const char* key, double v) {
    return (v >= 0.0 && v <= 0.5) || Fail(error, std::string("faults.") + key, v, "must be in [0, 0.5]");
  };
  if (!rate("reflection_rate", f.reflection_rate) || !rate("misassociation_rate", f.misassociation_rate) ||
      !rate("range_garble_rate", f.range_garble_rate) || !rate("split_rate", f.split_rate) ||
      !rate("identity_swap_rate", f.identity_swap_rate) || !rate("duplicate_squawk_rate", f.duplicate_squawk_rate))
    return false;
  if (!(f.reflection_azimuth_min_deg >= 0.0 && f.reflection_azimuth_min_deg <= f.reflection_azimuth_max_deg &&
        f.reflection_azimuth_max_deg <= 180.0))
    return Fail(error, "faults.reflection_azimuth_deg", f.reflection_azimuth_max_deg,
                "must be [min, max] with 0 <= min <= max <= 180");
  if (!(f.reflection_range_m >= 0.0 && f.reflection_range_m <= 1e5))
    return Fail(error, "faults.reflection_range_m", f.reflection_range_m, "must be in [0, 100000]");
  if (!(f.range_garble_min_m >= 0.0 && f.range_garble_min_m <= f.range_garble_max_m && f.range_garble_max_m <= 1e5))
    return Fail(error, "faults.range_garble_m", f.range_garble_max_m,
                "must be [min, max] with 0 <= min <= max <= 100000");
  if (!(f.split_range_min_m >= 0.0 && f.split_range_min_m <= f.split_range_max_m && f.split_range_max_m <= 1e5))
    return Fail(error, "faults.split_range_m", f.split_range_max_m,
                "must be [min, max] with 0 <= min <= max <= 100000");
  if (!(f.split_azimuth_max_deg >= 0.0 && f.split_azimuth_max_deg <= 10.0))
    return Fail(error, "faults.split_azimuth_max_deg", f.split_azimuth_max_deg, "must be in [0, 10]");
  return true;
}

bool CheckFixedTransponders(const std::vector<SimFixedTransponder>& list, std::string* error) {
  std::set<std::string> ft_ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const SimFixedTransponder& f = list[i];
    const std::string p = "fixed_transponders[" + std::to_string(i) + "].";
    if (f.id.empty()) return Fail(error, p + "id", "\"\"", "must not be empty");
    if (!ft_ids.insert(f.id).second) return Fail(error, p + "id", f.id, "duplicate fixed transponder id");
    if (f.mode_s.empty() && f.mode_3a.empty())
      return Fail(error, p + "mode_s", "<missing>", "a fixed transponder needs mode_s or mode_3a");
    if (!f.mode_s.empty() && !(f.mode_s.size() == 6 && AllOf(f.mode_s, IsHex)))
      return Fail(error, p + "mode_s", f.mode_s, "must be 6 hex digits");
    if (!f.mode_3a.empty() && !(f.mode_3a.size() == 4 && AllOf(f.mode_3a, IsOctal)))
      return Fail(error, p + "mode_3a", f.mode_3a, "must be 4 octal digits");
    if (!Finite(f.position_m.x()) || !Finite(f.position_m.y()))
      return Fail(error, p + "position", f.position_m.x(), "must be finite");
    if (!Finite(f.delay_m)) return Fail(error, p + "delay_m", f.delay_m, "must be finite");
    if (!(f.sigma_delay_m > 0.0) || !Finite(f.sigma_delay_m))
      return Fail(error, p + "sigma_delay_m", f.sigma_delay_m, "must be > 0");
  }
  return true;
}

// A service section's own Validate, its message named under `service.`.
template <class Options>
bool CheckService(const Options& options, const char* section, std::string* error) {
  std::string sub;
  if (options.Validate(&sub)) return true;
  if (error != nullptr) *error = std::string("service.") + section + ": " + sub;
  return false;
}

}  // namespace

// The sections in the order a scenario file lists them; the first broken rule
// is the one reported.
bool Scenario::Validate(std::string* error) const {
  if (!CheckRun(*this, error)) return false;
  if (radars.empty()) return Fail(error, "radars", "[]", "at least one radar is required");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < radars.size(); ++i)
    if (!CheckRadar(radars[i], i, &ids, error)) return false;

  if (aircraft.empty() && random_aircraft.count == 0 && terminal_area.count() == 0)
    return Fail(error, "aircraft", "[]", "no aircraft, random_aircraft.count = 0 and no terminal_area traffic");
  if (!columns.track_id && !columns.mode_s && !columns.mode_3a)
    return Fail(error, "columns", "{track_id: false, mode_s: false, mode_3a: false}",
                "at least one identity column is needed for pairing");
  for (std::size_t i = 0; i < aircraft.size(); ++i)
    if (!CheckAircraft(aircraft[i], i, error)) return false;
  if (!CheckIdentities(*this, error) || !CheckRandom(random_aircraft, error) ||
      !CheckTerminal(terminal_area, error) || !CheckFaults(faults, error) ||
      !CheckFixedTransponders(fixed_transponders, error))
    return false;
  for (std::size_t i = 0; i < radars.size(); ++i)
    if (!radars[i].bias_rate.vec().allFinite())
      return Fail(error, "radars[" + std::to_string(i) + "].bias_rate", "nan", "must be finite");
  return CheckService(estimation, "estimation", error) && CheckService(transponder, "transponder", error);
}

}  // namespace ssrbias::sim
