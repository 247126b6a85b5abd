// The transponder stage (paper §7): each aircraft's range delay as the
// correction path applies it. The per-aircraft EKF (TransponderFilter) is
// fed by the block banks with measurement pairs; with delays as nuisance
// parameters (DESIGN) it restarts at every block from the joint posterior.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/transponder_filter.hpp"
#include "ssrbias/core/types.hpp"

#include <cmath>
#include <vector>

namespace ssrbias {

class TransponderDelays {
 public:
  explicit TransponderDelays(const TransponderOptions& o) : options_(o), filter_(o.prior_sigma_m) {}

  void Ensure(std::size_t n) {
    if (n <= restarted_.size()) return;
    filter_.EnsureAircraft(n);
    restarted_.resize(n, 0);
  }
  [[nodiscard]] std::size_t size() const { return filter_.size(); }

  [[nodiscard]] TransponderFilter& filter() { return filter_; }
  [[nodiscard]] const TransponderFilter& filter() const { return filter_; }

  /// Restart from a joint posterior (nuisance mode, checkpoint resume).
  void Restart(AircraftIndex a, double b, double variance) {
    filter_.Restart(a, b, variance);
    restarted_[a] = 1;
  }
  /// Known at all: updated by a pair, or restarted from a posterior.
  [[nodiscard]] bool known(AircraftIndex a) const { return filter_.updates(a) > 0 || restarted_[a]; }

  /// The delay the correction path applies: 0 until known, and 0 while its σ
  /// is above transponder.apply_below_sigma_m (when set). `pair_cov(pair)`
  /// gives a radar pair's 6×6 bias covariance (the consider part of σ).
  template <class PairCovariance>
  [[nodiscard]] double Applied(AircraftIndex a, PairCovariance&& pair_cov) const {
    if (!known(a)) return 0.0;
    if (options_.apply_below_sigma_m < 1e9) {
      const double var = filter_.variance(a, pair_cov);
      if (!(std::sqrt(var) < options_.apply_below_sigma_m)) return 0.0;
    }
    return filter_.bias(a);
  }

 private:
  TransponderOptions options_;
  TransponderFilter filter_;
  std::vector<char> restarted_;
};

}  // namespace ssrbias
