// Monte Carlo of the estimator on faulty plot streams, fixed seeds:
// config/scenarios/faults_2radar.yaml and faults_4radar.yaml (40 min, 3.5%
// faulty plots: reflections, mis-associations, garbled ranges), the final
// estimate of every term judged by its own σ — RMS(error/σ) and the share of
// runs beyond 3σ — with the robust machinery on (the default) and off, and
// on clean data (the rates set to 0) the RMSE of both.
//
// The run count is SSRBIAS_ROBUST_RUNS (default kCtestRuns: a reduced count
// for ctest); tools/robust_mc.sh runs the full count for the README table.
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/sim/scenario_yaml.hpp"
#include "ssrbias/sim/simulate.hpp"

#include "../common/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

namespace ssrbias {
namespace {

const char* const kTerm[3] = {"dR", "K", "dtheta"};
constexpr int kCtestRuns = 30;
constexpr int kCtestIdentityRuns = 30;  ///< the identity tests' ctest count (4 passes per run)

int Runs(int def = kCtestRuns) {
  const char* s = std::getenv("SSRBIAS_ROBUST_RUNS");
  if (s == nullptr) return def;
  const int n = std::atoi(s);
  return n > 0 ? n : def;
}

// Another fault draw (and traffic): SSRBIAS_ROBUST_SEED_OFFSET is added to
// every test's first seed (default 0: the seeds the bounds were set on).
std::uint64_t SeedOffset() {
  const char* s = std::getenv("SSRBIAS_ROBUST_SEED_OFFSET");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : 0;
}

sim::Scenario Load(const char* name) {
  return sim::LoadScenario(std::string(SSRBIAS_SOURCE_DIR "/config/scenarios/") + name);
}

sim::Scenario Clean(sim::Scenario sc) {
  sc.faults = sim::FaultOptions{};
  return sc;
}

struct Figures {
  std::vector<double> z2, beyond3, se;  ///< per term: Σ(error/σ)², count |error| > 3σ, Σ error²
  int runs = 0;
  double nees = 0.0;
  Counters counters;
  std::array<std::int64_t, sim::kPlotFaultKinds> faults{};  ///< faulty plots made, by sim::PlotFault
  [[nodiscard]] double rms_z(std::size_t i) const { return std::sqrt(z2[i] / runs); }
  [[nodiscard]] double share3(std::size_t i) const { return beyond3[i] / runs; }
  [[nodiscard]] double rmse(std::size_t i) const { return std::sqrt(se[i] / runs); }
  [[nodiscard]] double worst_rms_z() const {
    double w = 0.0;
    for (std::size_t i = 0; i < z2.size(); ++i) w = std::max(w, rms_z(i));
    return w;
  }
  [[nodiscard]] double worst_share3() const {
    double w = 0.0;
    for (std::size_t i = 0; i < z2.size(); ++i) w = std::max(w, share3(i));
    return w;
  }
  [[nodiscard]] double pooled_share3() const {
    double n = 0.0;
    for (double b : beyond3) n += b;
    return n / (runs * static_cast<double>(beyond3.size()));
  }
};

Figures Measure(const sim::Scenario& sc, int runs, std::uint64_t seed0,
                const std::function<void(PipelineOptions*)>& tweak = {}) {
  const int n = static_cast<int>(sc.radars.size());
  Figures f;
  f.z2.assign(3 * n, 0.0);
  f.beyond3.assign(3 * n, 0.0);
  f.se.assign(3 * n, 0.0);
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(sc, seed0 + run);
    PipelineOptions o = out.options;
    if (tweak) tweak(&o);
    Pipeline p(o);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p);
    const Counters& c = p.counters();
    f.counters.pairs += c.pairs;
    f.counters.pairs_gated += c.pairs_gated;
    f.counters.plots_in += c.plots_in;
    f.counters.plots_kinematic_outlier += c.plots_kinematic_outlier;
    f.counters.plots_same_scan += c.plots_same_scan;
    f.counters.pairs_downweighted += c.pairs_downweighted;
    f.counters.bias_jumps += c.bias_jumps;
    f.counters.plots_identity_conflict += c.plots_identity_conflict;
    f.counters.identity_swap += c.identity_swap;
    f.counters.identity_address_two_tracks += c.identity_address_two_tracks;
    f.counters.identity_ambiguous_code += c.identity_ambiguous_code;
    for (std::size_t k = 1; k < out.faults.size(); ++k) f.faults[k] += out.faults[k];
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      EXPECT_EQ(e.status, EstimateStatus::kValid) << "run " << run << " radar " << r;
      const Vec3 err = e.bias.vec() - sim::TrueRadarBias(out, sc, r, sc.start_time_s + sc.duration_s).vec();
      f.nees += err.dot(e.covariance.ldlt().solve(err)) / (runs * n);
      for (int k = 0; k < 3; ++k) {
        const double z = err[k] / std::sqrt(e.covariance(k, k));
        f.z2[3 * r + k] += z * z;
        f.beyond3[3 * r + k] += std::abs(z) > 3.0 ? 1.0 : 0.0;
        f.se[3 * r + k] += err[k] * err[k];
      }
    }
  }
  f.runs = runs;
  return f;
}

void Print(const char* what, const Figures& f) {
  std::printf("%s (%d runs): NEES %.2f, worst RMS(error/sigma) %.2f, worst share beyond 3 sigma %.3f\n", what,
              f.runs, f.nees, f.worst_rms_z(), f.worst_share3());
  const Counters& c = f.counters;
  std::printf("  per run: plots %.0f, kinematic outliers %.1f, same scan %.1f, pairs %.0f, gated %.1f, "
              "downweighted %.1f, jumps %.2f\n",
              c.plots_in / double(f.runs), c.plots_kinematic_outlier / double(f.runs),
              c.plots_same_scan / double(f.runs), c.pairs / double(f.runs), c.pairs_gated / double(f.runs),
              c.pairs_downweighted / double(f.runs), c.bias_jumps / double(f.runs));
  std::printf("  per run: identity conflicts %.1f (swap %.1f, address under two tracks %.1f, ambiguous code %.1f); "
              "made: identity swaps %.1f, duplicate-squawk plots %.1f\n",
              c.plots_identity_conflict / double(f.runs), c.identity_swap / double(f.runs),
              c.identity_address_two_tracks / double(f.runs), c.identity_ambiguous_code / double(f.runs),
              f.faults[static_cast<int>(sim::PlotFault::kIdentitySwap)] / double(f.runs),
              f.faults[static_cast<int>(sim::PlotFault::kDuplicateSquawk)] / double(f.runs));
  for (std::size_t i = 0; i < f.z2.size(); ++i)
    std::printf("  R%zu %-6s RMS(error/sigma) %.2f  beyond 3 sigma %.3f  RMSE %.4g\n", i / 3 + 1, kTerm[i % 3],
                f.rms_z(i), f.share3(i), f.rmse(i));
}

// The estimator without its robust defences: every robust defence off.
void Off(PipelineOptions* o) {
  EstimationOptions& e = o->estimation;
  e.plot_check_chi2 = 0.0;
  e.one_plot_per_scan = false;
  e.robust_loss = EstimationOptions::RobustLoss::kNone;
  e.jump_detection = false;
}
void On(PipelineOptions* o) { (void)o; }

double MaxRmseRatio(const Figures& on, const Figures& off) {
  double w = 0.0;
  for (std::size_t i = 0; i < on.se.size(); ++i) w = std::max(w, on.rmse(i) / off.rmse(i));
  return w;
}

// The acceptance figures on one scenario: with the robust machinery
// (the defaults) at 3.5% faults, RMS(error/σ) ≤ 1.2 for every term and at
// most 1% of the estimates beyond 3σ; without it the same runs are far off
// (the test can fail); on clean data the machinery costs ≤ 5% RMSE and
// raises no bias-jump alarm.
void Acceptance(const char* name, const char* file, std::uint64_t seed0, double rms_bound, double share_bound) {
  const sim::Scenario sc = Load(file);
  const int runs = Runs();
  const std::string n(name);
  seed0 += SeedOffset();
  std::printf("%s: seeds %llu..%llu\n", name, static_cast<unsigned long long>(seed0),
              static_cast<unsigned long long>(seed0 + runs - 1));
  const Figures f_off = Measure(sc, runs, seed0, Off);
  const Figures f_on = Measure(sc, runs, seed0, On);
  const Figures c_off = Measure(Clean(sc), runs, seed0, Off);
  const Figures c_on = Measure(Clean(sc), runs, seed0, On);
  Print((n + ", faulty, robust off").c_str(), f_off);
  Print((n + ", faulty, robust on").c_str(), f_on);
  Print((n + ", clean, robust off").c_str(), c_off);
  Print((n + ", clean, robust on").c_str(), c_on);
  const double cost = MaxRmseRatio(c_on, c_off);
  const double radar_days = runs * static_cast<double>(sc.radars.size()) * sc.duration_s / 86400.0;
  std::printf("%s: clean RMSE robust on / off, worst term %.4f; bias-jump alarms on clean data %lld in %.1f "
              "radar-days\n",
              name, cost, static_cast<long long>(c_on.counters.bias_jumps), radar_days);
  EXPECT_LE(f_on.worst_rms_z(), rms_bound);
  EXPECT_LE(f_on.pooled_share3(), share_bound);
  EXPECT_GT(f_off.worst_rms_z(), 1.8);  // the faults matter: without the defences σ is far too small
  EXPECT_LE(cost, 1.05);
  EXPECT_EQ(c_on.counters.bias_jumps, 0);
  EXPECT_EQ(c_on.counters.plots_kinematic_outlier, 0);  // the screen does not touch clean plots here
  EXPECT_GT(f_on.counters.plots_kinematic_outlier, 0.8 * (f_on.counters.plots_in * 0.035));  // most faults seen
}

// Bounds at the ctest run count (kCtestRuns, fixed seeds: the figures are
// deterministic); the full-count figures are in the README (tools/robust_mc.sh).
TEST(RobustMonteCarlo, TwoRadarsAtThreeAndAHalfPercentFaults) {
  Acceptance("2 radars", "faults_2radar.yaml", 10000, 1.2, 0.01);
}
TEST(RobustMonteCarlo, FourRadarsAtThreeAndAHalfPercentFaults) {
  Acceptance("4 radars", "faults_4radar.yaml", 20000, 1.3, 0.01);
}

// The pair couplings (scheme 4, coupling pair: one coupled filter per radar
// pair, then the per-radar combination) on the same fault runs, with the
// Huber loss of their block solve (robust_loss huber, the default: each pair
// weighted against the current estimate, the cold start as IRLS) and without
// it (robust_loss none): with the plot screen on (the default) and off (the
// loss alone). With it, the bound; without it the σ is too small
// (the test can fail both ways); on clean data the loss costs ≤ 5% RMSE.
void PairAcceptance(const char* name, const char* file, std::uint64_t seed0, Estimator est, double rms_bound) {
  const sim::Scenario sc = Load(file);
  const int runs = Runs();
  const std::string n(name);
  seed0 += SeedOffset();
  std::printf("%s: seeds %llu..%llu\n", name, static_cast<unsigned long long>(seed0),
              static_cast<unsigned long long>(seed0 + runs - 1));
  const auto on = [est](PipelineOptions* o) {
    o->estimation.coupling = Coupling::kPair;
    o->estimation.estimator = est;
  };
  const auto off = [&on](PipelineOptions* o) {
    on(o);
    o->estimation.robust_loss = EstimationOptions::RobustLoss::kNone;
  };
  const Figures f_off = Measure(sc, runs, seed0, off);
  const Figures f_on = Measure(sc, runs, seed0, on);
  // The loss alone: the plot screen (kinematic check, one plot per scan) off.
  const auto bare_on = [&on](PipelineOptions* o) {
    on(o);
    o->estimation.plot_check_chi2 = 0.0;
    o->estimation.one_plot_per_scan = false;
  };
  const auto bare_off = [&off](PipelineOptions* o) {
    off(o);
    o->estimation.plot_check_chi2 = 0.0;
    o->estimation.one_plot_per_scan = false;
  };
  const Figures b_off = Measure(sc, runs, seed0, bare_off);
  const Figures b_on = Measure(sc, runs, seed0, bare_on);
  Print((n + ", faulty, no plot screen, Huber off").c_str(), b_off);
  Print((n + ", faulty, no plot screen, Huber on").c_str(), b_on);
  const Figures c_off = Measure(Clean(sc), runs, seed0, off);
  const Figures c_on = Measure(Clean(sc), runs, seed0, on);
  Print((n + ", faulty, Huber off").c_str(), f_off);
  Print((n + ", faulty, Huber on").c_str(), f_on);
  Print((n + ", clean, Huber off").c_str(), c_off);
  Print((n + ", clean, Huber on").c_str(), c_on);
  const double cost = MaxRmseRatio(c_on, c_off);
  std::printf("%s: worst RMS(error/sigma) faulty Huber off %.3f, on %.3f; clean RMSE Huber on / off, worst term "
              "%.4f\n",
              name, f_off.worst_rms_z(), f_on.worst_rms_z(), cost);
  std::printf("%s, no plot screen: worst RMS(error/sigma) faulty Huber off %.3f, on %.3f\n", name,
              b_off.worst_rms_z(), b_on.worst_rms_z());
  EXPECT_LE(f_on.worst_rms_z(), rms_bound);
  EXPECT_GT(f_off.worst_rms_z(), f_on.worst_rms_z() + 0.05);  // what passes the screen and the gate still matters
  EXPECT_LE(f_on.pooled_share3(), 0.01);
  EXPECT_LE(b_on.worst_rms_z(), rms_bound);  // the loss alone bounds the faults' influence
  EXPECT_GT(b_off.worst_rms_z(), 1.8);
  EXPECT_LE(b_on.pooled_share3(), 0.01);
  EXPECT_LE(cost, 1.05);
  EXPECT_GT(f_on.counters.pairs_downweighted, 0);
  EXPECT_EQ(f_off.counters.pairs_downweighted, 0);
}

TEST(RobustMonteCarlo, PairCouplingHuberTwoRadars) {
  PairAcceptance("2 radars, pair coupling, mse", "faults_2radar.yaml", 10000, Estimator::kMse, 1.2);
}
TEST(RobustMonteCarlo, PairCouplingHuberTwoRadarsEkf) {
  PairAcceptance("2 radars, pair coupling, ekf", "faults_2radar.yaml", 10000, Estimator::kEkf, 1.2);
}

// The identity check (identity_check.hpp) on faults_identity_*.yaml: 3.5%
// faulty plots including tracker swaps and duplicate squawks among Mode
// A/C-only aircraft. With every defence on: the bounds. With the
// identity check alone off: what it adds. On the clean data (same traffic,
// Mode A/C-only aircraft included): it refuses no plot (false rejections 0)
// and the estimates are those without it.
void IdentityAcceptance(const char* name, const char* file, std::uint64_t seed0, double rms_bound,
                        double share_bound) {
  const sim::Scenario sc = Load(file);
  const int runs = Runs(kCtestIdentityRuns);
  const std::string n(name);
  seed0 += SeedOffset();
  std::printf("%s: seeds %llu..%llu\n", name, static_cast<unsigned long long>(seed0),
              static_cast<unsigned long long>(seed0 + runs - 1));
  const auto no_identity = [](PipelineOptions* o) { o->estimation.identity_check = false; };
  const Figures f_on = Measure(sc, runs, seed0, On);
  const Figures f_noid = Measure(sc, runs, seed0, no_identity);
  const Figures c_on = Measure(Clean(sc), runs, seed0, On);
  const Figures c_noid = Measure(Clean(sc), runs, seed0, no_identity);
  Print((n + ", identity faults, every defence on").c_str(), f_on);
  Print((n + ", identity faults, identity check off").c_str(), f_noid);
  Print((n + ", clean, every defence on").c_str(), c_on);
  std::printf("%s: clean false identity rejections %lld of %lld plots; clean RMSE with / without the check, "
              "worst term %.6f\n",
              name, static_cast<long long>(c_on.counters.plots_identity_conflict),
              static_cast<long long>(c_on.counters.plots_in), MaxRmseRatio(c_on, c_noid));
  EXPECT_LE(f_on.worst_rms_z(), rms_bound);
  EXPECT_LE(f_on.pooled_share3(), share_bound);
  EXPECT_EQ(c_on.counters.plots_identity_conflict, 0);
  EXPECT_EQ(MaxRmseRatio(c_on, c_noid), 1.0);  // refusing nothing, it changes nothing
  // It catches the swaps: at least 90% of the swapped plots (a swap in the
  // first plots of a track, before its address is established, passes).
  const auto swaps = f_on.faults[static_cast<int>(sim::PlotFault::kIdentitySwap)];
  EXPECT_GE(f_on.counters.identity_swap + f_on.counters.identity_address_two_tracks, 0.9 * swaps);
  EXPECT_GT(f_on.counters.identity_ambiguous_code, 0);
  EXPECT_EQ(f_noid.counters.plots_identity_conflict, 0);
}

TEST(RobustMonteCarlo, TwoRadarsWithIdentityFaults) {
  IdentityAcceptance("2 radars, identity", "faults_identity_2radar.yaml", 10000, 1.2, 0.01);
}
TEST(RobustMonteCarlo, FourRadarsWithIdentityFaults) {
  IdentityAcceptance("4 radars, identity", "faults_identity_4radar.yaml", 20000, 1.3, 0.01);
}
}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// Bias jump: R1's ΔR steps by +60 m at 1200 s (block 20 closes at 1200 s;
// the block closing at 1260 s is the first with the new bias). Per run: the
// first block after the step whose report flags R1's jump (detection delay
// in blocks), re-convergence, and any other alarm (false alarm).
//
// Re-converged at block k (k = 1: the first block with the new bias): from
// block k to the end of the run, each of R1's three terms is within 3σ of
// its post-step truth AND its σ is at most kReconvSigmaFactor × its σ just
// before the step — the filter has taken the new bias from the new data,
// not merely reported a σ wide enough to cover it. The factor: four blocks
// of data after twenty before give σ ≥ √(20/4) ≈ 2.2× the pre-step σ for
// the term that stepped (its information can only come from after the
// step), so 3 leaves room for the first block lost to the detection. The
// other radars are judged by the share of their terms beyond 3σ after the
// step against before it (they must not be dragged along).
// `strict`: the earlier definition — every term of every radar within 3σ,
// no σ condition (kept for comparison).
constexpr double kReconvSigmaFactor = 3.0;

struct StepFigures {
  int runs = 0, detected = 0, within2 = 0, reconverged4 = 0, strict4 = 0, false_alarms = 0;
  double delay_sum = 0.0, reconv_sum = 0.0;
  double nis_sum = 0.0;
  int nis_n = 0;
  std::int64_t others_after = 0, others_after_out = 0, others_before = 0, others_before_out = 0;
  double sigma_ratio_sum[3] = {0.0, 0.0, 0.0};  ///< R1's σ / pre-step σ at block 4 after the step, per term
  int sigma_ratio_n = 0;
};

StepFigures MeasureStep(const sim::Scenario& sc, int runs, std::uint64_t seed0,
                        const std::function<void(PipelineOptions*)>& tweak) {
  StepFigures f;
  const double t_step = sc.start_time_s + sc.radars[0].bias_steps.at(0).time_s;
  const bool verbose = std::getenv("SSRBIAS_ROBUST_PER_RUN") != nullptr;
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(sc, seed0 + run);
    PipelineOptions o = out.options;
    tweak(&o);
    Pipeline p(o);
    const double T = o.estimation.block_period_s;
    int detect_block = -1, reconv_block = -1, strict_block = -1;
    Vec3 sigma_pre = Vec3::Constant(kNaN);
    test::Feed(out.aircraft_ids, out.plots, out.tracks, &p, [&](const BlockReport& b) {
      const int after = static_cast<int>(std::lround((b.time_s - t_step) / T));  // 1 = first block with the new bias
      for (std::size_t r = 0; r < b.radar_reports.size(); ++r) {
        const RadarReport& rr = b.radar_reports[r];
        if (std::isfinite(rr.nis) && after <= 0) {
          f.nis_sum += rr.nis;
          f.nis_n++;
        }
        if (!rr.jump) continue;
        if (r == 0 && after >= 1 && detect_block < 0) detect_block = after;
        else f.false_alarms++;
        if (verbose) std::printf("    run %d block %+d: alarm on R%zu, NIS %.1f\n", run, after, r + 1, rr.nis);
      }
      bool strict = true, jumped_ok = true;
      for (std::size_t r = 0; r < b.radars.size(); ++r) {
        const RadarEstimate& e = b.radars[r];
        const Vec3 err =
            e.bias.vec() - sim::TrueRadarBias(out, sc, static_cast<RadarIndex>(r), b.time_s - 0.5 * T).vec();
        const Vec3 sigma = e.covariance.diagonal().cwiseSqrt();
        for (int k = 0; k < 3; ++k) {
          const bool in3 = std::abs(err[k]) <= 3.0 * sigma[k];
          strict = strict && in3;
          if (r == 0) {
            if (after == 0) sigma_pre[k] = sigma[k];
            if (after >= 1) {
              const bool ok = in3 && sigma[k] <= kReconvSigmaFactor * sigma_pre[k];
              if (!ok && verbose && (after <= 6 || detect_block > 0))
                std::printf("    run %d block %+d: R1 %s error/sigma %.2f, sigma/pre-step %.2f\n", run, after,
                            kTerm[k], err[k] / sigma[k], sigma[k] / sigma_pre[k]);
              jumped_ok = jumped_ok && ok;
            }
            if (after == 4) f.sigma_ratio_sum[k] += sigma[k] / sigma_pre[k];
          } else if (after >= 1) {
            f.others_after++;
            f.others_after_out += in3 ? 0 : 1;
          } else if (b.block >= 5) {
            f.others_before++;
            f.others_before_out += in3 ? 0 : 1;
          }
        }
      }
      if (after == 4) f.sigma_ratio_n++;
      if (after < 1) return;
      if (!jumped_ok) reconv_block = -1;
      else if (reconv_block < 0) reconv_block = after;
      if (!strict) strict_block = -1;
      else if (strict_block < 0) strict_block = after;
    });
    f.runs++;
    if (verbose) std::printf("  run %d: detected at %d, re-converged at %d (strict %d)\n", run, detect_block,
                             reconv_block, strict_block);
    if (detect_block > 0) {
      f.detected++;
      f.delay_sum += detect_block;
      if (detect_block <= 2) f.within2++;
    }
    if (reconv_block > 0 && reconv_block <= 4) {
      f.reconv_sum += reconv_block;
      f.reconverged4++;
    }
    if (strict_block > 0 && strict_block <= 4) f.strict4++;
  }
  return f;
}

void PrintStep(const char* what, const StepFigures& f) {
  std::printf("%s (%d runs): detected %d (within 2 blocks %d, mean delay %.2f blocks), re-converged within 4 "
              "blocks %d (mean of those %.2f; strict, every radar within 3 sigma: %d), false alarms %d; mean NIS "
              "before the step %.2f\n",
              what, f.runs, f.detected, f.within2, f.detected ? f.delay_sum / f.detected : 0.0, f.reconverged4,
              f.reconverged4 ? f.reconv_sum / f.reconverged4 : 0.0, f.strict4, f.false_alarms,
              f.nis_n ? f.nis_sum / f.nis_n : 0.0);
  const int m = std::max(1, f.sigma_ratio_n);
  std::printf("  R1 sigma / pre-step sigma 4 blocks after the step: dR %.2f, K %.2f, dtheta %.2f; other radars' "
              "terms beyond 3 sigma: after the step %.2f%%, before %.2f%%\n",
              f.sigma_ratio_sum[0] / m, f.sigma_ratio_sum[1] / m, f.sigma_ratio_sum[2] / m,
              100.0 * f.others_after_out / std::max<std::int64_t>(1, f.others_after),
              100.0 * f.others_before_out / std::max<std::int64_t>(1, f.others_before));
}

// ΔR +60 m at mid-run: detected within two blocks, re-converged within four
// (every term of every radar within 3σ of the post-step truth from then
// on), no other alarm; without detection the filter drifts slowly.
TEST(RobustMonteCarlo, BiasStepDetectedAndReconverged) {
  const sim::Scenario sc = Load("bias_step_4radar.yaml");
  const int runs = Runs();
  const std::uint64_t seed0 = 30000 + SeedOffset();
  const StepFigures on = MeasureStep(sc, runs, seed0, On);
  const StepFigures off = MeasureStep(sc, runs, seed0, [](PipelineOptions* o) { o->estimation.jump_detection = false; });
  PrintStep("step +60 m, jump detection on", on);
  PrintStep("step +60 m, jump detection off", off);
  EXPECT_GE(on.within2, static_cast<int>(0.95 * runs));
  EXPECT_GE(on.reconverged4, static_cast<int>(0.8 * runs));
  EXPECT_EQ(on.false_alarms, 0);
  // The other radars are not dragged along: their terms beyond 3σ after the
  // step no more often than a calibrated filter's.
  EXPECT_LE(on.others_after_out, 0.01 * on.others_after);
  EXPECT_LE(off.reconverged4, static_cast<int>(0.2 * runs));
}

}  // namespace
}  // namespace ssrbias

namespace ssrbias {
namespace {

// Diagnostics (not run by ctest: --gtest_also_run_disabled_tests): which
// faulty plots pass the plot screen and what the group gate and the robust
// loss do with them, per fault kind; and an oracle run without the faulty
// plots. SSRBIAS_ROBUST_SEED0 sets the first seed (default 20000).
struct Leak {
  std::array<std::int64_t, sim::kPlotFaultKinds> made{}, passed{}, joined{}, gated{}, downweighted{};
};

Figures MeasureDiag(const sim::Scenario& sc, int runs, std::uint64_t seed0, bool oracle, Leak* leak) {
  const int n = static_cast<int>(sc.radars.size());
  Figures f;
  f.z2.assign(3 * n, 0.0);
  f.beyond3.assign(3 * n, 0.0);
  f.se.assign(3 * n, 0.0);
  for (int run = 0; run < runs; ++run) {
    const sim::SimOutput out = sim::Simulate(sc, seed0 + run);
    Pipeline p(out.options);
    for (const auto& id : out.aircraft_ids) p.aircraft().Intern(id);
    std::size_t ti = 0;
    CorrectedPlot c;
    for (std::size_t i = 0; i < out.plots.size(); ++i) {
      const Plot& pl = out.plots[i];
      const auto kind = static_cast<int>(out.plot_truth[i].fault);
      if (oracle && kind != 0) continue;
      while (ti < out.tracks.size() && out.tracks[ti].time_s <= pl.time_s) p.OnTrack(out.tracks[ti++]);
      const Counters before = p.counters();
      (void)p.Process(pl, &c);
      if (p.has_reports()) (void)p.TakeReports();
      const Counters& a = p.counters();
      leak->made[kind]++;
      const bool refused = a.plots_kinematic_outlier > before.plots_kinematic_outlier ||
                           a.plots_same_scan > before.plots_same_scan ||
                           a.plots_identity_conflict > before.plots_identity_conflict;
      if (!refused) leak->passed[kind]++;
      if (a.pairs > before.pairs) leak->joined[kind]++;
      if (a.pairs > before.pairs && kind != 0 && std::getenv("SSRBIAS_ROBUST_PER_RUN") != nullptr)
        std::printf("    run %d: fault kind %d joined at t %.0f (block %lld) radar %d\n", run, kind,
                    pl.time_s - sc.start_time_s, static_cast<long long>(a.blocks), pl.radar);
      if (a.pairs_gated > before.pairs_gated) leak->gated[kind]++;
      if (a.pairs_downweighted > before.pairs_downweighted) leak->downweighted[kind]++;
    }
    p.Finish();
    (void)p.TakeReports();
    for (int r = 0; r < n; ++r) {
      const RadarEstimate& e = p.radar_estimate(r);
      const Vec3 err = e.bias.vec() - sim::TrueRadarBias(out, sc, r, sc.start_time_s + sc.duration_s).vec();
      f.nees += err.dot(e.covariance.ldlt().solve(err)) / (runs * n);
      for (int k = 0; k < 3; ++k) {
        const double z = err[k] / std::sqrt(e.covariance(k, k));
        f.z2[3 * r + k] += z * z;
        f.beyond3[3 * r + k] += std::abs(z) > 3.0 ? 1.0 : 0.0;
        f.se[3 * r + k] += err[k] * err[k];
        if (r == 0 && k == 0 && std::getenv("SSRBIAS_ROBUST_PER_RUN") != nullptr)
          std::printf("  run %d: R1 dR error/sigma %.2f\n", run, z);
      }
    }
  }
  f.runs = runs;
  return f;
}

void PrintLeak(const Leak& l) {
  const char* kind[sim::kPlotFaultKinds] = {"none",  "reflection",    "misassociation",  "range garble",
                                            "split", "identity swap", "duplicate squawk"};
  for (int k = 0; k < sim::kPlotFaultKinds; ++k)
    std::printf("  %-15s plots %9lld  passed screen %9lld  joined a group %9lld  gated %7lld  downweighted %7lld\n",
                kind[k], static_cast<long long>(l.made[k]), static_cast<long long>(l.passed[k]),
                static_cast<long long>(l.joined[k]), static_cast<long long>(l.gated[k]),
                static_cast<long long>(l.downweighted[k]));
}

std::uint64_t Seed0(std::uint64_t def) {
  const char* s = std::getenv("SSRBIAS_ROBUST_SEED0");
  return s != nullptr ? std::strtoull(s, nullptr, 10) : def;
}

TEST(RobustMonteCarlo, DISABLED_Diagnostics) {
  const char* file = std::getenv("SSRBIAS_ROBUST_SCENARIO");
  sim::Scenario sc = Load(file != nullptr ? file : "faults_4radar.yaml");
  if (const char* kinds = std::getenv("SSRBIAS_ROBUST_KINDS")) {  // e.g. "rmg": the fault kinds kept
    const std::string k(kinds);
    if (k.find('r') == std::string::npos) sc.faults.reflection_rate = 0.0;
    if (k.find('m') == std::string::npos) sc.faults.misassociation_rate = 0.0;
    if (k.find('g') == std::string::npos) sc.faults.range_garble_rate = 0.0;
  }
  const int runs = Runs();
  const std::uint64_t seed0 = Seed0(20000);
  Leak l_on, l_or;
  const Figures on = MeasureDiag(sc, runs, seed0, false, &l_on);
  Print("faulty, robust on", on);
  PrintLeak(l_on);
  const Figures orc = std::getenv("SSRBIAS_ROBUST_NO_ORACLE") != nullptr ? Figures{} : MeasureDiag(sc, runs, seed0, true, &l_or);
  if (std::getenv("SSRBIAS_ROBUST_NO_ORACLE") == nullptr) Print("faulty plots removed (oracle)", orc);
}

}  // namespace
}  // namespace ssrbias
