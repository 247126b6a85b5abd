// WGS-84 forward model of the simulator; see wgs84_simulate.hpp.
#include "ssrbias/sim/wgs84_simulate.hpp"

#include "ssrbias/geo/mode_c_height.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/sim/random_streams.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace ssrbias::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kEarthRadiusM = 6371000.0;  // radio-horizon rule of thumb only




bool Fail(std::string* error, const std::string& field, double v, const std::string& rule) {
  if (error != nullptr) {
    std::ostringstream s;
    s << field << " = " << v << ": " << rule;
    *error = s.str();
  }
  return false;
}

// Geometry of one aircraft at one time, seen from one radar.
struct Seen {
  double range_m, azimuth_rad, elevation_rad, ground_m;
  double lat_deg, lon_deg, height_m, flight_level;
  KinematicState st;
};

}  // namespace

// ---- VerticalProfile

VerticalProfile::VerticalProfile(double start_s, double flight_level, const std::vector<VerticalLeg>& legs) {
  segments_ = {{-1e300, flight_level, 0.0}};
  double t = start_s;
  double fl = flight_level;
  for (const VerticalLeg& l : legs) {
    double d = l.duration_s;
    if (std::isnan(d)) {
      d = l.rate_fl_per_s != 0.0 ? (l.to_flight_level - fl) / l.rate_fl_per_s : 0.0;
      if (!(d >= 0.0)) d = 0.0;  // target on the wrong side: Validate refuses it
    }
    segments_.push_back({t, fl, l.rate_fl_per_s});
    t += d;
    fl += l.rate_fl_per_s * d;
  }
  segments_.push_back({t, fl, 0.0});
}

double VerticalProfile::FlightLevelAt(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double tt, const Segment& s) { return tt < s.t0; });
  const Segment& s = *(it == segments_.begin() ? it : it - 1);
  return s.fl0 + s.rate * std::max(0.0, t - s.t0);
}

double VerticalProfile::RateAt(double t) const {
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double tt, const Segment& s) { return tt < s.t0; });
  return (it == segments_.begin() ? *it : *(it - 1)).rate;
}

double VerticalProfile::MinFlightLevel() const {
  double m = segments_.front().fl0;
  for (const Segment& s : segments_) m = std::min(m, s.fl0);
  return m;
}
double VerticalProfile::MaxFlightLevel() const {
  double m = segments_.front().fl0;
  for (const Segment& s : segments_) m = std::max(m, s.fl0);
  return m;
}

// ---- Validation

bool Wgs84Settings::Validate(std::string* error) const {
  if (!(std::abs(origin_lat_deg) < 90.0)) return Fail(error, "system.origin.lat_deg", origin_lat_deg, "must be in (-90, 90)");
  if (!(std::abs(origin_lon_deg) <= 180.0))
    return Fail(error, "system.origin.lon_deg", origin_lon_deg, "must be in [-180, 180]");
  if (!(default_height_m >= -1000.0 && default_height_m <= 100000.0))
    return Fail(error, "system.default_height_m", default_height_m, "must be in [-1000, 100000]");
  if (!(std::abs(geoid_undulation_m) <= 200.0))
    return Fail(error, "system.geoid_undulation_m", geoid_undulation_m, "must be in [-200, 200]");
  if (!(mode_c_resolution_fl >= 0.0 && mode_c_resolution_fl <= 10.0))
    return Fail(error, "system.mode_c_resolution_fl", mode_c_resolution_fl, "must be in [0, 10]");
  if (!(radar_horizon_k >= 0.0 && radar_horizon_k <= 10.0))
    return Fail(error, "system.radar_horizon_k", radar_horizon_k, "must be in [0, 10] (0 = no horizon)");
  return true;
}

bool Wgs84Scenario::Validate(std::string* error) const {
  if (!base.Validate(error)) return false;
  if (!wgs84.Validate(error)) return false;
  for (std::size_t i = 0; i < base.radars.size(); ++i) {
    const RadarSite& s = base.radars[i].site;
    const std::string k = "radars[" + std::to_string(i) + "].position.";
    if (!(std::abs(s.lat_deg) <= 90.0)) return Fail(error, k + "lat_deg", s.lat_deg, "must be in [-90, 90]");
    if (!(std::abs(s.lon_deg) <= 180.0)) return Fail(error, k + "lon_deg", s.lon_deg, "must be in [-180, 180]");
    if (!(s.alt_m >= -500.0 && s.alt_m <= 9000.0)) return Fail(error, k + "alt_m", s.alt_m, "must be in [-500, 9000]");
  }
  if (vertical.size() > base.aircraft.size())
    return Fail(error, "vertical", static_cast<double>(vertical.size()), "more profiles than aircraft");
  for (std::size_t i = 0; i < vertical.size(); ++i) {
    double fl = base.aircraft[i].flight_level;
    for (std::size_t j = 0; j < vertical[i].size(); ++j) {
      const VerticalLeg& l = vertical[i][j];
      const std::string k = "aircraft[" + std::to_string(i) + "].vertical[" + std::to_string(j) + "].";
      if (!std::isfinite(l.rate_fl_per_s) || std::abs(l.rate_fl_per_s) > 1.5)
        return Fail(error, k + "rate_fpm", l.rate_fl_per_s * 6000.0, "must be finite, |rate| <= 9000 ft/min");
      if (std::isnan(l.duration_s) == std::isnan(l.to_flight_level))
        return Fail(error, k + "duration_s", l.duration_s, "give exactly one of duration_s, to_flight_level");
      if (!std::isnan(l.duration_s)) {
        if (!(l.duration_s >= 0.0)) return Fail(error, k + "duration_s", l.duration_s, "must be >= 0");
        fl += l.rate_fl_per_s * l.duration_s;
      } else {
        if (l.rate_fl_per_s == 0.0 || (l.to_flight_level - fl) * l.rate_fl_per_s < 0.0)
          return Fail(error, k + "to_flight_level", l.to_flight_level,
                      "must be reached at the leg's rate (climb: above, descent: below the level before it)");
        fl = l.to_flight_level;
      }
      if (!(fl >= -15.0 && fl <= 1500.0))
        return Fail(error, k + "flight_level", fl, "the profile must stay in [-15, 1500]");
    }
  }
  const RandomVertical& rv = random_vertical;
  if (!(rv.climbing_fraction >= 0.0 && rv.descending_fraction >= 0.0 &&
        rv.climbing_fraction + rv.descending_fraction <= 1.0))
    return Fail(error, "random_aircraft.vertical.climbing", rv.climbing_fraction,
                "climbing and descending must be >= 0 with a sum <= 1");
  if (!(rv.rate_min_fl_per_s > 0.0 && rv.rate_max_fl_per_s >= rv.rate_min_fl_per_s && rv.rate_max_fl_per_s <= 1.5))
    return Fail(error, "random_aircraft.vertical.rate_fpm", rv.rate_min_fl_per_s * 6000.0,
                "must be 0 < min <= max <= 9000 ft/min");
  return true;
}

std::shared_ptr<const geo::Wgs84Projection> ServiceProjection(const Wgs84Scenario& sc) {
  geo::Wgs84Options o;
  o.origin_lat_deg = sc.wgs84.origin_lat_deg;
  o.origin_lon_deg = sc.wgs84.origin_lon_deg;
  o.default_height_m = sc.wgs84.default_height_m;
  o.height_input = geo::HeightInput::kPressureAltitude;
  o.geoid_undulation_m = 0.0;
  std::vector<RadarSite> sites;
  for (const SimRadar& r : sc.base.radars) sites.push_back(r.site);
  return geo::MakeWgs84Projection(sites, o);
}

// ---- Simulation

Wgs84SimOutput SimulateWgs84(const Wgs84Scenario& sc, std::uint64_t seed) {
  std::string error;
  if (!sc.Validate(&error)) throw std::invalid_argument("invalid wgs84 scenario: " + error);
  const Scenario& base = sc.base;
  const Wgs84Settings& w = sc.wgs84;

  // World model: exact geometry, the simulated geoid.
  geo::Wgs84Options wo;
  wo.origin_lat_deg = w.origin_lat_deg;
  wo.origin_lon_deg = w.origin_lon_deg;
  wo.height_input = geo::HeightInput::kEllipsoidal;
  std::vector<RadarSite> sites;
  for (const SimRadar& r : base.radars) sites.push_back(r.site);
  const geo::Wgs84Projection world(sites, wo);

  Wgs84SimOutput result;
  result.wgs84 = w;
  SimOutput& out = result.sim;
  out.seed = seed;
  // True flight levels even when the plots carry no Mode C column.
  Scenario resolve = base;
  resolve.columns.flight_level = true;
  out.aircraft = ResolveAircraft(resolve, seed);
  const auto n_aircraft = static_cast<AircraftIndex>(out.aircraft.size());
  const auto n_radars = static_cast<RadarIndex>(base.radars.size());

  out.options.estimation = base.estimation;
  out.options.transponder = base.transponder;
  for (const SimRadar& r : base.radars) {
    out.options.network.radars.push_back(r.site);
    out.radar_biases.push_back(r.bias);
  }
  std::vector<Trajectory> paths;
  std::vector<bool> reports_mode_c(out.aircraft.size(), base.columns.flight_level);
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
    SimAircraft& a = out.aircraft[ai];
    out.aircraft_ids.push_back(a.identity);
    out.transponder_bias_m.push_back(a.spec.transponder_bias_m);
    paths.emplace_back(a.spec);
    std::vector<VerticalLeg> legs;
    if (static_cast<std::size_t>(ai) < base.aircraft.size()) {
      if (static_cast<std::size_t>(ai) < sc.vertical.size()) legs = sc.vertical[ai];
      if (static_cast<std::size_t>(ai) < sc.mode_c.size() && !sc.mode_c[ai]) reports_mode_c[ai] = false;
    } else {
      // Random aircraft: one climb or descent after a random delay.
      const RandomVertical& rv = sc.random_vertical;
      const RandomAircraft& ra = base.random_aircraft;
      std::mt19937_64 g = Stream(seed, kStreamVertical, static_cast<std::uint64_t>(ai));
      const double u = U01(g);
      const double delay = Uniform(g, 0.0, 0.5 * base.duration_s);
      const double rate = Uniform(g, rv.rate_min_fl_per_s, rv.rate_max_fl_per_s);
      const double fl = a.spec.flight_level;
      const double v = U01(g);
      if (u < rv.climbing_fraction && ra.flight_level_max > fl) {
        const double to = fl + (0.3 + 0.7 * v) * (ra.flight_level_max - fl);
        legs = {{0.0, delay, kNaN}, {rate, kNaN, to}};
      } else if (u < rv.climbing_fraction + rv.descending_fraction && ra.flight_level_min < fl) {
        const double to = fl - (0.3 + 0.7 * v) * (fl - ra.flight_level_min);
        legs = {{0.0, delay, kNaN}, {-rate, kNaN, to}};
      }
    }
    result.profiles.emplace_back(a.spec.start_s, a.spec.flight_level, legs);
    if (!reports_mode_c[ai]) a.spec.flight_level = kNaN;  // as ResolveAircraft does for the column
  }

  // Geometry of aircraft ai at scenario time t from radar ri.
  auto see = [&](RadarIndex ri, AircraftIndex ai, double t) {
    Seen s;
    s.st = paths[ai].At(t);
    world.plane().Reverse(s.st.p, &s.lat_deg, &s.lon_deg);
    s.flight_level = result.profiles[ai].FlightLevelAt(t);
    s.height_m = geo::EllipsoidHeightFromFlightLevel(s.flight_level, w.geoid_undulation_m);
    world.MeasureGeodetic(ri, s.lat_deg, s.lon_deg, s.height_m, &s.range_m, &s.azimuth_rad, &s.elevation_rad);
    s.ground_m = (s.st.p - world.site_plane(ri)).norm();
    return s;
  };
  auto visible = [&](RadarIndex ri, const Seen& s) {
    if (w.radar_horizon_k <= 0.0) return true;
    const double kr2 = 2.0 * w.radar_horizon_k * kEarthRadiusM;
    const double hr = std::max(0.0, base.radars[ri].site.alt_m - w.geoid_undulation_m);
    const double ha = std::max(0.0, s.height_m - w.geoid_undulation_m);
    return s.ground_m <= std::sqrt(kr2 * hr) + std::sqrt(kr2 * ha);
  };

  // ---- Plots: per radar, per aircraft, per antenna revolution (simulate.cpp).
  std::vector<Plot> raw;
  std::vector<PlotTruth> raw_truth;
  std::vector<Wgs84PlotTruth> raw_3d;
  for (RadarIndex ri = 0; ri < n_radars; ++ri) {
    const SimRadar& radar = base.radars[ri];
    const RadarSite& site = radar.site;
    const double P = site.scan_period_s;
    const double phi = AntennaPhase(radar.antenna_phase, seed, static_cast<std::uint64_t>(ri));
    const double sigma_r = radar.noise_sigma_range_m.value_or(site.sigma_range_m);
    const double sigma_t = radar.noise_sigma_azimuth_rad.value_or(site.sigma_azimuth_rad);
    const RadarBias& b = radar.bias;
    const Vec2 site_p = world.site_plane(ri);

    for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
      const Trajectory& path = paths[ai];
      const AircraftSpec& spec = out.aircraft[ai].spec;
      const double lo = std::max(0.0, path.start_s());
      double hi = std::isnan(path.end_s()) ? base.duration_s : std::min(base.duration_s, path.end_s());
      // Slant range ≥ ground distance / plane scale (≤ 1.003 here): 1 % margin.
      const double leaves = path.LeavesRangeAt(site_p, 1.01 * site.max_range_m);
      hi = std::min(hi, std::max(leaves, lo) + P);
      if (!(hi > lo)) continue;
      std::mt19937_64 g = Stream(seed, kStreamPlots, static_cast<std::uint64_t>(ri), static_cast<std::uint64_t>(ai));
      std::normal_distribution<double> normal(0.0, 1.0);
      const auto k_lo = static_cast<std::int64_t>(std::floor(lo / P + phi));
      const auto k_hi = static_cast<std::int64_t>(std::ceil(hi / P + phi));
      for (std::int64_t k = k_lo; k <= k_hi; ++k) {
        const double u = radar.detection_probability < 1.0 ? U01(g) : 0.0;
        const double z_r = normal(g);
        const double z_t = normal(g);

        const double tn = (static_cast<double>(k) - phi) * P;
        Seen s = see(ri, ai, tn);
        double theta = s.azimuth_rad;
        // The antenna points at the aircraft at t = t_k + θ(t)/(2π)·P (fixed point).
        double t = tn + theta / kTwoPi * P;
        bool next_scan = false;
        for (int it = 0; it < 2; ++it) {
          s = see(ri, ai, t);
          if (std::abs(s.azimuth_rad - theta) >= kPi) {
            next_scan = s.azimuth_rad < theta;
            break;
          }
          t = tn + s.azimuth_rad / kTwoPi * P;
          theta = s.azimuth_rad;
        }
        if (next_scan) continue;
        s = see(ri, ai, t);

        if (!(t >= lo && t < hi)) continue;
        bool in_outage = false;
        for (const Interval& o : radar.outages) in_outage = in_outage || (t >= o.start_s && t < o.end_s);
        if (in_outage) continue;
        if (s.ground_m < radar.min_range_m || s.range_m > site.max_range_m) continue;
        if (!visible(ri, s)) continue;
        if (u >= radar.detection_probability) continue;

        // Paper eqs (1)–(2) on the slant range.
        const double n_r = sigma_r * z_r;
        const double n_t = sigma_t * z_t;
        const double Rm = (1.0 + b.range_gain) * s.range_m + b.range_bias_m + spec.transponder_bias_m + n_r;
        const double theta_m = WrapTwoPi(s.azimuth_rad + b.azimuth_bias_rad + n_t);
        if (!(Rm > 0.0) || Rm > site.max_range_m) continue;

        Plot plot;
        plot.time_s = base.start_time_s + t;
        plot.radar = ri;
        plot.range_m = Rm;
        plot.azimuth_rad = theta_m;
        plot.aircraft = ai;
        if (reports_mode_c[ai]) {
          const double q = w.mode_c_resolution_fl;
          plot.flight_level = q > 0.0 ? q * std::round(s.flight_level / q) : s.flight_level;
        }
        raw.push_back(plot);
        raw_truth.push_back(PlotTruth{s.st.p, s.st.v, s.range_m, s.azimuth_rad, n_r, n_t});
        raw_3d.push_back(Wgs84PlotTruth{s.lat_deg, s.lon_deg, s.height_m, s.flight_level, s.elevation_rad});
      }
    }
  }

  // Sort by (time, radar, aircraft), as the flat simulator.
  std::vector<std::uint32_t> order(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
    if (raw[x].time_s != raw[y].time_s) return raw[x].time_s < raw[y].time_s;
    if (raw[x].radar != raw[y].radar) return raw[x].radar < raw[y].radar;
    return raw[x].aircraft < raw[y].aircraft;
  });
  out.plots.resize(raw.size());
  out.plot_truth.resize(raw.size());
  result.truth3d.resize(raw.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    out.plots[i] = raw[order[i]];
    out.plots[i].seq = i;
    out.plot_truth[i] = raw_truth[order[i]];
    result.truth3d[i] = raw_3d[order[i]];
    ++out.aircraft[out.plots[i].aircraft].plots;
  }

  // ---- Track feed (simulate.cpp), coverage = slant range within max range.
  if (base.generate_tracks) {
    std::vector<std::mt19937_64> gens;
    for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) gens.push_back(Stream(seed, kStreamTracks, static_cast<std::uint64_t>(ai)));
    std::normal_distribution<double> normal(0.0, 1.0);
    const auto steps = static_cast<std::int64_t>(std::ceil(base.duration_s / base.track_period_s));
    for (std::int64_t j = 0; j < steps; ++j) {
      const double t = static_cast<double>(j) * base.track_period_s;
      if (t >= base.duration_s) break;
      for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
        if (!paths[ai].Exists(t)) continue;
        std::mt19937_64& g = gens[ai];
        normal.reset();
        const std::array<double, 4> z{normal(g), normal(g), normal(g), normal(g)};
        bool covered = false;
        KinematicState st;
        for (RadarIndex ri = 0; ri < n_radars && !covered; ++ri) {
          const Seen s = see(ri, ai, t);
          st = s.st;
          covered = s.range_m <= base.radars[ri].site.max_range_m;
        }
        if (!covered) continue;
        TrackState ts;
        ts.time_s = base.start_time_s + t;
        ts.aircraft = ai;
        ts.vx_mps = st.v.x() + base.track_velocity_sigma_mps * z[0];
        ts.vy_mps = st.v.y() + base.track_velocity_sigma_mps * z[1];
        out.tracks.push_back(ts);
        out.track_positions.push_back(st.p + base.track_position_sigma_m * Vec2(z[2], z[3]));
      }
    }
  }
  return result;
}

}  // namespace ssrbias::sim
