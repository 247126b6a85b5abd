// Every rejection of Scenario::Validate, one case a rule: a valid scenario
// with one field broken must be refused with exactly this one-line message
// (the field as the scenario file names it, its value, the rule). The first
// failing rule wins, so each case breaks one field only.
#include "ssrbias/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ssrbias::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One radar, one aircraft, random and terminal traffic and one fixed
// transponder switched on, so that each section's rules are reached.
Scenario Valid() {
  Scenario sc;
  SimRadar r;
  r.site.id = "R1";
  r.site.sigma_range_m = 30.0;
  r.site.sigma_azimuth_rad = 0.05 * kDegToRad;
  r.site.max_range_m = 474000.0;
  r.site.scan_period_s = 4.0;
  r.bias_steps.push_back({100.0, {1.0, 0.0, 0.0}});
  r.outages.push_back({10.0, 20.0});
  sc.radars.push_back(r);
  AircraftSpec a;
  a.track_id = "1001";
  a.mode_s = "3c4a21";
  a.mode_3a = "1234";
  a.start_m = Vec2(1e5, 0.0);
  a.legs.push_back({60.0, 0.0, 0.0, 0.0});
  sc.aircraft.push_back(a);
  sc.random_aircraft.count = 2;
  sc.terminal_area.departures = 1;
  SimFixedTransponder f;
  f.id = "F1";
  f.mode_s = "ABCDEF";
  sc.fixed_transponders.push_back(f);
  return sc;
}

struct Case {
  std::function<void(Scenario&)> brk;
  std::string message;
};

std::vector<Case> Cases() {
  auto radar = [](Scenario& s) -> SimRadar& { return s.radars[0]; };
  auto plane = [](Scenario& s) -> AircraftSpec& { return s.aircraft[0]; };
  return {
      {[](Scenario& s) { s.start_time_s = kInf; }, "start_time_s = inf: must be finite"},
      {[](Scenario& s) { s.duration_s = 0; }, "duration_s = 0: must be > 0 and finite"},
      {[](Scenario& s) { s.track_period_s = -1; }, "track_period_s = -1: must be > 0"},
      {[](Scenario& s) { s.track_velocity_sigma_mps = -1; }, "track_velocity_sigma_mps = -1: must be >= 0"},
      {[](Scenario& s) { s.track_velocity_correlation_s = -1; }, "track_velocity_correlation_s = -1: must be >= 0"},
      {[](Scenario& s) { s.track_position_sigma_m = -1; }, "track_position_sigma_m = -1: must be >= 0"},
      {[](Scenario& s) { s.radars.clear(); }, "radars = []: at least one radar is required"},
      {[=](Scenario& s) { radar(s).site.id.clear(); }, "radars[0].id = \"\": must not be empty"},
      {[=](Scenario& s) { radar(s).site.id = "a b"; }, "radars[0].id = a b: must not contain ',', '\"', '\\' or spaces"},
      {[](Scenario& s) { s.radars.push_back(s.radars[0]); }, "radars[1].id = R1: duplicate radar id"},
      {[=](Scenario& s) { radar(s).site.sac = 256; }, "radars[0].sac = 256: must be in [0, 255]"},
      {[=](Scenario& s) { radar(s).site.sic = -2; }, "radars[0].sic = -2: must be in [0, 255]"},
      {[=](Scenario& s) { radar(s).site.sac = 1; }, "radars[0].sic = <missing>: sac and sic go together (ASTERIX data source)"},
      {[=](Scenario& s) { radar(s).site.sic = 1; }, "radars[0].sac = <missing>: sac and sic go together (ASTERIX data source)"},
      {[=](Scenario& s) { radar(s).site.x_m = kInf; }, "radars[0].position.x_m = inf: must be finite"},
      {[=](Scenario& s) { radar(s).site.y_m = kInf; }, "radars[0].position.y_m = inf: must be finite"},
      {[=](Scenario& s) { radar(s).site.sigma_range_m = 0; },
       "radars[0].sigma_range_m = 0: must be > 0 (for noiseless plots set noise.sigma_range_m: 0)"},
      {[=](Scenario& s) { radar(s).site.sigma_azimuth_rad = 0; },
       "radars[0].sigma_azimuth_deg = 0: must be in (0, 10) (for noiseless plots set noise.sigma_azimuth_deg: 0)"},
      {[=](Scenario& s) { radar(s).noise_sigma_range_m = -1.0; }, "radars[0].noise.sigma_range_m = -1: must be >= 0"},
      {[=](Scenario& s) { radar(s).noise_sigma_azimuth_rad = 11.0 * kDegToRad; },
       "radars[0].noise.sigma_azimuth_deg = 11: must be in [0, 10)"},
      {[=](Scenario& s) { radar(s).site.max_range_m = 0; }, "radars[0].max_range_m = 0: must be > 0"},
      {[=](Scenario& s) { radar(s).site.scan_period_s = 0; }, "radars[0].scan_period_s = 0: must be > 0"},
      {[=](Scenario& s) { radar(s).min_range_m = 5e5; }, "radars[0].min_range_m = 500000: must be in [0, max_range_m)"},
      {[=](Scenario& s) { radar(s).detection_probability = 0; }, "radars[0].detection_probability = 0: must be in (0, 1]"},
      {[=](Scenario& s) { radar(s).time_bias_s = -11; }, "radars[0].time_bias_s = -11: must be within ±10 s"},
      {[=](Scenario& s) { radar(s).bias.range_bias_m = 2e4; }, "radars[0].bias.range_bias_m = 20000: must be within ±10000"},
      {[=](Scenario& s) { radar(s).bias.range_gain = 0.01; }, "radars[0].bias.range_gain = 0.01: must be within ±0.01"},
      {[=](Scenario& s) { radar(s).bias.azimuth_bias_rad = 6.0 * kDegToRad; },
       "radars[0].bias.azimuth_bias_deg = 6: must be within ±5"},
      {[=](Scenario& s) { radar(s).antenna_phase = 1.0; }, "radars[0].antenna_phase = 1: must be in [0, 1)"},
      {[=](Scenario& s) { radar(s).bias_steps[0].time_s = kInf; }, "radars[0].bias_steps[0].time_s = inf: must be finite"},
      {[=](Scenario& s) { radar(s).bias_steps[0].delta.range_bias_m = -2e4; },
       "radars[0].bias_steps[0].range_bias_m = -20000: must be within ±10000"},
      {[=](Scenario& s) { radar(s).bias_steps[0].delta.range_gain = 0.02; },
       "radars[0].bias_steps[0].range_gain = 0.02: must be within ±0.01"},
      {[=](Scenario& s) { radar(s).bias_steps[0].delta.azimuth_bias_rad = -6.0 * kDegToRad; },
       "radars[0].bias_steps[0].azimuth_bias_deg = -6: must be within ±5"},
      {[=](Scenario& s) { radar(s).outages[0].start_s = kInf; }, "radars[0].outages[0].start_s = inf: must be finite"},
      {[=](Scenario& s) { radar(s).outages[0].end_s = 5.0; }, "radars[0].outages[0].end_s = 5: must be finite and > start_s"},
      {[](Scenario& s) {
         s.aircraft.clear();
         s.random_aircraft.count = 0;
         s.terminal_area.departures = 0;
       },
       "aircraft = []: no aircraft, random_aircraft.count = 0 and no terminal_area traffic"},
      {[](Scenario& s) { s.columns = {false, false, false, true}; },
       "columns = {track_id: false, mode_s: false, mode_3a: false}: at least one identity column is needed for pairing"},
      {[=](Scenario& s) { plane(s).track_id = plane(s).mode_s = plane(s).mode_3a = ""; },
       "aircraft[0].track_id = \"\": an aircraft needs track_id, mode_s or mode_3a"},
      {[=](Scenario& s) { plane(s).track_id = "a b"; }, "aircraft[0].track_id = a b: must be letters, digits, '_' or '-'"},
      {[=](Scenario& s) { plane(s).mode_s = "12345G"; }, "aircraft[0].mode_s = 12345G: must be 6 hex digits"},
      {[=](Scenario& s) { plane(s).mode_3a = "8000"; }, "aircraft[0].mode_3a = 8000: must be 4 octal digits"},
      {[=](Scenario& s) { plane(s).flight_level = 1600; }, "aircraft[0].flight_level = 1600: must be in [-15, 1500]"},
      {[=](Scenario& s) { plane(s).start_m.x() = kInf; }, "aircraft[0].start.x_m = inf: must be finite"},
      {[=](Scenario& s) { plane(s).start_m.y() = kInf; }, "aircraft[0].start.y_m = inf: must be finite"},
      {[=](Scenario& s) { plane(s).heading_rad = kInf; }, "aircraft[0].heading_deg = inf: must be finite"},
      {[=](Scenario& s) { plane(s).speed_mps = 0; }, "aircraft[0].speed_mps = 0: must be in (0, 1000]"},
      {[=](Scenario& s) { plane(s).transponder_bias_m = 2e4; },
       "aircraft[0].transponder_bias_m = 20000: must be within ±10000"},
      {[=](Scenario& s) { plane(s).start_s = kInf; }, "aircraft[0].start_s = inf: must be finite"},
      {[=](Scenario& s) { plane(s).end_s = -1; }, "aircraft[0].end_s = -1: must be > start_s"},
      {[=](Scenario& s) { plane(s).legs[0].duration_s = 0; }, "aircraft[0].legs[0].duration_s = 0: must be > 0"},
      {[=](Scenario& s) { plane(s).legs[0].turn_rate_rad_s = 11.0 * kDegToRad; },
       "aircraft[0].legs[0].turn_rate_deg_s = 11: must be within ±10"},
      {[=](Scenario& s) { plane(s).legs[0].acceleration_mps2 = 11; },
       "aircraft[0].legs[0].acceleration_mps2 = 11: must be within ±10"},
      {[=](Scenario& s) { plane(s).legs[0].climb_rate_mps = 101; },
       "aircraft[0].legs[0].climb_rate_mps = 101: must be within ±100"},
      {[=](Scenario& s) { plane(s).legs[0].acceleration_mps2 = -5; },
       "aircraft[0].legs[0].acceleration_mps2 = -5: leaves the speed outside (0, 1000] m/s at the end of the leg"},
      {[=](Scenario& s) {
         plane(s).track_id = "";
         s.columns.mode_s = s.columns.mode_3a = false;
       },
       "aircraft[0].track_id = \"\": no identity left after the columns filter (track_id, mode_s, mode_3a)"},
      {[](Scenario& s) {
         s.aircraft.push_back(s.aircraft[0]);
         s.aircraft[1].track_id = "";
         s.columns.track_id = false;
       },
       "aircraft[1].mode_s = 3C4A21: duplicate aircraft identity"},
      {[](Scenario& s) { s.random_aircraft.count = -1; }, "random_aircraft.count = -1: must be in [0, 1000000]"},
      {[](Scenario& s) { s.random_aircraft.x_max_m = -3e5; },
       "random_aircraft.area.x_max_m = -300000: must be finite and > x_min_m"},
      {[](Scenario& s) { s.random_aircraft.y_min_m = -kInf; },
       "random_aircraft.area.y_max_m = 200000: must be finite and > y_min_m"},
      {[](Scenario& s) { s.random_aircraft.speed_min_mps = 0; }, "random_aircraft.speed_mps[0] = 0: must be > 0"},
      {[](Scenario& s) { s.random_aircraft.speed_max_mps = 1001; },
       "random_aircraft.speed_mps[1] = 1001: must be in [speed_mps[0], 1000]"},
      {[](Scenario& s) { s.random_aircraft.flight_level_min = -16; },
       "random_aircraft.flight_level[0] = -16: must be >= -15"},
      {[](Scenario& s) { s.random_aircraft.flight_level_max = 50; },
       "random_aircraft.flight_level[1] = 50: must be in [flight_level[0], 1500]"},
      {[](Scenario& s) { s.random_aircraft.mode_ac_fraction = 1.5; },
       "random_aircraft.mode_ac_fraction = 1.5: must be in [0, 1]"},
      {[](Scenario& s) { s.random_aircraft.transponder_sigma_m = 1001; },
       "random_aircraft.transponder_sigma_m = 1001: must be in [0, 1000]"},
      {[](Scenario& s) { s.random_aircraft.turn_rate_min_rad_s = 0; },
       "random_aircraft.turn_rate_deg_s[0] = 0: must be > 0"},
      {[](Scenario& s) { s.random_aircraft.turn_rate_max_rad_s = 11.0 * kDegToRad; },
       "random_aircraft.turn_rate_deg_s[1] = 11: must be in [turn_rate_deg_s[0], 10]"},
      {[](Scenario& s) { s.random_aircraft.first_track_id = -1; },
       "random_aircraft.first_track_id = -1: must be >= 0"},
      {[](Scenario& s) { s.terminal_area.departures = -1; }, "terminal_area.departures = -1: must be in [0, 10000]"},
      {[](Scenario& s) { s.terminal_area.arrivals = 10001; }, "terminal_area.arrivals = 10001: must be in [0, 10000]"},
      {[](Scenario& s) { s.terminal_area.holding = -2; }, "terminal_area.holding = -2: must be in [0, 10000]"},
      {[](Scenario& s) { s.terminal_area.runway_m.y() = kInf; }, "terminal_area.runway = 0: must be finite"},
      {[](Scenario& s) { s.terminal_area.runway_heading_rad = kInf; },
       "terminal_area.runway.heading_deg = inf: must be finite"},
      {[](Scenario& s) { s.terminal_area.hold_fix_m.x() = kInf; }, "terminal_area.hold_fix = inf: must be finite"},
      {[](Scenario& s) { s.terminal_area.interval_s = 0; }, "terminal_area.interval_s = 0: must be in (0, 86400]"},
      {[](Scenario& s) { s.terminal_area.accel_min_mps2 = 0; }, "terminal_area.acceleration_mps2[0] = 0: must be > 0"},
      {[](Scenario& s) { s.terminal_area.accel_max_mps2 = 6; },
       "terminal_area.acceleration_mps2[1] = 6: must be in [acceleration_mps2[0], 5]"},
      {[](Scenario& s) { s.terminal_area.turn_rate_rad_s = 0.1 * kDegToRad; },
       "terminal_area.turn_rate_deg_s = 0.1: must be in [0.5, 10]"},
      {[](Scenario& s) { s.terminal_area.arrival_radius_m = 1000; },
       "terminal_area.arrival_radius_m = 1000: must be in [25000, 500000]"},
      {[](Scenario& s) { s.terminal_area.first_track_id = -1; }, "terminal_area.first_track_id = -1: must be >= 0"},
      {[](Scenario& s) { s.faults.reflection_rate = 0.6; }, "faults.reflection_rate = 0.6: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.misassociation_rate = -0.1; }, "faults.misassociation_rate = -0.1: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.range_garble_rate = 0.6; }, "faults.range_garble_rate = 0.6: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.split_rate = 0.6; }, "faults.split_rate = 0.6: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.identity_swap_rate = 0.6; }, "faults.identity_swap_rate = 0.6: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.duplicate_squawk_rate = 0.6; },
       "faults.duplicate_squawk_rate = 0.6: must be in [0, 0.5]"},
      {[](Scenario& s) { s.faults.reflection_azimuth_max_deg = 181; },
       "faults.reflection_azimuth_deg = 181: must be [min, max] with 0 <= min <= max <= 180"},
      {[](Scenario& s) { s.faults.reflection_range_m = -1; }, "faults.reflection_range_m = -1: must be in [0, 100000]"},
      {[](Scenario& s) { s.faults.range_garble_min_m = 9000; },
       "faults.range_garble_m = 8000: must be [min, max] with 0 <= min <= max <= 100000"},
      {[](Scenario& s) { s.faults.split_range_max_m = 2e5; },
       "faults.split_range_m = 200000: must be [min, max] with 0 <= min <= max <= 100000"},
      {[](Scenario& s) { s.faults.split_azimuth_max_deg = 11; },
       "faults.split_azimuth_max_deg = 11: must be in [0, 10]"},
      {[](Scenario& s) { s.fixed_transponders[0].id.clear(); }, "fixed_transponders[0].id = \"\": must not be empty"},
      {[](Scenario& s) { s.fixed_transponders.push_back(s.fixed_transponders[0]); },
       "fixed_transponders[1].id = F1: duplicate fixed transponder id"},
      {[](Scenario& s) { s.fixed_transponders[0].mode_s.clear(); },
       "fixed_transponders[0].mode_s = <missing>: a fixed transponder needs mode_s or mode_3a"},
      {[](Scenario& s) { s.fixed_transponders[0].mode_s = "ABCDE"; },
       "fixed_transponders[0].mode_s = ABCDE: must be 6 hex digits"},
      {[](Scenario& s) { s.fixed_transponders[0].mode_3a = "12345"; },
       "fixed_transponders[0].mode_3a = 12345: must be 4 octal digits"},
      {[](Scenario& s) { s.fixed_transponders[0].position_m.y() = kInf; },
       "fixed_transponders[0].position = 0: must be finite"},
      {[](Scenario& s) { s.fixed_transponders[0].delay_m = kInf; }, "fixed_transponders[0].delay_m = inf: must be finite"},
      {[](Scenario& s) { s.fixed_transponders[0].sigma_delay_m = 0; },
       "fixed_transponders[0].sigma_delay_m = 0: must be > 0"},
      {[=](Scenario& s) { radar(s).bias_rate.range_gain = kInf; }, "radars[0].bias_rate = nan: must be finite"},
  };
}

TEST(ScenarioValidate, RefusesEveryRuleWithItsMessage) {
  std::string error;
  ASSERT_TRUE(Valid().Validate(&error)) << error;
  const std::vector<Case> cases = Cases();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Scenario sc = Valid();
    cases[i].brk(sc);
    error.clear();
    EXPECT_FALSE(sc.Validate(&error)) << "case " << i << ": " << cases[i].message;
    EXPECT_EQ(error, cases[i].message) << "case " << i;
  }
}

// The service sections are checked by their own Validate, named under service.
TEST(ScenarioValidate, NamesTheServiceSections) {
  std::string error;
  Scenario sc = Valid();
  std::string sub;
  sc.estimation.block_period_s = -1;
  ASSERT_FALSE(sc.estimation.Validate(&sub));
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "service.estimation: " + sub);
  sc = Valid();
  sc.transponder.prior_sigma_m = -1;
  sub.clear();
  ASSERT_FALSE(sc.transponder.Validate(&sub));
  EXPECT_FALSE(sc.Validate(&error));
  EXPECT_EQ(error, "service.transponder: " + sub);
  // A null error pointer is allowed.
  EXPECT_FALSE(sc.Validate(nullptr));
}

}  // namespace
}  // namespace ssrbias::sim
