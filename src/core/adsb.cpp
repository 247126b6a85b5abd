// ADS-B reference: see the header for the model and the nuisance elimination.
#include "ssrbias/core/adsb.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ssrbias {

double NacpSigmaM(int nacp) {
  // EPU (95 % horizontal), DO-260B Table 2-70: NACp 1..11.
  static constexpr double kEpuM[12] = {kNaN, 18520.0, 7408.0, 3704.0, 1852.0, 926.0,
                                       555.6, 185.2, 92.6, 30.0, 10.0, 3.0};
  if (nacp < 1 || nacp > 11) return kNaN;
  return kEpuM[nacp] / 2.448;
}

double AdsbCorrelationInflation(double dt_s, double tau_s) {
  if (!(tau_s > 0.0) || !(dt_s < std::numeric_limits<double>::infinity())) return 1.0;
  // A report at (or before) the previous one's time adds nothing new: bounded
  // by a millisecond's interval, (1+ρ)/(1−ρ) ≈ 2τ/dt.
  constexpr double kMinDtS = 1e-3;
  const double x = std::max(dt_s, kMinDtS) / tau_s;
  const double one_minus_rho = -std::expm1(-x);  // 1 − ρ, exact for small x
  return (2.0 - one_minus_rho) / one_minus_rho;
}

// ---------------------------------------------------------------- AdsbTracks

AdsbTracks::Add AdsbTracks::Push(const AdsbReport& r) {
  if (!std::isfinite(r.time_s) || !r.p.allFinite()) return Add::kNotFinite;
  const int nacp = r.nacp >= 0 ? r.nacp : options_.assumed_nacp;
  const double sigma = NacpSigmaM(nacp);
  if (!std::isfinite(sigma)) return Add::kNoQuality;
  if (nacp < options_.min_nacp || (options_.min_nic > 0 && r.nic >= 0 && r.nic < options_.min_nic))
    return Add::kPoorQuality;
  Ring& ring = rings_[r.address];
  if (ring.n > 0) {
    const AdsbReport& last = ring.r[(ring.head + kKeep - 1) % kKeep];
    if (!(r.time_s > last.time_s)) return Add::kOutOfOrder;
  }
  ring.r[ring.head] = r;
  ring.var[ring.head] = sigma * sigma;
  ring.head = (ring.head + 1) % kKeep;
  ring.n = std::min(ring.n + 1, kKeep);
  return Add::kAccepted;
}

bool AdsbTracks::At(std::uint32_t address, TimeS t, Vec2* p, double* var) const {
  const auto it = rings_.find(address);
  if (it == rings_.end() || !std::isfinite(t)) return false;
  const Ring& ring = it->second;
  // Newest first: the pair (earlier, later) with earlier.time ≤ t ≤ later.time.
  for (int k = 1; k < ring.n; ++k) {
    const int i1 = (ring.head + kKeep - k) % kKeep;
    const int i0 = (ring.head + kKeep - k - 1) % kKeep;
    const AdsbReport& a = ring.r[i0];
    const AdsbReport& b = ring.r[i1];
    if (t > b.time_s) return false;  // newer than every report (no extrapolation)
    if (t < a.time_s) continue;
    if (b.time_s - a.time_s > options_.max_gap_s) return false;
    const double u = (t - a.time_s) / (b.time_s - a.time_s);
    *p = (1.0 - u) * a.p + u * b.p;
    // ADS-B errors are slow (they are a position source's, correlated over
    // seconds): the larger σ², not the average of independent errors.
    *var = std::max(ring.var[i0], ring.var[i1]);
    return true;
  }
  return false;
}

bool AdsbTracks::Velocity(std::uint32_t address, TimeS t, Vec2* v) const {
  const auto it = rings_.find(address);
  if (it == rings_.end() || !std::isfinite(t)) return false;
  const Ring& ring = it->second;
  // Σw, Σw·τ, Σw·τ², Σw·p, Σw·τ·p with τ = t_k − t (centred at t: well conditioned).
  double sw = 0.0, st = 0.0, stt = 0.0;
  Vec2 sp = Vec2::Zero(), stp = Vec2::Zero();
  int used = 0;
  for (int k = 0; k < ring.n; ++k) {  // newest first
    const int i = (ring.head + kKeep - 1 - k) % kKeep;
    const double tau = ring.r[i].time_s - t;
    if (tau > kVelocitySpanS) continue;
    if (tau < -kVelocitySpanS) break;  // the rest are older still
    const double w = 1.0 / ring.var[i];
    sw += w;
    st += w * tau;
    stt += w * tau * tau;
    sp += w * ring.r[i].p;
    stp += w * tau * ring.r[i].p;
    ++used;
  }
  const double d = sw * stt - st * st;
  if (used < 2 || !(d > 1e-12 * sw * stt)) return false;
  *v = (sw * stp - st * sp) / d;
  return true;
}

namespace {
template <class Map>
std::vector<std::uint32_t> SortedKeys(const Map& m) {
  std::vector<std::uint32_t> k;
  k.reserve(m.size());
  for (const auto& [key, v] : m) k.push_back(key);
  std::sort(k.begin(), k.end());
  return k;
}
constexpr std::int64_t kMaxAddresses = 1 << 24;

// The range normal equations A u = c over [ΔR_r, K_r] of every radar (the
// delays eliminated), solved on the radars that have range information at
// all (seen): u and its covariance, for K′ = K·10⁵ (metres at 100 km) so that
// the conditioning check is fair; ok false when ill-conditioned.
constexpr double kScale = 1e5;
struct RangeSolution {
  std::vector<int> seen;
  Eigen::MatrixXd cov;
  Eigen::VectorXd u;
  bool ok = false;
};
RangeSolution SolveRanges(const Eigen::MatrixXd& A, const Eigen::VectorXd& c, int n) {
  RangeSolution sol;
  for (int r = 0; r < n; ++r)
    if (A(2 * r, 2 * r) > 0.0) sol.seen.push_back(r);
  const int m = static_cast<int>(sol.seen.size());
  Eigen::MatrixXd As(2 * m, 2 * m);
  Eigen::VectorXd cs(2 * m);
  for (int i = 0; i < 2 * m; ++i) {
    const int gi = 2 * sol.seen[i / 2] + i % 2;
    const double si = i % 2 ? 1.0 / kScale : 1.0;
    cs(i) = c(gi) * si;
    for (int j = 0; j < 2 * m; ++j) {
      const int gj = 2 * sol.seen[j / 2] + j % 2;
      As(i, j) = A(gi, gj) * si * (j % 2 ? 1.0 / kScale : 1.0);
    }
  }
  sol.cov = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  sol.u = Eigen::VectorXd::Zero(2 * m);
  if (m > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(As);
    const Eigen::VectorXd ev = eig.eigenvalues();
    const double top = ev.maxCoeff();
    if (top > 0.0 && ev.minCoeff() > 1e-12 * top) {
      sol.cov = eig.eigenvectors() * ev.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
      sol.u = sol.cov * cs;
      sol.ok = true;
    }
  }
  return sol;
}
}  // namespace

TimeS AdsbTracks::Newest(std::uint32_t address) const {
  const auto it = rings_.find(address);
  if (it == rings_.end() || it->second.n == 0) return -std::numeric_limits<double>::infinity();
  return it->second.r[(it->second.head + kKeep - 1) % kKeep].time_s;
}

void AdsbTracks::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(rings_.size()));
  for (const std::uint32_t address : SortedKeys(rings_)) {
    const Ring& ring = rings_.at(address);
    out->PutInt(address);
    out->PutInt(ring.n);
    for (int k = ring.n; k >= 1; --k) {  // oldest first
      const int i = (ring.head + kKeep - k) % kKeep;
      const AdsbReport& r = ring.r[i];
      out->Put(r.time_s);
      out->PutMatrix(r.p);
      out->PutInt(r.nacp);
      out->PutInt(r.nic);
      out->Put(ring.var[i]);
    }
  }
}

bool AdsbTracks::Load(StateIn* in) {
  rings_.clear();
  const std::int64_t n = in->GetInt(0, kMaxAddresses);
  for (std::int64_t a = 0; a < n && in->ok(); ++a) {
    const auto address = static_cast<std::uint32_t>(in->GetInt(0, 0xFFFFFF));
    Ring& ring = rings_[address];
    ring.n = static_cast<int>(in->GetInt(0, kKeep));
    for (int k = 0; k < ring.n; ++k) {
      AdsbReport& r = ring.r[k];
      r.address = address;
      r.time_s = in->Get();
      in->GetFinite(r.p);
      r.nacp = static_cast<int>(in->GetInt(-1, 11));
      r.nic = static_cast<int>(in->GetInt(-1, 11));
      ring.var[k] = in->Get();
      if (!std::isfinite(r.time_s) || !(ring.var[k] > 0.0) || (k > 0 && !(r.time_s > ring.r[k - 1].time_s))) in->Fail();
    }
    ring.head = ring.n % kKeep;
  }
  return in->ok();
}

// ------------------------------------------------------------- AdsbReference

AdsbReference::AdsbReference(const PlaneProjection& projection, std::vector<double> sigma_range_m,
                             std::vector<double> sigma_azimuth_rad, const AdsbOptions& options)
    : projection_(projection), sigma_range_m_(std::move(sigma_range_m)),
      sigma_azimuth_rad_(std::move(sigma_azimuth_rad)), options_(options),
      estimates_(sigma_range_m_.size()) {}

void AdsbReference::OnPlot(const Plot& plot, std::uint32_t address, double height_m, const AdsbTracks& tracks) {
  if (address == 0 || plot.radar < 0 || plot.radar >= static_cast<RadarIndex>(sigma_range_m_.size())) return;
  if (!std::isfinite(plot.range_m) || !std::isfinite(plot.azimuth_rad)) return;
  Vec2 p;
  double var_a = 0.0;
  if (!tracks.At(address, plot.time_s, &p, &var_a)) {
    ++stats_.plots_unmatched;
    return;
  }
  double ra = 0.0, ta = 0.0;
  projection_.Measure(plot.radar, p, height_m, &ra, &ta);
  if (!std::isfinite(ra) || !std::isfinite(ta) || ra < 1.0) return;
  const double sr = sigma_range_m_[static_cast<std::size_t>(plot.radar)];
  const double st = sigma_azimuth_rad_[static_cast<std::size_t>(plot.radar)];
  const double y = plot.range_m - ra;
  const double yt = std::remainder(plot.azimuth_rad - ta, 2.0 * kPi);
  const double w = 1.0 / (sr * sr + var_a);
  const double aw = 1.0 / (st * st + var_a / (ra * ra));
  Aircraft& ac = aircraft_[address];
  ac.last = std::max(ac.last, plot.time_s);
  latest_ = std::max(latest_, plot.time_s);
  Sums& s = ac.by_radar[plot.radar];
  s.w += w;
  s.wr += w * ra;
  s.wrr += w * ra * ra;
  s.wy += w * y;
  s.wry += w * ra * y;
  s.wyy += w * y * y;
  s.aw += aw;
  s.awy += aw * yt;
  s.awyy += aw * yt * yt;
  ++s.n;
  ++stats_.plots_matched;
}

void AdsbReference::SolveOnce() {
  const int n = static_cast<int>(sigma_range_m_.size());
  const double prior = 1.0 / (options_.transponder_sigma_m * options_.transponder_sigma_m);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(2 * n);
  std::vector<double> aw(n, 0.0), awy(n, 0.0);
  std::vector<std::int64_t> plots(n, 0), aircraft(n, 0);
  Eigen::VectorXd g(2 * n);
  for (const auto& [address, ac] : aircraft_) {
    if (ac.excluded) continue;
    double ca = prior, da = 0.0;
    g.setZero();
    for (const auto& [r, s] : ac.by_radar) {
      A(2 * r, 2 * r) += s.w;
      A(2 * r, 2 * r + 1) += s.wr;
      A(2 * r + 1, 2 * r) += s.wr;
      A(2 * r + 1, 2 * r + 1) += s.wrr;
      c(2 * r) += s.wy;
      c(2 * r + 1) += s.wry;
      g(2 * r) = s.w;
      g(2 * r + 1) = s.wr;
      ca += s.w;
      da += s.wy;
      aw[r] += s.aw;
      awy[r] += s.awy;
      plots[r] += s.n;
      ++aircraft[r];
    }
    // Eliminate the aircraft's delay b (shared by its radars), prior N(0, σ_b²).
    A.noalias() -= (g / ca) * g.transpose();
    c -= g * (da / ca);
  }
  const RangeSolution sol = SolveRanges(A, c, n);
  for (int r = 0; r < n; ++r) {
    AdsbRadarEstimate& e = estimates_[r];
    e = AdsbRadarEstimate{};
    e.plots = plots[r];
    e.aircraft = aircraft[r];
  }
  for (int i = 0; i < static_cast<int>(sol.seen.size()); ++i) {
    const int r = sol.seen[i];
    if (!sol.ok || !(aw[r] > 0.0)) continue;
    AdsbRadarEstimate& e = estimates_[r];
    e.observable = true;
    e.bias.range_bias_m = sol.u(2 * i);
    e.bias.range_gain = sol.u(2 * i + 1) / kScale;
    e.bias.azimuth_bias_rad = awy[r] / aw[r];
    e.covariance(0, 0) = sol.cov(2 * i, 2 * i);
    e.covariance(0, 1) = e.covariance(1, 0) = sol.cov(2 * i, 2 * i + 1) / kScale;
    e.covariance(1, 1) = sol.cov(2 * i + 1, 2 * i + 1) / (kScale * kScale);
    e.covariance(2, 2) = 1.0 / aw[r];
  }
}

AdsbReference::Verdict AdsbReference::Judge(std::uint32_t address) const {
  const auto it = aircraft_.find(address);
  if (it == aircraft_.end() || !it->second.judged) return Verdict::kNotJudged;
  return it->second.excluded ? Verdict::kExcluded : Verdict::kGood;
}

void AdsbReference::Solve() {
  std::erase_if(aircraft_, [&](const auto& kv) { return kv.second.last < latest_ - options_.judge_window_s; });
  for (auto& [address, ac] : aircraft_) {
    ac.excluded = false;
    std::int64_t nplots = 0;
    for (const auto& [r, s] : ac.by_radar) nplots += s.n;
    ac.judged = nplots >= options_.bad_min_plots;
  }
  stats_.aircraft_excluded = stats_.plots_excluded = 0;
  const double sb = options_.transponder_sigma_m;
  const double prior = 1.0 / (sb * sb);
  for (int iteration = 0; iteration < 64; ++iteration) {
    SolveOnce();
    // The worst aircraft, if beyond what its stated quality allows.
    double worst = 0.0;
    Aircraft* worst_ac = nullptr;
    for (auto& [address, ac] : aircraft_) {
      if (ac.excluded) continue;
      double ca = prior, da = 0.0;
      std::int64_t nplots = 0;
      for (const auto& [r, s] : ac.by_radar) {
        const AdsbRadarEstimate& e = estimates_[r];
        ca += s.w;
        da += s.wy - (e.observable ? e.bias.range_bias_m * s.w + e.bias.range_gain * s.wr : 0.0);
        nplots += s.n;
      }
      if (nplots < options_.bad_min_plots) continue;
      const double b = da / ca;
      double chi2 = 0.0;
      for (const auto& [r, s] : ac.by_radar) {
        const AdsbRadarEstimate& e = estimates_[r];
        const double a = (e.observable ? e.bias.range_bias_m : 0.0) + b;
        const double k = e.observable ? e.bias.range_gain : 0.0;
        const double th = e.observable ? e.bias.azimuth_bias_rad : s.awy / s.aw;
        chi2 += s.wyy - 2 * a * s.wy - 2 * k * s.wry + a * a * s.w + 2 * a * k * s.wr + k * k * s.wrr;
        chi2 += s.awyy - 2 * th * s.awy + th * th * s.aw;
      }
      const double dof = static_cast<double>(2 * nplots - 1);
      const double score = std::max(chi2 / dof / options_.bad_chi2_per_dof, std::abs(b) / (options_.bad_delay_sigmas * sb));
      if (score > 1.0 && score > worst) {
        worst = score;
        worst_ac = &ac;
      }
    }
    if (worst_ac == nullptr) return;
    worst_ac->excluded = true;
    ++stats_.aircraft_excluded;
    for (const auto& [r, s] : worst_ac->by_radar) stats_.plots_excluded += s.n;
  }
  SolveOnce();
}

void AdsbReference::Save(StateOut* out) const {
  out->PutInt(stats_.plots_matched);
  out->PutInt(stats_.plots_unmatched);
  out->PutInt(stats_.aircraft_excluded);
  out->PutInt(stats_.plots_excluded);
  out->Put(latest_);
  out->PutInt(static_cast<std::int64_t>(aircraft_.size()));
  for (const std::uint32_t address : SortedKeys(aircraft_)) {
    const Aircraft& ac = aircraft_.at(address);
    out->PutInt(address);
    out->PutInt(ac.excluded ? 1 : 0);
    out->PutInt(ac.judged ? 1 : 0);
    out->Put(ac.last);
    std::vector<RadarIndex> radars;
    for (const auto& [r, sums] : ac.by_radar) radars.push_back(r);
    std::sort(radars.begin(), radars.end());
    out->PutInt(static_cast<std::int64_t>(radars.size()));
    for (const RadarIndex r : radars) {
      const Sums& m = ac.by_radar.at(r);
      out->PutInt(r);
      for (double v : {m.w, m.wr, m.wrr, m.wy, m.wry, m.wyy, m.aw, m.awy, m.awyy}) out->Put(v);
      out->PutInt(m.n);
    }
  }
  for (const AdsbRadarEstimate& e : estimates_) {
    out->PutInt(e.observable ? 1 : 0);
    out->PutMatrix(e.bias.vec());
    out->PutMatrix(e.covariance);
    out->PutInt(e.plots);
    out->PutInt(e.aircraft);
  }
}

bool AdsbReference::Load(StateIn* in) {
  const auto n_radars = static_cast<RadarIndex>(sigma_range_m_.size());
  constexpr std::int64_t kMaxCount = std::int64_t{1} << 52;
  stats_.plots_matched = in->GetInt(0, kMaxCount);
  stats_.plots_unmatched = in->GetInt(0, kMaxCount);
  stats_.aircraft_excluded = in->GetInt(0, kMaxAddresses);
  stats_.plots_excluded = in->GetInt(0, kMaxCount);
  latest_ = in->Get();
  if (std::isnan(latest_)) in->Fail();
  aircraft_.clear();
  const std::int64_t n = in->GetInt(0, kMaxAddresses);
  for (std::int64_t a = 0; a < n && in->ok(); ++a) {
    Aircraft& ac = aircraft_[static_cast<std::uint32_t>(in->GetInt(0, 0xFFFFFF))];
    ac.excluded = in->GetBool();
    ac.judged = in->GetBool();
    ac.last = in->Get();
    if (std::isnan(ac.last)) in->Fail();
    const std::int64_t m = in->GetInt(0, n_radars);
    for (std::int64_t k = 0; k < m && in->ok(); ++k) {
      Sums& s = ac.by_radar[static_cast<RadarIndex>(in->GetInt(0, n_radars - 1))];
      for (double* v : {&s.w, &s.wr, &s.wrr, &s.wy, &s.wry, &s.wyy, &s.aw, &s.awy, &s.awyy}) {
        *v = in->Get();
        if (!std::isfinite(*v)) in->Fail();
      }
      s.n = in->GetInt(0, kMaxCount);
    }
  }
  for (AdsbRadarEstimate& e : estimates_) {
    e.observable = in->GetBool();
    Vec3 b;
    in->GetFinite(b);
    e.bias = RadarBias::FromVec(b);
    in->GetFinite(e.covariance);
    e.plots = in->GetInt(0, kMaxCount);
    e.aircraft = in->GetInt(0, kMaxAddresses);
  }
  return in->ok();
}

std::vector<std::uint32_t> AdsbReference::excluded() const {
  std::vector<std::uint32_t> out;
  for (const auto& [address, ac] : aircraft_)
    if (ac.excluded) out.push_back(address);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace ssrbias
