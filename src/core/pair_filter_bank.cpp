// Block bank of radar pairs (pair_filter_bank.hpp); paper §4–§6.
#include "ssrbias/core/pair_filter_bank.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/combination.hpp"
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "ssrbias/core/reports.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <cmath>
#include <limits>

namespace ssrbias {

PairFilterBank::PairFilterBank(const BankEnvironment& env) : env_(env), e_(env.ctx.options.estimation) {
  const auto mode = e_.estimator == Estimator::kLse ? BlockAccumulator::Mode::kUnweighted
                                                    : BlockAccumulator::Mode::kWeighted;
  for (const RadarPair& spec : env_.pairs.all())
    pairs_.push_back(std::make_unique<Pair>(spec, env_.ctx.prior_info, env_.ctx.slot_prior_info, mode));
  radar_filter_.assign(env_.ctx.n_radars, RadarFilter(env_.ctx.radar_prior_info));
  robust_ = e_.scheme == 4 && e_.estimator != Estimator::kLse &&
            e_.robust_loss == EstimationOptions::RobustLoss::kHuber;
}

void PairFilterBank::EnsureAircraft(std::size_t n) {
  if (n > aircraft_.size()) aircraft_.resize(n);
}

// ------------------------------------------------------------------ per plot
void PairFilterBank::AddPlot(AircraftIndex aircraft, const StoredPlot& plot) {
  Aircraft& ac = aircraft_[aircraft];
  StoredPlot cur = plot;
  for (int k = 0; k < ac.n_last; ++k) {
    StoredPlot& q = ac.last[k];
    if (q.radar == cur.radar) continue;
    const int pi = env_.pairs.Index(q.radar, cur.radar);
    if (pi < 0) continue;
    Pair& pr = *pairs_[pi];
    if (std::abs(cur.t - q.t) > pr.max_gap_s) continue;
    if (q.used.Has(cur.radar)) continue;  // one use per radar pair (eq. 32)
    Vec2 v = Vec2::Zero();
    double var_v = 0.0;
    if (!env_.PairingVelocity(aircraft, q.t, cur.t, &v, &var_v)) continue;
    const bool cur_is_i = cur.radar == pr.i;
    const StoredPlot& pi_plot = cur_is_i ? cur : q;
    const StoredPlot& pj_plot = cur_is_i ? q : cur;
    const int slot = SlotOf(ac, aircraft, pi);
    PairSample s;
    const bool nuisance = e_.transponder_nuisance && slot >= 0;
    const double b_lin = nuisance ? pr.filter.slot_bias(slot) : 0.0;
    BuildSample(env_.table.bias[pr.i], env_.table.bias[pr.j], b_lin, pi_plot, pj_plot, v, var_v, slot, &s);
    const double chi2 = GateChi2(pr, s, slot);
    if (!(chi2 <= e_.gate_chi2)) {
      env_.counters.pairs_gated++;
      continue;
    }
    // Robust loss (Huber by reweighting, as the network bank): a pair whose
    // innovation against the current estimate is beyond k σ (χ² metric, full
    // covariance) enters with weight k/√χ², its noise inflated by 1/w; the
    // block information, and so the σ, is the weighted one.
    const double w = PairWeight(chi2);
    if (w < 1.0) {
      s.R /= w;
      env_.counters.pairs_downweighted++;
    }
    q.used.Add(cur.radar);
    cur.used.Add(q.radar);
    if (!e_.transponder_nuisance) s.slot = -1;
    Accumulate(pr, s);
    if (!Initialised(pr) && e_.bootstrap_iterations > 0) pr.bootstrap.push_back({pi_plot, pj_plot, v, var_v, s.slot, w});
    env_.counters.pairs++;
    pr.block_pairs++;
    env_.tally.pairs++;
    env_.tally.radar_samples[pr.i]++;
    env_.tally.radar_samples[pr.j]++;
    if (env_.ctx.options.transponder.enabled) env_.transponders.filter().Update(aircraft, pi, s, b_lin);
  }
  Store(ac, cur);
}

void PairFilterBank::Store(Aircraft& ac, const StoredPlot& p) {
  int k = 0;
  while (k < ac.n_last && ac.last[k].radar != p.radar) ++k;
  if (k == ac.n_last) {
    if (ac.n_last < kMaxRadarsPerAircraft) {
      ++ac.n_last;
    } else {  // replace the oldest
      k = 0;
      for (int m = 1; m < ac.n_last; ++m)
        if (ac.last[m].t < ac.last[k].t) k = m;
    }
  }
  ac.last[k] = p;
}

int PairFilterBank::SlotOf(Aircraft& ac, AircraftIndex a, int pair) {
  for (int k = 0; k < ac.n_slots; ++k)
    if (ac.slots[k].pair == pair) return ac.slots[k].slot;
  if (ac.n_slots == kMaxPairsPerAircraft) return -1;  // delay of this pair treated as noise
  Pair& pr = *pairs_[pair];
  const int slot = pr.filter.AddSlot(a);
  pr.acc.EnsureSlots(pr.filter.slot_capacity());
  pr.ekf.EnsureSlots(pr.filter.slot_capacity());
  ac.slots[ac.n_slots++] = {pair, slot};
  return slot;
}

// One measurement pair linearised at the biases (bi, bj) and delay b_lin
// (eqs 7–8, 22, 31, 44).
void PairFilterBank::BuildSample(const RadarBias& bi, const RadarBias& bj, double b_lin,
                                 const StoredPlot& a, const StoredPlot& b, const Vec2& v, double var_v, int slot,
                                 PairSample* s) const {
  Linearised Li = env_.ctx.LinearisePlot(a, bi, b_lin);
  Linearised Lj = env_.ctx.LinearisePlot(b, bj, b_lin);
  const double dt = b.t - a.t;
  // Both plots' Jacobians at the pair's fused position, each at its own time
  // (measurement_model.hpp MoveOf: where the Jacobians are taken). The
  // fusion is the plot group's, as the network filter makes it: at the
  // earlier plot's time, the later plot moved back with the extrapolation
  // variance.
  const double q = env_.ctx.ExtrapolationVariance(var_v, dt);
  const bool a_first = dt >= 0;
  const Vec2 back = -v * std::abs(dt);  // the later plot's shift to the earlier time
  PlotGroup fused;
  fused.Add(a.radar, Li, a_first ? Vec2::Zero() : back, a_first ? 0.0 : q);
  fused.Add(b.radar, Lj, a_first ? back : Vec2::Zero(), a_first ? q : 0.0);
  const Vec2 at = fused.Position();
  MoveLinearisation(a_first ? at : Vec2(at - back), &Li);
  MoveLinearisation(a_first ? Vec2(at - back) : at, &Lj);
  // The earlier plot is extrapolated to the later one's time (paper §4).
  if (a_first) Li.g += v * dt; else Lj.g -= v * dt;
  s->z = Lj.g - Li.g;
  s->H.leftCols<3>() = -Li.J;
  s->H.rightCols<3>() = Lj.J;
  s->h = Lj.jb - Li.jb;
  s->R = Li.Rn + Lj.Rn;
  s->R.diagonal().array() += q;
  s->slot = slot;
}

double PairFilterBank::GateChi2(const Pair& pr, const PairSample& s, int slot) const {
  // Predicted covariance of the difference: noise + current bias
  // uncertainty (+ the delay's); innovation relative to the pair filter.
  const bool scheme4 = e_.scheme == 4;
  const Vec6 d = scheme4 ? Vec6(pr.filter.x() - LinR(pr)) : Vec6::Zero();
  const Vec2 nu = s.z - s.H * d;
  const Mat6 P = scheme4 ? (pr.filter.initialised() ? pr.filter.P() : env_.ctx.gate_prior_cov)
                         : PairCovariance(env_.pairs.Index(pr.i, pr.j));
  Mat2 S = s.R + s.H * P * s.H.transpose();
  if (slot >= 0 && e_.transponder_nuisance) {
    S.noalias() += s.h * s.h.transpose() * pr.filter.slot_variance(slot);
  } else {
    S.noalias() += s.h * s.h.transpose() * env_.ctx.PriorDelayVariance();
  }
  return PipelineContext::Chi2(nu, S);
}

Vec6 PairFilterBank::LinR(const Pair& pr) const {
  Vec6 c;
  c.head<3>() = env_.table.bias[pr.i].vec();
  c.tail<3>() = env_.table.bias[pr.j].vec();
  return c;
}

bool PairFilterBank::Initialised(const Pair& pr) const {
  return e_.scheme == 4 ? pr.filter.initialised() : pr.bootstrapped;
}

void PairFilterBank::Accumulate(Pair& pr, const PairSample& s) {
  if (e_.estimator == Estimator::kEkf) {
    if (pr.ekf.count() == 0 && !pr.ekf_ready) ResetEkf(pr);
    pr.ekf.Add(s);
  } else {
    pr.acc.Add(s);
  }
}

void PairFilterBank::ResetEkf(Pair& pr) {
  // Block-level prior on the increment: the configured σ (removed again
  // when the block's information goes to the time filter).
  pr.ekf.Reset(env_.ctx.gate_prior_cov, env_.ctx.PriorDelayVariance(), env_.ctx.plant);
  pr.ekf_ready = true;
}

// Covariance of a pair's six radar biases, as the transponder filter's
// consider parameters and the schemes 1–3 gate see it.
Mat6 PairFilterBank::PairCovariance(int pair) const {
  const Pair& pr = *pairs_[pair];
  if (e_.scheme == 4) return pr.filter.P();
  Mat6 C = env_.ctx.gate_prior_cov;
  if (env_.table.estimated[pr.i]) C.topLeftCorner<3, 3>() = env_.table.estimate[pr.i].covariance;
  if (env_.table.estimated[pr.j]) C.bottomRightCorner<3, 3>() = env_.table.estimate[pr.j].covariance;
  return C;
}

// ----------------------------------------------------------------- per block
BlockEstimate PairFilterBank::SolveBlock(Pair& pr) {
  switch (e_.estimator) {
    case Estimator::kMse: return SolveMse(pr.acc, Mat6::Zero(), env_.ctx.slot_prior_info, e_);  // eq. (34)
    case Estimator::kLse: return SolveLse(pr.acc, env_.ctx.slot_prior_info, e_);                // eq. (27)
    case Estimator::kEkf: return pr.ekf.Result(e_);                                              // eqs (37)–(39)
  }
  return {};
}

// Cold start: the first block of a pair is linearised at zero biases, where
// the second-order terms of eqs (5)–(6) are largest (R·Δθ²/2 is 7.6 m at
// 250 km for Δθ = 0.5°), and a time filter would keep that error with weight
// Λ₁/Λ_total for ever. So the first observable block is solved by
// Gauss–Newton iterations over its own measurement pairs (kept for that one
// block only), relinearised at each iterate; later blocks are differential
// (paper, end of §4.3) and linearised near the truth already.
// With the robust loss the iterations are IRLS: each measurement pair is
// re-weighted at every iterate against the block's own solution (noise and
// delay prior only; its pairs joined against the wide prior, nothing
// estimated yet), Huber inside the gate and left out beyond it, as the
// network bank's cold start.
// Returns the block estimate at the final linearisation point *lin, with
// pr.acc / pr.ekf refilled there.
BlockEstimate PairFilterBank::Bootstrap(Pair& pr, BlockEstimate est, Vec6* lin) {
  Vec6 x = *lin;
  const double delay_var = env_.ctx.PriorDelayVariance();
  for (int it = 0; it < e_.bootstrap_iterations; ++it) {
    const Vec6 step = est.delta;
    x += step;
    pr.acc.Clear();
    if (e_.estimator == Estimator::kEkf) ResetEkf(pr);
    const RadarBias bi = RadarBias::FromVec(x.head<3>()), bj = RadarBias::FromVec(x.tail<3>());
    for (const RawPair& r : pr.bootstrap) {
      PairSample s;
      BuildSample(bi, bj, 0.0, r.a, r.b, r.v, r.var_v, r.slot, &s);
      s.slot = r.slot;
      double w = r.w;
      if (robust_) {
        Mat2 S = s.R;
        S.noalias() += s.h * s.h.transpose() * delay_var;
        const double chi2 = PipelineContext::Chi2(s.z, S);
        if (!(chi2 <= e_.gate_chi2)) continue;
        w = PairWeight(chi2);
      }
      if (w < 1.0) s.R /= w;
      Accumulate(pr, s);
    }
    const BlockEstimate next = SolveBlock(pr);
    if (!next.observable) break;
    est = next;
    if (NegligibleStep(step, est.cov)) break;
  }
  *lin = x;
  return est;
}

void PairFilterBank::Fire(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) {
  const int n = env_.ctx.n_radars;
  // Schemes 1–2: per radar, the pairs' block estimates of this block.
  std::vector<std::vector<Contribution>> block_contrib(e_.scheme <= 2 ? n : 0);
  for (auto& pp : pairs_) FirePair(*pp, dt, report, updated, &block_contrib);
  std::vector<Contribution> contrib;
  for (int r = 0; r < n; ++r) {
    Candidate& c = (*cand)[r];
    if (e_.scheme <= 2) {
      RadarTimeFilter(r, dt, block_contrib[r], &c);
    } else {
      CombinePairs(r, &contrib, &c);
    }
    // The pairs' guard already judged observability: the combined
    // information passes the publication guard.
    if (c.have && !InvertSpd3(c.P, &c.info)) c.have = false;
  }
}

// One pair's block: solved (cold start on its first observable block), the
// pair's filters predicted and updated by scheme, reported, and the
// accumulators made ready for the next block.
void PairFilterBank::FirePair(Pair& pr, double dt, BlockReport* report, std::vector<char>* updated,
                              std::vector<std::vector<Contribution>>* block_contrib) {
  const int scheme = e_.scheme;
  const Vec6& q = env_.ctx.q_per_s;
  BlockEstimate est = SolveBlock(pr);
  if (scheme == 4) pr.filter.Predict(q, dt);
  if (scheme == 3) {
    pr.fi.Predict(q.head<3>(), dt);
    pr.fj.Predict(q.head<3>(), dt);
  }
  Vec6 lin = LinR(pr);
  const Vec6 lin0 = lin;
  if (est.observable) {
    if (!Initialised(pr) && !pr.bootstrap.empty()) est = Bootstrap(pr, est, &lin);
    UpdatePair(pr, est, lin, lin0, block_contrib);
    pr.bootstrapped = true;
    report->pair_filters_updated++;
    if (pr.for_i) (*updated)[pr.i] = 1;
    if (pr.for_j) (*updated)[pr.j] = 1;
  } else if (pr.block_pairs > 0) {
    env_.counters.blocks_unobservable++;
  }
  PairReport rep;
  rep.i = pr.i;
  rep.j = pr.j;
  rep.pairs = pr.block_pairs;
  rep.observable = est.observable;
  rep.reason = est.reason;
  rep.condition = est.condition;
  if (est.observable) {
    rep.block_estimate = lin + est.delta;
    rep.block_sigma = est.cov.diagonal().cwiseSqrt();
  }
  report->pair_reports.push_back(rep);
  pr.acc.Clear();
  if (Initialised(pr)) std::vector<RawPair>().swap(pr.bootstrap);
  else pr.bootstrap.clear();
  pr.ekf_ready = false;
  if (e_.estimator == Estimator::kEkf) ResetEkf(pr);
  pr.block_pairs = 0;
}

// The pair's observable block estimate (at lin; lin0: the radars' current
// corrections) into its filters by scheme.
void PairFilterBank::UpdatePair(Pair& pr, const BlockEstimate& est, const Vec6& lin, const Vec6& lin0,
                                std::vector<std::vector<Contribution>>* block_contrib) {
  const int scheme = e_.scheme;
  const Vec6 total = lin + est.delta;
  switch (scheme) {
    case 4:
      if (est.use_arrow)
        pr.filter.UpdateArrow(e_.estimator == Estimator::kEkf ? pr.ekf.arrow() : pr.acc.info(), lin);
      else
        pr.filter.UpdatePseudo(est.info, est.info_vec, lin);
      break;
    case 3:
      pr.fi.Update(total.head<3>(), est.cov.topLeftCorner<3, 3>());
      pr.fj.Update(total.tail<3>(), est.cov.bottomRightCorner<3, 3>());
      break;
    default:
      // Scheme 1 combines the totals, scheme 2 the differential
      // corrections over the radar's current correction lin0.
      if (pr.for_i)
        (*block_contrib)[pr.i].push_back({scheme == 1 ? Vec3(total.head<3>()) : Vec3(total.head<3>() - lin0.head<3>()),
                                          est.cov.topLeftCorner<3, 3>()});
      if (pr.for_j)
        (*block_contrib)[pr.j].push_back({scheme == 1 ? Vec3(total.tail<3>()) : Vec3(total.tail<3>() - lin0.tail<3>()),
                                          est.cov.bottomRightCorner<3, 3>()});
      break;
  }
}

// Schemes 1–2: the combination of this block's estimates of radar r, then
// the radar's time filter.
void PairFilterBank::RadarTimeFilter(int r, double dt, const std::vector<Contribution>& block, Candidate* c) {
  RadarFilter& f = radar_filter_[r];
  f.Predict(env_.ctx.q_per_s.head<3>(), dt);
  Vec3 m;
  Mat3 C;
  if (Combine(block, e_.combination, &m, &C)) {
    if (e_.scheme == 2) m += env_.table.bias[r].vec();  // measured totals = correction + combined δ
    f.Update(m, C);
  }
  if (f.initialised()) *c = {true, f.x(), f.P(), Mat3::Zero()};
}

// Schemes 3–4: the per-radar combination of the pair filters (paper §5–6).
void PairFilterBank::CombinePairs(int r, std::vector<Contribution>* contrib, Candidate* c) const {
  contrib->clear();
  for (const auto& pp : pairs_) {
    const Pair& pr = *pp;
    if (!Initialised(pr)) continue;
    if (e_.scheme == 4) {
      if (pr.i == r && pr.for_i) contrib->push_back({pr.filter.x().head<3>(), pr.filter.P().topLeftCorner<3, 3>()});
      if (pr.j == r && pr.for_j) contrib->push_back({pr.filter.x().tail<3>(), pr.filter.P().bottomRightCorner<3, 3>()});
    } else {
      if (pr.i == r && pr.for_i && pr.fi.initialised()) contrib->push_back({pr.fi.x(), pr.fi.P()});
      if (pr.j == r && pr.for_j && pr.fj.initialised()) contrib->push_back({pr.fj.x(), pr.fj.P()});
    }
  }
  Vec3 x;
  Mat3 P;
  if (Combine(*contrib, e_.combination, &x, &P)) *c = {true, x, P, Mat3::Zero()};
}

void PairFilterBank::RestartTransponders(TransponderDelays* t) {
  if (e_.scheme != 4) return;  // schemes 1–3 carry no delay across blocks
  // Best (smallest σ) joint posterior of each aircraft over its pairs.
  for (std::size_t a = 0; a < aircraft_.size(); ++a) {
    const Aircraft& ac = aircraft_[a];
    if (ac.n_slots == 0) continue;
    double best_var = std::numeric_limits<double>::infinity(), best_b = 0.0;
    for (int k = 0; k < ac.n_slots; ++k) {
      const Pair& pr = *pairs_[ac.slots[k].pair];
      if (!pr.filter.initialised()) continue;
      const double var = pr.filter.slot_variance(ac.slots[k].slot);
      if (var < best_var) best_var = var, best_b = pr.filter.slot_bias(ac.slots[k].slot);
    }
    const auto ai = static_cast<AircraftIndex>(a);
    if (std::isfinite(best_var) && t->filter().updates(ai) > 0) t->Restart(ai, best_b, best_var);
  }
}

void PairFilterBank::Retire(AircraftIndex a) {
  if (static_cast<std::size_t>(a) >= aircraft_.size()) return;
  Aircraft& ac = aircraft_[a];
  for (int k = 0; k < ac.n_slots; ++k) pairs_[ac.slots[k].pair]->filter.RemoveSlot(ac.slots[k].slot);
  ac = Aircraft{};
}

void PairFilterBank::Resume(const std::vector<char>& have, const std::vector<Mat3>& info) {
  for (int r = 0; r < env_.ctx.n_radars; ++r)
    if (have[r]) radar_filter_[r].Resume(env_.table.estimate[r].bias.vec(), env_.table.estimate[r].covariance);
  // Filters start from the checkpointed estimates as priors.
  auto radar_info = [&](int r) { return have[r] ? info[r] : Mat3(env_.ctx.radar_prior_info.asDiagonal()); };
  for (auto& pp : pairs_) {
    Pair& pr = *pp;
    if (!have[pr.i] && !have[pr.j]) continue;
    Mat6 L = Mat6::Zero();
    L.topLeftCorner<3, 3>() = radar_info(pr.i);
    L.bottomRightCorner<3, 3>() = radar_info(pr.j);
    pr.filter.Restore(LinR(pr), L, {}, 1);
    if (have[pr.i]) pr.fi.Resume(env_.table.estimate[pr.i].bias.vec(), env_.table.estimate[pr.i].covariance);
    if (have[pr.j]) pr.fj.Resume(env_.table.estimate[pr.j].bias.vec(), env_.table.estimate[pr.j].covariance);
  }
}

// ------------------------------------------------------------- checkpoint
// At a block boundary the accumulators are empty, the cold-start pairs
// dropped and the EKFs reset (Fire): what carries over is each pair's time
// filters, the per-radar filters, and per aircraft its last plot of each
// radar (with the pairing marks) and its delay slots.
void PairFilterBank::Save(StateOut* out) const {
  out->PutInt(static_cast<std::int64_t>(aircraft_.size()));
  out->PutInt(static_cast<std::int64_t>(pairs_.size()));
  for (const auto& pp : pairs_) {
    const Pair& pr = *pp;
    pr.filter.Save(out);
    pr.fi.Save(out);
    pr.fj.Save(out);
    out->PutInt(pr.bootstrapped ? 1 : 0);
  }
  out->PutInt(static_cast<std::int64_t>(radar_filter_.size()));
  for (const RadarFilter& f : radar_filter_) f.Save(out);
  for (const Aircraft& ac : aircraft_) {
    out->PutInt(ac.n_last);
    for (int k = 0; k < ac.n_last; ++k) PutPlot(out, ac.last[k]);
    out->PutInt(ac.n_slots);
    for (int k = 0; k < ac.n_slots; ++k) {
      out->PutInt(ac.slots[k].pair);
      out->PutInt(ac.slots[k].slot);
    }
  }
}

bool PairFilterBank::Load(StateIn* in) {
  const int n = env_.ctx.n_radars;
  const auto n_aircraft = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (in->GetInt(0, 1 << 20) != static_cast<std::int64_t>(pairs_.size()) || !in->ok()) return false;
  for (auto& pp : pairs_) {
    Pair& pr = *pp;
    if (!pr.filter.Load(in, static_cast<AircraftIndex>(n_aircraft)) || !pr.fi.Load(in) || !pr.fj.Load(in)) return false;
    pr.bootstrapped = in->GetBool();
    // As Fire leaves them: empty accumulators, the EKF reset for the next block.
    pr.acc.Clear();
    pr.acc.EnsureSlots(pr.filter.slot_capacity());
    pr.ekf.EnsureSlots(pr.filter.slot_capacity());
    pr.ekf_ready = false;
    if (e_.estimator == Estimator::kEkf) ResetEkf(pr);
    pr.block_pairs = 0;
    pr.bootstrap.clear();
  }
  if (in->GetInt(0, 1 << 20) != static_cast<std::int64_t>(radar_filter_.size())) return false;
  for (RadarFilter& f : radar_filter_)
    if (!f.Load(in)) return false;
  aircraft_.assign(n_aircraft, Aircraft{});
  for (Aircraft& ac : aircraft_) {
    ac.n_last = static_cast<int>(in->GetInt(0, kMaxRadarsPerAircraft));
    for (int k = 0; k < ac.n_last; ++k) GetPlot(in, n, &ac.last[k]);
    ac.n_slots = static_cast<int>(in->GetInt(0, kMaxPairsPerAircraft));
    for (int k = 0; k < ac.n_slots && in->ok(); ++k) {
      const int pi = static_cast<int>(in->GetInt(0, static_cast<std::int64_t>(pairs_.size()) - 1));
      const int slot = static_cast<int>(in->GetInt(0, 1 << 26));
      if (!in->ok() || static_cast<std::size_t>(slot) >= pairs_[pi]->filter.slot_capacity()) return false;
      ac.slots[k] = {pi, slot};
    }
    if (!in->ok()) return false;
  }
  return in->ok();
}

}  // namespace ssrbias
