// Radar pair selection (paper §5) and the pairing gap rule.
#include "ssrbias/core/radar_pairs.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias {

double PairMaxGapS(const EstimationOptions& e, const RadarSite& a, const RadarSite& b) {
  return e.pair_max_gap_s > 0 ? e.pair_max_gap_s : std::max(a.scan_period_s, b.scan_period_s);
}

RadarPairs::RadarPairs(const PipelineOptions& options) {
  const auto& rs = options.network.radars;
  const int n = static_cast<int>(rs.size());
  n_ = n;
  index_.assign(static_cast<std::size_t>(n) * n, -1);
  auto distance = [&](int a, int b) { return std::hypot(rs[a].x_m - rs[b].x_m, rs[a].y_m - rs[b].y_m); };
  auto overlap = [&](int a, int b) { return distance(a, b) < rs[a].max_range_m + rs[b].max_range_m; };
  auto add = [&](int a, int b, bool fa, bool fb) {
    if (a > b) {
      std::swap(a, b);
      std::swap(fa, fb);
    }
    int& idx = index_[a * n + b];
    if (idx >= 0) {
      pairs_[idx].for_i = pairs_[idx].for_i || fa;
      pairs_[idx].for_j = pairs_[idx].for_j || fb;
      return;
    }
    pairs_.push_back({a, b, fa, fb, PairMaxGapS(options.estimation, rs[a], rs[b])});
    idx = static_cast<int>(pairs_.size()) - 1;
    index_[b * n + a] = idx;
  };
  // The nearest radar to a that overlaps it (and passes `ok`), -1 if none.
  auto nearest = [&](int a, auto ok) {
    int best = -1;
    double bd = 0;
    for (int b = 0; b < n; ++b) {
      if (b == a || !ok(b) || !overlap(a, b)) continue;
      const double d = distance(a, b);
      if (best < 0 || d < bd) best = b, bd = d;
    }
    return best;
  };
  switch (options.estimation.pairs) {
    case PairSelection::kAll:
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
          if (overlap(a, b)) add(a, b, true, true);
      break;
    case PairSelection::kDisjoint: {
      // Greedy: closest unpaired radars first (most overlapped coverage).
      std::vector<char> taken(n, 0);
      for (int a = 0; a < n; ++a) {
        if (taken[a]) continue;
        const int best = nearest(a, [&](int b) { return !taken[b]; });
        if (best >= 0) {
          taken[a] = taken[best] = 1;
          add(a, best, true, true);
        }
      }
      break;
    }
    case PairSelection::kAdjacent:
      // Each radar with its nearest neighbour; that pair estimates the first one.
      for (int a = 0; a < n; ++a) {
        const int best = nearest(a, [](int) { return true; });
        if (best >= 0) add(a, best, true, false);
      }
      break;
  }
}

}  // namespace ssrbias
