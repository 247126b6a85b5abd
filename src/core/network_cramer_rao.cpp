// Network Cramér–Rao bound for the plot-group statistics (see header).
// Paper eqs (7)–(8), (31), (44).
#include "ssrbias/core/network_cramer_rao.hpp"

#include "ssrbias/core/cramer_rao_parts.hpp"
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

struct AircraftInfo : cramer_rao::AircraftSums {
  std::vector<Member> group;
  int ft = -1;  ///< fixed transponder index, -1: traffic
};

double HeightOf(const Plot& p) { return FlightLevelToMetres(p.flight_level); }

// ADS-B reports per address, in time order (those of acceptable quality and
// not excluded), interpolated to a group's time as the estimator does.
class AdsbPositions {
 public:
  AdsbPositions(const AdsbOptions& options, const std::vector<AdsbReport>* adsb,
                const std::vector<std::uint32_t>* excluded)
      : options_(options) {
    if (adsb == nullptr) return;
    for (const AdsbReport& r : *adsb) {
      const int nacp = r.nacp >= 0 ? r.nacp : options.assumed_nacp;
      if (!std::isfinite(NacpSigmaM(nacp)) || nacp < options.min_nacp) continue;
      if (excluded != nullptr && std::find(excluded->begin(), excluded->end(), r.address) != excluded->end())
        continue;
      reports_[r.address].push_back(&r);
    }
    for (auto& [address, v] : reports_)
      std::stable_sort(v.begin(), v.end(), [](const AdsbReport* a, const AdsbReport* b) { return a->time_s < b->time_s; });
  }

  // The interpolated report at t and its per-axis variance (false: none
  // bracketing it closely enough).
  bool At(std::uint32_t address, double t, Vec2* p, double* var) const {
    const auto it = reports_.find(address);
    if (address == 0 || it == reports_.end()) return false;
    const auto& v = it->second;
    const auto hi = std::lower_bound(v.begin(), v.end(), t, [](const AdsbReport* r, double x) { return r->time_s < x; });
    if (hi == v.end() || hi == v.begin()) return false;  // no report after t, or none before it
    const AdsbReport& b = **hi;
    const AdsbReport& a = **(hi - 1);
    if (b.time_s - a.time_s > options_.max_gap_s) return false;
    const double u = (t - a.time_s) / (b.time_s - a.time_s);
    *p = (1.0 - u) * a.p + u * b.p;
    auto sig = [&](const AdsbReport& r) { return NacpSigmaM(r.nacp >= 0 ? r.nacp : options_.assumed_nacp); };
    *var = std::pow(std::max(sig(a), sig(b)), 2);
    return true;
  }

 private:
  const AdsbOptions& options_;
  std::unordered_map<std::uint32_t, std::vector<const AdsbReport*>> reports_;
};

// One group's stacked model y = E x₀ + A θ + n, Cov(n) = C (header).
struct StackedGroup {
  Eigen::MatrixXd A, C, E;
  int m = 0;     ///< radar members
  int tcol = 0;  ///< first time-bias column (time_bias)
  int dcol = 0;  ///< the delay's column
};

// The bound's sums over the plot stream.
class NetworkBound {
 public:
  NetworkBound(const PipelineOptions& options, const std::vector<RadarBias>& truth, const PlaneProjection& proj,
               const AdsbPositions& adsb)
      : e_(options.estimation), rs_(options.network.radars), fts_(options.network.fixed_transponders),
        truth_(truth), proj_(proj), adsb_(adsb), n_(static_cast<int>(rs_.size())), tb_(e_.time_bias),
        // With time biases the parameters are [3N biases; N time biases] (the
        // estimator's order, network_filter.hpp); N3 is then the whole dimension.
        N3_((tb_ ? 4 : 3) * n_), ft_lrb_(fts_.size(), Eigen::VectorXd::Zero(N3_)), ft_lbb_(fts_.size(), 0.0) {
    out_.information = Eigen::MatrixXd::Zero(N3_, N3_);
  }

  void OnPlot(const Plot& p, AircraftInfo& a, const std::vector<std::string>* aircraft_ids) {
    if (a.lrb.size() == 0) {
      a.lrb = Eigen::VectorXd::Zero(N3_);
      if (aircraft_ids != nullptr && static_cast<std::size_t>(p.aircraft) < aircraft_ids->size())
        for (std::size_t f = 0; f < fts_.size(); ++f)
          if (fts_[f].identity == (*aircraft_ids)[p.aircraft]) a.ft = static_cast<int>(f);
    }
    if (a.ft >= 0) {  // fixed transponder: an absolute measurement (centralised)
      if (e_.fixed_transponder_mode == FixedTransponderMode::kCentralised) AddFixedTransponderPlot(p, a.ft);
      return;
    }
    double q = 0.0;
    if (!Joins(p, a, &q)) CloseGroup(a);
    a.group.push_back({p, q});
  }

  // Closed-form information of the aircraft's group (header), scattered into the sums.
  void CloseGroup(AircraftInfo& a) {
    Vec2 ya;
    double va = 0.0;
    const int m = static_cast<int>(a.group.size());
    const bool ref = m >= 1 && adsb_.At(a.group.front().p.mode_s, a.group.front().p.time_s, &ya, &va);
    if (m + (ref ? 1 : 0) >= 2) {
      const StackedGroup g = Stack(a, ref, va);
      Scatter(a, g, GroupInformation(g));
      out_.pairs += m + (ref ? 1 : 0) - 1;
    }
    a.group.clear();
  }

  CramerRaoResult Finish(const std::vector<AircraftInfo>& ac) {
    // Delay nuisances (prior N(0, σ_b²); fixed transponders: their calibration σ).
    if (e_.transponder_nuisance) {
      const double sb2 = e_.transponder_prior_sigma_m * e_.transponder_prior_sigma_m;
      for (const AircraftInfo& a : ac)
        if (a.lrb.size() != 0 && a.ft < 0) cramer_rao::MarginaliseDelay(a.lrb, a.lbb, sb2, &out_.information);
    }
    for (std::size_t f = 0; f < fts_.size(); ++f)
      cramer_rao::MarginaliseDelay(ft_lrb_[f], ft_lbb_[f], fts_[f].sigma_delay_m * fts_[f].sigma_delay_m,
                                   &out_.information);
    // The prior N(0, σ_t²) of the network-common time bias (the mean of the
    // N): the only information on it (no radar pair observes it).
    if (tb_)
      out_.information.bottomRightCorner(n_, n_).array() +=
          1.0 / (e_.time_bias_prior_sigma_s * e_.time_bias_prior_sigma_s) / (static_cast<double>(n_) * n_);
    cramer_rao::Symmetrise(&out_.information);
    Eigen::MatrixXd cov;
    if (InvertSpdScaled(out_.information, &cov)) out_.covariance = cov;
    return out_;
  }

 private:
  [[nodiscard]] Linearised LinearisePlot(const Plot& p, double height) const {
    return Linearise(proj_, rs_[p.radar], p.radar, p.range_m, p.azimuth_rad, height, truth_[p.radar], 0.0);
  }

  void AddFixedTransponderPlot(const Plot& p, int ft) {
    const FixedTransponderSite& site = fts_[ft];
    const Linearised L = LinearisePlot(p, std::isfinite(HeightOf(p)) ? HeightOf(p) : site.height_m);
    Mat2 R = L.Rn;
    R.diagonal().array() += site.sigma_position_m * site.sigma_position_m;
    const Mat2 W = R.inverse();
    out_.information.block<3, 3>(3 * p.radar, 3 * p.radar) += L.J.transpose() * W * L.J;
    ft_lrb_[ft].segment<3>(3 * p.radar) += L.J.transpose() * W * L.jb;
    ft_lbb_[ft] += L.jb.dot(W * L.jb);
  }

  // The estimator's grouping rule without its gate: one plot per radar,
  // within the pair gap of the first, a velocity near the group's middle;
  // *q the extrapolation variance to the group's first time.
  bool Joins(const Plot& p, const AircraftInfo& a, double* q) const {
    if (a.group.empty() || static_cast<int>(a.group.size()) >= kMaxGroupRadars) return false;
    bool repeat = false;
    for (const Member& m : a.group) repeat = repeat || m.p.radar == p.radar;
    const Plot& first = a.group.front().p;
    const double gap = PairMaxGapS(e_, rs_[first.radar], rs_[p.radar]);
    const double mid = 0.5 * (p.time_s + first.time_s);
    if (repeat || !(std::abs(p.time_s - first.time_s) <= gap) || !(std::abs(mid - a.tv) <= cramer_rao::kVelocityMaxAgeS))
      return false;
    const double dt = p.time_s - first.time_s;  // extrapolated to the group's first time
    const double am = e_.manoeuvre_sigma_mps2 * 0.5 * dt * dt;
    *q = e_.track_velocity_sigma_mps * e_.track_velocity_sigma_mps * dt * dt + am * am;
    return true;
  }

  // The members' radars, (time_bias: their time biases,) then the delay;
  // the ADS-B reference (GNSS time, ref) has no time column.
  [[nodiscard]] StackedGroup Stack(const AircraftInfo& a, bool ref, double va) const {
    StackedGroup g;
    g.m = static_cast<int>(a.group.size());
    const int rows = g.m + (ref ? 1 : 0);
    g.tcol = 3 * g.m;
    g.dcol = tb_ ? 4 * g.m : 3 * g.m;
    g.A = Eigen::MatrixXd::Zero(2 * rows, g.dcol + 1);
    g.C = Eigen::MatrixXd::Zero(2 * rows, 2 * rows);
    g.E.resize(2 * rows, 2);
    if (ref) {  // the reference: A = 0, its own noise
      g.C.block<2, 2>(2 * g.m, 2 * g.m) = va * Mat2::Identity();
      g.E.block<2, 2>(2 * g.m, 0) = Mat2::Identity();
    }
    for (int k = 0; k < g.m; ++k) {
      const Linearised L = LinearisePlot(a.group[k].p, HeightOf(a.group[k].p));
      g.A.block<2, 3>(2 * k, 3 * k) = L.J;
      g.A.block<2, 1>(2 * k, g.dcol) = L.jb;
      // Time-stamp bias: the plot shows the aircraft where it was Δt
      // before its stamp, −v·Δt (v: the track's velocity).
      if (tb_) g.A.block<2, 1>(2 * k, g.tcol + k) = -a.v;
      g.C.block<2, 2>(2 * k, 2 * k) = L.Rn + a.group[k].q * Mat2::Identity();
      g.E.block<2, 2>(2 * k, 0) = Mat2::Identity();
    }
    return g;
  }

  // F = Aᵀ C⁻¹ A − Aᵀ C⁻¹ E (Eᵀ C⁻¹ E)⁻¹ Eᵀ C⁻¹ A, symmetrised.
  static Eigen::MatrixXd GroupInformation(const StackedGroup& g) {
    const Eigen::LLT<Eigen::MatrixXd> llt(g.C);
    const Eigen::MatrixXd CiA = llt.solve(g.A), CiE = llt.solve(g.E);
    const Eigen::MatrixXd EtCiE = g.E.transpose() * CiE;
    const Eigen::MatrixXd AtCiE = g.A.transpose() * CiE;
    Eigen::MatrixXd F = g.A.transpose() * CiA - AtCiE * EtCiE.ldlt().solve(AtCiE.transpose());
    F = 0.5 * (F + F.transpose()).eval();
    return F;
  }

  // The group's F into the network's parameters (member k → its radar).
  void Scatter(AircraftInfo& a, const StackedGroup& g, const Eigen::MatrixXd& F) {
    Eigen::MatrixXd& info = out_.information;
    for (int k = 0; k < g.m; ++k) {
      const int rk = a.group[k].p.radar;
      for (int l = 0; l < g.m; ++l) info.block<3, 3>(3 * rk, 3 * a.group[l].p.radar) += F.block<3, 3>(3 * k, 3 * l);
      if (e_.transponder_nuisance) a.lrb.segment<3>(3 * rk) += F.block<3, 1>(3 * k, g.dcol);
      if (tb_) {
        const int tk = 3 * n_ + rk;
        for (int l = 0; l < g.m; ++l) {
          const int rl = a.group[l].p.radar;
          info.block<1, 3>(tk, 3 * rl) += F.block<1, 3>(g.tcol + k, 3 * l);
          info.block<3, 1>(3 * rl, tk) += F.block<3, 1>(3 * l, g.tcol + k);
          info(tk, 3 * n_ + rl) += F(g.tcol + k, g.tcol + l);
        }
        if (e_.transponder_nuisance) a.lrb[tk] += F(g.tcol + k, g.dcol);
      }
    }
    if (e_.transponder_nuisance) a.lbb += F(g.dcol, g.dcol);
  }

  const EstimationOptions& e_;
  const std::vector<RadarSite>& rs_;
  const std::vector<FixedTransponderSite>& fts_;
  const std::vector<RadarBias>& truth_;
  const PlaneProjection& proj_;
  const AdsbPositions& adsb_;
  const int n_;
  const bool tb_;
  const int N3_;
  CramerRaoResult out_;
  std::vector<Eigen::VectorXd> ft_lrb_;
  std::vector<double> ft_lbb_;
};

}  // namespace

CramerRaoResult NetworkCramerRaoBound(const PipelineOptions& options, const std::vector<RadarBias>& truth,
                                      const std::vector<Plot>& plots, const std::vector<TrackState>& tracks,
                                      const std::vector<std::string>* aircraft_ids,
                                      const PlaneProjection* projection, const std::vector<AdsbReport>* adsb,
                                      const std::vector<std::uint32_t>* adsb_excluded) {
  const FlatProjection flat(options.network.radars);
  const PlaneProjection& proj = projection != nullptr ? *projection : flat;
  const AdsbPositions positions(options.adsb, adsb, adsb_excluded);
  NetworkBound bound(options, truth, proj, positions);
  std::vector<AircraftInfo> ac;
  cramer_rao::WalkPlots(plots, tracks, static_cast<int>(options.network.radars.size()), &ac,
                        [&](const Plot& p, AircraftInfo& a) { bound.OnPlot(p, a, aircraft_ids); });
  for (AircraftInfo& a : ac) bound.CloseGroup(a);
  return bound.Finish(ac);
}

}  // namespace ssrbias
