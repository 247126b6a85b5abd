// A small deterministic two-radar scenario for the core unit tests (the full
// simulator lives in src/sim). Straight-line aircraft, exact velocities,
// rotating antennas with their own phase, optional noise and delays.
#pragma once

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace ssrbias::test {

struct TestAircraft {
  Vec2 p0;
  Vec2 v;
  double delay_m = 0.0;
};

struct TestScenario {
  PipelineOptions options;
  std::vector<RadarBias> truth;
  std::vector<TestAircraft> aircraft;
  std::vector<Plot> plots;
  std::vector<TrackState> tracks;
  double duration_s = 600.0;
};

inline PipelineOptions TwoRadarOptions() {
  PipelineOptions o;
  RadarSite a;
  a.id = "R1";
  a.x_m = 0.0;
  a.y_m = 0.0;
  a.sigma_range_m = 30.0;
  a.sigma_azimuth_rad = 0.05 * kDegToRad;
  RadarSite b = a;
  b.id = "R2";
  b.x_m = 200000.0;
  o.network.radars = {a, b};
  return o;
}

/// Plots of every aircraft by every radar, sorted by time. noise=false gives
/// exact measurements (biases and delays only).
inline void Generate(TestScenario* sc, bool noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  FlatProjection proj(sc->options.network.radars);
  const auto& rs = sc->options.network.radars;
  sc->plots.clear();
  sc->tracks.clear();
  for (std::size_t r = 0; r < rs.size(); ++r) {
    const double T = rs[r].scan_period_s;
    const double phase = std::uniform_real_distribution<double>(0.0, T)(rng);
    for (std::size_t a = 0; a < sc->aircraft.size(); ++a) {
      const auto& ac = sc->aircraft[a];
      for (double t0 = -phase; t0 < sc->duration_s; t0 += T) {
        // antenna at azimuth 2π(t − t0)/T meets the aircraft: fixed point.
        double t = t0;
        for (int it = 0; it < 4; ++it) {
          double R, az;
          proj.Measure(static_cast<RadarIndex>(r), ac.p0 + ac.v * t, kNaN, &R, &az);
          t = t0 + az / (2.0 * kPi) * T;
        }
        if (t < 0.0 || t >= sc->duration_s) continue;
        double R, az;
        proj.Measure(static_cast<RadarIndex>(r), ac.p0 + ac.v * t, kNaN, &R, &az);
        if (R > rs[r].max_range_m) continue;
        double Rm, azm;
        ApplyBias(R, az, sc->truth[r], ac.delay_m, &Rm, &azm);
        if (noise) {
          Rm += rs[r].sigma_range_m * n01(rng);
          azm = WrapTwoPi(azm + rs[r].sigma_azimuth_rad * n01(rng));
        }
        Plot p;
        p.time_s = t;
        p.radar = static_cast<RadarIndex>(r);
        p.range_m = Rm;
        p.azimuth_rad = azm;
        p.aircraft = static_cast<AircraftIndex>(a);
        sc->plots.push_back(p);
      }
    }
  }
  std::stable_sort(sc->plots.begin(), sc->plots.end(),
                   [](const Plot& x, const Plot& y) { return x.time_s < y.time_s; });
  for (std::size_t i = 0; i < sc->plots.size(); ++i) sc->plots[i].seq = i;
  // Track feed: the exact velocity every 4 s (the pipeline uses the latest
  // one not older than 30 s).
  for (double t0 = 0.0; t0 < sc->duration_s; t0 += 4.0) {
    for (std::size_t a = 0; a < sc->aircraft.size(); ++a) {
      TrackState t;
      t.time_s = t0;
      t.aircraft = static_cast<AircraftIndex>(a);
      t.vx_mps = sc->aircraft[a].v.x();
      t.vy_mps = sc->aircraft[a].v.y();
      sc->tracks.push_back(t);
    }
  }
}

/// The paper's §8 geometry: two radars 200 km apart, ten aircraft spread over
/// the common coverage with varied headings, one crossing the baseline.
inline TestScenario PaperLike(bool noise, std::uint64_t seed, double crossing_delay_m = 0.0,
                              double fleet_delay_sigma_m = 0.0) {
  TestScenario sc;
  sc.options = TwoRadarOptions();
  const double K = 150.0 / 474000.0;
  sc.truth = {RadarBias{100.0, K, 0.04 * kDegToRad}, RadarBias{-60.0, -0.5 * K, -0.03 * kDegToRad}};
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> ux(-150000.0, 350000.0), uy(-250000.0, 250000.0), uh(0, 2 * kPi),
      us(120.0, 250.0);
  std::normal_distribution<double> ub(0.0, 1.0);
  for (int k = 0; k < 9; ++k) {
    const double h = uh(rng), s = us(rng);
    const Vec2 p0(ux(rng), uy(rng));
    const double delay = fleet_delay_sigma_m * ub(rng);
    sc.aircraft.push_back({p0, Vec2(s * std::sin(h), s * std::cos(h)), delay});
  }
  // crossing the baseline (x = 100 km) from south to north
  sc.aircraft.push_back({Vec2(100000.0, -60000.0), Vec2(0.0, 200.0), crossing_delay_m});
  Generate(&sc, noise, seed);
  return sc;
}

}  // namespace ssrbias::test
