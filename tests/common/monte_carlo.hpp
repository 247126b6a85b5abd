// Shared by the Monte Carlo tests: the NEES acceptance band and feeding a
// simulated run through a Pipeline exactly as the offline replay does.
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace ssrbias::test {

/// Two-sided 95% band of the mean of m independent χ²(k) values
/// (Wilson–Hilferty approximation of the χ²(m·k) quantiles).
inline std::pair<double, double> NeesBand(int m, int k) {
  const double n = static_cast<double>(m) * k;
  auto q = [n](double z) {
    const double a = 2.0 / (9.0 * n);
    const double c = 1.0 - a + z * std::sqrt(a);
    return n * c * c * c;
  };
  return {q(-1.959964) / m, q(1.959964) / m};
}

/// Interns the identities in index order, feeds plots and tracks merged by
/// time (a track at or before a plot's time first), then Finish(); `on_block`
/// (optional) sees every block report.
inline void Feed(const std::vector<std::string>& aircraft_ids, const std::vector<Plot>& plots,
                 const std::vector<TrackState>& tracks, Pipeline* p,
                 const std::function<void(const BlockReport&)>& on_block = {}) {
  auto drain = [&] {
    if (!p->has_reports()) return;
    for (const BlockReport& b : p->TakeReports())
      if (on_block) on_block(b);
  };
  for (const auto& id : aircraft_ids) p->aircraft().Intern(id);
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : plots) {
    while (ti < tracks.size() && tracks[ti].time_s <= pl.time_s) p->OnTrack(tracks[ti++]);
    (void)p->Process(pl, &c);
    drain();
  }
  p->Finish();
  drain();
}

}  // namespace ssrbias::test
