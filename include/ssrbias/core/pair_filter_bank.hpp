// Block bank of radar pairs (paper §4–§6): schemes 1–3, and scheme 4 with
// coupling pair (the paper's Fig. 5).
//
// Per plot, the pair builder (docs/design.md "pair builder"): the plot is paired with
// the most recent plot of every other radar of the same aircraft within the
// pair's gap, each plot used once per radar pair (eq. 32); the earlier plot
// is extrapolated to the later one's time (§4); the pair's difference is
// linear in the six biases (eqs 7–8, 22) and passes a χ² gate against the
// current estimate before it enters the pair's block accumulator.
//
// Per block, by scheme (options.hpp):
//   1  pair block estimates → per-radar combination of the totals (lin + δ)
//      → 3-state time filter per radar (RadarFilter);
//   2  the same with the differential corrections δ combined (equal to 1:
//      every pair of a radar is linearised at that radar's correction);
//   3  per pair, two uncoupled 3-state filters fed with the block marginals
//      → per-radar combination;
//   4  one coupled 6-state PairFilter per radar pair (with the delays of the
//      aircraft as nuisance slots), then per-radar combination.
#pragma once

#include "ssrbias/core/block_accumulator.hpp"
#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/combination.hpp"
#include "ssrbias/core/estimators.hpp"
#include "ssrbias/core/pair_filter.hpp"
#include "ssrbias/core/radar_filter.hpp"

#include <array>
#include <memory>
#include <vector>

namespace ssrbias {

class PairFilterBank final : public BlockBank {
 public:
  explicit PairFilterBank(const BankEnvironment& env);

  void EnsureAircraft(std::size_t n) override;
  void AddPlot(AircraftIndex a, const StoredPlot& p) override;
  void Fire(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) override;
  void RestartTransponders(TransponderDelays* t) override;
  void Retire(AircraftIndex a) override;
  [[nodiscard]] Mat6 PairCovariance(int pair) const override;
  void Resume(const std::vector<char>& have, const std::vector<Mat3>& info) override;
  void Save(StateOut* out) const override;
  bool Load(StateIn* in) override;

 private:
  static constexpr int kMaxRadarsPerAircraft = 8;  // most recent plot kept per radar
  // Delay slots per aircraft (coupled pair filters): every pair of the radars
  // that see it over its life; beyond this a pair takes the delay as noise.
  static constexpr int kMaxPairsPerAircraft = 64;

  /// A measurement pair as received, kept only during a pair's first
  /// observable block (cold start, see Bootstrap).
  struct RawPair {
    StoredPlot a, b;  ///< plots of radar i and radar j
    Vec2 v;
    double var_v;
    int slot;
    double w = 1.0;  ///< robust weight it was accumulated with
  };
  struct Pair {
    Pair(const RadarPair& spec, const Mat6& prior, double slot_prior, BlockAccumulator::Mode m)
        : i(spec.i), j(spec.j), for_i(spec.for_i), for_j(spec.for_j), max_gap_s(spec.max_gap_s),
          filter(spec.i, spec.j, prior, slot_prior), acc(m), fi(prior.diagonal().head<3>()),
          fj(prior.diagonal().tail<3>()) {}
    RadarIndex i, j;
    bool for_i, for_j;
    double max_gap_s;
    PairFilter filter;   ///< scheme 4
    BlockAccumulator acc;
    SequentialEkf ekf;
    RadarFilter fi, fj;  ///< scheme 3: uncoupled filters of radar i and radar j
    int block_pairs = 0;
    bool ekf_ready = false;
    bool bootstrapped = false;       ///< schemes 1–3: first observable block done
    std::vector<RawPair> bootstrap;  ///< until the pair has its first estimate
  };
  struct PairSlotRef {
    int pair = -1;
    int slot = -1;
  };
  /// Per aircraft: its most recent plot of each radar, and its delay slots.
  struct Aircraft {
    std::array<StoredPlot, kMaxRadarsPerAircraft> last{};
    int n_last = 0;
    std::array<PairSlotRef, kMaxPairsPerAircraft> slots{};
    int n_slots = 0;
  };

  void Store(Aircraft& ac, const StoredPlot& p);
  int SlotOf(Aircraft& ac, AircraftIndex a, int pair);
  void BuildSample(const RadarBias& bi, const RadarBias& bj, double b_lin, const StoredPlot& a,
                   const StoredPlot& b, const Vec2& v, double var_v, int slot, PairSample* s) const;
  /// χ² of the pair's innovation against the current estimate, full
  /// covariance (the gate keeps it when ≤ gate_chi2).
  [[nodiscard]] double GateChi2(const Pair& pr, const PairSample& s, int slot) const;
  /// Huber weight of a pair with this χ² (1 when the robust loss does not
  /// apply: schemes 1–3 and LSE, see robust_).
  [[nodiscard]] double PairWeight(double chi2) const { return robust_ ? env_.ctx.RobustWeight(chi2) : 1.0; }
  [[nodiscard]] Vec6 LinR(const Pair& pr) const;
  [[nodiscard]] bool Initialised(const Pair& pr) const;
  void Accumulate(Pair& pr, const PairSample& s);
  void ResetEkf(Pair& pr);
  BlockEstimate SolveBlock(Pair& pr);
  BlockEstimate Bootstrap(Pair& pr, BlockEstimate est, Vec6* lin);
  void FirePair(Pair& pr, double dt, BlockReport* report, std::vector<char>* updated,
                std::vector<std::vector<Contribution>>* block_contrib);
  void UpdatePair(Pair& pr, const BlockEstimate& est, const Vec6& lin, const Vec6& lin0,
                  std::vector<std::vector<Contribution>>* block_contrib);
  void RadarTimeFilter(int r, double dt, const std::vector<Contribution>& block, Candidate* c);
  void CombinePairs(int r, std::vector<Contribution>* contrib, Candidate* c) const;

  BankEnvironment env_;
  const EstimationOptions& e_;
  /// The robust loss applies to the coupled pair filters (scheme 4) with a
  /// weighted block estimator (MSE, EKF): robust_loss huber.
  bool robust_ = false;
  std::vector<std::unique_ptr<Pair>> pairs_;
  std::vector<RadarFilter> radar_filter_;  ///< schemes 1–2, per radar
  std::vector<Aircraft> aircraft_;
};

}  // namespace ssrbias
