// The parts of plot and track generation that the flat simulator
// (simulate.cpp) and the WGS-84 one (wgs84_simulate.cpp) share; only the
// geometry differs between them (what a radar sees of an aircraft at a time).
//
//   StartOutput     the service options, the truth and the trajectories;
//   ForEachScan     one radar's antenna revolutions over one aircraft: the
//                   draws of a scan, the time the antenna points at it, the
//                   window, outages and detection;
//   PlotFactory     paper eqs (1)–(2) with the radar's biases at that time,
//                   the identity columns, the fault injection, and the
//                   (time, radar, aircraft) sort;
//   GenerateTracks  the track feed.
//
// The draw order is the reproducibility contract of simulate.hpp: changing
// what is drawn when changes every golden output.
#pragma once

#include "ssrbias/sim/random_streams.hpp"
#include "ssrbias/sim/scenario.hpp"
#include "ssrbias/sim/simulate.hpp"
#include "ssrbias/sim/trajectory.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace ssrbias::sim::generation {

constexpr double kTwoPi = 2.0 * kPi;

/// out->aircraft = aircraft, the service options (radar sites, estimation,
/// transponder, fixed-transponder sites), the truth by radar and by aircraft,
/// and one trajectory per aircraft.
void StartOutput(const Scenario& sc, std::uint64_t seed, std::vector<SimAircraft> aircraft, SimOutput* out,
                 std::vector<Trajectory>* paths);

/// One radar as it scans: antenna period and phase, the injected noise.
struct RadarScan {
  const SimRadar* radar = nullptr;
  RadarIndex index = 0;
  double period_s = 0.0;
  double phase = 0.0;  ///< antenna azimuth α(t) = 2π(phase + t/period): north at t_k = (k − phase)·period
  double sigma_range_m = 0.0;
  double sigma_azimuth_rad = 0.0;
};
RadarScan MakeRadarScan(const SimRadar& radar, RadarIndex ri, std::uint64_t seed);

/// The scenario times [*lo, *hi) in which a radar can see the aircraft: its
/// life within the run, up to a scan after it leaves `reach_m` of `site` for
/// good (long --plots-only runs of traffic that flies away). False when empty.
bool ScanWindow(const Trajectory& path, double duration_s, const Vec2& site, double reach_m, double period_s,
                double* lo, double* hi);

/// The draws of one scan, made whatever happens to it.
struct ScanDraws {
  double z_range = 0.0;    ///< N(0, 1) of n_R
  double z_azimuth = 0.0;  ///< N(0, 1) of n_θ
};

bool InOutage(const SimRadar& radar, double t);

/// Every antenna revolution k of `rs` over [lo, hi): the draws first (the
/// noise of scan k does not depend on coverage, outages or detection of other
/// scans), then the time t = t_k + θ(t)/(2π)·P at which the antenna points at
/// the aircraft (two fixed-point steps: the aircraft's azimuth rate ≪ the
/// antenna's), then the window, the outages and the detection draw.
/// `see(t)` gives what the radar sees at scenario time t (anything with an
/// `azimuth_rad`); `accept(t, seen, draws)` gets each detected scan.
template <class See, class Accept>
void ForEachScan(const RadarScan& rs, double lo, double hi, std::mt19937_64& g, See see, Accept accept) {
  const SimRadar& radar = *rs.radar;
  const double P = rs.period_s;
  const double phi = rs.phase;
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto k_lo = static_cast<std::int64_t>(std::floor(lo / P + phi));
  const auto k_hi = static_cast<std::int64_t>(std::ceil(hi / P + phi));
  for (std::int64_t k = k_lo; k <= k_hi; ++k) {
    const double u = radar.detection_probability < 1.0 ? U01(g) : 0.0;
    ScanDraws draws;
    draws.z_range = normal(g);
    draws.z_azimuth = normal(g);

    const double tn = (static_cast<double>(k) - phi) * P;
    auto seen = see(tn);
    double theta = seen.azimuth_rad;
    double t = tn + theta / kTwoPi * P;
    bool next_scan = false;
    for (int it = 0; it < 2; ++it) {
      seen = see(t);
      if (std::abs(seen.azimuth_rad - theta) >= kPi) {
        // Crossed north while the antenna closed in: clockwise, the antenna
        // meets it just after north, i.e. on the next scan; counter-
        // clockwise, it met it just after t_k (t already ≈ t_k).
        next_scan = seen.azimuth_rad < theta;
        break;
      }
      t = tn + seen.azimuth_rad / kTwoPi * P;
      theta = seen.azimuth_rad;
    }
    if (next_scan) continue;
    seen = see(t);
    if (!(t >= lo && t < hi)) continue;
    if (InOutage(radar, t)) continue;
    if (u >= radar.detection_probability) continue;
    accept(t, seen, draws);
  }
}

/// What is true of one detection before the measurement model.
struct Detection {
  AircraftIndex aircraft = 0;
  double time_s = 0.0;       ///< scenario time
  double range_m = 0.0;      ///< true range (flat: ground; WGS-84: slant)
  double azimuth_rad = 0.0;  ///< true azimuth
  Vec2 p = Vec2::Zero();     ///< true position and velocity, system plane
  Vec2 v = Vec2::Zero();
  double flight_level = kNaN;  ///< the plot's Mode C (NaN: none)
};

/// The plots of a run, as generated and then sorted.
class PlotFactory {
 public:
  /// The identity columns of every aircraft of out->aircraft and the identity
  /// faults that are an aircraft's own (a duplicate squawk lasts the run).
  PlotFactory(const Scenario& sc, std::uint64_t seed, SimOutput* out);

  /// The fault streams of one radar–aircraft pair.
  struct Streams {
    std::mt19937_64 faults, swaps;
  };
  [[nodiscard]] Streams StreamsFor(RadarIndex ri, AircraftIndex ai) const;

  /// Paper eqs (1)–(2) at the detection's time with the radar's biases then
  /// (drift and steps), stamped t + Δt, then the fault injection. Adds the
  /// plot (and a fault's extra plots) unless the measured range is outside
  /// the instrumented one.
  void Emit(const RadarScan& rs, const Detection& d, const ScanDraws& draws, Streams* streams);

  /// Plots generated so far (unsorted).
  [[nodiscard]] std::size_t size() const { return raw_.size(); }

  /// Sorts by (time, radar, aircraft) into out->plots and plot_truth (seq =
  /// position) and counts each aircraft's plots. Returns, for each sorted
  /// plot, its index among the generated ones.
  std::vector<std::uint32_t> Finish();

 private:
  void SetColumns(AircraftIndex a, Plot* p) const;
  void InjectFaults(const RadarScan& rs, Streams* streams, Plot* plot, PlotTruth* truth);
  void SwapIdentity(AircraftIndex ai, Streams* streams, Plot* plot, PlotTruth* truth);
  void Count(PlotFault kind) { ++out_->faults[static_cast<int>(kind)]; }

  const Scenario& sc_;
  SimOutput* out_;
  AircraftIndex n_traffic_ = 0;  ///< the aircraft before the fixed transponders
  std::uint64_t seed_ = 0;
  std::vector<std::uint32_t> mode_s_;
  std::vector<std::uint16_t> mode_3a_;
  std::vector<IdentityKind> kind_;
  std::vector<AircraftIndex> track_aircraft_;  ///< traffic identified by a track number
  std::vector<AircraftIndex> squawks_as_;      ///< duplicate squawk: whose code (kNoAircraft: own)
  std::vector<Plot> raw_;
  std::vector<PlotTruth> raw_truth_;
};

/// One radar over every aircraft: each one's window (ScanWindow with `site`
/// and `reach_m`), its plot stream and fault streams, then ForEachScan with
/// see(ai, t) and accept(ai, t, seen, draws, streams).
template <class See, class Accept>
void ScanRadar(const RadarScan& rs, std::uint64_t seed, double duration_s, const std::vector<Trajectory>& paths,
               const Vec2& site, double reach_m, const PlotFactory& plots, See see, Accept accept) {
  const auto n_aircraft = static_cast<AircraftIndex>(paths.size());
  for (AircraftIndex ai = 0; ai < n_aircraft; ++ai) {
    double lo = 0.0, hi = 0.0;
    if (!ScanWindow(paths[ai], duration_s, site, reach_m, rs.period_s, &lo, &hi)) continue;
    std::mt19937_64 g = Stream(seed, kStreamPlots, static_cast<std::uint64_t>(rs.index), static_cast<std::uint64_t>(ai));
    PlotFactory::Streams streams = plots.StreamsFor(rs.index, ai);
    ForEachScan(
        rs, lo, hi, g, [&](double t) { return see(ai, t); },
        [&](double t, const auto& seen, const ScanDraws& draws) { accept(ai, t, seen, draws, &streams); });
  }
}

/// Where aircraft `ai` is at scenario time t if some radar covers it there
/// (*st), or false.
using CoverageFn = std::function<bool(AircraftIndex ai, double t, KinematicState* st)>;

/// The track feed, time-major (so sorted by (time, aircraft)): every
/// track_period_s while the aircraft exists and is covered, velocity error
/// e_k = ρ·e_{k−1} + √(1−ρ²)·σ_v·w_k (ρ = exp(−Δt/τ); white when τ = 0),
/// position noise track_position_sigma_m.
void GenerateTracks(const Scenario& sc, std::uint64_t seed, const std::vector<Trajectory>& paths,
                    const CoverageFn& covered, SimOutput* out);

}  // namespace ssrbias::sim::generation
