// Shared by the per-path track-linking tests (ASTERIX feed, DDS mapping; the
// CSV path is tests/integration/track_link_csv_test.py): a shipped scenario
// simulated, its plots and tracks merged as the offline replay delivers them
// (every track at or before a plot's time first), fed to a pipeline, and
// what a run must show: every radar's estimate and the plots served by a
// track (core/track_links.hpp).
#pragma once

#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ssrbias::test {

/// The shipped scenario `name` (config/scenarios/<name>.yaml), simulated.
inline sim::SimOutput SimulateShipped(const std::string& name) {
  const sim::Scenario sc = sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + name + ".yaml");
  return sim::Simulate(sc, sc.seed);
}

/// Calls on_track(k) and on_plot(i) in the replay's merge order.
template <class OnTrack, class OnPlot>
void ForEachMerged(const sim::SimOutput& out, OnTrack&& on_track, OnPlot&& on_plot) {
  std::size_t k = 0;
  for (std::size_t i = 0; i < out.plots.size(); ++i) {
    while (k < out.tracks.size() && out.tracks[k].time_s <= out.plots[i].time_s) on_track(k++);
    on_plot(i);
  }
  while (k < out.tracks.size()) on_track(k++);
}

/// One run's items in feed order, as a path converted them.
struct Feed {
  struct Item {
    bool is_track = false;
    Plot plot;
    TrackState track;
  };
  std::vector<Item> items;
  void Add(const Plot& p) { items.push_back({false, p, {}}); }
  void Add(const TrackState& t) { items.push_back({true, {}, t}); }
};

struct LinkedRun {
  std::vector<RadarEstimate> estimates;   ///< by radar, after Finish()
  std::vector<std::int64_t> served;       ///< RadarHealth::plots_served_by_track
  std::vector<std::int64_t> plots;        ///< plots fed, by radar
  std::int64_t tracks_rejected = 0;
};

/// Feeds the items to *p (whose registry holds the identities the path
/// interned) and finishes it.
inline LinkedRun Run(const Feed& feed, Pipeline* p) {
  LinkedRun r;
  const std::size_t n = p->options().network.radars.size();
  r.plots.assign(n, 0);
  CorrectedPlot c;
  for (const Feed::Item& it : feed.items) {
    if (it.is_track) {
      (void)p->OnTrack(it.track);
      continue;
    }
    ++r.plots[static_cast<std::size_t>(it.plot.radar)];
    (void)p->Process(it.plot, &c);
    (void)p->TakeReports();
  }
  p->Finish();
  for (std::size_t i = 0; i < n; ++i) {
    r.estimates.push_back(p->radar_estimate(static_cast<RadarIndex>(i)));
    r.served.push_back(p->radar_health()[i].plots_served_by_track);
  }
  r.tracks_rejected = p->counters().tracks_rejected;
  return r;
}

/// Bit-equal estimates (every term, σ and status) and equal served counts.
inline void ExpectSameRun(const LinkedRun& got, const LinkedRun& want) {
  ASSERT_EQ(got.estimates.size(), want.estimates.size());
  for (std::size_t i = 0; i < got.estimates.size(); ++i) {
    const RadarEstimate& a = got.estimates[i];
    const RadarEstimate& b = want.estimates[i];
    EXPECT_EQ(a.status, b.status) << "radar " << i;
    EXPECT_EQ(a.bias.range_bias_m, b.bias.range_bias_m) << "radar " << i;
    EXPECT_EQ(a.bias.range_gain, b.bias.range_gain) << "radar " << i;
    EXPECT_EQ(a.bias.azimuth_bias_rad, b.bias.azimuth_bias_rad) << "radar " << i;
    EXPECT_EQ(a.time_bias_s, b.time_bias_s) << "radar " << i;
    EXPECT_EQ(a.covariance, b.covariance) << "radar " << i;
    EXPECT_EQ(got.served[i], want.served[i]) << "radar " << i;
  }
}

}  // namespace ssrbias::test
