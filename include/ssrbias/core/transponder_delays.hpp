// The transponder stage (paper §7): each aircraft's range delay as the
// correction path applies it. The per-aircraft EKF (TransponderFilter) is
// fed by the block banks with measurement pairs; with delays as nuisance
// parameters (docs/design.md) it restarts at every block from the joint posterior.
#pragma once

#include "ssrbias/core/options.hpp"
#include "ssrbias/core/state_stream.hpp"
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
  /// Checkpoint (state_stream.hpp): each aircraft's EKF state (§7: delay,
  /// information, consider sensitivities to its pairs' radar biases, counts).
  void Save(StateOut* out) const {
    out->PutInt(static_cast<std::int64_t>(restarted_.size()));
    for (std::size_t a = 0; a < restarted_.size(); ++a) {
      const TransponderFilter::State& st = filter_.state(static_cast<AircraftIndex>(a));
      out->PutInt(restarted_[a]);
      out->Put(st.b);
      out->Put(st.info);
      out->PutInt(st.plots);
      out->PutInt(st.updates);
      out->PutInt(st.n_pairs);
      for (int k = 0; k < st.n_pairs; ++k) {
        out->PutInt(st.pair[k]);
        out->PutMatrix(st.sens[k]);
      }
    }
  }
  bool Load(StateIn* in, int n_pairs) {
    const auto n = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
    if (!in->ok()) return false;
    Ensure(n);
    for (std::size_t a = 0; a < n; ++a) {
      TransponderFilter::State st;
      restarted_[a] = static_cast<char>(in->GetBool());
      st.b = in->Get();
      st.info = in->Get();
      st.plots = in->GetInt(0, 1ll << 52);
      st.updates = in->GetInt(0, 1ll << 52);
      st.n_pairs = static_cast<int>(in->GetInt(0, static_cast<std::int64_t>(st.pair.size())));
      for (int k = 0; k < st.n_pairs; ++k) {
        st.pair[k] = static_cast<int>(in->GetInt(0, n_pairs - 1));
        in->GetFinite(st.sens[k]);
      }
      if (!std::isfinite(st.b) || !(st.info >= 0.0) || !std::isfinite(st.info)) in->Fail();
      if (!in->ok()) return false;
      filter_.SetState(static_cast<AircraftIndex>(a), st);
    }
    return true;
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
