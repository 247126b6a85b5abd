// Cramér–Rao bound of the radar biases (see header). Eqs (7)–(8), (31), (44).
#include "ssrbias/core/cramer_rao.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/radar_set.hpp"
#include "ssrbias/core/units.hpp"
#include "ssrbias/core/projection.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <map>

namespace ssrbias {

CramerRaoResult CramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                               const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                               const PlaneProjection* projection) {
  const auto& rs = options.network.radars;
  const auto& e = options.estimation;
  const int n = static_cast<int>(rs.size());
  const FlatProjection flat(rs);
  const PlaneProjection& proj = projection != nullptr ? *projection : flat;
  auto height = [](const Plot& p) { return FlightLevelToMetres(p.flight_level); };
  CramerRaoResult out;
  out.information = Eigen::MatrixXd::Zero(3 * n, 3 * n);

  struct Last {
    Plot p;
    RadarSet used;
  };
  struct Ac {
    std::map<RadarIndex, Last> last;
    Vec2 v = Vec2::Zero();
    double tv = -1e300;
    Eigen::VectorXd lrb;  // Σ Hᵀ W h over the 3N parameters
    double lbb = 0.0;
  };
  std::vector<Ac> ac;
  const double sb2 = e.transponder_prior_sigma_m * e.transponder_prior_sigma_m;
  std::size_t ti = 0;
  for (const Plot& p : plots) {
    while (ti < tracks.size() && tracks[ti].time_s <= p.time_s) {
      const TrackState& t = tracks[ti++];
      if (t.aircraft < 0) continue;
      if (static_cast<std::size_t>(t.aircraft) >= ac.size()) ac.resize(t.aircraft + 1);
      ac[t.aircraft].v = Vec2(t.vx_mps, t.vy_mps);
      ac[t.aircraft].tv = t.time_s;
    }
    if (p.aircraft < 0 || p.radar < 0 || p.radar >= n) continue;
    if (static_cast<std::size_t>(p.aircraft) >= ac.size()) ac.resize(p.aircraft + 1);
    Ac& a = ac[p.aircraft];
    if (a.lrb.size() == 0) a.lrb = Eigen::VectorXd::Zero(3 * n);
    Last cur{p, {}};
    const bool have_v = std::abs(p.time_s - a.tv) <= 30.0;
    for (auto& [radar, q] : a.last) {
      if (radar == p.radar || !have_v) continue;
      const double gap = PairMaxGapS(e, rs[radar], rs[p.radar]);
      if (std::abs(p.time_s - q.p.time_s) > gap || q.used.Has(p.radar)) continue;
      q.used.Add(p.radar);
      cur.used.Add(radar);
      const Plot& pi = radar < p.radar ? q.p : p;
      const Plot& pj = radar < p.radar ? p : q.p;
      const RadarIndex i = pi.radar, j = pj.radar;
      // Linearised at the true biases (delay linearisation point irrelevant to first order).
      const Linearised Li = Linearise(proj, rs[i], i, pi.range_m, pi.azimuth_rad, height(pi), truth[i], 0.0);
      const Linearised Lj = Linearise(proj, rs[j], j, pj.range_m, pj.azimuth_rad, height(pj), truth[j], 0.0);
      const double dt = pj.time_s - pi.time_s;
      Mat2 R = Li.Rn + Lj.Rn;
      R.diagonal().array() += e.track_velocity_sigma_mps * e.track_velocity_sigma_mps * dt * dt;
      const Mat2 W = R.inverse();
      Eigen::Matrix<double, 2, Eigen::Dynamic> H = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, 3 * n);
      H.middleCols<3>(3 * i) = -Li.J;
      H.middleCols<3>(3 * j) = Lj.J;
      out.information.noalias() += H.transpose() * W * H;
      if (e.transponder_nuisance) {
        const Vec2 h = Lj.jb - Li.jb;
        a.lrb.noalias() += H.transpose() * (W * h);
        a.lbb += h.dot(W * h);
      }
      ++out.pairs;
    }
    a.last[p.radar] = cur;
  }
  if (e.transponder_nuisance) {
    for (const Ac& a : ac) {
      if (a.lrb.size() == 0) continue;
      const double d = a.lbb + 1.0 / sb2;
      out.information.noalias() -= a.lrb * a.lrb.transpose() / d;
    }
  }
  out.information = 0.5 * (out.information + out.information.transpose()).eval();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(out.information);
  if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all())
    out.covariance = ldlt.solve(Eigen::MatrixXd::Identity(3 * n, 3 * n));
  return out;
}

}  // namespace ssrbias
