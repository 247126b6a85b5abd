// Cramér–Rao bound of the radar biases (see header). Eqs (7)–(8), (31), (44).
#include "ssrbias/core/cramer_rao.hpp"

#include "ssrbias/core/cramer_rao_parts.hpp"
#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/radar_set.hpp"
#include "ssrbias/core/units.hpp"
#include "ssrbias/core/projection.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <map>

namespace ssrbias {

namespace cramer_rao {

void MarginaliseDelay(const Eigen::VectorXd& lrb, double lbb, double prior_var, Eigen::MatrixXd* information) {
  const double d = lbb + 1.0 / prior_var;
  information->noalias() -= lrb * lrb.transpose() / d;
}

void Symmetrise(Eigen::MatrixXd* information) {
  *information = 0.5 * (*information + information->transpose()).eval();
}

}  // namespace cramer_rao

namespace {

struct Last {
  Plot p;
  RadarSet used;  ///< radars it was paired with
};

struct Aircraft : cramer_rao::AircraftSums {
  std::map<RadarIndex, Last> last;  ///< latest plot of each radar
};

// The information of one measurement pair (pi the earlier radar index's
// plot), linearised at the true biases (the delay's linearisation point is
// irrelevant to first order).
void AddPair(const PipelineOptions& options, const std::vector<RadarBias>& truth, const PlaneProjection& proj,
             const Plot& pi, const Plot& pj, Aircraft* a, CramerRaoResult* out) {
  const auto& rs = options.network.radars;
  const auto& e = options.estimation;
  const int n = static_cast<int>(rs.size());
  auto height = [](const Plot& p) { return FlightLevelToMetres(p.flight_level); };
  const RadarIndex i = pi.radar, j = pj.radar;
  const Linearised Li = Linearise(proj, rs[i], i, pi.range_m, pi.azimuth_rad, height(pi), truth[i], 0.0);
  const Linearised Lj = Linearise(proj, rs[j], j, pj.range_m, pj.azimuth_rad, height(pj), truth[j], 0.0);
  const double dt = pj.time_s - pi.time_s;
  Mat2 R = Li.Rn + Lj.Rn;
  R.diagonal().array() += e.track_velocity_sigma_mps * e.track_velocity_sigma_mps * dt * dt;
  const Mat2 W = R.inverse();
  Eigen::Matrix<double, 2, Eigen::Dynamic> H = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, 3 * n);
  H.middleCols<3>(3 * i) = -Li.J;
  H.middleCols<3>(3 * j) = Lj.J;
  out->information.noalias() += H.transpose() * W * H;
  if (e.transponder_nuisance) {
    const Vec2 h = Lj.jb - Li.jb;
    a->lrb.noalias() += H.transpose() * (W * h);
    a->lbb += h.dot(W * h);
  }
  ++out->pairs;
}

}  // namespace

CramerRaoResult CramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                               const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                               const PlaneProjection* projection) {
  const auto& rs = options.network.radars;
  const auto& e = options.estimation;
  const int n = static_cast<int>(rs.size());
  const FlatProjection flat(rs);
  const PlaneProjection& proj = projection != nullptr ? *projection : flat;
  CramerRaoResult out;
  out.information = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  std::vector<Aircraft> ac;
  // Pairs by the docs/design.md rule: the latest plot of every other radar
  // within the pair gap, each plot once per radar pair.
  cramer_rao::WalkPlots(plots, tracks, n, &ac, [&](const Plot& p, Aircraft& a) {
    if (a.lrb.size() == 0) a.lrb = Eigen::VectorXd::Zero(3 * n);
    Last cur{p, {}};
    const bool have_v = std::abs(p.time_s - a.tv) <= cramer_rao::kVelocityMaxAgeS;
    for (auto& [radar, q] : a.last) {
      if (radar == p.radar || !have_v) continue;
      const double gap = PairMaxGapS(e, rs[radar], rs[p.radar]);
      if (std::abs(p.time_s - q.p.time_s) > gap || q.used.Has(p.radar)) continue;
      q.used.Add(p.radar);
      cur.used.Add(radar);
      if (radar < p.radar) AddPair(options, truth, proj, q.p, p, &a, &out);
      else AddPair(options, truth, proj, p, q.p, &a, &out);
    }
    a.last[p.radar] = cur;
  });
  if (e.transponder_nuisance) {
    const double sb2 = e.transponder_prior_sigma_m * e.transponder_prior_sigma_m;
    for (const Aircraft& a : ac)
      if (a.lrb.size() != 0) cramer_rao::MarginaliseDelay(a.lrb, a.lbb, sb2, &out.information);
  }
  cramer_rao::Symmetrise(&out.information);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(out.information);
  if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all())
    out.covariance = ldlt.solve(Eigen::MatrixXd::Identity(3 * n, 3 * n));
  return out;
}

}  // namespace ssrbias
