// Block bank of the joint network filter (network_filter_bank.hpp); paper §6
// scheme 4, built past the paper with plot groups (no plot counted twice)
// and every aircraft's delay as a nuisance parameter (docs/design.md).
#include "ssrbias/core/network_filter_bank.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/fixed_transponder.hpp"
#include "ssrbias/core/reports.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias {

NetworkFilterBank::NetworkFilterBank(const BankEnvironment& env)
    : env_(env),
      e_(env.ctx.options.estimation),
      cold_(env.ctx),
      guard_(e_),
      jumps_(e_),
      // Time biases: each radar's Δt variance for the gate, the configured prior at first.
      time_(e_.time_bias ? TimeBiasShift(env.ctx.n_radars, e_.time_bias_prior_sigma_s) : TimeBiasShift()),
      pair_block_pairs_(env.pairs.size(), 0) {
  const int n = env_.ctx.n_radars;
  const bool tb = e_.time_bias;
  // Time biases: the configured σ is the prior of the network-common Δt (the
  // only thing that fixes it); each Δt is otherwise diffuse (σ × 1000, as the
  // other terms), so that the relative time biases come from the data alone.
  const double sc = e_.time_bias_prior_sigma_s;
  const double time_info = tb ? 1.0 / (1e6 * sc * sc) : 0.0;
  net_ = std::make_unique<NetworkFilter>(n, env_.ctx.radar_prior_info, time_info, tb ? 1.0 / (sc * sc) : 0.0);
  block_ = NetworkBlock(n, tb);
  ft_block_ = NetworkBlock(n, tb);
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
  cold_.EnsureSlots(cap);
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
  if (G.CanJoin(r, slot, cur.t, env_.ctx) && env_.PairingVelocity(aircraft, G.m[0].plot.t, cur.t, &v, &var_v)) {
    const double dt = G.m[0].plot.t - cur.t;  // to the group's first time
    if (Join(aircraft, ac, L, GroupMember{cur, v * dt, env_.ctx.ExtrapolationVariance(var_v, dt), 1.0, v}, b_lin))
      return;
  }
  FlushGroup(aircraft, G);
  StartGroup(ac, cur, slot, L);
}

// The plot against the group's fused prediction, with the current
// estimate's covariance (and the delay's, and with time biases theirs along
// the track): it joins when the gate passes.
bool NetworkFilterBank::Join(AircraftIndex aircraft, Aircraft& ac, const Linearised& L, GroupMember m, double b_lin) {
  Group& G = ac.group;
  const RadarIndex r = m.plot.radar, r0 = G.m[0].plot.radar;
  if (G.epoch != lin_epoch_) Relinearise(G);
  Vec2 tshift = Vec2::Zero();  // time_bias: from the corrected times
  if (e_.time_bias) {
    // The reference moves with member 0's velocity (RefShift).
    if (G.TakeFirstVelocity(m.v) && G.ref_at >= 0) Relinearise(G);
    tshift = TimeBiasShift::Member(m.v, net_->TimeMean(r), net_->TimeMean(r0));
  }
  const GroupPrediction pred = G.fused.Predict(L, m.shift + tshift, m.q);
  Mat3 P;
  Vec3 d;
  GateTerms(r, &P, &d);
  const double delay_var = G.slot >= 0 ? GateDelayVariance(ac, G.slot) : env_.ctx.PriorDelayVariance();
  double chi2;
  if (e_.time_bias) {  // the time biases' uncertainty along the track (new radar's and the first member's)
    GroupPrediction pg = pred;
    time_.InflateGate(m.v, r, r0, &pg.R);
    chi2 = G.fused.Gate(pg, L.J, P, d, delay_var);
  } else {
    chi2 = G.fused.Gate(pred, L.J, P, d, delay_var);
  }
  if (!(chi2 <= e_.gate_chi2)) {
    env_.counters.pairs_gated++;
    return false;
  }
  // Robust loss (Huber by reweighting): an innovation beyond k σ (in the
  // χ² metric, full covariance) enters with weight k/√χ², its noise
  // inflated by 1/w, so that what passes the gate has bounded influence;
  // the information (and so the σ) is the weighted one.
  m.w = env_.ctx.RobustWeight(chi2);
  if (m.w < 1.0) env_.counters.pairs_downweighted++;
  const Linearised Lw = WeightedNoise(L, m.w);
  GroupPrediction pw = pred;
  pw.R /= m.w;
  if (env_.ctx.options.transponder.enabled) TransponderUpdateFromGroup(aircraft, G, r, Lw, pw, b_lin);
  if (!e_.time_bias) m.v = Vec2::Zero();
  G.Join(m, Lw, tshift, P, d, e_.time_bias);
  if (G.slot >= 0) ac.slot_radars.Add(r);
  CountJoin(G, r);
  return true;
}

void NetworkFilterBank::CountJoin(const Group& G, RadarIndex r) {
  env_.counters.pairs++;  // one innovation = one measurement pair's worth
  env_.tally.pairs++;
  for (int k = 0; k < G.n; ++k) env_.tally.radar_samples[G.m[k].plot.radar]++;
  const int pi = env_.pairs.Index(r, G.m[0].plot.radar);
  if (pi >= 0) pair_block_pairs_[pi]++;
}

void NetworkFilterBank::StartGroup(Aircraft& ac, const StoredPlot& plot, int slot, const Linearised& L) {
  Mat3 P;
  Vec3 d;
  GateTerms(plot.radar, &P, &d);
  ac.group.Start(plot, slot, L, P, d, lin_epoch_);
  if (slot >= 0) ac.slot_radars.Add(plot.radar);
}

// The group's information not yet in a block goes into the current one.
void NetworkFilterBank::FlushGroup(AircraftIndex a, Group& G) {
  if (G.n == 0) return;
  TryReference(a, G);
  if (G.size() < 2 || G.counted >= G.size()) return;
  if (G.epoch != lin_epoch_) Relinearise(G);
  // The members' Jacobians at their fused position, not at each plot's own
  // noisy azimuth (measurement_model.hpp MoveOf: where the Jacobians are taken).
  G.fused.MoveDerivativesTo(G.fused.Position());
  G.fused.Flush(G.counted, G.slot, &block_);
  if (!net_->initialised() && e_.bootstrap_iterations > 0) cold_.Record(G.Record());
  G.counted = G.size();
}

// ADS-B (adsb_stage.hpp): the aircraft's position at the group's first time,
// once per group, tried when the group flushes (the report after that time
// has usually arrived by then; at a block's end it may not have: the next
// flush tries again). Gated against the group's radar fusion with the
// radars' covariance and the delay's, and weighted by the robust loss, as a
// plot joining the group is. The gate takes the report's marginal variance
// (one innovation); its information is inflated for the error's correlation
// with the aircraft's previous reference member (AdsbCorrelationInflation).
void NetworkFilterBank::TryReference(AircraftIndex a, Group& G) {
  if (env_.adsb == nullptr || G.ref_at != Group::kNoReference || G.size() >= kMaxGroupRadars) return;
  Vec2 y;
  double var = 0.0;
  switch (env_.adsb->ReferenceAt(a, G.m[0].plot.t, &y, &var)) {
    case AdsbStage::Match::kNone: return;  // no report bracketing the time (yet)
    case AdsbStage::Match::kRefused: G.ref_at = Group::kReferenceRefused; return;
    case AdsbStage::Match::kUse: break;
  }
  if (e_.time_bias) {
    // Against the reference, member 0's −v·δΔt₀ is seen whole (time_bias_shift.hpp):
    // its column and the reference's shift take the reference's own velocity.
    Vec2 v;
    if (!env_.adsb->VelocityAt(a, G.m[0].plot.t, &v)) return;  // none: the next flush tries again
    G.TakeReferenceVelocity(v);
  }
  if (G.epoch != lin_epoch_) Relinearise(G);
  const GroupPrediction pred = G.fused.PredictReference(y + RefShift(G), var);
  const double delay_var = G.slot >= 0 ? SlotVariance(aircraft_[a], G.slot) : env_.ctx.PriorDelayVariance();
  const double chi2 = G.fused.Gate(pred, Mat23::Zero(), Mat3::Zero(), Vec3::Zero(), delay_var);
  if (!(chi2 <= e_.gate_chi2)) {
    G.ref_at = Group::kReferenceRefused;
    env_.adsb->CountMember(true);
    return;
  }
  Aircraft& ac = aircraft_[a];
  const TimeS t = G.m[0].plot.t;
  var *= AdsbCorrelationInflation(t - ac.ref_t, env_.ctx.options.adsb.error_tau_s);
  var /= env_.ctx.RobustWeight(chi2);  // separately: error_tau_s 0 leaves the white model bit for bit
  ac.ref_t = t;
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
    G.fused.Add(p.radar, WeightedNoise(env_.ctx.LinearisePlot(p, env_.table.bias[p.radar], b_lin), w), G.m[k].shift + ts,
                G.m[k].q / w, P, d);
    if (e_.time_bias) G.fused.SetTimeColumn(G.fused.size() - 1, -G.m[k].v);
  }
  if (G.ref_at == G.n) G.fused.AddReference(ref_y, G.ref_var);
  G.epoch = lin_epoch_;
}

// time_bias (time_bias_shift.hpp): the group's time is member 0's corrected
// time t₀ − Δt̂₀.
Vec2 NetworkFilterBank::RefShift(const Group& G) const {
  if (!e_.time_bias || G.n == 0) return Vec2::Zero();
  return TimeBiasShift::Reference(G.m[0].v, net_->TimeMean(G.m[0].plot.radar));
}

Vec2 NetworkFilterBank::TimeShift(const Group& G, int k) const {
  return TimeBiasShift::Member(G.m[k].v, net_->TimeMean(G.m[k].plot.radar), net_->TimeMean(G.m[0].plot.radar));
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
  net_->Predict(env_.ctx.q_per_s.head<3>(), dt);
  FlushAll();
  Eigen::VectorXd lin = LinNetwork();
  if (!net_->initialised() && !cold_.empty() && block_.samples() > 0 && e_.bootstrap_iterations > 0) ColdStart(&lin);
  if (ft_block_.samples() > 0) {
    ft_block_.Shift(lin - LinNetwork());
    block_.AddBlock(ft_block_);
  }
  env_.counters.blocks_unobservable +=
      guard_.Judge(block_, net_->slot_prior_info(), env_.tally.radar_ft_plots, updated);
  std::vector<Jump> jumped;
  if (block_.samples() > 0 && net_->initialised()) CheckConsistency(lin, *updated, report, &jumped);
  if (e_.jump_sized && !jumped.empty()) TakeJumps(jumped);
  if (block_.samples() > 0) {
    net_->Update(block_, lin);
    report->pair_filters_updated = 1;
  }
  ReportPairs(*updated, report);
  SetCandidates(cand);
  block_.Clear();
  ft_block_.Clear();
  cold_.Clear(net_->initialised());
  FreshSlots(jumped);
}

void NetworkFilterBank::FlushAll() {
  for (std::size_t a = 0; a < aircraft_.size(); ++a)  // open groups: their information so far
    FlushGroup(static_cast<AircraftIndex>(a), aircraft_[a].group);
  block_.Complete();
  ft_block_.Complete();
}

// Gauss–Newton over the network's first block's groups, as the pair bank's
// Bootstrap does for a pair.
void NetworkFilterBank::ColdStart(Eigen::VectorXd* lin) {
  int regated = 0;
  if (cold_.Solve(net_->slot_prior_info(), diffuse_diag_, &block_, lin, &regated))
    env_.counters.pairs_gated += regated;  // the first block's members left out by its own solution
}

void NetworkFilterBank::ReportPairs(const std::vector<char>& updated, BlockReport* report) {
  for (int k = 0; k < env_.pairs.size(); ++k) {
    const RadarPair& pr = env_.pairs[k];
    PairReport rep;
    rep.i = pr.i;
    rep.j = pr.j;
    rep.pairs = pair_block_pairs_[k];
    rep.observable = updated[pr.i] && updated[pr.j] && rep.pairs > 0;
    rep.reason = rep.observable ? "" : (rep.pairs == 0 ? "no data" : "radar not observable in this block");
    if (rep.observable) {  // network coupling: the joint filter's estimate (no pair-alone estimate)
      rep.block_estimate.head<3>() = net_->RadarMean(pr.i);
      rep.block_estimate.tail<3>() = net_->RadarMean(pr.j);
      rep.block_sigma = net_->PairCovariance(pr.i, pr.j).diagonal().cwiseSqrt();
    }
    report->pair_reports.push_back(rep);
    pair_block_pairs_[k] = 0;
  }
}

void NetworkFilterBank::SetCandidates(std::vector<Candidate>* cand) {
  if (!net_->initialised()) return;
  const int n = env_.ctx.n_radars;
  for (int r = 0; r < n; ++r)
    (*cand)[r] = {true, net_->RadarMean(r), net_->RadarCovariance(r), net_->RadarDataInformation(r)};
  if (net_->time_bias())
    time_.SetCandidates(net_->x().tail(n), net_->P().bottomRightCorner(n, n), env_.table.estimated, cand);
}

// A radar whose biases jumped, without jump_sized: the delays learnt with its
// old biases are marginalised out (their information stays in the radars,
// exactly) and their aircraft get fresh slots; then the radar's covariance is
// inflated — with no delay coupled to it any more, exactly a random-walk step
// of its biases — so that the next blocks take its new biases.
void NetworkFilterBank::FreshSlots(const std::vector<Jump>& jumped) {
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
// prediction, radar by radar (jump_detector.hpp). On alarm the radar's
// covariance is inflated so the filter takes the new biases from the block
// and the next ones instead of drifting towards them (TakeJumps before this
// block's update, or FreshSlots after it).
void NetworkFilterBank::CheckConsistency(const Eigen::VectorXd& lin, const std::vector<char>& updated,
                                         BlockReport* report, std::vector<Jump>* jumped) {
  const int n = env_.ctx.n_radars;
  jumps_.Ensure(n);
  Eigen::VectorXd delta;
  Eigen::MatrixXd cov;
  // The block alone with every delay's physical prior (a fresh slot after a
  // jump has none in the filter, TakeJumps; the block alone needs it).
  std::vector<double> sp = net_->slot_prior_info();
  for (double& v : sp)
    if (v > 0.0) v = std::max(v, env_.ctx.slot_prior_info);
  if (!SolveNetworkBlock(block_, sp, diffuse_diag_, &delta, &cov)) return;
  for (int r = 0; r < n; ++r) {
    if (!updated[r] || !env_.table.estimated[r]) continue;
    const Vec3 nu = lin.segment<3>(3 * r) + delta.segment<3>(3 * r) - net_->RadarMean(r);
    const Mat3 S = net_->RadarCovariance(r) + cov.block<3, 3>(3 * r, 3 * r);
    const JumpDetector::Verdict v = jumps_.Test(r, nu, S);
    if (!v.tested) continue;
    RadarReport& rr = report->radar_reports[r];
    rr.nis = v.nis;
    rr.consistency = v.consistency;
    if (!v.jump) continue;
    rr.jump = true;
    env_.counters.bias_jumps++;
    jumped->push_back(v.size);
  }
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

}  // namespace ssrbias
