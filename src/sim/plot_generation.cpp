// Plot and track generation shared by the flat and WGS-84 simulators; see
// plot_generation.hpp.
#include "plot_generation.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/sim/adsb_sim.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace ssrbias::sim::generation {
namespace {

// lo + (hi − lo)·u for a u already drawn.
double Uniform1(double u, double lo, double hi) { return lo + (hi - lo) * u; }

// The radar's true biases at scenario time t: drift (ramp tests) and steps
// (jump tests) on the bias at time 0.
RadarBias BiasAt(const SimRadar& radar, double t) {
  Vec3 bv = radar.bias.vec() + radar.bias_rate.vec() * t;
  for (const SimRadar::BiasStep& s : radar.bias_steps)
    if (t >= s.time_s) bv += s.delta.vec();
  return RadarBias::FromVec(bv);
}

}  // namespace

void StartOutput(const Scenario& sc, std::uint64_t seed, std::vector<SimAircraft> aircraft, SimOutput* out,
                 std::vector<Trajectory>* paths) {
  out->seed = seed;
  out->aircraft = std::move(aircraft);
  out->options.estimation = sc.estimation;
  out->options.transponder = sc.transponder;
  out->options.network.radars.reserve(sc.radars.size());
  for (const SimRadar& r : sc.radars) {
    out->options.network.radars.push_back(r.site);
    out->radar_biases.push_back(r.bias);
    out->radar_bias_rates.push_back(r.bias_rate);
    out->radar_time_biases_s.push_back(r.time_bias_s);
    out->radar_bias_steps.push_back(r.bias_steps);
  }
  const std::size_t first_ft = out->aircraft.size() - sc.fixed_transponders.size();
  for (std::size_t f = 0; f < sc.fixed_transponders.size(); ++f) {
    const SimFixedTransponder& s = sc.fixed_transponders[f];
    FixedTransponderSite site;
    site.id = s.id;
    site.identity = out->aircraft[first_ft + f].identity;
    site.x_m = s.position_m.x();
    site.y_m = s.position_m.y();
    site.delay_m = s.configured_delay_m.value_or(s.delay_m);
    site.sigma_delay_m = s.sigma_delay_m;
    out->options.network.fixed_transponders.push_back(site);
  }
  out->aircraft_ids.reserve(out->aircraft.size());
  out->transponder_bias_m.reserve(out->aircraft.size());
  paths->reserve(out->aircraft.size());
  for (const SimAircraft& a : out->aircraft) {
    out->aircraft_ids.push_back(a.identity);
    out->transponder_bias_m.push_back(a.spec.transponder_bias_m);
    paths->emplace_back(a.spec);
  }
}

RadarScan MakeRadarScan(const SimRadar& radar, RadarIndex ri, std::uint64_t seed) {
  RadarScan rs;
  rs.radar = &radar;
  rs.index = ri;
  rs.period_s = radar.site.scan_period_s;
  rs.phase = AntennaPhase(radar.antenna_phase, seed, static_cast<std::uint64_t>(ri));
  rs.sigma_range_m = radar.noise_sigma_range_m.value_or(radar.site.sigma_range_m);
  rs.sigma_azimuth_rad = radar.noise_sigma_azimuth_rad.value_or(radar.site.sigma_azimuth_rad);
  return rs;
}

bool ScanWindow(const Trajectory& path, double duration_s, const Vec2& site, double reach_m, double period_s,
                double* lo, double* hi) {
  *lo = std::max(0.0, path.start_s());
  *hi = std::isnan(path.end_s()) ? duration_s : std::min(duration_s, path.end_s());
  const double leaves = path.LeavesRangeAt(site, reach_m);
  *hi = std::min(*hi, std::max(leaves, *lo) + period_s);
  return *hi > *lo;
}

bool InOutage(const SimRadar& radar, double t) {
  bool in_outage = false;
  for (const Interval& o : radar.outages) in_outage = in_outage || (t >= o.start_s && t < o.end_s);
  return in_outage;
}

// ---- PlotFactory

PlotFactory::PlotFactory(const Scenario& sc, std::uint64_t seed, SimOutput* out)
    : sc_(sc), out_(out), seed_(seed) {
  const auto n_aircraft = static_cast<AircraftIndex>(out->aircraft.size());
  double expected = 0.0;
  for (const SimRadar& r : sc.radars) expected += sc.duration_s / r.site.scan_period_s;
  raw_.reserve(static_cast<std::size_t>(expected * n_aircraft * 0.6) + 16);
  raw_truth_.reserve(raw_.capacity());
  // Mis-associations take the identity of another traffic aircraft (never a
  // fixed transponder's: the service knows those).
  n_traffic_ = static_cast<AircraftIndex>(out->aircraft.size() - sc.fixed_transponders.size());
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
    const AircraftSpec& s = out->aircraft[static_cast<std::size_t>(ai)].spec;
    std::uint16_t code = kNoMode3A;
    if (s.mode_3a.size() == 4) code = static_cast<std::uint16_t>(std::stoul(s.mode_3a, nullptr, 8));
    mode_s_.push_back(ParseModeS(s.mode_s));
    mode_3a_.push_back(code);
    kind_.push_back(!s.track_id.empty()  ? IdentityKind::kTrack
                    : !s.mode_s.empty() ? IdentityKind::kModeS
                                        : IdentityKind::kMode3A);
    if (ai < n_traffic_ && kind_.back() == IdentityKind::kTrack) track_aircraft_.push_back(ai);
  }
  squawks_as_.assign(out->aircraft.size(), kNoAircraft);
  if (!(sc.faults.duplicate_squawk_rate > 0.0)) return;
  std::vector<AircraftIndex> candidates;
  for (AircraftIndex ai = 0; ai < n_traffic_; ++ai) {
    std::mt19937_64 gq = Stream(seed, kStreamIdentity, 0, static_cast<std::uint64_t>(ai));
    const double u = U01(gq), w = U01(gq);
    if (!(u < sc.faults.duplicate_squawk_rate) || mode_3a_[ai] == kNoMode3A) continue;
    // A Mode A/C-only aircraft takes another Mode A/C-only one's code (then
    // its plots carry that identity); an aircraft with an address any code.
    const bool code_only = kind_[ai] == IdentityKind::kMode3A;
    candidates.clear();
    for (AircraftIndex b = 0; b < n_traffic_; ++b) {
      if (b != ai && mode_3a_[b] != kNoMode3A && (!code_only || kind_[b] == IdentityKind::kMode3A))
        candidates.push_back(b);
    }
    if (candidates.empty()) continue;
    squawks_as_[ai] = candidates[std::min(candidates.size() - 1, static_cast<std::size_t>(w * candidates.size()))];
  }
}

PlotFactory::Streams PlotFactory::StreamsFor(RadarIndex ri, AircraftIndex ai) const {
  return {Stream(seed_, kStreamFaults, static_cast<std::uint64_t>(ri), static_cast<std::uint64_t>(ai)),
          Stream(seed_, kStreamIdentity, static_cast<std::uint64_t>(ri) + 1, static_cast<std::uint64_t>(ai))};
}

void PlotFactory::SetColumns(AircraftIndex a, Plot* p) const {
  const auto i = static_cast<std::size_t>(a);
  p->aircraft = a;
  p->mode_s = mode_s_[i];
  p->mode_3a = mode_3a_[i];
  p->identity_kind = kind_[i];
}

void PlotFactory::Emit(const RadarScan& rs, const Detection& d, const ScanDraws& draws, Streams* streams) {
  const SimRadar& radar = *rs.radar;
  const RadarSite& site = radar.site;
  const double t = d.time_s;
  // Paper eqs (1)–(2).
  const double n_r = rs.sigma_range_m * draws.z_range;
  const double n_t = rs.sigma_azimuth_rad * draws.z_azimuth;
  const RadarBias bt = BiasAt(radar, t);
  const double transponder_bias_m = out_->aircraft[static_cast<std::size_t>(d.aircraft)].spec.transponder_bias_m;
  const double Rm = (1.0 + bt.range_gain) * d.range_m + bt.range_bias_m + transponder_bias_m + n_r;
  const double theta_m = WrapTwoPi(d.azimuth_rad + bt.azimuth_bias_rad + n_t);
  if (!(Rm > 0.0) || Rm > site.max_range_m) return;  // instrumented range

  Plot plot;
  plot.time_s = sc_.start_time_s + t + radar.time_bias_s;  // stamped t + Δt
  plot.radar = rs.index;
  plot.range_m = Rm;
  plot.azimuth_rad = theta_m;
  SetColumns(d.aircraft, &plot);
  plot.flight_level = d.flight_level;
  PlotTruth truth{d.p, d.v, d.range_m, d.azimuth_rad, n_r, n_t};
  const AircraftIndex squawk = squawks_as_[static_cast<std::size_t>(d.aircraft)];
  if (squawk != kNoAircraft) {  // its transponder replies with that code
    plot.mode_3a = mode_3a_[static_cast<std::size_t>(squawk)];
    if (plot.identity_kind == IdentityKind::kMode3A) plot.aircraft = squawk;
  }
  if (sc_.faults.any()) {
    InjectFaults(rs, streams, &plot, &truth);
    if (truth.fault == PlotFault::kNone && plot.aircraft != d.aircraft) {
      truth.fault = PlotFault::kDuplicateSquawk;
      Count(PlotFault::kDuplicateSquawk);
    }
    SwapIdentity(d.aircraft, streams, &plot, &truth);
  }
  raw_.push_back(plot);
  raw_truth_.push_back(truth);
}

// A tracker swap: another aircraft's track number on this plot.
void PlotFactory::SwapIdentity(AircraftIndex ai, Streams* streams, Plot* plot, PlotTruth* truth) {
  const FaultOptions& f = sc_.faults;
  const double us = f.identity_swap_rate > 0.0 ? U01(streams->swaps) : 1.0;
  const double uw = f.identity_swap_rate > 0.0 ? U01(streams->swaps) : 0.0;
  if (us < f.identity_swap_rate && truth->fault == PlotFault::kNone && plot->identity_kind == IdentityKind::kTrack &&
      track_aircraft_.size() > 1) {
    auto k = std::min(track_aircraft_.size() - 1, static_cast<std::size_t>(uw * (track_aircraft_.size() - 1)));
    if (track_aircraft_[k] >= ai) ++k;  // track_aircraft_ is sorted and holds ai
    plot->aircraft = track_aircraft_[std::min(k, track_aircraft_.size() - 1)];
    truth->fault = PlotFault::kIdentitySwap;
    Count(PlotFault::kIdentitySwap);
  }
}

// The fault injection of one plot (FaultOptions): always the same draws per
// plot, whatever happens, so that a rate changes which plots are faulty and
// nothing else. Modifies *plot (mis-association, garbled range) or adds an
// extra plot (reflection, split).
void PlotFactory::InjectFaults(const RadarScan& rs, Streams* streams, Plot* plot, PlotTruth* truth) {
  const FaultOptions& f = sc_.faults;
  const RadarSite& site = rs.radar->site;
  std::mt19937_64* g = &streams->faults;
  double u[12];
  for (double& x : u) x = U01(*g);
  auto sign = [](double x) { return x < 0.5 ? -1.0 : 1.0; };
  const bool traffic = plot->aircraft < n_traffic_;
  auto extra = [&](double dt, double dr, double daz, PlotFault kind) {
    Plot p = *plot;
    p.time_s += dt;
    p.range_m += dr;
    p.azimuth_rad = WrapTwoPi(p.azimuth_rad + daz);
    if (!(p.range_m > 0.0) || p.range_m > site.max_range_m) return;
    PlotTruth t = *truth;
    t.fault = kind;
    raw_.push_back(p);
    raw_truth_.push_back(t);
    Count(kind);
  };
  if (traffic && u[0] < f.reflection_rate) {
    const double daz = sign(u[1]) * Uniform1(u[2], f.reflection_azimuth_min_deg, f.reflection_azimuth_max_deg) * kDegToRad;
    // The antenna (clockwise) meets the false azimuth daz/2π of a turn later.
    extra(daz / kTwoPi * rs.period_s, Uniform1(u[3], -f.reflection_range_m, f.reflection_range_m), daz,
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
      Count(PlotFault::kRangeGarble);
    }
  }
  // Drawn apart: the other identity is a second draw only when needed.
  const double um = U01(*g), uw = U01(*g);
  if (traffic && n_traffic_ > 1 && um < f.misassociation_rate && truth->fault == PlotFault::kNone) {
    auto other = static_cast<AircraftIndex>(uw * (n_traffic_ - 1));
    if (other >= plot->aircraft) ++other;
    SetColumns(std::min<AircraftIndex>(other, n_traffic_ - 1), plot);  // all its columns
    truth->fault = PlotFault::kMisassociation;
    Count(PlotFault::kMisassociation);
  }
}

std::vector<std::uint32_t> PlotFactory::Finish() {
  struct Key {
    double t;
    RadarIndex r;
    AircraftIndex a;
    std::uint32_t i;
  };
  std::vector<Key> keys(raw_.size());
  for (std::size_t i = 0; i < raw_.size(); ++i)
    keys[i] = Key{raw_[i].time_s, raw_[i].radar, raw_[i].aircraft, static_cast<std::uint32_t>(i)};
  // Deterministic; per-radar times non-decreasing.
  std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
    if (x.t != y.t) return x.t < y.t;
    if (x.r != y.r) return x.r < y.r;
    return x.a < y.a;
  });
  std::vector<std::uint32_t> order(keys.size());
  out_->plots.resize(raw_.size());
  out_->plot_truth.resize(raw_.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    order[i] = keys[i].i;
    out_->plots[i] = raw_[keys[i].i];
    out_->plots[i].seq = i;
    out_->plot_truth[i] = raw_truth_[keys[i].i];
    ++out_->aircraft[out_->plots[i].aircraft].plots;
  }
  return order;
}

// ---- Track feed

void GenerateTracks(const Scenario& sc, std::uint64_t seed, const std::vector<Trajectory>& paths,
                    const CoverageFn& covered, SimOutput* out) {
  const auto n_aircraft = static_cast<AircraftIndex>(paths.size());
  std::vector<std::mt19937_64> gens;
  gens.reserve(paths.size());
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai)
    gens.push_back(Stream(seed, kStreamTracks, static_cast<std::uint64_t>(ai)));
  std::normal_distribution<double> normal(0.0, 1.0);
  const double tau = sc.track_velocity_correlation_s;
  const double rho = tau > 0.0 ? std::exp(-sc.track_period_s / tau) : 0.0;
  const double innov = std::sqrt(1.0 - rho * rho);
  std::vector<Vec2> err(paths.size(), Vec2::Zero());
  std::vector<char> started(paths.size(), 0);
  const auto steps = static_cast<std::int64_t>(std::ceil(sc.duration_s / sc.track_period_s));
  out->tracks.reserve(static_cast<std::size_t>(steps) * paths.size() / 2 + 16);
  out->track_positions.reserve(out->tracks.capacity());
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
      KinematicState st;
      if (!covered(ai, t, &st)) continue;
      TrackState ts;
      ts.time_s = sc.start_time_s + t;
      ts.aircraft = ai;
      ts.vx_mps = st.v.x() + sc.track_velocity_sigma_mps * err[ai].x();
      ts.vy_mps = st.v.y() + sc.track_velocity_sigma_mps * err[ai].y();
      out->tracks.push_back(ts);
      out->track_positions.push_back(st.p + sc.track_position_sigma_m * Vec2(z[2], z[3]));
    }
  }
}

}  // namespace ssrbias::sim::generation
