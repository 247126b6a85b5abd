// The paper's flat simplification against the WGS-84 geometry, on the same
// wgs84 data: prints a markdown table of the systematic error each
// processing leaves in every bias term (README "WGS-84").
//
//   geo_flat_vs_wgs84 [--scenario S.yaml] [--runs N] [--seed S] [--check]
//
// --check (how ctest runs it, geo.flat_vs_wgs84_table) asserts what the
// README's table says, and exits 1 when a claim fails:
//   - wgs84 leaves no systematic error: |mean| ≤ 3 standard errors in every
//     term of every radar;
//   - the paper's flat model does: ΔR off by more than 50 m and Δθ by more
//     than 0.1°, each more than 10 standard errors from zero;
//   - that azimuth error is the meridian convergence: the convergence
//     correction removes at least 90 % of it.
//
// Data: SimulateWgs84 on the scenario (exact ECEF forward model), N runs with
// fixed seeds (noise and antenna phases redrawn). Transponder delays are set
// to zero so that the table shows geometry only (a delay the prior pulls
// towards 0 leaks into ΔR whatever the geometry: docs/design.md, "What the paper's
// method leaves open").
// Processing, the same plots and tracks each time:
//   wgs84       the service's wgs84 projection (slant range, Mode C height,
//               ellipsoid, stereographic plane);
//   flat        the paper's model: radars at their system-plane positions,
//               slant range used as ground range, azimuth (from true north)
//               used as a grid bearing (FlatProjection);
//   +slant      flat earth, slant range reduced to ground range with Mode C,
//               D = sqrt(ρ² − (h − h_r)²);
//   +slant+conv also the azimuth turned to grid north by the site's meridian
//               convergence γ (grid bearing = θ − γ): the best a flat model
//               does; what is left is earth curvature.
// "Systematic error" = mean over the runs of (estimate − truth) after the
// last block, ± its standard error (std/√N).
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/geo/mode_c_height.hpp"
#include "ssrbias/sim/wgs84_scenario_yaml.hpp"
#include "ssrbias/sim/wgs84_simulate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace ssrbias;

// Flat earth with Mode C slant-range reduction: p = site + D(sin β, cos β),
// D = sqrt(ρ² − Δh²), Δh = h − h_r (h from Mode C as the wgs84 projection
// converts it; the fallback height without); β = θ − γ_site with the
// convergence correction, else β = θ.
class FlatSlantProjection final : public PlaneProjection {
 public:
  FlatSlantProjection(const std::vector<RadarSite>& radars, const geo::Wgs84Projection& heights, bool convergence)
      : heights_(heights) {
    for (const auto& r : radars) {
      sites_.emplace_back(r.x_m, r.y_m);
      alt_.push_back(r.alt_m);
      gamma_.push_back(convergence ? heights.plane().Convergence(r.lat_deg, r.lon_deg) : 0.0);
    }
  }
  Projected Project(RadarIndex r, double rho, double th, double height_m) const override {
    const double dh = heights_.EllipsoidHeight(height_m) - alt_[r];
    const double D = std::sqrt(std::max(rho * rho - dh * dh, 1.0));
    const Vec2 u(std::sin(th - gamma_[r]), std::cos(th - gamma_[r]));
    Projected out;
    out.p = sites_[r] + D * u;
    out.dp_drange = (rho / D) * u;
    out.dp_dazimuth = D * Vec2(u.y(), -u.x());
    return out;
  }
  void Measure(RadarIndex r, const Vec2& p, double height_m, double* rho, double* th) const override {
    const Vec2 d = p - sites_[r];
    const double dh = heights_.EllipsoidHeight(height_m) - alt_[r];
    *rho = std::sqrt(d.squaredNorm() + dh * dh);
    double a = std::atan2(d.x(), d.y()) + gamma_[r];
    a = std::fmod(a, 2 * kPi);
    *th = a < 0 ? a + 2 * kPi : a;
  }

 private:
  const geo::Wgs84Projection& heights_;
  std::vector<Vec2> sites_;
  std::vector<double> alt_, gamma_;
};

struct Acc {
  std::vector<double> sum, sum2;
  int n = 0;
  void Add(const std::vector<double>& e) {
    if (sum.empty()) sum.assign(e.size(), 0.0), sum2.assign(e.size(), 0.0);
    for (std::size_t i = 0; i < e.size(); ++i) sum[i] += e[i], sum2[i] += e[i] * e[i];
    ++n;
  }
  [[nodiscard]] double Mean(std::size_t i) const { return sum[i] / n; }
  [[nodiscard]] double StdErr(std::size_t i) const {
    const double m = Mean(i);
    return n > 1 ? std::sqrt(std::max(0.0, (sum2[i] / n - m * m) * n / (n - 1)) / n) : 0.0;
  }
};

std::vector<double> RunOnce(const sim::SimOutput& out, std::shared_ptr<const PlaneProjection> proj) {
  Pipeline p(out.options, std::move(proj));
  for (const auto& id : out.aircraft_ids) p.aircraft().Intern(id);
  std::size_t ti = 0;
  CorrectedPlot c;
  for (const auto& pl : out.plots) {
    while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p.OnTrack(out.tracks[ti++]);
    (void)p.Process(pl, &c);
  }
  p.Finish();
  std::vector<double> err;
  for (std::size_t r = 0; r < out.radar_biases.size(); ++r) {
    const Vec3 e = p.radar_estimate(static_cast<RadarIndex>(r)).bias.vec() - out.radar_biases[r].vec();
    for (int k = 0; k < 3; ++k) err.push_back(e[k]);
  }
  return err;
}

std::string Cell(const Acc& a, std::size_t i, int term) {
  char buf[96];
  const double m = a.Mean(i), s = a.StdErr(i);
  if (term == kRangeBias) std::snprintf(buf, sizeof buf, "%+.1f ± %.1f m", m, s);
  if (term == kRangeGain) std::snprintf(buf, sizeof buf, "%+.2f ± %.2f ×10⁻⁴", m * 1e4, s * 1e4);
  if (term == kAzimuthBias) std::snprintf(buf, sizeof buf, "%+.4f ± %.4f°", m * kRadToDeg, s * kRadToDeg);
  return buf;
}

// One claim of the README's table; prints it and returns whether it holds.
bool Claim(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  return ok;
}

// The README's claims about the table (see the header); returns the number that fail.
int Check(const std::vector<RadarSite>& sites, const Acc& wgs84, const Acc& flat, const Acc& conv) {
  const char* names[3] = {"ΔR", "K", "Δθ"};
  int failed = 0;
  char buf[256];
  std::printf("\n");
  for (std::size_t r = 0; r < sites.size(); ++r) {
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = 3 * r + k;
      const double m = wgs84.Mean(i), se = wgs84.StdErr(i);
      std::snprintf(buf, sizeof buf, "%s %s wgs84: |mean| %.3g <= 3 standard errors (%.3g)", sites[r].id.c_str(),
                    names[k], std::abs(m), 3.0 * se);
      failed += !Claim(std::abs(m) <= 3.0 * se, buf);
    }
    const std::size_t ir = 3 * r + kRangeBias, ia = 3 * r + kAzimuthBias;
    const double fr = flat.Mean(ir), fa = flat.Mean(ia);
    std::snprintf(buf, sizeof buf, "%s ΔR flat: |mean| %.1f m > 50 m and > 10 standard errors (%.1f m)",
                  sites[r].id.c_str(), std::abs(fr), 10.0 * flat.StdErr(ir));
    failed += !Claim(std::abs(fr) > 50.0 && std::abs(fr) > 10.0 * flat.StdErr(ir), buf);
    std::snprintf(buf, sizeof buf, "%s Δθ flat: |mean| %.4f° > 0.1° and > 10 standard errors (%.4f°)",
                  sites[r].id.c_str(), std::abs(fa) * kRadToDeg, 10.0 * flat.StdErr(ia) * kRadToDeg);
    failed += !Claim(std::abs(fa) > 0.1 * kDegToRad && std::abs(fa) > 10.0 * flat.StdErr(ia), buf);
    std::snprintf(buf, sizeof buf, "%s Δθ flat + convergence: |mean| %.4f° < 10 %% of flat's", sites[r].id.c_str(),
                  std::abs(conv.Mean(ia)) * kRadToDeg);
    failed += !Claim(std::abs(conv.Mean(ia)) < 0.1 * std::abs(fa), buf);
  }
  return failed;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario = SSRBIAS_SOURCE_DIR "/config/scenarios/paper_2radar_wgs84.yaml";
  int runs = 30;
  std::uint64_t seed = 50000;
  bool check = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << "usage: geo_flat_vs_wgs84 [--scenario S.yaml] [--runs N] [--seed S] [--check]\n"
                   "Markdown table: systematic error in each bias term, wgs84 vs the paper's flat model.\n"
                   "--check: exit 1 unless the table shows what the README says (wgs84 unbiased,\n"
                   "flat biased in range and azimuth, the azimuth bias the meridian convergence).\n";
      return 0;
    } else if (a == "--scenario" && i + 1 < argc) {
      scenario = argv[++i];
    } else if (a == "--check") {
      check = true;
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::cerr << "geo_flat_vs_wgs84: unknown argument '" << a << "' (--help)\n";
      return 2;
    }
  }
  if (runs < 1 || (check && runs < 2)) {
    std::cerr << "geo_flat_vs_wgs84: --runs must be >= 1 (>= 2 with --check: standard errors)\n";
    return 2;
  }
  sim::Wgs84ScenarioFile file;
  try {
    file = sim::LoadWgs84ScenarioFile(scenario);
  } catch (const std::exception& e) {
    std::cerr << "geo_flat_vs_wgs84: " << e.what() << "\n";
    return 2;
  }
  sim::Wgs84Scenario& sc = file.scenario;
  for (auto& a : sc.base.aircraft) a.transponder_bias_m = 0.0;
  sc.base.random_aircraft.transponder_sigma_m = 0.0;
  const auto wgs84 = sim::ServiceProjection(sc);
  std::vector<RadarSite> sites;
  for (const auto& r : sc.base.radars) sites.push_back(r.site);
  const auto flat = std::make_shared<const FlatProjection>(sites);
  const auto flat_slant = std::make_shared<const FlatSlantProjection>(sites, *wgs84, false);
  const auto flat_conv = std::make_shared<const FlatSlantProjection>(sites, *wgs84, true);

  Acc a_w, a_f, a_s, a_c;
  std::size_t plots = 0;
  for (int run = 0; run < runs; ++run) {
    const sim::Wgs84SimOutput w = sim::SimulateWgs84(sc, seed + run);
    plots += w.sim.plots.size();
    a_w.Add(RunOnce(w.sim, wgs84));
    a_f.Add(RunOnce(w.sim, flat));
    a_s.Add(RunOnce(w.sim, flat_slant));
    a_c.Add(RunOnce(w.sim, flat_conv));
  }

  std::printf("Systematic error (mean of estimate − truth over %d runs ± standard error) after %.0f s, %s, "
              "%.0f plots/run, delays 0.\n\n",
              runs, sc.base.duration_s, scenario.substr(scenario.rfind('/') + 1).c_str(),
              static_cast<double>(plots) / runs);
  std::printf("| radar | term | truth | wgs84 | flat (paper) | flat + slant reduction | flat + slant + convergence |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  const char* names[3] = {"ΔR", "K", "Δθ"};
  for (std::size_t r = 0; r < sites.size(); ++r) {
    const RadarBias& b = sc.base.radars[r].bias;
    for (int k = 0; k < 3; ++k) {
      char truth[64];
      if (k == kRangeBias) std::snprintf(truth, sizeof truth, "%.0f m", b.range_bias_m);
      if (k == kRangeGain) std::snprintf(truth, sizeof truth, "%.2f ×10⁻⁴", b.range_gain * 1e4);
      if (k == kAzimuthBias) std::snprintf(truth, sizeof truth, "%.3f°", b.azimuth_bias_rad * kRadToDeg);
      const std::size_t i = 3 * r + k;
      std::printf("| %s | %s | %s | %s | %s | %s | %s |\n", sites[r].id.c_str(), names[k], truth,
                  Cell(a_w, i, k).c_str(), Cell(a_f, i, k).c_str(), Cell(a_s, i, k).c_str(), Cell(a_c, i, k).c_str());
    }
  }
  if (check) {
    const int failed = Check(sites, a_w, a_f, a_c);
    if (failed > 0) {
      std::printf("%d claim(s) of the README's WGS-84 table do not hold\n", failed);
      return 1;
    }
  }
  return 0;
}
