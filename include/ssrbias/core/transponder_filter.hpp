// Per-aircraft transponder-bias EKF (paper §7, eqs 40–45) on radar-corrected
// plots. Each measurement pair of the aircraft gives (eq. 44–45)
//     Δr = z − h·(b̂ − b_lin) ≈ h·(b − b̂) + H δr + n,   h = u_j − u_i,
// a scalar-state EKF (the form of eqs 37–39 with a 1-state filter).
// The radar-bias errors δr it inherits are not white (docs/design.md): they are
// carried as "consider" parameters — the estimate's sensitivity g to the
// pair's six radar biases is accumulated, and the reported variance is
//     σ_b² = P + gᵀ P_pair g.
// When the pair filters estimate delays as nuisances, their joint posterior
// (honest, correlation with the radar biases included) restarts this filter
// at every block, and the per-plot EKF refines it within the block.
#pragma once

#include "ssrbias/core/block_accumulator.hpp"
#include "ssrbias/core/types.hpp"

#include <array>
#include <vector>

namespace ssrbias {

class TransponderFilter {
 public:
  explicit TransponderFilter(double prior_sigma_m = 30.0) : prior_var_(prior_sigma_m * prior_sigma_m) {}

  void EnsureAircraft(std::size_t n);
  /// A plot of the aircraft was seen (counts plots).
  void CountPlot(AircraftIndex a) { state_[a].plots++; }
  /// One measurement pair of pair `pair`: s.z linearised at delay b_lin.
  void Update(AircraftIndex a, int pair, const PairSample& s, double b_lin);
  /// Restart from a joint posterior (b, σ²) that already includes the
  /// radar-bias uncertainty.
  void Restart(AircraftIndex a, double b, double variance);
  /// Forget an aircraft (it left).
  void Forget(AircraftIndex a);

  [[nodiscard]] double bias(AircraftIndex a) const { return state_[a].b; }
  /// Reported variance: EKF variance + inherited radar-bias part, with the
  /// pairs' current radar-bias covariances.
  template <class PairCovariance>
  [[nodiscard]] double variance(AircraftIndex a, PairCovariance&& pair_cov) const {
    const State& s = state_[a];
    double v = 1.0 / s.info;
    for (int k = 0; k < s.n_pairs; ++k) {
      const Vec6 g = s.sens[k] / s.info;
      v += g.dot(pair_cov(s.pair[k]) * g);
    }
    return v;
  }
  [[nodiscard]] std::int64_t plots(AircraftIndex a) const { return state_[a].plots; }
  [[nodiscard]] std::int64_t updates(AircraftIndex a) const { return state_[a].updates; }
  [[nodiscard]] std::size_t size() const { return state_.size(); }

  struct State {
    double b = 0.0;
    double info = 0.0;  ///< 1/P (0 until first use: prior applied then)
    std::int64_t plots = 0;
    std::int64_t updates = 0;
    int n_pairs = 0;
    std::array<int, 4> pair{};
    std::array<Vec6, 4> sens{};  ///< Σ hᵀW H of each pair (negated sensitivity × info)
  };
  [[nodiscard]] const State& state(AircraftIndex a) const { return state_[a]; }
  void SetState(AircraftIndex a, const State& s) { state_[a] = s; }

 private:
  double prior_var_;
  std::vector<State> state_;
};

}  // namespace ssrbias
