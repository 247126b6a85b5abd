// What the two Cramér–Rao bounds (cramer_rao.hpp, pair-wise;
// network_cramer_rao.hpp, plot groups) share: the walk over a recorded plot
// stream with each aircraft's latest track velocity, and the elimination of
// a delay nuisance from the information.
#pragma once

#include "ssrbias/core/types.hpp"

#include <Eigen/Core>
#include <vector>

namespace ssrbias::cramer_rao {

/// A pair or group needs a track state of its aircraft this recent, as in
/// the pipeline.
inline constexpr double kVelocityMaxAgeS = 30.0;

/// What a bound keeps of an aircraft at least: its latest track velocity
/// (v at time tv) and its delay's cross-information with the biases, l_rb =
/// Σ Hᵀ W h, and with itself, l_bb = Σ hᵀ W h.
struct AircraftSums {
  Vec2 v = Vec2::Zero();
  double tv = -1e300;
  Eigen::VectorXd lrb;
  double lbb = 0.0;
};

/// The plots in time order, each after the track states up to its time (the
/// velocity the pipeline would have): on_plot(plot, aircraft) for every plot
/// of a known aircraft and one of the n_radars, `aircraft` its entry in *ac
/// (grown on first sight; on_plot must not grow *ac). Aircraft derives from
/// AircraftSums.
template <class Aircraft, class OnPlot>
void WalkPlots(const std::vector<Plot>& plots, const std::vector<TrackState>& tracks, int n_radars,
               std::vector<Aircraft>* ac, OnPlot&& on_plot) {
  std::size_t ti = 0;
  for (const Plot& p : plots) {
    while (ti < tracks.size() && tracks[ti].time_s <= p.time_s) {
      const TrackState& t = tracks[ti++];
      if (t.aircraft < 0) continue;
      if (static_cast<std::size_t>(t.aircraft) >= ac->size()) ac->resize(t.aircraft + 1);
      (*ac)[t.aircraft].v = Vec2(t.vx_mps, t.vy_mps);
      (*ac)[t.aircraft].tv = t.time_s;
    }
    if (p.aircraft < 0 || p.radar < 0 || p.radar >= n_radars) continue;
    if (static_cast<std::size_t>(p.aircraft) >= ac->size()) ac->resize(p.aircraft + 1);
    on_plot(p, (*ac)[p.aircraft]);
  }
}

/// Marginalises a delay with prior N(0, prior_var) out of the information
/// (Schur complement): information −= l_rb l_rbᵀ / (l_bb + 1/prior_var).
void MarginaliseDelay(const Eigen::VectorXd& lrb, double lbb, double prior_var, Eigen::MatrixXd* information);

/// ½(I + Iᵀ): the information exactly symmetric before it is inverted.
void Symmetrise(Eigen::MatrixXd* information);

}  // namespace ssrbias::cramer_rao
