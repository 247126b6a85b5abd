// Network Cramér–Rao bound for the plot-group statistics (see header).
// Paper eqs (7)–(8), (31), (44).
#include "ssrbias/core/network_cramer_rao.hpp"

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/units.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/projection.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ssrbias {

namespace {

struct Member {
  Plot p;
  double q = 0.0;  // extrapolation variance from the previous member
};

struct AircraftInfo {
  std::vector<Member> group;
  Vec2 v = Vec2::Zero();
  double tv = -1e300;
  Eigen::VectorXd lrb;  // Σ F_rb over its groups (3N)
  double lbb = 0.0;
  bool fixed = false;
  int ft = -1;
};

}  // namespace

CramerRaoResult NetworkCramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                                      const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                                      const std::vector<std::string>* aircraft_ids,
                                      const PlaneProjection* projection, const std::vector<AdsbReport>* adsb,
                                      const std::vector<std::uint32_t>* adsb_excluded) {
  const auto& rs = options.network.radars;
  const auto& e = options.estimation;
  const auto& fts = options.network.fixed_transponders;
  const bool centralised = e.fixed_transponder_mode == FixedTransponderMode::kCentralised;
  const int n = static_cast<int>(rs.size());
  // With time biases the parameters are [3N biases; N time biases] (the
  // estimator's order, network_filter.hpp); N3 is then the whole dimension.
  const bool tb = e.time_bias;
  const int N3 = (tb ? 4 : 3) * n;
  const FlatProjection flat(rs);
  const PlaneProjection& proj = projection != nullptr ? *projection : flat;
  CramerRaoResult out;
  out.information = Eigen::MatrixXd::Zero(N3, N3);
  std::vector<AircraftInfo> ac;
  std::vector<Eigen::VectorXd> ft_lrb(fts.size(), Eigen::VectorXd::Zero(N3));
  std::vector<double> ft_lbb(fts.size(), 0.0);

  auto linearise = [&](const Plot& p, double height) {
    return Linearise(proj, rs[p.radar], p.radar, p.range_m, p.azimuth_rad, height, truth[p.radar], 0.0);
  };
  auto height_of = [](const Plot& p) { return FlightLevelToMetres(p.flight_level); };

  // ADS-B reports per address, in time order (those of acceptable quality).
  std::unordered_map<std::uint32_t, std::vector<const AdsbReport*>> reports;
  if (adsb != nullptr) {
    for (const AdsbReport& r : *adsb) {
      const int nacp = r.nacp >= 0 ? r.nacp : options.adsb.assumed_nacp;
      if (!std::isfinite(NacpSigmaM(nacp)) || nacp < options.adsb.min_nacp) continue;
      if (adsb_excluded != nullptr &&
          std::find(adsb_excluded->begin(), adsb_excluded->end(), r.address) != adsb_excluded->end())
        continue;
      reports[r.address].push_back(&r);
    }
    for (auto& [address, v] : reports)
      std::stable_sort(v.begin(), v.end(), [](const AdsbReport* a, const AdsbReport* b) { return a->time_s < b->time_s; });
  }
  // The interpolated report at t (false: none bracketing it closely enough).
  auto adsb_at = [&](std::uint32_t address, double t, Vec2* p, double* var) {
    const auto it = reports.find(address);
    if (address == 0 || it == reports.end()) return false;
    const auto& v = it->second;
    const auto hi = std::lower_bound(v.begin(), v.end(), t, [](const AdsbReport* r, double x) { return r->time_s < x; });
    if (hi == v.end() || hi == v.begin()) return false;  // no report after t, or none before it
    const AdsbReport& b = **hi;
    const AdsbReport& a = **(hi - 1);
    if (b.time_s - a.time_s > options.adsb.max_gap_s) return false;
    const double u = (t - a.time_s) / (b.time_s - a.time_s);
    *p = (1.0 - u) * a.p + u * b.p;
    auto sig = [&](const AdsbReport& r) { return NacpSigmaM(r.nacp >= 0 ? r.nacp : options.adsb.assumed_nacp); };
    *var = std::pow(std::max(sig(a), sig(b)), 2);
    return true;
  };

  // Closed-form information of one group (header), scattered into the sums.
  auto close_group = [&](AircraftInfo& a) {
    const int m = static_cast<int>(a.group.size());
    Vec2 ya;
    double va = 0.0;
    const bool ref = m >= 1 && adsb_at(a.group.front().p.mode_s, a.group.front().p.time_s, &ya, &va);
    const int rows = m + (ref ? 1 : 0);
    if (rows >= 2) {
      // The members' radars, (time_bias: their time biases,) then the delay;
      // the ADS-B reference (GNSS time) has no time column.
      const int tcol = 3 * m, dcol = tb ? 4 * m : 3 * m;
      const int cols = dcol + 1;
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * rows, cols);
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * rows, 2 * rows);
      Eigen::MatrixXd E(2 * rows, 2);
      if (ref) {  // the reference: A = 0, its own noise
        C.block<2, 2>(2 * m, 2 * m) = va * Mat2::Identity();
        E.block<2, 2>(2 * m, 0) = Mat2::Identity();
      }
      for (int k = 0; k < m; ++k) {
        const Linearised L = linearise(a.group[k].p, height_of(a.group[k].p));
        A.block<2, 3>(2 * k, 3 * k) = L.J;
        A.block<2, 1>(2 * k, dcol) = L.jb;
        // Time-stamp bias: the plot shows the aircraft where it was Δt
        // before its stamp, −v·Δt (v: the track's velocity).
        if (tb) A.block<2, 1>(2 * k, tcol + k) = -a.v;
        C.block<2, 2>(2 * k, 2 * k) = L.Rn + a.group[k].q * Mat2::Identity();
        E.block<2, 2>(2 * k, 0) = Mat2::Identity();
      }
      const Eigen::LLT<Eigen::MatrixXd> llt(C);
      const Eigen::MatrixXd CiA = llt.solve(A), CiE = llt.solve(E);
      const Eigen::MatrixXd EtCiE = E.transpose() * CiE;
      const Eigen::MatrixXd AtCiE = A.transpose() * CiE;
      Eigen::MatrixXd F = A.transpose() * CiA - AtCiE * EtCiE.ldlt().solve(AtCiE.transpose());
      F = 0.5 * (F + F.transpose()).eval();
      for (int k = 0; k < m; ++k) {
        const int rk = a.group[k].p.radar;
        for (int l = 0; l < m; ++l)
          out.information.block<3, 3>(3 * rk, 3 * a.group[l].p.radar) += F.block<3, 3>(3 * k, 3 * l);
        if (e.transponder_nuisance) a.lrb.segment<3>(3 * rk) += F.block<3, 1>(3 * k, dcol);
        if (tb) {
          const int tk = 3 * n + rk;
          for (int l = 0; l < m; ++l) {
            const int rl = a.group[l].p.radar;
            out.information.block<1, 3>(tk, 3 * rl) += F.block<1, 3>(tcol + k, 3 * l);
            out.information.block<3, 1>(3 * rl, tk) += F.block<3, 1>(3 * l, tcol + k);
            out.information(tk, 3 * n + rl) += F(tcol + k, tcol + l);
          }
          if (e.transponder_nuisance) a.lrb[tk] += F(tcol + k, dcol);
        }
      }
      if (e.transponder_nuisance) a.lbb += F(dcol, dcol);
      out.pairs += rows - 1;
    }
    a.group.clear();
  };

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
    AircraftInfo& a = ac[p.aircraft];
    if (a.lrb.size() == 0) {
      a.lrb = Eigen::VectorXd::Zero(N3);
      if (aircraft_ids != nullptr && static_cast<std::size_t>(p.aircraft) < aircraft_ids->size())
        for (std::size_t f = 0; f < fts.size(); ++f)
          if (fts[f].identity == (*aircraft_ids)[p.aircraft]) a.ft = static_cast<int>(f);
    }
    if (a.ft >= 0) {  // fixed transponder: an absolute measurement (centralised)
      if (!centralised) continue;
      const FixedTransponderSite& site = fts[a.ft];
      const Linearised L = linearise(p, std::isfinite(height_of(p)) ? height_of(p) : site.height_m);
      Mat2 R = L.Rn;
      R.diagonal().array() += site.sigma_position_m * site.sigma_position_m;
      const Mat2 W = R.inverse();
      out.information.block<3, 3>(3 * p.radar, 3 * p.radar) += L.J.transpose() * W * L.J;
      ft_lrb[a.ft].segment<3>(3 * p.radar) += L.J.transpose() * W * L.jb;
      ft_lbb[a.ft] += L.jb.dot(W * L.jb);
      continue;
    }
    bool join = false;
    double q = 0.0;
    if (!a.group.empty() && static_cast<int>(a.group.size()) < kMaxGroupRadars) {
      bool repeat = false;
      for (const Member& m : a.group) repeat = repeat || m.p.radar == p.radar;
      const Plot& first = a.group.front().p;
      const double gap = PairMaxGapS(e, rs[first.radar], rs[p.radar]);
      const double mid = 0.5 * (p.time_s + first.time_s);
      if (!repeat && std::abs(p.time_s - first.time_s) <= gap && std::abs(mid - a.tv) <= 30.0) {
        join = true;
        const double dt = p.time_s - first.time_s;  // extrapolated to the group's first time
        const double am = e.manoeuvre_sigma_mps2 * 0.5 * dt * dt;
        q = e.track_velocity_sigma_mps * e.track_velocity_sigma_mps * dt * dt + am * am;
      }
    }
    if (!join) close_group(a);
    a.group.push_back({p, q});
  }
  for (AircraftInfo& a : ac) close_group(a);
  // Delay nuisances (prior N(0, σ_b²); fixed transponders: their calibration σ).
  if (e.transponder_nuisance) {
    const double sb2 = e.transponder_prior_sigma_m * e.transponder_prior_sigma_m;
    for (const AircraftInfo& a : ac) {
      if (a.lrb.size() == 0 || a.ft >= 0) continue;
      out.information.noalias() -= a.lrb * a.lrb.transpose() / (a.lbb + 1.0 / sb2);
    }
  }
  for (std::size_t f = 0; f < fts.size(); ++f) {
    const double d = ft_lbb[f] + 1.0 / (fts[f].sigma_delay_m * fts[f].sigma_delay_m);
    out.information.noalias() -= ft_lrb[f] * ft_lrb[f].transpose() / d;
  }
  // The prior N(0, σ_t²) of the network-common time bias (the mean of the
  // N): the only information on it (no radar pair observes it).
  if (tb)
    out.information.bottomRightCorner(n, n).array() +=
        1.0 / (e.time_bias_prior_sigma_s * e.time_bias_prior_sigma_s) / (static_cast<double>(n) * n);
  out.information = 0.5 * (out.information + out.information.transpose()).eval();
  Eigen::MatrixXd cov;
  if (InvertSpdScaled(out.information, &cov)) out.covariance = cov;
  return out;
}

}  // namespace ssrbias
