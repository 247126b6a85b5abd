// The aircraft of a run (ResolveAircraft): the scenario's explicit ones, then
// random traffic, terminal-area traffic and fixed transponders, each drawn
// from its own stream (sim/random_streams.hpp), then the identity columns.
#include "ssrbias/sim/simulate.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/sim/random_streams.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <stdexcept>
#include <unordered_set>

namespace ssrbias::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;

// (−π, π]
double WrapPi(double a) {
  a = WrapTwoPi(a);
  return a > kPi ? a - kTwoPi : a;
}

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// Random straight legs and turns. Near the edge of the area (or outside it) a
// turn points the aircraft back to the centre, so traffic stays in coverage
// for long scenarios (throughput runs) instead of flying away.
std::vector<Leg> RandomLegs(const RandomAircraft& ra, const AircraftSpec& spec, double duration_s,
                            std::mt19937_64& g) {
  std::vector<Leg> legs;
  const Vec2 centre(0.5 * (ra.x_min_m + ra.x_max_m), 0.5 * (ra.y_min_m + ra.y_max_m));
  const Vec2 half(0.5 * (ra.x_max_m - ra.x_min_m), 0.5 * (ra.y_max_m - ra.y_min_m));
  AircraftSpec probe = spec;
  double t = 0.0;
  Vec2 p = spec.start_m;
  double h = spec.heading_rad;
  while (t < duration_s) {
    const Vec2 rel = (p - centre).cwiseQuotient(half);
    const bool outside = rel.cwiseAbs().maxCoeff() > 0.8;
    // (1) straight leg: shorter when outside so the return turn comes soon.
    const double straight = outside ? Uniform(g, 20.0, 60.0) : Uniform(g, 60.0, 300.0);
    legs.push_back({straight, 0.0});
    t += straight;
    p += spec.speed_mps * straight * Vec2(std::sin(h), std::cos(h));
    // (2) turn: back to the centre if near the edge, else a random change.
    const Vec2 to_c = centre - p;
    const double rel_after = ((p - centre).cwiseQuotient(half)).cwiseAbs().maxCoeff();
    double angle = 0.0;
    if (rel_after > 0.7) {
      angle = WrapPi(std::atan2(to_c.x(), to_c.y()) - h) + Uniform(g, -0.3, 0.3);
    } else {
      angle = Uniform(g, -2.0, 2.0);
    }
    const double rate = Uniform(g, ra.turn_rate_min_rad_s, ra.turn_rate_max_rad_s);
    const double turn_s = std::abs(angle) / rate;
    if (turn_s > 1e-3) {
      const double omega = angle > 0 ? rate : -rate;
      legs.push_back({turn_s, omega});
      t += turn_s;
      probe.legs = legs;
      const KinematicState end = Trajectory(probe).At(spec.start_s + t);
      p = end.p;
      h = end.heading_rad;
    }
  }
  return legs;
}


// kStreamIdentity's `a` of the equipage draw (a Mode A/C-only aircraft):
// apart from the duplicate squawk's (0) and the swaps' (radar + 1).
constexpr std::uint64_t kModeAcStream = 1ULL << 32;

struct UsedIdentities {
  std::set<std::string> track, mode_s, mode_3a;
};

// Track number (the next free one from *next_track), Mode S address and
// Mode 3/A code of a generated aircraft (never an emergency code).
void DrawIdentity(std::mt19937_64& g, int* next_track, UsedIdentities* used, AircraftSpec* s) {
  while (used->track.count(std::to_string(*next_track)) != 0) ++*next_track;
  s->track_id = std::to_string((*next_track)++);
  char buf[16];
  for (int tries = 0;; ++tries) {
    const auto address = static_cast<unsigned>(1 + g() % 0xFFFFFEULL);
    std::snprintf(buf, sizeof buf, "%06X", address);
    if (used->mode_s.insert(buf).second || tries > 100) break;
  }
  s->mode_s = buf;
  for (int tries = 0;; ++tries) {
    const auto code = static_cast<unsigned>(g() % 4096ULL);
    std::snprintf(buf, sizeof buf, "%04o", code);
    const bool emergency = code == 07500 || code == 07600 || code == 07700;
    if ((!emergency && used->mode_3a.insert(buf).second) || tries > 100) break;
  }
  s->mode_3a = buf;
}

constexpr double kFtPerM = 1.0 / 0.3048;

double Heading(const Vec2& d) { return WrapTwoPi(std::atan2(d.x(), d.y())); }
Vec2 Unit(double heading) { return Vec2(std::sin(heading), std::cos(heading)); }

// Where the legs so far leave the aircraft (closed form, Trajectory).
KinematicState EndOf(const AircraftSpec& spec) {
  AircraftSpec probe = spec;
  double t = spec.start_s;
  for (const Leg& l : spec.legs) t += l.duration_s;
  probe.end_s = kNaN;
  return Trajectory(probe).At(t);
}

// A departure (TerminalArea): lift-off at 80 m/s, accelerating and climbing.
void Departure(const TerminalArea& ta, int i, std::mt19937_64& g, AircraftSpec* s) {
  const double a1 = Uniform(g, ta.accel_min_mps2, ta.accel_max_mps2);
  const double a2 = Uniform(g, ta.accel_min_mps2, ta.accel_max_mps2);
  const double straight = Uniform(g, 20.0, 60.0);
  const double turn = Uniform(g, 30.0, 150.0) * kDegToRad * (U01(g) < 0.5 ? -1.0 : 1.0);
  const double jitter = Uniform(g, 0.0, 0.3) * ta.interval_s;
  s->start_s = i * ta.interval_s + jitter;
  s->heading_rad = ta.runway_heading_rad;
  s->start_m = ta.runway_m + 1500.0 * Unit(ta.runway_heading_rad);  // lift-off point
  s->speed_mps = 80.0;
  s->flight_level = 5.0;
  const double w = std::copysign(ta.turn_rate_rad_s, turn);
  const double turn_s = std::abs(turn) / ta.turn_rate_rad_s;
  double v = 80.0;
  // (1) initial climb accelerating to 130 m/s, (2) straight, slow
  // acceleration, (3) standard-rate turn accelerating at half the rate, (4)
  // acceleration to 220 m/s, (5) climb on.
  s->legs.push_back({(130.0 - v) / a1, 0.0, a1, 10.0});
  v = 130.0;
  s->legs.push_back({straight, 0.0, 0.3, 10.0});
  v += 0.3 * straight;
  s->legs.push_back({turn_s, w, 0.5 * a2, 10.0});
  v += 0.5 * a2 * turn_s;
  if (v < 215.0) s->legs.push_back({(220.0 - v) / a2, 0.0, a2, 12.0});
  s->legs.push_back({300.0, 0.0, 0.0, 8.0});
}

// An arrival (TerminalArea): towards the final approach fix, a turn onto the
// final, decelerating to 70 m/s on a 3° descent; it ends at the threshold.
void Arrival(const TerminalArea& ta, int i, std::mt19937_64& g, AircraftSpec* s) {
  const double bearing = Uniform(g, 0.0, 2.0 * kPi);
  const double jitter = Uniform(g, 0.3, 0.6) * ta.interval_s;
  const double fl = std::round(Uniform(g, 90.0, 130.0));
  const double v0 = Uniform(g, 140.0, 170.0);
  const Vec2 faf = ta.runway_m - 20000.0 * Unit(ta.runway_heading_rad);  // final approach fix
  s->start_s = i * ta.interval_s + jitter - 300.0;  // some are inbound at the start
  s->start_m = ta.runway_m + ta.arrival_radius_m * Unit(bearing);
  s->heading_rad = Heading(faf - s->start_m);
  s->speed_mps = v0;
  s->flight_level = fl;
  // (1) straight at the FAF, decelerating to 110 m/s, descending; the turn
  // onto the final starts a turn radius (and a lead) short of it.
  const double to_faf = (faf - s->start_m).norm();
  const double change = std::abs(WrapTwoPi(ta.runway_heading_rad - s->heading_rad + kPi) - kPi);
  const double r = 110.0 / ta.turn_rate_rad_s;
  const double lead = std::min(r * std::tan(0.5 * std::min(change, 2.5)), 0.8 * to_faf);
  const double decel = -0.3;
  const double t_dec = (v0 - 110.0) / -decel;
  const double d_dec = v0 * t_dec + 0.5 * decel * t_dec * t_dec;
  const double d1 = std::max(to_faf - lead, 1000.0);
  const double descent = -(fl - 40.0) * 100.0 / kFtPerM / (d1 / 120.0 + change / ta.turn_rate_rad_s);
  if (d_dec < d1) {
    s->legs.push_back({t_dec, 0.0, decel, descent});
    s->legs.push_back({(d1 - d_dec) / 110.0, 0.0, 0.0, descent});
  } else {
    s->legs.push_back({d1 / v0, 0.0, 0.0, descent});
  }
  KinematicState st = EndOf(*s);
  // (2) standard-rate turn onto the runway heading.
  const double dh = WrapTwoPi(ta.runway_heading_rad - st.heading_rad + kPi) - kPi;
  if (std::abs(dh) > 1e-3)
    s->legs.push_back({std::abs(dh) / ta.turn_rate_rad_s, std::copysign(ta.turn_rate_rad_s, dh), 0.0, descent});
  st = EndOf(*s);
  // (3) final: decelerating to 70 m/s, 3° glide; then (4) at 70 m/s to the
  // threshold (along-track distance left), where it ends.
  const double v = st.speed_mps;
  const double a3 = -0.5;
  const double t3 = std::max(0.0, (v - 70.0) / -a3);
  const double glide = std::tan(3.0 * kDegToRad);
  if (t3 > 0.0) s->legs.push_back({t3, 0.0, a3, -glide * 0.5 * (v + 70.0)});
  st = EndOf(*s);
  const double left = (ta.runway_m - st.p).dot(Unit(ta.runway_heading_rad));
  double t_end = s->start_s;
  for (const Leg& l : s->legs) t_end += l.duration_s;
  if (left > 0.0) {
    s->legs.push_back({left / 70.0, 0.0, 0.0, -glide * 70.0});
    t_end += left / 70.0;
  }
  s->end_s = t_end;
}

// A holding aircraft (TerminalArea): racetrack at the hold fix, stacked
// 1000 ft apart, 1 min legs, 180° right turns at standard rate.
void Holding(const TerminalArea& ta, int i, double duration_s, std::mt19937_64& g, AircraftSpec* s) {
  s->start_s = 0.0;
  s->heading_rad = Uniform(g, 0.0, 2.0 * kPi);
  s->start_m = ta.hold_fix_m;
  s->speed_mps = Uniform(g, 100.0, 120.0);
  s->flight_level = 70.0 + 10.0 * i;
  const double turn_s = kPi / ta.turn_rate_rad_s;
  double t = 0.0;
  s->legs.push_back({Uniform(g, 1.0, 60.0), 0.0, 0.0, 0.0});
  t += s->legs.back().duration_s;
  while (t < duration_s + 120.0) {
    s->legs.push_back({turn_s, ta.turn_rate_rad_s, 0.0, 0.0});
    s->legs.push_back({60.0, 0.0, 0.0, 0.0});
    t += turn_s + 60.0;
  }
}

// The scenario's own aircraft, their addresses in upper case.
void ExplicitAircraft(const Scenario& sc, UsedIdentities* used, std::vector<SimAircraft>* out) {
  for (const AircraftSpec& spec : sc.aircraft) {
    SimAircraft a;
    a.spec = spec;
    a.spec.mode_s = Upper(a.spec.mode_s);
    used->track.insert(a.spec.track_id);
    used->mode_s.insert(a.spec.mode_s);
    used->mode_3a.insert(a.spec.mode_3a);
    out->push_back(std::move(a));
  }
}

// random_aircraft: identities, start, speed, level, delay and legs from the
// layout stream; the Mode A/C-only equipage from its own.
void RandomTraffic(const Scenario& sc, std::uint64_t seed, UsedIdentities* used, std::vector<SimAircraft>* out) {
  const RandomAircraft& ra = sc.random_aircraft;
  std::mt19937_64 g = Stream(ra.seed.value_or(seed), kStreamLayout);
  int next_track = ra.first_track_id;
  for (int i = 0; i < ra.count; ++i) {
    SimAircraft a;
    AircraftSpec& s = a.spec;
    DrawIdentity(g, &next_track, used, &s);
    if (ra.mode_ac_fraction > 0.0) {
      std::mt19937_64 gi = Stream(ra.seed.value_or(seed), kStreamIdentity, kModeAcStream, static_cast<std::uint64_t>(i));
      a.mode_ac_only = U01(gi) < ra.mode_ac_fraction;
    }
    s.start_m = Vec2(Uniform(g, ra.x_min_m, ra.x_max_m), Uniform(g, ra.y_min_m, ra.y_max_m));
    s.heading_rad = Uniform(g, 0.0, kTwoPi);
    s.speed_mps = Uniform(g, ra.speed_min_mps, ra.speed_max_mps);
    // Mode C resolution is 25 ft = 0.25 FL.
    s.flight_level = std::round(4.0 * Uniform(g, ra.flight_level_min, ra.flight_level_max)) / 4.0;
    s.transponder_bias_m =
        ra.transponder_sigma_m > 0.0
            ? ra.transponder_sigma_m * std::normal_distribution<double>(0.0, 1.0)(g)
            : 0.0;
    s.start_s = 0.0;
    if (ra.manoeuvres) s.legs = RandomLegs(ra, s, sc.duration_s, g);
    out->push_back(std::move(a));
  }
}

// Terminal-area traffic: departures, then arrivals, then holding aircraft.
void TerminalTraffic(const Scenario& sc, std::uint64_t seed, UsedIdentities* used, std::vector<SimAircraft>* out) {
  const TerminalArea& ta = sc.terminal_area;
  if (ta.count() == 0) return;
  std::mt19937_64 gt = Stream(ta.seed.value_or(seed), kStreamTerminal);
  int next_ta = ta.first_track_id;
  for (int kind = 0; kind < 3; ++kind) {
    const int n = kind == 0 ? ta.departures : kind == 1 ? ta.arrivals : ta.holding;
    for (int i = 0; i < n; ++i) {
      SimAircraft a;
      DrawIdentity(gt, &next_ta, used, &a.spec);
      if (kind == 0) Departure(ta, i, gt, &a.spec);
      else if (kind == 1) Arrival(ta, i, gt, &a.spec);
      else Holding(ta, i, sc.duration_s, gt, &a.spec);
      out->push_back(std::move(a));
    }
  }
}

// Fixed transponders: stationary, at the ground (no Mode C).
void FixedTransponderAircraft(const Scenario& sc, std::vector<SimAircraft>* out) {
  for (const SimFixedTransponder& f : sc.fixed_transponders) {
    SimAircraft a;
    a.spec.mode_s = Upper(f.mode_s);
    a.spec.mode_3a = f.mode_3a;
    a.spec.flight_level = kNaN;
    a.spec.start_m = f.position_m;
    a.spec.speed_mps = 0.0;
    a.spec.transponder_bias_m = f.delay_m;
    out->push_back(std::move(a));
  }
}

// The columns the scenario writes (scenario.columns; a Mode A/C-only aircraft
// has no address and no track), and each aircraft's identity, unique.
void ApplyColumns(const Columns& columns, std::vector<SimAircraft>* aircraft) {
  std::unordered_set<std::string> identities;
  for (SimAircraft& a : *aircraft) {
    if (!columns.track_id) a.spec.track_id.clear();
    if (!columns.mode_s) a.spec.mode_s.clear();
    if (!columns.mode_3a) a.spec.mode_3a.clear();
    if (a.mode_ac_only) {  // a Mode A/C transponder, plots not associated with a track
      a.spec.mode_s.clear();
      a.spec.track_id.clear();
    }
    if (!columns.flight_level) a.spec.flight_level = kNaN;
    a.identity = FormatIdentity(a.spec.track_id, a.spec.mode_s, a.spec.mode_3a);
    if (a.identity.empty())
      throw std::invalid_argument("aircraft without identity: the enabled columns are all empty");
    if (!identities.insert(a.identity).second)
      throw std::invalid_argument("aircraft identity " + a.identity +
                                  " is not unique: two aircraft would be paired as one");
  }
}

}  // namespace

std::string FormatIdentity(std::string_view track_id, std::string_view mode_s,
                           std::string_view mode_3a) {
  if (!track_id.empty()) return "track:" + std::string(track_id);
  if (!mode_s.empty()) {
    std::string id = "mode_s:";
    for (char c : mode_s) id.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    return id;
  }
  if (!mode_3a.empty()) return "mode_3a:" + std::string(mode_3a);
  return {};
}

std::vector<SimAircraft> ResolveAircraft(const Scenario& sc, std::uint64_t seed) {
  std::vector<SimAircraft> out;
  out.reserve(sc.aircraft.size() + static_cast<std::size_t>(sc.random_aircraft.count));
  UsedIdentities used;
  ExplicitAircraft(sc, &used, &out);
  RandomTraffic(sc, seed, &used, &out);
  TerminalTraffic(sc, seed, &used, &out);
  FixedTransponderAircraft(sc, &out);
  ApplyColumns(sc.columns, &out);
  return out;
}

}  // namespace ssrbias::sim
