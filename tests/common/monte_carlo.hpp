// Shared by the Monte Carlo tests: the NEES acceptance band and feeding a
// simulated run through a Pipeline exactly as the offline replay does.
#pragma once

#include "ssrbias/core/pipeline.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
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

/// The three terms of a radar, as the tests print them.
inline const char* const kRadarTerm[3] = {"range_bias", "range_gain", "azimuth_bias"};

/// Each radar's σ_R and σ_θ, in site order (the ADS-B judge takes them).
inline void RadarSigmas(const std::vector<RadarSite>& sites, std::vector<double>* sigma_range_m,
                        std::vector<double>* sigma_azimuth_rad) {
  sigma_range_m->clear();
  sigma_azimuth_rad->clear();
  for (const RadarSite& r : sites) {
    sigma_range_m->push_back(r.sigma_range_m);
    sigma_azimuth_rad->push_back(r.sigma_azimuth_rad);
  }
}

/// Radar estimates against their truth over Monte Carlo runs, per term
/// (3 per radar, term 3r + k): squared error, error, the bound's variance
/// and the reported variance, summed; and the pooled NEES (3 dof each).
struct RadarErrorStats {
  explicit RadarErrorStats(int radars)
      : se(3 * radars, 0.0), err(3 * radars, 0.0), crlb(3 * radars, 0.0), sigma2(3 * radars, 0.0) {}
  std::vector<double> se, err, crlb, sigma2;
  double nees = 0.0;
  int nees_n = 0;

  /// Adds radar r's estimate; `bound` (optional) is the Cramér–Rao
  /// covariance of the whole network, radar r's terms at 3r.
  Vec3 Add(int r, const RadarEstimate& e, const RadarBias& truth, const Eigen::MatrixXd* bound = nullptr) {
    const Vec3 d = e.bias.vec() - truth.vec();
    nees += d.dot(e.covariance.ldlt().solve(d));
    nees_n++;
    for (int k = 0; k < 3; ++k) {
      const int i = 3 * r + k;
      se[i] += d[k] * d[k];
      err[i] += d[k];
      sigma2[i] += e.covariance(k, k);
      if (bound != nullptr) crlb[i] += (*bound)(i, i);
    }
    return d;
  }
  [[nodiscard]] double Nees() const { return nees / nees_n; }
  [[nodiscard]] double Rmse(std::size_t i, int runs) const { return std::sqrt(se[i] / runs); }
  [[nodiscard]] double Bound(std::size_t i, int runs) const { return std::sqrt(crlb[i] / runs); }
  [[nodiscard]] double Sigma(std::size_t i, int runs) const { return std::sqrt(sigma2[i] / runs); }

  /// Prints RMSE, bound and ratio per term and expects RMSE ≤ factor × bound.
  void ExpectAtBound(int runs, double factor) const {
    for (std::size_t i = 0; i < se.size(); ++i) {
      const double rmse = Rmse(i, runs), bound = Bound(i, runs);
      std::printf("R%zu %-12s RMSE %.4g  CRLB %.4g  ratio %.3f\n", i / 3 + 1, kRadarTerm[i % 3], rmse, bound,
                  rmse / bound);
      EXPECT_LE(rmse, factor * bound) << "R" << i / 3 + 1 << " " << kRadarTerm[i % 3];
    }
  }
  /// Prints the NEES with its 95% band and expects it inside.
  void ExpectNeesInBand(const char* what = "radar") const {
    const auto [lo, hi] = NeesBand(nees_n, 3);
    std::printf("%s NEES %.3f  95%% band [%.3f, %.3f]\n", what, Nees(), lo, hi);
    EXPECT_GT(Nees(), lo) << what;
    EXPECT_LT(Nees(), hi) << what;
  }
};

/// Scalar estimates (transponder delays) against their truth.
struct ScalarErrorStats {
  double se = 0.0, nees = 0.0;
  int n = 0, in3 = 0;
  void Add(double estimate, double truth, double sigma) {
    const double d = estimate - truth;
    se += d * d;
    nees += d * d / (sigma * sigma);
    in3 += std::abs(d) <= 3.0 * sigma;
    n++;
  }
  [[nodiscard]] double Rmse() const { return std::sqrt(se / n); }
  [[nodiscard]] double Nees() const { return nees / n; }
};

}  // namespace ssrbias::test
