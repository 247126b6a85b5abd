// Scenario → plots, tracks and truth (paper eqs 1–2 on the flat projection,
// eqs 9–11). See simulate.hpp for the model and the determinism contract; the
// scan loop, the measurement model, the faults and the track feed are
// plot_generation.hpp's, shared with the WGS-84 simulator.
#include "ssrbias/sim/simulate.hpp"

#include "plot_generation.hpp"

#include <cmath>
#include <stdexcept>

namespace ssrbias::sim {
namespace {

using generation::kTwoPi;

// What a radar sees of an aircraft on the flat projection.
struct FlatSeen {
  KinematicState st;
  double range_m = 0.0;      ///< ground range R
  double azimuth_rad = 0.0;  ///< θ
};

// Flat projection inverse (paper eqs 9–11, ATC azimuth): R = |d|, θ = atan2(dx, dy).
void RangeAzimuth(const Vec2& p, const RadarSite& site, double* range_m, double* azimuth_rad) {
  const double dx = p.x() - site.x_m;
  const double dy = p.y() - site.y_m;
  *range_m = std::sqrt(dx * dx + dy * dy);  // no overflow at these scales; hypot is 3× slower
  double az = std::atan2(dx, dy);           // (−π, π]
  if (az < 0.0) az += kTwoPi;
  *azimuth_rad = az >= kTwoPi ? 0.0 : az;
}

// The plots of one radar (all aircraft, every revolution).
void ScanRadar(const Scenario& sc, std::uint64_t seed, RadarIndex ri, const std::vector<Trajectory>& paths,
               generation::PlotFactory* plots) {
  const SimRadar& radar = sc.radars[ri];
  const RadarSite& site = radar.site;
  const generation::RadarScan rs = generation::MakeRadarScan(radar, ri, seed);
  auto see = [&](AircraftIndex ai, double t) {
    FlatSeen s;
    s.st = paths[ai].At(t);
    RangeAzimuth(s.st.p, site, &s.range_m, &s.azimuth_rad);
    return s;
  };
  auto accept = [&](AircraftIndex ai, double t, const FlatSeen& s, const generation::ScanDraws& draws,
                    generation::PlotFactory::Streams* streams) {
    if (s.range_m < radar.min_range_m || s.range_m > site.max_range_m) return;
    // Mode C: the spec's level, or as it climbs.
    plots->Emit(rs, generation::Detection{ai, t, s.range_m, s.azimuth_rad, s.st.p, s.st.v, s.st.flight_level}, draws,
                streams);
  };
  generation::ScanRadar(rs, seed, sc.duration_s, paths, Vec2(site.x_m, site.y_m), site.max_range_m, *plots, see,
                        accept);
}

}  // namespace

SimOutput Simulate(const Scenario& sc, std::uint64_t seed) {
  std::string error;
  if (!sc.Validate(&error)) throw std::invalid_argument("invalid scenario: " + error);

  SimOutput out;
  std::vector<Trajectory> paths;
  generation::StartOutput(sc, seed, ResolveAircraft(sc, seed), &out, &paths);

  // ---- Plots: per radar, per aircraft, per antenna revolution.
  generation::PlotFactory plots(sc, seed, &out);
  for (RadarIndex ri = 0; ri < static_cast<RadarIndex>(sc.radars.size()); ++ri) ScanRadar(sc, seed, ri, paths, &plots);
  (void)plots.Finish();

  // ---- Track feed: covered = within a radar's max range (ground range).
  if (sc.generate_tracks) {
    auto covered = [&](AircraftIndex ai, double t, KinematicState* st) {
      *st = paths[ai].At(t);
      bool in = false;
      for (const SimRadar& r : sc.radars) {
        const double dx = st->p.x() - r.site.x_m;
        const double dy = st->p.y() - r.site.y_m;
        in = in || dx * dx + dy * dy <= r.site.max_range_m * r.site.max_range_m;
      }
      return in;
    };
    generation::GenerateTracks(sc, seed, paths, covered, &out);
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
