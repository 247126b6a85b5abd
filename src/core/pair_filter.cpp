// Scheme 4 (paper §6, Fig. 5): coupled per-pair time filter; see header.
#include "ssrbias/core/pair_filter.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <Eigen/Dense>

namespace ssrbias {

PairFilter::PairFilter(RadarIndex i, RadarIndex j, const Mat6& prior_information,
                       double slot_prior_information)
    : i_(i), j_(j), slot_prior_(slot_prior_information), Lrr_(prior_information) {
  Refresh();
}

int PairFilter::AddSlot(AircraftIndex aircraft) {
  int s;
  if (!free_.empty()) {
    s = free_.back();
    free_.pop_back();
  } else {
    s = static_cast<int>(slots_.size());
    slots_.emplace_back();
    nu_b_.push_back(0.0);
  }
  Slot& sl = slots_[s];
  sl.aircraft = aircraft;
  sl.b = 0.0;
  sl.lrb.setZero();
  sl.lbb = slot_prior_;
  sl.used = true;
  return s;
}

void PairFilter::RemoveSlot(int slot) {
  Slot& sl = slots_[slot];
  if (!sl.used) return;
  // Exact marginalisation of the delay: the Schur complement moves into Λ_rr.
  Lrr_.noalias() -= (sl.lrb / sl.lbb) * sl.lrb.transpose();
  Symmetrise(Lrr_);
  sl = Slot{};
  free_.push_back(slot);
  // S and P are unchanged by marginalisation (up to rounding).
}

double PairFilter::slot_variance(int slot) const {
  const Slot& sl = slots_[slot];
  const Vec6 g = sl.lrb / sl.lbb;
  return 1.0 / sl.lbb + g.dot(P_ * g);
}

void PairFilter::Refresh() {
  S_ = Lrr_;
  for (const Slot& sl : slots_) {
    if (!sl.used) continue;
    S_.noalias() -= (sl.lrb / sl.lbb) * sl.lrb.transpose();
  }
  Symmetrise(S_);
  if (!InvertSpd(S_, &P_)) {
    // Cannot happen with a proper prior; keep the last P rather than NaN.
    P_ = P_.allFinite() ? P_ : Mat6::Identity();
  }
}

void PairFilter::Predict(const Vec6& q_per_s, double dt) {
  if (!(dt > 0.0) || q_per_s.isZero(0.0)) return;
  Mat6 Ppred = P_;
  Ppred.diagonal() += q_per_s * dt;
  Mat6 Spred;
  if (!InvertSpd(Ppred, &Spred)) return;
  // Λ_rr ← Λ_rr − S + (S⁻¹ + Q)⁻¹: the marginal of r gets Q, the delays keep
  // their conditionals on r.
  Lrr_ += Spred - S_;
  Symmetrise(Lrr_);
  Refresh();
}

void PairFilter::Solve(const Vec6& nu_r, const std::vector<int>& touched) {
  Refresh();
  Vec6 y = nu_r;
  for (int s : touched) {
    const Slot& sl = slots_[s];
    y.noalias() -= sl.lrb * (nu_b_[s] / sl.lbb);
  }
  const Vec6 dr = P_ * y;
  x_ += dr;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    Slot& sl = slots_[s];
    if (!sl.used) continue;
    sl.b += (nu_b_[s] - sl.lrb.dot(dr)) / sl.lbb;
    nu_b_[s] = 0.0;
  }
  ++updates_;
}

void PairFilter::UpdateArrow(const ArrowInfo& block, const Vec6& lin_r) {
  // Innovation of the block at the filter's state: η_k − Λ_k (x − x_lin); the
  // delays were linearised at the filter's own values, so only r differs.
  const Vec6 d = x_ - lin_r;
  const Vec6 nu_r = block.er - block.Lrr * d;
  Lrr_ += block.Lrr;
  Symmetrise(Lrr_);
  for (int s : block.touched) {
    const SlotInfo& bi = block.slots[s];
    Slot& sl = slots_[s];
    nu_b_[s] = bi.eb - bi.lrb.dot(d);
    sl.lrb += bi.lrb;
    sl.lbb += bi.lbb;
  }
  Solve(nu_r, block.touched);
}

void PairFilter::UpdatePseudo(const Mat6& info, const Vec6& info_vec, const Vec6& lin_r) {
  const Vec6 d = x_ - lin_r;
  const Vec6 nu_r = info_vec - info * d;
  Lrr_ += info;
  Symmetrise(Lrr_);
  static const std::vector<int> kNone;
  Solve(nu_r, kNone);
}

void PairFilter::Restore(const Vec6& x, const Mat6& Lrr, std::vector<Slot> slots, int updates) {
  x_ = x;
  Lrr_ = Lrr;
  slots_ = std::move(slots);
  free_.clear();
  nu_b_.assign(slots_.size(), 0.0);
  for (std::size_t s = 0; s < slots_.size(); ++s)
    if (!slots_[s].used) free_.push_back(static_cast<int>(s));
  updates_ = updates;
  Refresh();
}

void PairFilter::Save(StateOut* out) const {
  out->PutInt(updates_);
  out->PutMatrix(x_);
  out->PutMatrix(Lrr_);
  out->PutMatrix(S_);
  out->PutMatrix(P_);
  out->PutInt(static_cast<std::int64_t>(slots_.size()));
  for (const Slot& sl : slots_) {
    out->PutInt(sl.used ? 1 : 0);
    if (!sl.used) continue;
    out->PutInt(sl.aircraft);
    out->Put(sl.b);
    out->PutMatrix(sl.lrb);
    out->Put(sl.lbb);
  }
  out->PutInt(static_cast<std::int64_t>(free_.size()));
  for (int f : free_) out->PutInt(f);
}

bool PairFilter::Load(StateIn* in, AircraftIndex n_aircraft) {
  const int updates = static_cast<int>(in->GetInt(0, 1ll << 31));
  Vec6 x;
  Mat6 L, S, P;
  in->GetFinite(x);
  in->GetFinite(L);
  in->GetFinite(S);
  in->GetFinite(P);
  const auto n = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  std::vector<Slot> slots(n);
  for (std::size_t s = 0; s < n && in->ok(); ++s) {
    Slot& sl = slots[s];
    sl.used = in->GetBool();
    if (!sl.used) continue;
    sl.aircraft = static_cast<AircraftIndex>(in->GetInt(0, std::max<AircraftIndex>(n_aircraft - 1, 0)));
    sl.b = in->Get();
    in->GetFinite(sl.lrb);
    sl.lbb = in->Get();
    if (!std::isfinite(sl.b) || !(sl.lbb > 0.0) || !std::isfinite(sl.lbb)) in->Fail();
  }
  std::vector<int> free(static_cast<std::size_t>(in->GetInt(0, static_cast<std::int64_t>(n))));
  for (auto& f : free) {
    f = static_cast<int>(in->GetInt(0, static_cast<std::int64_t>(n) - 1));
    if (in->ok() && slots[f].used) in->Fail();
  }
  if (!in->ok()) return false;
  updates_ = updates;
  x_ = x;
  Lrr_ = L;
  S_ = S;
  P_ = P;
  slots_ = std::move(slots);
  free_ = std::move(free);
  nu_b_.assign(slots_.size(), 0.0);
  return true;
}

}  // namespace ssrbias
