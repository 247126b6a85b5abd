// WGS-84 forward model of the simulator; see wgs84_simulate.hpp.
#include "ssrbias/sim/wgs84_simulate.hpp"

#include "plot_generation.hpp"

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

namespace {

// The vertical profile of aircraft ai: an explicit aircraft's own legs, or
// for random traffic one climb or descent after a random delay.
VerticalProfile ProfileOf(const Wgs84Scenario& sc, std::uint64_t seed, AircraftIndex ai, const AircraftSpec& spec) {
  const Scenario& base = sc.base;
  std::vector<VerticalLeg> legs;
  if (static_cast<std::size_t>(ai) < base.aircraft.size()) {
    if (static_cast<std::size_t>(ai) < sc.vertical.size()) legs = sc.vertical[ai];
  } else {
    const RandomVertical& rv = sc.random_vertical;
    const RandomAircraft& ra = base.random_aircraft;
    std::mt19937_64 g = Stream(seed, kStreamVertical, static_cast<std::uint64_t>(ai));
    const double u = U01(g);
    const double delay = Uniform(g, 0.0, 0.5 * base.duration_s);
    const double rate = Uniform(g, rv.rate_min_fl_per_s, rv.rate_max_fl_per_s);
    const double fl = spec.flight_level;
    const double v = U01(g);
    if (u < rv.climbing_fraction && ra.flight_level_max > fl) {
      const double to = fl + (0.3 + 0.7 * v) * (ra.flight_level_max - fl);
      legs = {{0.0, delay, kNaN}, {rate, kNaN, to}};
    } else if (u < rv.climbing_fraction + rv.descending_fraction && ra.flight_level_min < fl) {
      const double to = fl - (0.3 + 0.7 * v) * (fl - ra.flight_level_min);
      legs = {{0.0, delay, kNaN}, {-rate, kNaN, to}};
    }
  }
  return VerticalProfile(spec.start_s, spec.flight_level, legs);
}

// The simulated world and what its radars see of the aircraft.
class World {
 public:
  World(const Wgs84Scenario& sc, const std::vector<Trajectory>& paths, const std::vector<VerticalProfile>& profiles)
      : sc_(sc), paths_(paths), profiles_(profiles), projection_(Sites(sc), Options(sc.wgs84)) {}

  // Geometry of aircraft ai at scenario time t from radar ri.
  [[nodiscard]] Seen See(RadarIndex ri, AircraftIndex ai, double t) const {
    Seen s;
    s.st = paths_[ai].At(t);
    projection_.plane().Reverse(s.st.p, &s.lat_deg, &s.lon_deg);
    s.flight_level = profiles_[ai].FlightLevelAt(t);
    s.height_m = geo::EllipsoidHeightFromFlightLevel(s.flight_level, sc_.wgs84.geoid_undulation_m);
    projection_.MeasureGeodetic(ri, s.lat_deg, s.lon_deg, s.height_m, &s.range_m, &s.azimuth_rad, &s.elevation_rad);
    s.ground_m = (s.st.p - projection_.site_plane(ri)).norm();
    return s;
  }
  // Above the radio horizon of a k-earth (always, for k = 0).
  [[nodiscard]] bool Visible(RadarIndex ri, const Seen& s) const {
    const Wgs84Settings& w = sc_.wgs84;
    if (w.radar_horizon_k <= 0.0) return true;
    const double kr2 = 2.0 * w.radar_horizon_k * kEarthRadiusM;
    const double hr = std::max(0.0, sc_.base.radars[ri].site.alt_m - w.geoid_undulation_m);
    const double ha = std::max(0.0, s.height_m - w.geoid_undulation_m);
    return s.ground_m <= std::sqrt(kr2 * hr) + std::sqrt(kr2 * ha);
  }
  [[nodiscard]] Vec2 SitePlane(RadarIndex ri) const { return projection_.site_plane(ri); }

 private:
  static std::vector<RadarSite> Sites(const Wgs84Scenario& sc) {
    std::vector<RadarSite> sites;
    for (const SimRadar& r : sc.base.radars) sites.push_back(r.site);
    return sites;
  }
  // Exact geometry, the simulated geoid.
  static geo::Wgs84Options Options(const Wgs84Settings& w) {
    geo::Wgs84Options wo;
    wo.origin_lat_deg = w.origin_lat_deg;
    wo.origin_lon_deg = w.origin_lon_deg;
    wo.height_input = geo::HeightInput::kEllipsoidal;
    return wo;
  }
  const Wgs84Scenario& sc_;
  const std::vector<Trajectory>& paths_;
  const std::vector<VerticalProfile>& profiles_;
  const geo::Wgs84Projection projection_;
};

// The plots of one radar, with their 3-D truth (raw_3d, parallel to the
// factory's generated plots).
void ScanRadar(const Wgs84Scenario& sc, std::uint64_t seed, RadarIndex ri, const World& world,
               const std::vector<Trajectory>& paths, const std::vector<bool>& reports_mode_c,
               generation::PlotFactory* plots, std::vector<Wgs84PlotTruth>* raw_3d) {
  const SimRadar& radar = sc.base.radars[ri];
  const RadarSite& site = radar.site;
  const generation::RadarScan rs = generation::MakeRadarScan(radar, ri, seed);
  auto see = [&](AircraftIndex ai, double t) { return world.See(ri, ai, t); };
  auto accept = [&](AircraftIndex ai, double t, const Seen& s, const generation::ScanDraws& draws,
                    generation::PlotFactory::Streams* streams) {
    if (s.ground_m < radar.min_range_m || s.range_m > site.max_range_m) return;
    if (!world.Visible(ri, s)) return;
    // Eqs (1)–(2) on the slant range; Mode C quantised (or absent).
    double mode_c = kNaN;
    if (reports_mode_c[ai]) {
      const double q = sc.wgs84.mode_c_resolution_fl;
      mode_c = q > 0.0 ? q * std::round(s.flight_level / q) : s.flight_level;
    }
    const std::size_t before = plots->size();
    plots->Emit(rs, generation::Detection{ai, t, s.range_m, s.azimuth_rad, s.st.p, s.st.v, mode_c}, draws, streams);
    for (std::size_t i = before; i < plots->size(); ++i)
      raw_3d->push_back(Wgs84PlotTruth{s.lat_deg, s.lon_deg, s.height_m, s.flight_level, s.elevation_rad});
  };
  // Slant range ≥ ground distance / plane scale (≤ 1.003 here): 1 % margin.
  generation::ScanRadar(rs, seed, sc.base.duration_s, paths, world.SitePlane(ri), 1.01 * site.max_range_m, *plots,
                        see, accept);
}

}  // namespace

Wgs84SimOutput SimulateWgs84(const Wgs84Scenario& sc, std::uint64_t seed) {
  std::string error;
  if (!sc.Validate(&error)) throw std::invalid_argument("invalid wgs84 scenario: " + error);
  const Scenario& base = sc.base;

  Wgs84SimOutput result;
  result.wgs84 = sc.wgs84;
  SimOutput& out = result.sim;
  // True flight levels even when the plots carry no Mode C column.
  Scenario resolve = base;
  resolve.columns.flight_level = true;
  std::vector<Trajectory> paths;
  generation::StartOutput(base, seed, ResolveAircraft(resolve, seed), &out, &paths);
  const auto n_aircraft = static_cast<AircraftIndex>(out.aircraft.size());
  std::vector<bool> reports_mode_c(out.aircraft.size(), base.columns.flight_level);
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
    AircraftSpec& spec = out.aircraft[ai].spec;
    const auto i = static_cast<std::size_t>(ai);
    if (i < base.aircraft.size() && i < sc.mode_c.size() && !sc.mode_c[i]) reports_mode_c[i] = false;
    result.profiles.push_back(ProfileOf(sc, seed, ai, spec));
    if (!reports_mode_c[i]) spec.flight_level = kNaN;  // as ResolveAircraft does for the column
  }
  const World world(sc, paths, result.profiles);

  // ---- Plots: per radar, per aircraft, per antenna revolution.
  generation::PlotFactory plots(base, seed, &out);
  std::vector<Wgs84PlotTruth> raw_3d;
  for (RadarIndex ri = 0; ri < static_cast<RadarIndex>(base.radars.size()); ++ri)
    ScanRadar(sc, seed, ri, world, paths, reports_mode_c, &plots, &raw_3d);
  const std::vector<std::uint32_t> order = plots.Finish();
  result.truth3d.resize(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) result.truth3d[i] = raw_3d[order[i]];

  // ---- Track feed: covered = slant range within a radar's max range.
  if (base.generate_tracks) {
    auto covered = [&](AircraftIndex ai, double t, KinematicState* st) {
      for (RadarIndex ri = 0; ri < static_cast<RadarIndex>(base.radars.size()); ++ri) {
        const Seen s = world.See(ri, ai, t);
        *st = s.st;
        if (s.range_m <= base.radars[ri].site.max_range_m) return true;
      }
      return false;
    };
    generation::GenerateTracks(base, seed, paths, covered, &out);
  }
  return result;
}

}  // namespace ssrbias::sim
