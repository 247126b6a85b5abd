// Block bank of the joint network filter (network_filter_bank.hpp); paper §6
// scheme 4, built past the paper with plot groups (no plot counted twice)
// and every aircraft's delay as a nuisance parameter (docs/design.md).
#include "ssrbias/core/network_filter_bank.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace ssrbias {

namespace {
// The time biases of the joint filter as each radar's candidate: the marginal
// (its σ holds the prior's network-common part, which no pair observes) and
// the σ of the radar's Δt relative to the network mean (the observable part).
void SetTimeCandidates(const NetworkFilter& net, std::vector<Candidate>* cand) {
  const int n = net.radars();
  const Eigen::MatrixXd Ptt = net.P().bottomRightCorner(n, n);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd Prel = C * Ptt * C.transpose();
  const double common = Ptt.sum() / (static_cast<double>(n) * n);
  for (int r = 0; r < n; ++r) {
    Candidate& c = (*cand)[r];
    c.has_time = true;
    c.time_bias_s = net.TimeMean(r);
    c.time_var = Ptt(r, r);
    c.time_rel_var = Prel(r, r);
    c.time_common_var = common;
  }
}
}  // namespace

double NetworkFilterBank::RobustWeight(double chi2) const { return env_.ctx.RobustWeight(chi2); }

Linearised NetworkFilterBank::Weighted(Linearised L, double w) {
  if (w < 1.0) L.Rn /= w;
  return L;
}

NetworkFilterBank::NetworkFilterBank(const BankEnvironment& env)
    : env_(env), e_(env.ctx.options.estimation), pair_block_pairs_(env.pairs.size(), 0) {
  const int n = env_.ctx.n_radars;
  const bool tb = e_.time_bias;
  // Time biases: the configured σ is the prior of the network-common Δt (the
  // only thing that fixes it); each Δt is otherwise diffuse (σ × 1000, as the
  // other terms), so that the relative time biases come from the data alone.
  const double sc = e_.time_bias_prior_sigma_s;
  const double time_info = tb ? 1.0 / (1e6 * sc * sc) : 0.0;
  net_ = std::make_unique<NetworkFilter>(n, env_.ctx.radar_prior_info, time_info, tb ? 1.0 / (sc * sc) : 0.0);
  if (tb) time_gate_var_.assign(n, sc * sc);
  block_ = NetworkBlock(n, tb);
  ft_block_ = NetworkBlock(n, tb);
  scratch_ = NetworkBlock(n, tb);
  diffuse_diag_ = Eigen::VectorXd((tb ? 4 : 3) * n);
  for (int r = 0; r < n; ++r) diffuse_diag_.segment<3>(3 * r) = env_.ctx.radar_prior_info;
  // A block alone: the time biases diffuse too (the common Δt, unobserved,
  // then stays at the linearisation point).
  if (tb) diffuse_diag_.tail(n).setConstant(time_info);
  EnsureBlockSlots();
}

void NetworkFilterBank::EnsureAircraft(std::size_t n) {
  if (n > aircraft_.size()) aircraft_.resize(n);
}

void NetworkFilterBank::EnsureBlockSlots() {
  const std::size_t cap = net_->slot_capacity();
  block_.EnsureSlots(cap);
  ft_block_.EnsureSlots(cap);
  scratch_.EnsureSlots(cap);
}

int NetworkFilterBank::AddFixedTransponderSlot(double info, double delay_m) {
  const int slot = net_->AddSlot(info, delay_m);
  EnsureBlockSlots();
  return slot;
}

int NetworkFilterBank::NetSlotOf(Aircraft& ac) {
  if (ac.net_slot >= 0) return ac.net_slot;
  ac.net_slot = net_->AddSlot(env_.ctx.slot_prior_info, 0.0);
  ac.slot_radars.Clear();
  ac.slot_var_epoch = 0;
  EnsureBlockSlots();
  return ac.net_slot;
}

// ------------------------------------------------------------------ per plot
// A plot of a radar already in the group, too late for the group's first
// plot, without velocity, or refused by the gate, closes the group and starts
// a new one. O(size of the group) per plot; the group's information goes to
// the block when it closes or when the block fires (FlushGroup).
void NetworkFilterBank::AddPlot(AircraftIndex aircraft, const StoredPlot& cur) {
  Aircraft& ac = aircraft_[aircraft];
  Group& G = ac.group;
  const RadarIndex r = cur.radar;
  const int slot = e_.transponder_nuisance ? NetSlotOf(ac) : -1;
  if (slot >= 0 && (ac.reslot || ac.slot_radars.CountWith(r) > kMaxSlotRadars)) {
    // The delay slot's coupling is full (an aircraft seen by more than
    // kMaxSlotRadars radars over its life): its plots wait for a fresh
    // slot, given at the next block.
    ac.reslot = true;
    FlushGroup(aircraft, G);
    G.n = 0;
    return;
  }
  const double b_lin = slot >= 0 ? net_->slot_bias(slot) : 0.0;
  const Linearised L = env_.ctx.LinearisePlot(cur, env_.table.bias[r], b_lin);
  Vec2 v = Vec2::Zero();
  double var_v = 0.0;
  bool join = G.n > 0 && G.size() < kMaxGroupRadars && !G.fused.Has(r) && G.slot == slot &&
              std::abs(cur.t - G.m[0].plot.t) <= PairMaxGapS(e_, env_.ctx.site(G.m[0].plot.radar), env_.ctx.site(r));
  if (join && !env_.aircraft.Velocity(aircraft, 0.5 * (cur.t + G.m[0].plot.t), &v, &var_v)) {
    env_.counters.pairs_no_velocity++;
    join = false;
  }
  if (join && env_.aircraft.Judge(aircraft, G.m[0].plot.t, cur.t) != AircraftTable::Verdict::kTrusted) {
    env_.counters.pairs_manoeuvre++;  // a biased extrapolation is kept out, not down-weighted
    join = false;
  }
  const double dt = G.n > 0 ? G.m[0].plot.t - cur.t : 0.0;  // to the group's first time
  const Vec2 shift = v * dt;
  const double q = env_.ctx.ExtrapolationVariance(var_v, dt);
  if (join) {
    if (G.epoch != lin_epoch_) Relinearise(G);
    Vec2 tshift = Vec2::Zero();  // time_bias: from the corrected times
    if (e_.time_bias) {
      if (G.n == 1 && G.m[0].v.isZero(0.0)) {  // the first member takes the first join's velocity
        G.m[0].v = v;
        G.fused.SetTimeColumn(0, -v);  // member 0 is the fused group's first (a reference comes after it)
        if (G.ref_at >= 0) Relinearise(G);  // the reference moves with member 0's velocity (RefShift)
      }
      tshift = v * (net_->TimeMean(r) - net_->TimeMean(G.m[0].plot.radar));
    }
    const GroupPrediction pred = G.fused.Predict(L, shift + tshift, q);
    Mat3 P;
    Vec3 d;
    GateTerms(r, &P, &d);
    const double delay_var = slot >= 0 ? GateDelayVariance(ac, slot) : env_.ctx.PriorDelayVariance();
    double chi2;
    if (e_.time_bias) {  // the time biases' uncertainty along the track (new radar's and the first member's)
      GroupPrediction pg = pred;
      pg.R.noalias() += v * v.transpose() * (time_gate_var_[r] + time_gate_var_[G.m[0].plot.radar]);
      chi2 = G.fused.Gate(pg, L.J, P, d, delay_var);
    } else {
      chi2 = G.fused.Gate(pred, L.J, P, d, delay_var);
    }
    if (chi2 <= e_.gate_chi2) {
      // Robust loss (Huber by reweighting): an innovation beyond k σ (in the
      // χ² metric, full covariance) enters with weight k/√χ², its noise
      // inflated by 1/w, so that what passes the gate has bounded influence;
      // the information (and so the σ) is the weighted one.
      const double w = RobustWeight(chi2);
      if (w < 1.0) env_.counters.pairs_downweighted++;
      const Linearised Lw = Weighted(L, w);
      GroupPrediction pw = pred;
      pw.R /= w;
      if (env_.ctx.options.transponder.enabled) TransponderUpdateFromGroup(aircraft, G, r, Lw, pw, b_lin);
      G.fused.Add(r, Lw, shift + tshift, q / w, P, d);
      if (e_.time_bias) G.fused.SetTimeColumn(G.fused.size() - 1, -v);
      G.m[G.n++] = GroupMember{cur, shift, q, w, e_.time_bias ? v : Vec2::Zero()};
      if (slot >= 0) ac.slot_radars.Add(r);
      env_.counters.pairs++;  // one innovation = one measurement pair's worth
      env_.tally.pairs++;
      for (int k = 0; k < G.n; ++k) env_.tally.radar_samples[G.m[k].plot.radar]++;
      const int pi = env_.pairs.Index(r, G.m[0].plot.radar);
      if (pi >= 0) pair_block_pairs_[pi]++;
      return;
    }
    env_.counters.pairs_gated++;
  }
  FlushGroup(aircraft, G);
  G.n = 1;
  G.counted = 0;
  G.slot = slot;
  G.ref_at = kNoReference;
  G.m[0] = GroupMember{cur, Vec2::Zero(), 0.0};
  G.fused.Clear();
  Mat3 P;
  Vec3 d;
  GateTerms(r, &P, &d);
  G.fused.Add(r, L, Vec2::Zero(), 0.0, P, d);
  G.epoch = lin_epoch_;
  if (slot >= 0) ac.slot_radars.Add(r);
}

// The group's information not yet in a block goes into the current one.
void NetworkFilterBank::FlushGroup(AircraftIndex a, Group& G) {
  if (G.n == 0) return;
  TryReference(a, G);
  if (G.size() < 2 || G.counted >= G.size()) return;
  if (G.epoch != lin_epoch_) Relinearise(G);
  G.fused.Flush(G.counted, G.slot, &block_);
  if (!net_->initialised() && e_.bootstrap_iterations > 0)
    boot_.push_back(BootGroup{G.slot, G.counted, std::vector<GroupMember>(G.m.begin(), G.m.begin() + G.n), G.ref_at,
                              G.ref_y, G.ref_var});
  G.counted = G.size();
}

// ADS-B (adsb_stage.hpp): the aircraft's position at the group's first time,
// once per group, tried when the group flushes (the report after that time
// has usually arrived by then; at a block's end it may not have: the next
// flush tries again). Gated against the group's radar fusion with the
// radars' covariance and the delay's, and weighted by the robust loss, as a
// plot joining the group is.
void NetworkFilterBank::TryReference(AircraftIndex a, Group& G) {
  if (env_.adsb == nullptr || G.ref_at != kNoReference || G.size() >= kMaxGroupRadars) return;
  Vec2 y;
  double var = 0.0;
  switch (env_.adsb->ReferenceAt(a, G.m[0].plot.t, &y, &var)) {
    case AdsbStage::Match::kNone: return;  // no report bracketing the time (yet)
    case AdsbStage::Match::kRefused: G.ref_at = kReferenceRefused; return;
    case AdsbStage::Match::kUse: break;
  }
  if (G.epoch != lin_epoch_) Relinearise(G);
  const GroupPrediction pred = G.fused.PredictReference(y + RefShift(G), var);
  const double delay_var = G.slot >= 0 ? SlotVariance(aircraft_[a], G.slot) : env_.ctx.PriorDelayVariance();
  const double chi2 = G.fused.Gate(pred, Mat23::Zero(), Mat3::Zero(), Vec3::Zero(), delay_var);
  if (!(chi2 <= e_.gate_chi2)) {
    G.ref_at = kReferenceRefused;
    env_.adsb->CountMember(true);
    return;
  }
  var /= RobustWeight(chi2);
  G.ref_at = G.size();
  G.ref_y = y;
  G.ref_var = var;
  G.fused.AddReference(y + RefShift(G), var);
  env_.adsb->CountMember(false);
}

// The delay's marginal variance changes only when the network filter does
// (at a block): cached per aircraft and linearisation epoch.
double NetworkFilterBank::SlotVariance(Aircraft& ac, int slot) const {
  if (ac.slot_var_epoch != lin_epoch_) {
    ac.slot_var = net_->slot_variance(slot);
    ac.slot_var_epoch = lin_epoch_;
  }
  return ac.slot_var;
}

double NetworkFilterBank::GateDelayVariance(Aircraft& ac, int slot) const {
  const double v = SlotVariance(ac, slot);
  return net_->slot_prior_info()[slot] < env_.ctx.slot_prior_info ? std::min(v, env_.ctx.PriorDelayVariance()) : v;
}

// The group's members linearised again at the current corrections and delay
// (a block changed them since).
void NetworkFilterBank::Relinearise(Group& G) const {
  const double b_lin = G.slot >= 0 ? net_->slot_bias(G.slot) : 0.0;
  G.fused.Clear();
  const Vec2 ref_y = G.ref_y + RefShift(G);
  for (int k = 0; k < G.n; ++k) {
    if (k == G.ref_at) G.fused.AddReference(ref_y, G.ref_var);
    const StoredPlot& p = G.m[k].plot;
    Mat3 P;
    Vec3 d;
    GateTerms(p.radar, &P, &d);
    const double w = G.m[k].w;
    const Vec2 ts = e_.time_bias ? TimeShift(G, k) : Vec2::Zero();
    G.fused.Add(p.radar, Weighted(env_.ctx.LinearisePlot(p, env_.table.bias[p.radar], b_lin), w), G.m[k].shift + ts,
                G.m[k].q / w, P, d);
    if (e_.time_bias) G.fused.SetTimeColumn(G.fused.size() - 1, -G.m[k].v);
  }
  if (G.ref_at == G.n) G.fused.AddReference(ref_y, G.ref_var);
  G.epoch = lin_epoch_;
}

// time_bias: the group's time is member 0's corrected time t₀ − Δt̂₀; the
// ADS-B reference (GNSS time: no time bias of its own, a zero time column)
// is taken at the stamp t₀ and extrapolated back by Δt̂₀ with member 0's
// velocity. Against it, member 0's −v·δΔt₀ is seen whole: with ADS-B the
// network-common time bias is observable.
Vec2 NetworkFilterBank::RefShift(const Group& G) const {
  if (!e_.time_bias || G.n == 0) return Vec2::Zero();
  return -G.m[0].v * net_->TimeMean(G.m[0].plot.radar);
}

Vec2 NetworkFilterBank::TimeShift(const Group& G, int k, const Eigen::VectorXd* x) const {
  const RadarIndex r = G.m[k].plot.radar, r0 = G.m[0].plot.radar;
  if (x == nullptr) return G.m[k].v * (net_->TimeMean(r) - net_->TimeMean(r0));
  const int toff = 3 * env_.ctx.n_radars;
  return G.m[k].v * ((*x)[toff + r] - (*x)[toff + r0]);
}

// A recorded group's information at biases x (3N) and delay 0 (the network
// is not initialised yet), into *block. With a robust loss the members are
// weighted again at x (IRLS): each member's innovation against the fusion of
// the members before it, noise and delay prior only (x is the block's own
// solution), Huber weight inside the gate and out beyond it — the
// redescending end, which the first block needs: its groups joined against
// the wide prior (nothing estimated yet) and before the plot screen had a
// kinematic state, so a garbled range of a few km could join one. Returns
// the members left out.
int NetworkFilterBank::ReplayBoot(const BootGroup& bg, const Eigen::VectorXd& x, NetworkBlock* block) const {
  PlotGroup g;
  const int n = static_cast<int>(bg.members.size());
  const bool robust = e_.robust_loss != EstimationOptions::RobustLoss::kNone;
  const double delay_var = env_.ctx.PriorDelayVariance();
  const int toff = 3 * env_.ctx.n_radars;
  // time_bias: the reference (ADS-B at member 0's stamp) moved to member 0's
  // corrected time, as the plots are.
  const Vec2 ref_y = e_.time_bias && n > 0 ? Vec2(bg.ref_y - bg.members[0].v * x[toff + bg.members[0].plot.radar]) : bg.ref_y;
  // entry: position in the recorded group (members and the ADS-B reference),
  // the unit of bg.counted; counted: the entries kept among the first bg.counted.
  int entry = 0, counted = 0, out = 0;
  const auto reference = [&] {
    g.AddReference(ref_y, bg.ref_var);
    if (entry++ < bg.counted) ++counted;
  };
  for (int k = 0; k < n; ++k) {
    if (k == bg.ref_at) reference();
    const GroupMember& m = bg.members[static_cast<std::size_t>(k)];
    const RadarIndex r = m.plot.radar;
    Vec2 ts = Vec2::Zero();
    if (e_.time_bias) ts = m.v * (x[toff + r] - x[toff + bg.members[0].plot.radar]);
    const Linearised L = env_.ctx.LinearisePlot(m.plot, RadarBias::FromVec(x.segment<3>(3 * r)), 0.0);
    double w = m.w;
    if (robust && g.size() > 0) {
      const double chi2 = g.Gate(g.Predict(L, m.shift + ts, m.q), L.J, Mat3::Zero(), Vec3::Zero(), delay_var);
      if (!(chi2 <= e_.gate_chi2)) {
        ++out;
        ++entry;
        continue;
      }
      w = RobustWeight(chi2);
    }
    g.Add(r, Weighted(L, w), m.shift + ts, m.q / w);
    if (e_.time_bias) g.SetTimeColumn(g.size() - 1, -m.v);
    if (entry++ < bg.counted) ++counted;
  }
  if (bg.ref_at == n) reference();
  g.Flush(counted, bg.slot, block);
  return out;
}

// χ² gate of a network sample against the network's prediction: each radar's
// marginal covariance (radars without an estimate yet: the configured prior,
// as the pair gate). The cross-covariances between the radars are left out:
// O(m) instead of O(m²) per plot, and once the biases are known the noise
// dominates S anyway. Only the gate is approximate.
bool NetworkFilterBank::GateNetwork(const NetSample& s, double delay_var) const {
  const Eigen::VectorXd& x = net_->x();
  const Eigen::MatrixXd& P = net_->P();
  Vec2 nu = s.z;
  Mat2 S = s.R + s.h * s.h.transpose() * delay_var;
  for (int k = 0; k < s.m; ++k) {
    const RadarIndex a = s.radar[k];
    if (env_.table.estimated[a]) {
      nu.noalias() -= s.H[k] * (x.segment<3>(3 * a) - env_.table.bias[a].vec());
      S.noalias() += s.H[k] * P.block<3, 3>(3 * a, 3 * a) * s.H[k].transpose();
    } else {
      S.noalias() += s.H[k] * env_.ctx.gate_prior_cov.topLeftCorner<3, 3>() * s.H[k].transpose();
    }
  }
  return env_.ctx.WithinGate(nu, S);
}

// A radar's terms in the gate: its marginal covariance and the filter's
// offset from the correction; the configured prior before its first estimate.
void NetworkFilterBank::GateTerms(RadarIndex r, Mat3* P, Vec3* d) const {
  if (env_.table.estimated[r]) {
    *P = net_->RadarCovariance(r);
    *d = net_->RadarMean(r) - env_.table.bias[r].vec();
  } else {
    *P = env_.ctx.gate_prior_cov.topLeftCorner<3, 3>();
    d->setZero();
  }
}

void NetworkFilterBank::TransponderUpdateFromGroup(AircraftIndex a, const Group& G, RadarIndex r,
                                                   const Linearised& L, const GroupPrediction& pred, double b_lin) {
  // The transponder EKF works per radar pair: the pair of the new plot's
  // radar and the group's first plot's (for two radars, the exact sample).
  const RadarIndex first = G.m[0].plot.radar;
  const int pi = env_.pairs.Index(r, first);
  if (pi < 0) return;
  const RadarPair& pr = env_.pairs[pi];
  PairSample ps;
  ps.z = pred.z;
  ps.h = pred.h;
  ps.R = pred.R;
  ps.slot = G.slot;
  const Mat23 Hf = -G.fused.Sensitivity(0);
  const bool new_is_i = r == pr.i;
  ps.H.leftCols<3>() = new_is_i ? L.J : Hf;
  ps.H.rightCols<3>() = new_is_i ? Hf : L.J;
  env_.transponders.filter().Update(a, pi, ps, b_lin);
}

Mat6 NetworkFilterBank::PairCovariance(int pair) const {
  const RadarPair& pr = env_.pairs[pair];
  return net_->PairCovariance(pr.i, pr.j);
}

Eigen::VectorXd NetworkFilterBank::LinNetwork() const {
  Eigen::VectorXd lin(net_->x().size());
  for (int r = 0; r < env_.ctx.n_radars; ++r) lin.segment<3>(3 * r) = env_.table.bias[r].vec();
  // Time biases: linearised at the filter's own estimate (no correction table).
  if (net_->time_bias()) lin.tail(env_.ctx.n_radars) = net_->x().tail(env_.ctx.n_radars);
  return lin;
}

void NetworkFilterBank::AddFixedTransponderPlot(int slot, const StoredPlot& p, const FixedTransponderSite& site) {
  const RadarIndex r = p.radar;
  const Linearised L = env_.ctx.LinearisePlot(p, env_.table.bias[r], net_->slot_bias(slot));
  NetSample s;
  FixedTransponderSample(r, L, site, slot, &s);
  if (!GateNetwork(s, net_->slot_variance(slot))) {
    env_.counters.pairs_gated++;
    return;
  }
  if (ft_block_.Add(s)) {
    env_.tally.radar_samples[r]++;
    env_.tally.ft_samples++;
  }
}

// ----------------------------------------------------------------- per block
void NetworkFilterBank::Fire(double dt, BlockReport* report, std::vector<char>* updated,
                             std::vector<Candidate>* cand) {
  const int n = env_.ctx.n_radars;
  net_->Predict(env_.ctx.q_per_s.head<3>(), dt);
  for (std::size_t a = 0; a < aircraft_.size(); ++a)  // open groups: their information so far
    FlushGroup(static_cast<AircraftIndex>(a), aircraft_[a].group);
  block_.Complete();
  ft_block_.Complete();
  Eigen::VectorXd lin = LinNetwork();
  // Cold start: Gauss–Newton over the first block's groups.
  if (!net_->initialised() && !boot_.empty() && block_.samples() > 0 && e_.bootstrap_iterations > 0)
    BootstrapNetwork(&lin);
  if (ft_block_.samples() > 0) {
    ft_block_.Shift(lin - LinNetwork());
    block_.AddBlock(ft_block_);
  }
  // Per-radar observability guard on the block: enough measurements, and a
  // well-conditioned diagonal block of the block's information with the
  // delays eliminated (the radar's information given the others').
  // O(slots · radars per slot); the block-alone solve is not needed.
  std::vector<Mat3> reduced(n, Mat3::Zero());
  for (int r = 0; r < n; ++r) reduced[r] = block_.Lrr.block<3, 3>(3 * r, 3 * r);
  const std::vector<double>& sp = net_->slot_prior_info();
  for (int sidx : block_.touched) {
    const NetworkBlock::Slot& sl = block_.slots[sidx];
    const double d = sl.lbb + sp[sidx];
    if (!(d > 0.0)) continue;
    for (int k = 0; k < sl.lrb.n; ++k) reduced[sl.lrb.radar[k]].noalias() -= sl.lrb.v[k] * sl.lrb.v[k].transpose() / d;
  }
  for (int r = 0; r < n; ++r) {
    const int cnt = block_.count(r);
    if (cnt == 0) continue;
    bool ok = cnt >= e_.min_pairs_per_block;
    if (ok) {
      Mat3 D = reduced[r];
      ok = ScaledConditionNumber3(D) < e_.max_condition_number;
      if (!ok && env_.tally.radar_ft_plots[r] > 0) {
        const double sk = e_.fixed_transponder_range_gain_sigma;
        D(kRangeGain, kRangeGain) += 1.0 / (sk * sk);
        ok = ScaledConditionNumber3(D) < e_.max_condition_number;
      }
    }
    if (ok) {
      (*updated)[r] = 1;
    } else {
      env_.counters.blocks_unobservable++;
    }
  }
  std::vector<Jump> jumped;
  if (block_.samples() > 0 && net_->initialised()) CheckConsistency(lin, *updated, report, &jumped);
  if (e_.jump_sized && !jumped.empty()) TakeJumps(jumped);
  if (block_.samples() > 0) {
    net_->Update(block_, lin);
    report->pair_filters_updated = 1;
  }
  for (int k = 0; k < env_.pairs.size(); ++k) {
    const RadarPair& pr = env_.pairs[k];
    PairReport rep;
    rep.i = pr.i;
    rep.j = pr.j;
    rep.pairs = pair_block_pairs_[k];
    rep.observable = (*updated)[pr.i] && (*updated)[pr.j] && rep.pairs > 0;
    rep.reason = rep.observable ? "" : (rep.pairs == 0 ? "no data" : "radar not observable in this block");
    if (rep.observable) {  // network coupling: the joint filter's estimate (no pair-alone estimate)
      rep.block_estimate.head<3>() = net_->RadarMean(pr.i);
      rep.block_estimate.tail<3>() = net_->RadarMean(pr.j);
      rep.block_sigma = net_->PairCovariance(pr.i, pr.j).diagonal().cwiseSqrt();
    }
    report->pair_reports.push_back(rep);
    pair_block_pairs_[k] = 0;
  }
  if (net_->initialised()) {
    for (int r = 0; r < n; ++r)
      (*cand)[r] = {true, net_->RadarMean(r), net_->RadarCovariance(r), net_->RadarDataInformation(r)};
    if (net_->time_bias()) {
      SetTimeCandidates(*net_, cand);
      for (int r = 0; r < n; ++r) time_gate_var_[r] = (*cand)[r].time_rel_var;  // the common part cancels in a group
    }
  }
  block_.Clear();
  ft_block_.Clear();
  if (net_->initialised()) std::vector<BootGroup>().swap(boot_);
  else boot_.clear();
  // A radar whose biases jumped: the delays learnt with its old biases are
  // marginalised out (their information stays in the radars, exactly) and
  // their aircraft get fresh slots; then the radar's covariance is inflated
  // — with no delay coupled to it any more, exactly a random-walk step of its
  // biases — so that the next blocks take its new biases.
  if (!e_.jump_sized)
    for (const Jump& j : jumped)
      for (auto& ac : aircraft_)
        if (ac.net_slot >= 0 && net_->slot_couples(ac.net_slot, j.radar)) ac.reslot = true;
  // Aircraft whose delay slot's coupling filled up get a fresh slot.
  for (auto& ac : aircraft_) {
    if (!ac.reslot || ac.net_slot < 0) continue;
    net_->RemoveSlot(ac.net_slot);
    ac.net_slot = -1;
    ac.reslot = false;
    ac.slot_radars.Clear();
    ac.group.n = 0;  // flushed above; the next plot starts a group on the new slot
  }
  if (!e_.jump_sized)
    for (const Jump& j : jumped)
      net_->Inflate(j.radar, (e_.jump_inflation - 1.0) * net_->RadarCovariance(j.radar).diagonal());
  if (!jumped.empty()) ++lin_epoch_;  // the gate's cached delay variances
}

// The jump as the alarm block sees it: ν with covariance S. The terms that
// jumped are taken greedily, each time the one whose freeing best explains ν
// (leaves the smallest χ² of ν on the terms not taken — a ΔR step, whose
// block estimate is correlated with K's, is explained by ΔR, not K), until
// what is left is consistent with no jump (at most the 3σ quantile of its
// dof: 9 for one term, 11.8 for two); the first always is — unless several
// terms explain ν alone (then all of them are taken). Each taken term
// is loosened by ν_k² + S_kk (a conservative estimate of the step's square:
// E[ν²] = step² + S); the others keep their information.
NetworkFilterBank::Jump NetworkFilterBank::SizeJump(RadarIndex r, const Vec3& nu, const Mat3& S) {
  // χ² of ν on the terms whose bit is clear in `taken`.
  auto rest = [&](unsigned taken) {
    int idx[3], m = 0;
    for (int k = 0; k < 3; ++k)
      if (!(taken & (1u << k))) idx[m++] = k;
    if (m == 0) return 0.0;
    if (m == 1) return nu[idx[0]] * nu[idx[0]] / S(idx[0], idx[0]);
    if (m == 2) {
      const double a = S(idx[0], idx[0]), b = S(idx[0], idx[1]), c = S(idx[1], idx[1]);
      const double x = nu[idx[0]], y = nu[idx[1]];
      return (c * x * x - 2.0 * b * x * y + a * y * y) / (a * c - b * b);
    }
    Mat3 Si;
    return InvertSpd3(S, &Si) ? nu.dot(Si * nu) : 0.0;
  };
  Jump j;
  j.radar = r;
  unsigned taken = 0;
  // Ambiguous (more than one term alone explains ν, e.g. a ΔR step seen as
  // a K step by a block whose two estimates are strongly correlated): all
  // of them are loosened — losing some information, not taking a wrong term.
  for (int k = 0; k < 3; ++k)
    if (rest(1u << k) <= 11.83) taken |= 1u << k;
  if (std::popcount(taken) >= 2) {
    for (int k = 0; k < 3; ++k)
      if (taken & (1u << k)) j.add[k] = nu[k] * nu[k] + S(k, k);
    return j;
  }
  taken = 0;
  for (int m = 3; m > 0; --m) {
    int best = -1;
    double best_rest = 0.0;
    for (int k = 0; k < 3; ++k) {
      if (taken & (1u << k)) continue;
      const double c = rest(taken | (1u << k));
      if (best < 0 || c < best_rest) {
        best = k;
        best_rest = c;
      }
    }
    taken |= 1u << best;
    j.add[best] = nu[best] * nu[best] + S(best, best);
    if (!(best_rest > (m - 1 == 1 ? 9.0 : 11.83))) break;  // m − 1 terms left (none: 0)
  }
  return j;
}

// The delays of the aircraft seen by a radar that jumped were learnt with its
// old biases: kept, the covariance inflation (which keeps each delay's
// conditional on the radars) would drag them along with the radar's new
// biases. They are marginalised out (exact: their information stays in the
// radars) and the aircraft continue on fresh slots — with a negligible
// prior, since the delay's prior is already in what was marginalised (a
// second one would be information nobody measured: the common range offset
// of the network is mostly fixed by the delay priors). The block's sums on
// the old slot move to the fresh one (linearised at the same delay). Then
// the radar's covariance is inflated: with no delay coupled to it, exactly a
// random-walk step of its biases; and the block's update that follows takes
// the new biases at once.
void NetworkFilterBank::TakeJumps(const std::vector<Jump>& jumps) {
  constexpr double kFreshDelayInfo = 1e-10;  // 1/(100 km)²: no prior, numerically safe
  for (auto& ac : aircraft_) {
    const int s = ac.net_slot;
    if (s < 0) continue;
    const bool in_block = static_cast<std::size_t>(s) < block_.is_touched.size() && block_.is_touched[s];
    bool coupled = false;
    for (const Jump& j : jumps)
      coupled = coupled || net_->slot_couples(s, j.radar) || (in_block && block_.slots[s].lrb.Find(j.radar) >= 0);
    if (!coupled) continue;
    const int fresh = net_->AddSlot(kFreshDelayInfo, net_->slot_bias(s));
    EnsureBlockSlots();
    block_.MoveSlot(s, fresh);
    net_->RemoveSlot(s);
    ac.net_slot = fresh;
    ac.slot_radars.Clear();
    if (in_block) {
      const SparseCoupling& c = block_.slots[fresh].lrb;
      for (int k = 0; k < c.n; ++k) ac.slot_radars.Add(c.radar[k]);
    }
    ac.slot_var_epoch = 0;
    ac.group.n = 0;  // flushed; the next plot starts a group on the fresh slot
  }
  for (const Jump& j : jumps) net_->Inflate(j.radar, j.add);
}

// The block alone (its own solve, diffuse radar priors) against the filter's
// prediction, radar by radar: ν = x̂_block − x̂, S = P_block + P (each radar's
// marginal; block and prediction are independent). χ²(3)/3 is the radar's
// normalised innovation statistic (NIS) of the block, ≈ 1 when the model
// fits. A step in the radar's biases makes ν the step (the block sees the
// new biases, the prediction the old ones): a one-sided CUSUM on
// χ² − (3 + 3) over the blocks raises the alarm past jump_threshold. On
// alarm the radar's covariance is inflated (jump_inflation × its diagonal)
// so the filter takes the new biases from the
// block and the next ones instead of drifting towards them (done in Fire,
// after this block's update: see there).
void NetworkFilterBank::CheckConsistency(const Eigen::VectorXd& lin, const std::vector<char>& updated,
                                         BlockReport* report, std::vector<Jump>* jumped) {
  const int n = env_.ctx.n_radars;
  if (health_.size() != static_cast<std::size_t>(n)) health_.assign(n, Health{});
  Eigen::VectorXd delta;
  Eigen::MatrixXd cov;
  // The block alone with every delay's physical prior (a fresh slot after a
  // jump has none in the filter, TakeJumps; the block alone needs it).
  std::vector<double> sp = net_->slot_prior_info();
  for (double& v : sp)
    if (v > 0.0) v = std::max(v, env_.ctx.slot_prior_info);
  if (!SolveNetworkBlock(block_, sp, diffuse_diag_, &delta, &cov)) return;
  const auto window = static_cast<std::size_t>(e_.consistency_blocks);
  for (int r = 0; r < n; ++r) {
    if (!updated[r] || !env_.table.estimated[r]) continue;
    const Vec3 nu = lin.segment<3>(3 * r) + delta.segment<3>(3 * r) - net_->RadarMean(r);
    const Mat3 S = net_->RadarCovariance(r) + cov.block<3, 3>(3 * r, 3 * r);
    Mat3 Si;
    if (!InvertSpd3(S, &Si)) continue;
    const double chi2 = nu.dot(Si * nu);
    if (!std::isfinite(chi2)) continue;
    Health& h = health_[r];
    h.recent.push_back(chi2 / 3.0);
    if (h.recent.size() > window) h.recent.erase(h.recent.begin(), h.recent.end() - static_cast<std::ptrdiff_t>(window));
    double mean = 0.0;
    for (double v : h.recent) mean += v / static_cast<double>(h.recent.size());
    RadarReport& rr = report->radar_reports[r];
    rr.nis = chi2 / 3.0;
    rr.consistency = mean;
    if (!e_.jump_detection) continue;
    h.cusum = std::max(0.0, h.cusum + chi2 - 6.0);
    if (h.cusum > e_.jump_threshold) {
      rr.jump = true;
      env_.counters.bias_jumps++;
      h.cusum = 0.0;
      jumped->push_back(SizeJump(r, nu, S));
    }
  }
}

// Gauss–Newton over the network's first block, as the pair bank's Bootstrap
// does for a pair.
void NetworkFilterBank::BootstrapNetwork(Eigen::VectorXd* lin) {
  Eigen::VectorXd delta;
  Eigen::MatrixXd cov;
  const std::vector<double>& sp = net_->slot_prior_info();
  if (!SolveNetworkBlock(block_, sp, diffuse_diag_, &delta, &cov)) return;
  Eigen::VectorXd x = *lin;
  bool replayed = false;
  int regated = 0;
  for (int it = 0; it < e_.bootstrap_iterations; ++it) {
    const Eigen::VectorXd step = delta;
    x += step;
    scratch_.Clear();
    int out = 0;
    for (const BootGroup& bg : boot_) out += ReplayBoot(bg, x, &scratch_);
    scratch_.Complete();
    Eigen::VectorXd next;
    Eigen::MatrixXd next_cov;
    // An iterate that diverged (an ill-posed first block) can linearise a
    // group to a singular noise: its information is then infinite or NaN in
    // the delay slots, which the radar solve skips. Stop at the last good
    // iterate, as when the solve fails (fuzz: tests/fuzz/corpus/pipeline/
    // regression_bootstrap_diverges.bin).
    if (!x.allFinite() || !scratch_.AllFinite() ||
        !SolveNetworkBlock(scratch_, sp, diffuse_diag_, &next, &next_cov)) {
      x -= step;
      break;
    }
    replayed = true;
    regated = out;
    delta = next;
    cov = next_cov;
    bool small = true;
    for (Eigen::Index k = 0; k < step.size(); ++k)
      small = small && std::abs(step[k]) < 1e-9 * std::sqrt(cov(k, k)) + 1e-15;
    if (small) break;
  }
  if (!replayed) return;
  env_.counters.pairs_gated += regated;  // the first block's members left out by its own solution
  std::swap(block_, scratch_);
  *lin = x;
}

void NetworkFilterBank::RestartTransponders(TransponderDelays* t) {
  if (!net_->initialised()) return;
  for (std::size_t a = 0; a < aircraft_.size(); ++a) {
    Aircraft& ac = aircraft_[a];
    const auto ai = static_cast<AircraftIndex>(a);
    if (ac.net_slot < 0 || t->filter().updates(ai) == 0) continue;
    const double var = net_->slot_variance(ac.net_slot);
    t->Restart(ai, net_->slot_bias(ac.net_slot), var);
    ac.slot_var = var;  // the gate's cache for the next block (EndBlock increments the epoch)
    ac.slot_var_epoch = lin_epoch_ + 1;
  }
}

void NetworkFilterBank::Retire(AircraftIndex a) {
  if (static_cast<std::size_t>(a) >= aircraft_.size()) return;
  Aircraft& ac = aircraft_[a];
  if (ac.net_slot >= 0) net_->RemoveSlot(ac.net_slot);
  ac = Aircraft{};
}

void NetworkFilterBank::Resume(const std::vector<char>& have, const std::vector<Mat3>& info) {
  const int n = env_.ctx.n_radars;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(net_->x().size());
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(x.size(), x.size());
  for (int r = 0; r < n; ++r) {
    x.segment<3>(3 * r) = env_.table.bias[r].vec();
    L.block<3, 3>(3 * r, 3 * r) = have[r] ? info[r] : Mat3(env_.ctx.radar_prior_info.asDiagonal());
  }
  // Time biases: from the published estimates (checkpoint radar lines) with
  // their prior's information only (conservative: the data re-inform them).
  if (net_->time_bias()) {
    L.bottomRightCorner(n, n) = net_->TimePriorInformation();
    for (int r = 0; r < n; ++r)
      if (env_.table.estimate[r].has_time_bias) x[3 * n + r] = env_.table.estimate[r].time_bias_s;
  }
  net_->Resume(x, L);
}

// ------------------------------------------------------------- checkpoint
// At a block boundary the blocks are empty and every group's information is
// in the filter (Fire flushed it): what carries over is the joint filter
// (radar biases with all their correlations, every delay slot with its
// coupling), and per aircraft its slot and its open plot group — the group's
// members, which the next plots may join (linearised again on first use, as
// after any block).
void NetworkFilterBank::Save(StateOut* out) const {
  net_->Save(out);
  out->PutInt(static_cast<std::int64_t>(aircraft_.size()));
  for (const Aircraft& ac : aircraft_) {
    out->PutInt(ac.net_slot);
    out->PutRadarSet(ac.slot_radars);
    out->PutInt(ac.reslot ? 1 : 0);
    const Group& G = ac.group;
    out->PutInt(G.n);
    out->PutInt(G.counted);
    out->PutInt(G.slot);
    for (int k = 0; k < G.n; ++k) {
      PutPlot(out, G.m[k].plot);
      out->PutMatrix(G.m[k].shift);
      out->Put(G.m[k].q);
      out->Put(G.m[k].w);
      if (e_.time_bias) out->PutMatrix(G.m[k].v);
    }
  }
  out->PutInt(static_cast<std::int64_t>(health_.size()));
  for (const Health& h : health_) {
    out->Put(h.cusum);
    out->PutInt(static_cast<std::int64_t>(h.recent.size()));
    for (double v : h.recent) out->Put(v);
  }
  // The open groups' ADS-B reference members: optional at the
  // end, so that a checkpoint written before them still loads.
  std::int64_t refs = 0;
  for (const Aircraft& ac : aircraft_) refs += ac.group.ref_at != kNoReference;
  out->PutInt(refs);
  for (std::size_t a = 0; a < aircraft_.size(); ++a) {
    const Group& G = aircraft_[a].group;
    if (G.ref_at == kNoReference) continue;
    out->PutInt(static_cast<std::int64_t>(a));
    out->PutInt(G.ref_at);
    out->PutMatrix(G.ref_y);
    out->Put(G.ref_var);
  }
}

bool NetworkFilterBank::Load(StateIn* in) {
  const int n = env_.ctx.n_radars;
  if (!net_->Load(in)) return false;
  EnsureBlockSlots();
  const auto cap = static_cast<std::int64_t>(net_->slot_capacity());
  auto slot_ok = [&](std::int64_t s) { return s == -1 || net_->slot_used(static_cast<int>(s)); };
  const auto n_aircraft = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  aircraft_.assign(n_aircraft, Aircraft{});
  for (Aircraft& ac : aircraft_) {
    ac.net_slot = static_cast<int>(in->GetInt(-1, cap - 1));
    ac.slot_radars = in->GetRadarSet();
    ac.reslot = in->GetBool();
    Group& G = ac.group;
    G.n = static_cast<int>(in->GetInt(0, kMaxGroupRadars));
    G.counted = static_cast<int>(in->GetInt(0, G.n + 1));  // ≤ size(): checked with the references
    G.slot = static_cast<int>(in->GetInt(-1, cap - 1));
    for (int k = 0; k < G.n; ++k) {
      GetPlot(in, n, &G.m[k].plot);
      in->GetFinite(G.m[k].shift);
      G.m[k].q = in->Get();
      G.m[k].w = in->Get();
      if (e_.time_bias) in->GetFinite(G.m[k].v);
      if (!(G.m[k].w > 0.0 && G.m[k].w <= 1.0)) return false;
    }
    if (!in->ok() || !slot_ok(ac.net_slot) || !slot_ok(G.slot)) return false;
    ac.slot_var_epoch = 0;
  }
  const auto n_health = static_cast<std::size_t>(in->GetInt(0, n));
  if (!in->ok()) return false;
  health_.assign(n_health, Health{});
  for (Health& h : health_) {
    h.cusum = in->Get();
    const auto m = static_cast<std::size_t>(in->GetInt(0, 1000));
    if (!in->ok() || !(h.cusum >= 0.0)) return false;
    h.recent.resize(m);
    for (double& v : h.recent) v = in->Get();
  }
  if (!in->done()) {
    const auto refs = in->GetInt(0, static_cast<std::int64_t>(aircraft_.size()));
    for (std::int64_t k = 0; k < refs && in->ok(); ++k) {
      Group& G = aircraft_[static_cast<std::size_t>(in->GetInt(0, static_cast<std::int64_t>(aircraft_.size()) - 1))].group;
      G.ref_at = static_cast<int>(in->GetInt(kReferenceRefused, G.n));
      in->GetFinite(G.ref_y);
      G.ref_var = in->Get();
      if (G.ref_at >= 0 && !(G.ref_var > 0.0 && std::isfinite(G.ref_var))) return false;
    }
  }
  if (!in->ok()) return false;
  for (const Aircraft& ac : aircraft_)
    if (ac.group.counted > ac.group.size() || ac.group.size() > kMaxGroupRadars) return false;
  // The open groups linearised at the restored corrections and delays, as
  // their first use after the block would (the publication is loaded first).
  for (Aircraft& ac : aircraft_)
    if (ac.group.n > 0) Relinearise(ac.group);
  block_.Clear();
  ft_block_.Clear();
  boot_.clear();
  std::fill(pair_block_pairs_.begin(), pair_block_pairs_.end(), 0);
  return in->ok();
}

}  // namespace ssrbias
