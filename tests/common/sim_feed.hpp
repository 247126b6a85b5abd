// Shared by the tests that feed simulated runs with ADS-B: the plots with the
// Mode S address the readers give them, and the plots, tracks and reports
// merged as the offline replay (or a live feed) delivers them.
#pragma once

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/adsb_sim.hpp"
#include "ssrbias/sim/simulate.hpp"

#include <vector>

namespace ssrbias::test {

/// The run's plots with their aircraft's Mode S address (as the CSV and
/// ASTERIX readers set it), only those of `only_radar` when ≥ 0.
inline std::vector<Plot> PlotsWithAddress(const sim::SimOutput& out, int only_radar = -1) {
  std::vector<Plot> v;
  v.reserve(out.plots.size());
  for (Plot p : out.plots) {
    if (only_radar >= 0 && p.radar != only_radar) continue;
    if (p.aircraft >= 0) p.mode_s = sim::ParseModeS(out.aircraft[static_cast<std::size_t>(p.aircraft)].spec.mode_s);
    v.push_back(p);
  }
  return v;
}

/// As the offline replay does: the reports up to adsb.max_gap_s ahead of
/// each plot, then Finish() and the judge. live = true: as a live feed
/// delivers them, each report after the plots of its time.
inline void FeedWithAdsb(const sim::SimOutput& out, const std::vector<Plot>& plots,
                         const std::vector<AdsbReport>& reports, Pipeline* p, bool live = false) {
  for (const auto& id : out.aircraft_ids) p->aircraft().Intern(id);
  const double ahead = live ? -1e-9 : p->options().adsb.max_gap_s;
  std::size_t ti = 0, k = 0;
  CorrectedPlot c;
  for (const Plot& pl : plots) {
    while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p->OnTrack(out.tracks[ti++]);
    for (; k < reports.size() && reports[k].time_s <= pl.time_s + ahead; ++k) (void)p->OnAdsb(reports[k]);
    (void)p->Process(pl, &c);
    (void)p->TakeReports();
  }
  for (; k < reports.size(); ++k) (void)p->OnAdsb(reports[k]);
  p->Finish();
  p->JudgeAdsb();
}

}  // namespace ssrbias::test
