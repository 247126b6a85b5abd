// A four-radar network scenario and a pipeline runner shared by the unit
// tests of the network stages (pair and network banks, pair selection,
// publication, fixed transponders, bounds): small and deterministic, the
// statistics are the Monte Carlo tests' job.
#pragma once

#include "ssrbias/core/aircraft_table.hpp"
#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/correction_table.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/transponder_delays.hpp"
#include "test_scenario.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace ssrbias::test {

// Four radars on a 200 km square, `n` aircraft over it, delays N(0, σ_b).
inline TestScenario FourRadar(bool noise, std::uint64_t seed, int n = 12, double delay_sigma_m = 20.0) {
  TestScenario sc;
  RadarSite s;
  s.sigma_range_m = 30.0;
  s.sigma_azimuth_rad = 0.05 * kDegToRad;
  const double xy[4][2] = {{-100000, -100000}, {100000, -100000}, {100000, 100000}, {-100000, 100000}};
  const double scan[4] = {4.0, 4.5, 4.0, 5.0};
  for (int r = 0; r < 4; ++r) {
    s.id = std::string(1, 'R') += std::to_string(r + 1);
    s.x_m = xy[r][0];
    s.y_m = xy[r][1];
    s.scan_period_s = scan[r];
    sc.options.network.radars.push_back(s);
  }
  const double K = 1.0 / 474000.0;
  sc.truth = {RadarBias{100.0, 150 * K, 0.04 * kDegToRad}, RadarBias{-60.0, 100 * K, -0.03 * kDegToRad},
              RadarBias{40.0, -50 * K, 0.02 * kDegToRad}, RadarBias{-20.0, 70 * K, -0.05 * kDegToRad}};
  std::mt19937_64 rng(seed * 31 + 5);
  std::uniform_real_distribution<double> ux(-250000.0, 250000.0), uh(0, 2 * kPi), us(120.0, 250.0);
  std::normal_distribution<double> nb(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    const double h = uh(rng), v = us(rng);
    sc.aircraft.push_back({Vec2(ux(rng), ux(rng)), Vec2(v * std::sin(h), v * std::cos(h)), delay_sigma_m * nb(rng)});
  }
  Generate(&sc, noise, seed);
  return sc;
}

struct ScenarioRun {
  std::vector<BlockReport> blocks;
  Counters counters;
};

inline ScenarioRun RunScenario(const TestScenario& sc, const PipelineOptions& o) {
  Pipeline p(o);
  ScenarioRun r;
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : sc.plots) {
    while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
    (void)p.Process(pl, &c);
    for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  }
  p.Finish();
  for (auto& b : p.TakeReports()) r.blocks.push_back(std::move(b));
  r.counters = p.counters();
  return r;
}

inline double RelErr(const RadarBias& e, const RadarBias& t) {
  return std::max({std::abs(e.range_bias_m - t.range_bias_m) / std::abs(t.range_bias_m),
                   std::abs(e.range_gain - t.range_gain) / std::abs(t.range_gain),
                   std::abs(e.azimuth_bias_rad - t.azimuth_bias_rad) / std::abs(t.azimuth_bias_rad)});
}

/// What a block bank reads and writes (BankEnvironment), owned by the test:
/// the bank is driven through its public interface as the pipeline drives it.
struct BankHarness {
  PipelineOptions options;
  FlatProjection proj;
  PipelineContext ctx;
  RadarPairs pairs;
  CorrectionTable table;
  AircraftTable aircraft;
  TransponderDelays transponders;
  Counters counters;
  BlockTally tally;
  BankEnvironment env;
  std::size_t next_track = 0;

  explicit BankHarness(const PipelineOptions& o)
      : options(o), proj(options.network.radars), ctx(options, &proj), pairs(options), table(ctx.n_radars),
        aircraft(ctx), transponders(options.transponder), tally(ctx.n_radars),
        env{ctx, pairs, table, aircraft, transponders, counters, tally} {}

  void Ensure(BlockBank& bank, AircraftIndex a) {
    aircraft.Ensure(a);
    transponders.Ensure(aircraft.size());
    bank.EnsureAircraft(aircraft.size());
  }
  /// The scenario's tracks and plots with t0 ≤ t < t1 (track states merged by time).
  void Feed(BlockBank& bank, const TestScenario& sc, const std::vector<Plot>& plots, double t0, double t1) {
    std::size_t& ti = next_track;
    for (const Plot& p : plots) {
      if (p.time_s < t0 || p.time_s >= t1) continue;
      for (; ti < sc.tracks.size() && sc.tracks[ti].time_s <= p.time_s; ++ti) {
        if (aircraft.OnTrack(sc.tracks[ti])) Ensure(bank, sc.tracks[ti].aircraft);
      }
      Ensure(bank, p.aircraft);
      aircraft.Seen(p.aircraft, p.time_s);
      StoredPlot s;
      s.radar = p.radar;
      s.t = p.time_s;
      s.range_m = p.range_m;
      s.azimuth_rad = p.azimuth_rad;
      bank.AddPlot(p.aircraft, s);
    }
  }
  struct Fired {
    BlockReport report;
    std::vector<char> updated;
    std::vector<Candidate> cand;
  };
  Fired Fire(BlockBank& bank, double dt) {
    Fired f;
    f.report.radar_reports.resize(ctx.n_radars);
    f.updated.assign(ctx.n_radars, 0);
    f.cand.assign(ctx.n_radars, Candidate{});
    bank.Fire(dt, &f.report, &f.updated, &f.cand);
    return f;
  }
};

}  // namespace ssrbias::test
