// Scenario → plots, tracks and truth (paper eqs 1–2 on the flat projection,
// eqs 9–11). See simulate.hpp for the model and the determinism contract.
#include "ssrbias/sim/simulate.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/random_streams.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <algorithm>
#include <array>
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


// lo + (hi − lo)·u for a u already drawn.
double Uniform1(double u, double lo, double hi) { return lo + (hi - lo) * u; }

// (−π, π]
double WrapPi(double a) {
  a = WrapTwoPi(a);
  return a > kPi ? a - kTwoPi : a;
}

// Flat projection inverse (paper eqs 9–11, ATC azimuth): R = |d|, θ = atan2(dx, dy).
void RangeAzimuth(const Vec2& p, const RadarSite& site, double* range_m, double* azimuth_rad) {
  const double dx = p.x() - site.x_m;
  const double dy = p.y() - site.y_m;
  *range_m = std::sqrt(dx * dx + dy * dy);  // no overflow at these scales; hypot is 3× slower
  double az = std::atan2(dx, dy);           // (−π, π]
  if (az < 0.0) az += kTwoPi;
  *azimuth_rad = az >= kTwoPi ? 0.0 : az;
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

// The fault injection of one plot (FaultOptions): always the same draws per
// plot, whatever happens, so that a rate changes which plots are faulty and
// nothing else. Modifies *plot (mis-association, garbled range) or appends
// an extra plot (reflection, split).
// The identity columns of each aircraft's plots, as a plot carries them.
struct PlotColumns {
  std::vector<std::uint32_t> mode_s;
  std::vector<std::uint16_t> mode_3a;
  std::vector<IdentityKind> kind;
  void Set(AircraftIndex a, Plot* p) const {
    const auto i = static_cast<std::size_t>(a);
    p->aircraft = a;
    p->mode_s = mode_s[i];
    p->mode_3a = mode_3a[i];
    p->identity_kind = kind[i];
  }
};

void InjectFaults(const FaultOptions& f, const RadarSite& site, double scan_period_s, AircraftIndex n_traffic,
                  const PlotColumns& columns, std::mt19937_64* g, Plot* plot, PlotTruth* truth,
                  std::vector<Plot>* raw, std::vector<PlotTruth>* raw_truth,
                  std::array<std::int64_t, kPlotFaultKinds>* count) {
  double u[12];
  for (double& x : u) x = U01(*g);
  auto sign = [](double x) { return x < 0.5 ? -1.0 : 1.0; };
  const bool traffic = plot->aircraft < n_traffic;
  auto extra = [&](double dt, double dr, double daz, PlotFault kind) {
    Plot p = *plot;
    p.time_s += dt;
    p.range_m += dr;
    p.azimuth_rad = WrapTwoPi(p.azimuth_rad + daz);
    if (!(p.range_m > 0.0) || p.range_m > site.max_range_m) return;
    PlotTruth t = *truth;
    t.fault = kind;
    raw->push_back(p);
    raw_truth->push_back(t);
    ++(*count)[static_cast<int>(kind)];
  };
  if (traffic && u[0] < f.reflection_rate) {
    const double daz = sign(u[1]) * Uniform1(u[2], f.reflection_azimuth_min_deg, f.reflection_azimuth_max_deg) * kDegToRad;
    // The antenna (clockwise) meets the false azimuth daz/2π of a turn later.
    extra(daz / kTwoPi * scan_period_s, Uniform1(u[3], -f.reflection_range_m, f.reflection_range_m), daz,
          PlotFault::kReflection);
  }
  if (traffic && u[4] < f.split_rate) {
    extra(0.05 * u[5], sign(u[6]) * Uniform1(u[7], f.split_range_min_m, f.split_range_max_m),
          sign(u[8]) * f.split_azimuth_max_deg * kDegToRad * u[9], PlotFault::kSplit);
  }
  if (traffic && u[10] < f.range_garble_rate) {
    const double r = u[11] < 0.5 ? -1.0 : 1.0;
    const double mag = Uniform1(2.0 * std::abs(u[11] - 0.5), f.range_garble_min_m, f.range_garble_max_m);
    const double rm = plot->range_m + r * mag;
    if (rm > 0.0 && rm <= site.max_range_m) {
      plot->range_m = rm;
      truth->fault = PlotFault::kRangeGarble;
      ++(*count)[static_cast<int>(PlotFault::kRangeGarble)];
    }
  }
  // Drawn apart: the other identity is a second draw only when needed.
  const double um = U01(*g), uw = U01(*g);
  if (traffic && n_traffic > 1 && um < f.misassociation_rate && truth->fault == PlotFault::kNone) {
    auto other = static_cast<AircraftIndex>(uw * (n_traffic - 1));
    if (other >= plot->aircraft) ++other;
    columns.Set(std::min<AircraftIndex>(other, n_traffic - 1), plot);  // all its columns
    truth->fault = PlotFault::kMisassociation;
    ++(*count)[static_cast<int>(PlotFault::kMisassociation)];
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
  for (const AircraftSpec& spec : sc.aircraft) {
    SimAircraft a;
    a.spec = spec;
    a.spec.mode_s = Upper(a.spec.mode_s);
    used.track.insert(a.spec.track_id);
    used.mode_s.insert(a.spec.mode_s);
    used.mode_3a.insert(a.spec.mode_3a);
    out.push_back(std::move(a));
  }

  const RandomAircraft& ra = sc.random_aircraft;
  std::mt19937_64 g = Stream(ra.seed.value_or(seed), kStreamLayout);
  int next_track = ra.first_track_id;
  for (int i = 0; i < ra.count; ++i) {
    SimAircraft a;
    AircraftSpec& s = a.spec;
    DrawIdentity(g, &next_track, &used, &s);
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
    out.push_back(std::move(a));
  }
  // Terminal-area traffic, after the random aircraft.
  const TerminalArea& ta = sc.terminal_area;
  if (ta.count() > 0) {
    std::mt19937_64 gt = Stream(ta.seed.value_or(seed), kStreamTerminal);
    int next_ta = ta.first_track_id;
    for (int kind = 0; kind < 3; ++kind) {
      const int n = kind == 0 ? ta.departures : kind == 1 ? ta.arrivals : ta.holding;
      for (int i = 0; i < n; ++i) {
        SimAircraft a;
        DrawIdentity(gt, &next_ta, &used, &a.spec);
        if (kind == 0) Departure(ta, i, gt, &a.spec);
        else if (kind == 1) Arrival(ta, i, gt, &a.spec);
        else Holding(ta, i, sc.duration_s, gt, &a.spec);
        out.push_back(std::move(a));
      }
    }
  }
  // Fixed transponders: stationary, at the ground (no Mode C), after the rest.
  for (const SimFixedTransponder& f : sc.fixed_transponders) {
    SimAircraft a;
    a.spec.mode_s = Upper(f.mode_s);
    a.spec.mode_3a = f.mode_3a;
    a.spec.flight_level = kNaN;
    a.spec.start_m = f.position_m;
    a.spec.speed_mps = 0.0;
    a.spec.transponder_bias_m = f.delay_m;
    out.push_back(std::move(a));
  }

  std::unordered_set<std::string> identities;
  for (SimAircraft& a : out) {
    if (!sc.columns.track_id) a.spec.track_id.clear();
    if (!sc.columns.mode_s) a.spec.mode_s.clear();
    if (!sc.columns.mode_3a) a.spec.mode_3a.clear();
    if (a.mode_ac_only) {  // a Mode A/C transponder, plots not associated with a track
      a.spec.mode_s.clear();
      a.spec.track_id.clear();
    }
    if (!sc.columns.flight_level) a.spec.flight_level = kNaN;
    a.identity = FormatIdentity(a.spec.track_id, a.spec.mode_s, a.spec.mode_3a);
    if (a.identity.empty())
      throw std::invalid_argument("aircraft without identity: the enabled columns are all empty");
    if (!identities.insert(a.identity).second)
      throw std::invalid_argument("aircraft identity " + a.identity +
                                  " is not unique: two aircraft would be paired as one");
  }
  return out;
}

SimOutput Simulate(const Scenario& sc, std::uint64_t seed) {
  std::string error;
  if (!sc.Validate(&error)) throw std::invalid_argument("invalid scenario: " + error);

  SimOutput out;
  out.seed = seed;
  out.aircraft = ResolveAircraft(sc, seed);
  const auto n_aircraft = static_cast<AircraftIndex>(out.aircraft.size());
  const auto n_radars = static_cast<RadarIndex>(sc.radars.size());

  out.options.estimation = sc.estimation;
  out.options.transponder = sc.transponder;
  out.options.network.radars.reserve(sc.radars.size());
  for (const SimRadar& r : sc.radars) {
    out.options.network.radars.push_back(r.site);
    out.radar_biases.push_back(r.bias);
    out.radar_bias_rates.push_back(r.bias_rate);
    out.radar_time_biases_s.push_back(r.time_bias_s);
    out.radar_bias_steps.push_back(r.bias_steps);
  }
  const std::size_t first_ft = out.aircraft.size() - sc.fixed_transponders.size();
  for (std::size_t f = 0; f < sc.fixed_transponders.size(); ++f) {
    const SimFixedTransponder& s = sc.fixed_transponders[f];
    FixedTransponderSite site;
    site.id = s.id;
    site.identity = out.aircraft[first_ft + f].identity;
    site.x_m = s.position_m.x();
    site.y_m = s.position_m.y();
    site.delay_m = s.configured_delay_m.value_or(s.delay_m);
    site.sigma_delay_m = s.sigma_delay_m;
    out.options.network.fixed_transponders.push_back(site);
  }
  out.aircraft_ids.reserve(out.aircraft.size());
  out.transponder_bias_m.reserve(out.aircraft.size());
  std::vector<Trajectory> paths;
  paths.reserve(out.aircraft.size());
  for (const SimAircraft& a : out.aircraft) {
    out.aircraft_ids.push_back(a.identity);
    out.transponder_bias_m.push_back(a.spec.transponder_bias_m);
    paths.emplace_back(a.spec);
  }

  // ---- Plots: per radar, per aircraft, per antenna revolution.
  double expected = 0.0;
  for (const SimRadar& r : sc.radars) expected += sc.duration_s / r.site.scan_period_s;
  std::vector<Plot> raw;
  std::vector<PlotTruth> raw_truth;
  raw.reserve(static_cast<std::size_t>(expected * n_aircraft * 0.6) + 16);
  raw_truth.reserve(raw.capacity());

  const FaultOptions& faults = sc.faults;
  // Mis-associations take the identity of another traffic aircraft (never a
  // fixed transponder's: the service knows those).
  const auto n_traffic = static_cast<AircraftIndex>(out.aircraft.size() - sc.fixed_transponders.size());
  // The identity columns of each aircraft, and the identity faults that are
  // the aircraft's own (a duplicate squawk lasts the whole run).
  PlotColumns columns;
  std::vector<AircraftIndex> track_aircraft;  // traffic identified by a track number
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
    const AircraftSpec& s = out.aircraft[static_cast<std::size_t>(ai)].spec;
    std::uint16_t code = kNoMode3A;
    if (s.mode_3a.size() == 4) code = static_cast<std::uint16_t>(std::stoul(s.mode_3a, nullptr, 8));
    columns.mode_s.push_back(ParseModeS(s.mode_s));
    columns.mode_3a.push_back(code);
    columns.kind.push_back(!s.track_id.empty() ? IdentityKind::kTrack
                           : !s.mode_s.empty() ? IdentityKind::kModeS
                                               : IdentityKind::kMode3A);
    if (ai < n_traffic && columns.kind.back() == IdentityKind::kTrack) track_aircraft.push_back(ai);
  }
  std::vector<AircraftIndex> squawks_as(out.aircraft.size(), kNoAircraft);  // duplicate squawk: whose code
  if (faults.duplicate_squawk_rate > 0.0) {
    std::vector<AircraftIndex> candidates;
    for (AircraftIndex ai = 0; ai < n_traffic; ++ai) {
      std::mt19937_64 gq = Stream(seed, kStreamIdentity, 0, static_cast<std::uint64_t>(ai));
      const double u = U01(gq), w = U01(gq);
      if (!(u < faults.duplicate_squawk_rate) || columns.mode_3a[ai] == kNoMode3A) continue;
      // A Mode A/C-only aircraft takes another Mode A/C-only one's code (then
      // its plots carry that identity); an aircraft with an address any code.
      const bool code_only = columns.kind[ai] == IdentityKind::kMode3A;
      candidates.clear();
      for (AircraftIndex b = 0; b < n_traffic; ++b) {
        if (b != ai && columns.mode_3a[b] != kNoMode3A && (!code_only || columns.kind[b] == IdentityKind::kMode3A))
          candidates.push_back(b);
      }
      if (candidates.empty()) continue;
      squawks_as[ai] = candidates[std::min(candidates.size() - 1, static_cast<std::size_t>(w * candidates.size()))];
    }
  }
  for (RadarIndex ri = 0; ri < n_radars; ++ri) {
    const SimRadar& radar = sc.radars[ri];
    const RadarSite& site = radar.site;
    const double P = site.scan_period_s;
    // Antenna azimuth α(t) = 2π(φ + t/P): north at t_k = (k − φ)·P.
    const double phi = AntennaPhase(radar.antenna_phase, seed, static_cast<std::uint64_t>(ri));
    const double sigma_r = radar.noise_sigma_range_m.value_or(site.sigma_range_m);
    const double sigma_t = radar.noise_sigma_azimuth_rad.value_or(site.sigma_azimuth_rad);
    const RadarBias& b = radar.bias;

    for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
      const Trajectory& path = paths[ai];
      const AircraftSpec& spec = out.aircraft[ai].spec;
      const double lo = std::max(0.0, path.start_s());
      double hi = std::isnan(path.end_s()) ? sc.duration_s : std::min(sc.duration_s, path.end_s());
      // Past this time it never comes back into coverage: skip those scans
      // (long --plots-only runs of traffic that flies away).
      const double leaves = path.LeavesRangeAt(Vec2(site.x_m, site.y_m), site.max_range_m);
      hi = std::min(hi, std::max(leaves, lo) + P);
      if (!(hi > lo)) continue;
      std::mt19937_64 g = Stream(seed, kStreamPlots, static_cast<std::uint64_t>(ri),
                                 static_cast<std::uint64_t>(ai));
      std::mt19937_64 gf = Stream(seed, kStreamFaults, static_cast<std::uint64_t>(ri),
                                  static_cast<std::uint64_t>(ai));
      std::mt19937_64 gs = Stream(seed, kStreamIdentity, static_cast<std::uint64_t>(ri) + 1,
                                  static_cast<std::uint64_t>(ai));
      std::normal_distribution<double> normal(0.0, 1.0);
      const auto k_lo = static_cast<std::int64_t>(std::floor(lo / P + phi));
      const auto k_hi = static_cast<std::int64_t>(std::ceil(hi / P + phi));
      for (std::int64_t k = k_lo; k <= k_hi; ++k) {
        // Draws first, whatever happens to this scan: the noise of scan k
        // does not depend on coverage, outages or detection of other scans.
        const double u = radar.detection_probability < 1.0 ? U01(g) : 0.0;
        const double z_r = normal(g);
        const double z_t = normal(g);

        const double tn = (static_cast<double>(k) - phi) * P;
        double R = 0.0, theta = 0.0;
        KinematicState st = path.At(tn);
        RangeAzimuth(st.p, site, &R, &theta);
        // Time at which the antenna points at the aircraft: t = t_k + θ(t)/(2π)·P,
        // two fixed-point steps (the aircraft's azimuth rate ≪ the antenna's).
        double t = tn + theta / kTwoPi * P;
        bool next_scan = false;
        for (int it = 0; it < 2; ++it) {
          st = path.At(t);
          double R2 = 0.0, theta2 = 0.0;
          RangeAzimuth(st.p, site, &R2, &theta2);
          if (std::abs(theta2 - theta) >= kPi) {
            // Crossed north while the antenna closed in: clockwise, the antenna
            // meets it just after north, i.e. on the next scan; counter-
            // clockwise, it met it just after t_k (t already ≈ t_k).
            next_scan = theta2 < theta;
            break;
          }
          t = tn + theta2 / kTwoPi * P;
          theta = theta2;
        }
        if (next_scan) continue;
        st = path.At(t);
        RangeAzimuth(st.p, site, &R, &theta);

        if (!(t >= lo && t < hi)) continue;
        bool in_outage = false;
        for (const Interval& o : radar.outages) in_outage = in_outage || (t >= o.start_s && t < o.end_s);
        if (in_outage) continue;
        if (R < radar.min_range_m || R > site.max_range_m) continue;
        if (u >= radar.detection_probability) continue;

        // Paper eqs (1)–(2).
        const double n_r = sigma_r * z_r;
        const double n_t = sigma_t * z_t;
        Vec3 bv = b.vec() + radar.bias_rate.vec() * t;  // drift (ramp tests)
        for (const SimRadar::BiasStep& s : radar.bias_steps)
          if (t >= s.time_s) bv += s.delta.vec();  // steps (jump tests)
        const RadarBias bt = RadarBias::FromVec(bv);
        const double Rm = (1.0 + bt.range_gain) * R + bt.range_bias_m + spec.transponder_bias_m + n_r;
        const double theta_m = WrapTwoPi(theta + bt.azimuth_bias_rad + n_t);
        if (!(Rm > 0.0) || Rm > site.max_range_m) continue;  // instrumented range

        Plot plot;
        plot.time_s = sc.start_time_s + t + radar.time_bias_s;  // stamped t + Δt
        plot.radar = ri;
        plot.range_m = Rm;
        plot.azimuth_rad = theta_m;
        columns.Set(ai, &plot);
        plot.flight_level = st.flight_level;  // spec's, or as it climbs
        PlotTruth truth{st.p, st.v, R, theta, n_r, n_t};
        const AircraftIndex squawk = squawks_as[static_cast<std::size_t>(ai)];
        if (squawk != kNoAircraft) {  // its transponder replies with that code
          plot.mode_3a = columns.mode_3a[static_cast<std::size_t>(squawk)];
          if (plot.identity_kind == IdentityKind::kMode3A) plot.aircraft = squawk;
        }
        if (faults.any()) {
          InjectFaults(faults, site, P, n_traffic, columns, &gf, &plot, &truth, &raw, &raw_truth, &out.faults);
          if (truth.fault == PlotFault::kNone && plot.aircraft != ai) {
            truth.fault = PlotFault::kDuplicateSquawk;
            ++out.faults[static_cast<int>(PlotFault::kDuplicateSquawk)];
          }
          // A tracker swap: another aircraft's track number on this plot.
          const double us = faults.identity_swap_rate > 0.0 ? U01(gs) : 1.0;
          const double uw = faults.identity_swap_rate > 0.0 ? U01(gs) : 0.0;
          if (us < faults.identity_swap_rate && truth.fault == PlotFault::kNone &&
              plot.identity_kind == IdentityKind::kTrack && track_aircraft.size() > 1) {
            auto k = std::min(track_aircraft.size() - 1, static_cast<std::size_t>(uw * (track_aircraft.size() - 1)));
            if (track_aircraft[k] >= ai) ++k;  // track_aircraft is sorted and holds ai
            plot.aircraft = track_aircraft[std::min(k, track_aircraft.size() - 1)];
            truth.fault = PlotFault::kIdentitySwap;
            ++out.faults[static_cast<int>(PlotFault::kIdentitySwap)];
          }
        }
        raw.push_back(plot);
        raw_truth.push_back(truth);
      }
    }
  }

  // Sort by (time, radar, aircraft): deterministic, per-radar times non-decreasing.
  struct Key {
    double t;
    RadarIndex r;
    AircraftIndex a;
    std::uint32_t i;
  };
  std::vector<Key> keys(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i)
    keys[i] = Key{raw[i].time_s, raw[i].radar, raw[i].aircraft, static_cast<std::uint32_t>(i)};
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
    if (x.t != y.t) return x.t < y.t;
    if (x.r != y.r) return x.r < y.r;
    return x.a < y.a;
  });
  out.plots.resize(raw.size());
  out.plot_truth.resize(raw.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    out.plots[i] = raw[keys[i].i];
    out.plots[i].seq = i;
    out.plot_truth[i] = raw_truth[keys[i].i];
    ++out.aircraft[out.plots[i].aircraft].plots;
  }

  // ---- Track feed: time-major, so already sorted by (time, aircraft).
  if (sc.generate_tracks) {
    std::vector<std::mt19937_64> gens;
    gens.reserve(out.aircraft.size());
    for (AircraftIndex ai = 0; ai < n_aircraft; ++ai)
      gens.push_back(Stream(seed, kStreamTracks, static_cast<std::uint64_t>(ai)));
    std::normal_distribution<double> normal(0.0, 1.0);
    // Velocity error e_k = ρ·e_{k−1} + √(1−ρ²)·σ_v·w_k, ρ = exp(−Δt/τ):
    // stationary N(0, σ_v²) per axis; white when τ = 0.
    const double tau = sc.track_velocity_correlation_s;
    const double rho = tau > 0.0 ? std::exp(-sc.track_period_s / tau) : 0.0;
    const double innov = std::sqrt(1.0 - rho * rho);
    std::vector<Vec2> err(out.aircraft.size(), Vec2::Zero());
    std::vector<char> started(out.aircraft.size(), 0);
    const auto steps = static_cast<std::int64_t>(std::ceil(sc.duration_s / sc.track_period_s));
    out.tracks.reserve(static_cast<std::size_t>(steps) * out.aircraft.size() / 2 + 16);
    out.track_positions.reserve(out.tracks.capacity());
    for (std::int64_t j = 0; j < steps; ++j) {
      const double t = static_cast<double>(j) * sc.track_period_s;
      if (t >= sc.duration_s) break;
      for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
        if (!paths[ai].Exists(t)) continue;
        std::mt19937_64& g = gens[ai];
        normal.reset();
        const std::array<double, 4> z{normal(g), normal(g), normal(g), normal(g)};
        const Vec2 w(z[0], z[1]);
        err[ai] = started[ai] ? Vec2(rho * err[ai] + innov * w) : w;
        started[ai] = 1;
        const KinematicState st = paths[ai].At(t);
        bool covered = false;
        for (const SimRadar& r : sc.radars) {
          const double dx = st.p.x() - r.site.x_m;
          const double dy = st.p.y() - r.site.y_m;
          covered = covered || dx * dx + dy * dy <= r.site.max_range_m * r.site.max_range_m;
        }
        if (!covered) continue;
        TrackState ts;
        ts.time_s = sc.start_time_s + t;
        ts.aircraft = ai;
        ts.vx_mps = st.v.x() + sc.track_velocity_sigma_mps * err[ai].x();
        ts.vy_mps = st.v.y() + sc.track_velocity_sigma_mps * err[ai].y();
        out.tracks.push_back(ts);
        out.track_positions.push_back(st.p + sc.track_position_sigma_m * Vec2(z[2], z[3]));
      }
    }
  }
  return out;
}

RadarBias TrueRadarBias(const SimOutput& out, const Scenario& scenario, RadarIndex r, TimeS t) {
  const Vec3 rate = r < static_cast<RadarIndex>(out.radar_bias_rates.size()) ? out.radar_bias_rates[r].vec() : Vec3::Zero();
  Vec3 b = out.radar_biases[r].vec() + rate * (t - scenario.start_time_s);
  if (r < static_cast<RadarIndex>(out.radar_bias_steps.size()))
    for (const SimRadar::BiasStep& s : out.radar_bias_steps[r])
      if (t - scenario.start_time_s >= s.time_s) b += s.delta.vec();
  return RadarBias::FromVec(b);
}

}  // namespace ssrbias::sim
