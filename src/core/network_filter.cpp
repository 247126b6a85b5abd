// Joint network time filter (scheme 4, coupling network); see header.
#include "ssrbias/core/network_filter.hpp"

#include <algorithm>

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <Eigen/Dense>
#include <cassert>
#include <cmath>

namespace ssrbias {

int SparseCoupling::Insert(RadarIndex r) {
  const int k = Find(r);
  if (k >= 0) return k;
  if (n == kMaxSlotRadars) return -1;
  radar[n] = r;
  v[n].setZero();
  t[n] = 0.0;
  return n++;
}

double SparseCoupling::Dot(const Eigen::VectorXd& x, int toff) const {
  double s = 0.0;
  for (int k = 0; k < n; ++k) s += v[k].dot(x.segment<3>(3 * radar[k]));
  if (toff > 0)
    for (int k = 0; k < n; ++k) s += t[k] * x[toff + radar[k]];
  return s;
}

namespace {

// S −= a aᵀ / d for a sparse a (with its time column at toff > 0).
void SubtractOuter(const SparseCoupling& a, double d, Eigen::MatrixXd* S, int toff = 0) {
  for (int k = 0; k < a.n; ++k) {
    const Vec3 ak = a.v[k] / d;
    for (int l = 0; l < a.n; ++l) S->block<3, 3>(3 * a.radar[k], 3 * a.radar[l]).noalias() -= ak * a.v[l].transpose();
  }
  if (toff <= 0) return;
  for (int k = 0; k < a.n; ++k) {
    const double tk = a.t[k] / d;
    const int rk = toff + a.radar[k];
    for (int l = 0; l < a.n; ++l) {
      const int rl = a.radar[l];
      const Eigen::RowVector3d c = tk * a.v[l].transpose();
      S->block<1, 3>(rk, 3 * rl) -= c;
      S->block<3, 1>(3 * rl, rk) -= c.transpose();
      (*S)(rk, toff + rl) -= tk * a.t[l];
    }
  }
}

// y −= a · c for a sparse a.
void SubtractScaled(const SparseCoupling& a, double c, Eigen::VectorXd* y, int toff = 0) {
  for (int k = 0; k < a.n; ++k) y->segment<3>(3 * a.radar[k]).noalias() -= a.v[k] * c;
  if (toff > 0)
    for (int k = 0; k < a.n; ++k) (*y)[toff + a.radar[k]] -= a.t[k] * c;
}

bool Inverse2(const Mat2& R, Mat2* W) {
  const double det = R(0, 0) * R(1, 1) - R(0, 1) * R(1, 0);
  if (!(det > 0.0) || !(R(0, 0) > 0.0)) return false;
  *W << R(1, 1), -R(0, 1), -R(1, 0), R(0, 0);
  *W /= det;
  return true;
}

}  // namespace

bool InvertSpdScaled(const Eigen::MatrixXd& S, Eigen::MatrixXd* inverse) {
  const Eigen::Index n = S.rows();
  Eigen::VectorXd d = S.diagonal();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(d[i] > 0.0) || !std::isfinite(d[i])) return false;
    d[i] = 1.0 / std::sqrt(d[i]);
  }
  const Eigen::MatrixXd N = d.asDiagonal() * S * d.asDiagonal();
  Eigen::LLT<Eigen::MatrixXd> llt(N);
  if (llt.info() != Eigen::Success) return false;
  Eigen::MatrixXd Ninv = llt.solve(Eigen::MatrixXd::Identity(n, n));
  *inverse = d.asDiagonal() * Ninv * d.asDiagonal();
  Symmetrise(*inverse);
  return inverse->allFinite();
}

// ------------------------------------------------------------------ block

NetworkBlock::NetworkBlock(int n_radars, bool time_bias)
    : Lrr(Eigen::MatrixXd::Zero((time_bias ? 4 : 3) * n_radars, (time_bias ? 4 : 3) * n_radars)),
      er(Eigen::VectorXd::Zero((time_bias ? 4 : 3) * n_radars)),
      n_(n_radars),
      toff_(time_bias ? 3 * n_radars : 0),
      count_(n_radars, 0) {}

void NetworkBlock::EnsureSlots(std::size_t n) {
  if (slots.size() < n) {
    slots.resize(n);
    is_touched.resize(n, 0);
  }
}

void NetworkBlock::Clear() {
  Lrr.setZero();
  complete_ = true;
  er.setZero();
  for (int s : touched) {
    slots[s] = Slot{};
    is_touched[s] = 0;
  }
  touched.clear();
  samples_ = 0;
  std::fill(count_.begin(), count_.end(), 0);
}

void NetworkBlock::MoveSlot(int from, int to) {
  if (!is_touched[from] || from == to) return;
  assert(!is_touched[to]);
  slots[to] = slots[from];
  slots[from] = Slot{};
  is_touched[from] = 0;
  is_touched[to] = 1;
  std::replace(touched.begin(), touched.end(), from, to);
}

void NetworkBlock::Touch(int slot) {
  if (!is_touched[slot]) {
    is_touched[slot] = 1;
    touched.push_back(slot);
  }
}

bool NetworkBlock::Add(const NetSample& s) {
  Mat2 W;
  if (!Inverse2(s.R, &W)) return false;
  if (s.slot >= 0 && slots[s.slot].lrb.n + s.m > kMaxSlotRadars) {  // room in the slot's coupling?
    const SparseCoupling& c = slots[s.slot].lrb;
    int extra = 0;
    for (int k = 0; k < s.m; ++k) extra += c.Find(s.radar[k]) < 0 ? 1 : 0;
    if (c.n + extra > kMaxSlotRadars) return false;
  }
  std::array<Eigen::Matrix<double, 3, 2>, kMaxGroupRadars + 1> HtW;
  for (int k = 0; k < s.m; ++k) HtW[k].noalias() = s.H[k].transpose() * W;
  // Upper block triangle only (radar_k ≤ radar_l): Complete() mirrors it.
  for (int k = 0; k < s.m; ++k) {
    const RadarIndex rk = s.radar[k];
    const int a = 3 * rk;
    for (int l = 0; l < s.m; ++l)
      if (rk <= s.radar[l]) Lrr.block<3, 3>(a, 3 * s.radar[l]).noalias() += HtW[k] * s.H[l];
    er.segment<3>(a).noalias() += HtW[k] * s.z;
    count_[rk]++;
  }
  complete_ = false;
  if (s.slot >= 0) {
    Slot& sl = slots[s.slot];
    Touch(s.slot);
    const Vec2 Wh = W * s.h;
    for (int k = 0; k < s.m; ++k) sl.lrb.v[sl.lrb.Insert(s.radar[k])].noalias() += s.H[k].transpose() * Wh;
    sl.lbb += s.h.dot(Wh);
    sl.eb += Wh.dot(s.z);
  }
  ++samples_;
  return true;
}

void NetworkBlock::Complete() {
  if (complete_) return;
  for (int a = 0; a < n_; ++a) {
    Lrr.block<3, 3>(3 * a, 3 * a) = (0.5 * (Lrr.block<3, 3>(3 * a, 3 * a) + Lrr.block<3, 3>(3 * a, 3 * a).transpose())).eval();
    for (int b = a + 1; b < n_; ++b) Lrr.block<3, 3>(3 * b, 3 * a) = Lrr.block<3, 3>(3 * a, 3 * b).transpose();
  }
  if (toff_ > 0) {  // time rows were filled in full: mirror them into the columns
    Lrr.topRightCorner(toff_, n_) = Lrr.bottomLeftCorner(n_, toff_).transpose();
    const Eigen::MatrixXd tt = Lrr.bottomRightCorner(n_, n_);
    Lrr.bottomRightCorner(n_, n_) = 0.5 * (tt + tt.transpose());
  }
  complete_ = true;
}

bool NetworkBlock::AllFinite() const {
  if (!Lrr.allFinite() || !er.allFinite()) return false;
  for (int s : touched) {
    const Slot& sl = slots[s];
    if (!std::isfinite(sl.lbb) || !std::isfinite(sl.eb)) return false;
    for (int k = 0; k < sl.lrb.n; ++k)
      if (!sl.lrb.v[k].allFinite()) return false;
  }
  return true;
}

void NetworkBlock::AddBlock(const NetworkBlock& o) {
  Complete();
  assert(o.complete_);
  Lrr += o.Lrr;
  er += o.er;
  EnsureSlots(o.slots.size());
  for (int s : o.touched) {
    const Slot& os = o.slots[s];
    Slot& sl = slots[s];
    Touch(s);
    for (int k = 0; k < os.lrb.n; ++k) {
      const int idx = sl.lrb.Insert(os.lrb.radar[k]);
      if (idx >= 0) {
        sl.lrb.v[idx] += os.lrb.v[k];
        sl.lrb.t[idx] += os.lrb.t[k];
      }
    }
    sl.lbb += os.lbb;
    sl.eb += os.eb;
  }
  samples_ += o.samples_;
  for (int r = 0; r < n_; ++r) count_[r] += o.count_[r];
}

void NetworkBlock::Shift(const Eigen::VectorXd& d) {
  assert(complete_);
  er.noalias() -= Lrr * d;
  for (int s : touched) slots[s].eb -= slots[s].lrb.Dot(d, toff_);
}

bool SolveNetworkBlock(const NetworkBlock& b, const std::vector<double>& slot_prior_info,
                       const Eigen::VectorXd& radar_prior_info, Eigen::VectorXd* delta, Eigen::MatrixXd* cov,
                       Eigen::MatrixXd* reduced) {
  assert(b.complete());
  Eigen::MatrixXd S = b.Lrr;
  Eigen::VectorXd y = b.er;
  for (int s : b.touched) {
    const NetworkBlock::Slot& sl = b.slots[s];
    const double d = sl.lbb + (static_cast<std::size_t>(s) < slot_prior_info.size() ? slot_prior_info[s] : 0.0);
    if (!(d > 0.0)) continue;
    SubtractOuter(sl.lrb, d, &S, b.time_offset());
    SubtractScaled(sl.lrb, sl.eb / d, &y, b.time_offset());
  }
  Symmetrise(S);
  if (reduced != nullptr) *reduced = S;
  S.diagonal() += radar_prior_info;
  if (!InvertSpdScaled(S, cov)) return false;
  *delta = *cov * y;  // eq. (34), network-wide
  return delta->allFinite();
}

// ----------------------------------------------------------------- filter

NetworkFilter::NetworkFilter(int n_radars, const Vec3& prior_info, double time_prior_info, double time_common_info)
    : n_(n_radars),
      toff_(time_prior_info > 0.0 ? 3 * n_radars : 0),
      prior_info_(prior_info),
      time_prior_info_(time_prior_info > 0.0 ? time_prior_info : 0.0),
      time_common_info_(time_prior_info > 0.0 && time_common_info > 0.0 ? time_common_info : 0.0),
      x_(Eigen::VectorXd::Zero(toff_ > 0 ? 4 * n_radars : 3 * n_radars)),
      Lrr_(Eigen::MatrixXd::Zero(x_.size(), x_.size())) {
  for (int r = 0; r < n_; ++r) Lrr_.diagonal().segment<3>(3 * r) = prior_info_;
  if (toff_ > 0) Lrr_.bottomRightCorner(n_, n_) = TimePriorInformation();
  Refresh();
}

Eigen::MatrixXd NetworkFilter::TimePriorInformation() const {
  if (toff_ == 0) return {};
  const double nn = static_cast<double>(n_) * n_;
  Eigen::MatrixXd L = Eigen::MatrixXd::Constant(n_, n_, time_common_info_ / nn);
  L.diagonal().array() += time_prior_info_;
  return L;
}

int NetworkFilter::AddSlot(double prior_info, double prior_mean) {
  int s;
  if (!free_.empty()) {
    s = free_.back();
    free_.pop_back();
  } else {
    s = static_cast<int>(slots_.size());
    slots_.emplace_back();
    slot_prior_.push_back(0.0);
    nu_b_.push_back(0.0);
  }
  Slot& sl = slots_[s];
  sl.used = true;
  sl.b = prior_mean;
  sl.lrb.Clear();
  sl.lbb = prior_info;
  slot_prior_[s] = prior_info;
  return s;
}

void NetworkFilter::RemoveSlot(int slot) {
  Slot& sl = slots_[slot];
  if (!sl.used) return;
  // Exact marginalisation of the delay: its Schur complement moves into Λ_rr
  // (S and P are unchanged, up to rounding).
  SubtractOuter(sl.lrb, sl.lbb, &Lrr_, toff_);
  Symmetrise(Lrr_);
  sl = Slot{};
  slot_prior_[slot] = 0.0;
  free_.push_back(slot);
}

double NetworkFilter::slot_variance(int slot) const {
  const Slot& sl = slots_[slot];
  double v = 1.0 / sl.lbb;
  for (int k = 0; k < sl.lrb.n; ++k)
    for (int l = 0; l < sl.lrb.n; ++l)
      v += sl.lrb.v[k].dot(P_.block<3, 3>(3 * sl.lrb.radar[k], 3 * sl.lrb.radar[l]) * sl.lrb.v[l]) /
           (sl.lbb * sl.lbb);
  if (toff_ > 0) {  // the time-bias parts of the coupling
    for (int k = 0; k < sl.lrb.n; ++k) {
      const int tk = toff_ + sl.lrb.radar[k];
      for (int l = 0; l < sl.lrb.n; ++l) {
        const int rl = sl.lrb.radar[l];
        v += (2.0 * sl.lrb.t[k] * P_.block<1, 3>(tk, 3 * rl).dot(sl.lrb.v[l]) +
              sl.lrb.t[k] * P_(tk, toff_ + rl) * sl.lrb.t[l]) /
             (sl.lbb * sl.lbb);
      }
    }
  }
  return v;
}

Mat6 NetworkFilter::PairCovariance(RadarIndex i, RadarIndex j) const {
  Mat6 C;
  C.topLeftCorner<3, 3>() = P_.block<3, 3>(3 * i, 3 * i);
  C.topRightCorner<3, 3>() = P_.block<3, 3>(3 * i, 3 * j);
  C.bottomLeftCorner<3, 3>() = P_.block<3, 3>(3 * j, 3 * i);
  C.bottomRightCorner<3, 3>() = P_.block<3, 3>(3 * j, 3 * j);
  return C;
}

Mat3 NetworkFilter::RadarDataInformation(RadarIndex r) const {
  Mat3 I;
  if (!InvertSpd3(RadarCovariance(r), &I)) return Mat3::Zero();
  I.diagonal() -= prior_info_;
  Symmetrise(I);
  return I;
}

void NetworkFilter::Refresh() {
  S_ = Lrr_;
  for (const Slot& sl : slots_)
    if (sl.used) SubtractOuter(sl.lrb, sl.lbb, &S_, toff_);
  Symmetrise(S_);
  Eigen::MatrixXd P;
  if (InvertSpdScaled(S_, &P)) {
    P_ = std::move(P);
  } else if (P_.size() == 0) {  // cannot happen with a proper prior
    P_ = Eigen::MatrixXd::Identity(x_.size(), x_.size());
  }
}

void NetworkFilter::Predict(const Vec3& q_per_s, double dt) {
  if (!(dt > 0.0) || q_per_s.isZero(0.0)) return;
  Eigen::MatrixXd Ppred = P_;
  for (int r = 0; r < n_; ++r) Ppred.diagonal().segment<3>(3 * r) += q_per_s * dt;
  Eigen::MatrixXd Spred;
  if (!InvertSpdScaled(Ppred, &Spred)) return;
  // Λ_rr ← Λ_rr − S + (S⁻¹ + Q)⁻¹: the marginal of r gets Q, each delay keeps
  // its conditional on r (as PairFilter). Approximate: the delays are
  // constant, so their conditional on the drifted r is in truth looser and
  // their regression on r weaker; the exact prediction couples every pair of
  // delays and has no arrow form. Measured consequence (README): a drifting
  // ΔR is partly taken by the delays and leaks into the other radars' range
  // gains. Exact when Q = 0.
  Lrr_ += Spred - S_;
  Symmetrise(Lrr_);
  Refresh();
}

void NetworkFilter::Inflate(RadarIndex r, const Vec3& add) {
  if (!(add.minCoeff() >= 0.0) || add.isZero(0.0)) return;
  Eigen::MatrixXd Ppred = P_;
  Ppred.diagonal().segment<3>(3 * r) += add;
  Eigen::MatrixXd Spred;
  if (!InvertSpdScaled(Ppred, &Spred)) return;
  Lrr_ += Spred - S_;  // as Predict: the delays keep their conditional on the radars
  Symmetrise(Lrr_);
  Refresh();
}

void NetworkFilter::Update(const NetworkBlock& block, const Eigen::VectorXd& lin) {
  assert(block.complete());
  // (1) innovation of the block at the filter's state: η_k − Λ_k (x − x_lin);
  // the delays were linearised at the slots' own values.
  const Eigen::VectorXd d = x_ - lin;
  Eigen::VectorXd nu_r = block.er;
  nu_r.noalias() -= block.Lrr * d;
  // (2) information update.
  Lrr_ += block.Lrr;
  Symmetrise(Lrr_);
  for (int s : block.touched) {
    const NetworkBlock::Slot& bs = block.slots[s];
    Slot& sl = slots_[s];
    nu_b_[s] = bs.eb - bs.lrb.Dot(d, toff_);
    for (int k = 0; k < bs.lrb.n; ++k) {
      const int idx = sl.lrb.Insert(bs.lrb.radar[k]);
      if (idx >= 0) {  // the pipeline keeps room (kMaxSlotRadars)
        sl.lrb.v[idx] += bs.lrb.v[k];
        sl.lrb.t[idx] += bs.lrb.t[k];
      }
    }
    sl.lbb += bs.lbb;
  }
  // (3) solve by Schur complement over the slots (arrow_solver.hpp).
  Refresh();
  Eigen::VectorXd y = nu_r;
  for (int s : block.touched) {
    const Slot& sl = slots_[s];
    SubtractScaled(sl.lrb, nu_b_[s] / sl.lbb, &y, toff_);
  }
  const Eigen::VectorXd dr = P_ * y;
  x_ += dr;
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    Slot& sl = slots_[s];
    if (!sl.used) continue;
    sl.b += (nu_b_[s] - sl.lrb.Dot(dr, toff_)) / sl.lbb;
    nu_b_[s] = 0.0;
  }
  ++updates_;
}

void NetworkFilter::Resume(const Eigen::VectorXd& x, const Eigen::MatrixXd& info) {
  x_ = x;
  Lrr_ = info;
  updates_ = std::max(updates_, 1);
  Refresh();
}

// ------------------------------------------------------------- checkpoint

// With time biases the radar count is written negated (a filter without them
// refuses the state, and a state of an older version, positive, does not fit
// a filter with them), and each slot coupling carries its time column.
void NetworkFilter::Save(StateOut* out) const {
  out->PutInt(toff_ > 0 ? -n_ : n_);
  out->PutInt(updates_);
  out->PutMatrix(x_);
  out->PutMatrix(Lrr_);
  out->PutMatrix(S_);
  out->PutMatrix(P_);
  out->PutInt(static_cast<std::int64_t>(slots_.size()));
  for (std::size_t s = 0; s < slots_.size(); ++s) {
    const Slot& sl = slots_[s];
    out->PutInt(sl.used ? 1 : 0);
    if (!sl.used) continue;
    out->Put(sl.b);
    out->Put(sl.lbb);
    out->Put(slot_prior_[s]);
    out->PutInt(sl.lrb.n);
    for (int k = 0; k < sl.lrb.n; ++k) {
      out->PutInt(sl.lrb.radar[k]);
      out->PutMatrix(sl.lrb.v[k]);
      if (toff_ > 0) out->Put(sl.lrb.t[k]);
    }
  }
  out->PutInt(static_cast<std::int64_t>(free_.size()));
  for (int f : free_) out->PutInt(f);
}

bool NetworkFilter::Load(StateIn* in) {
  if (in->GetInt(-(1 << 20), 1 << 20) != (toff_ > 0 ? -n_ : n_)) return false;
  const int updates = static_cast<int>(in->GetInt(0, 1ll << 31));
  const auto m = x_.size();
  Eigen::VectorXd x(m);
  Eigen::MatrixXd L(m, m), S(m, m), P(m, m);
  in->GetFinite(x);
  in->GetFinite(L);
  in->GetFinite(S);
  in->GetFinite(P);
  const auto n_slots = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  std::vector<Slot> slots(n_slots);
  std::vector<double> prior(n_slots, 0.0);
  for (std::size_t s = 0; s < n_slots && in->ok(); ++s) {
    Slot& sl = slots[s];
    sl.used = in->GetBool();
    if (!sl.used) continue;
    sl.b = in->Get();
    sl.lbb = in->Get();
    prior[s] = in->Get();
    if (!std::isfinite(sl.b) || !(sl.lbb > 0.0) || !std::isfinite(sl.lbb) || !std::isfinite(prior[s])) in->Fail();
    sl.lrb.n = static_cast<int>(in->GetInt(0, kMaxSlotRadars));
    for (int k = 0; k < sl.lrb.n; ++k) {
      sl.lrb.radar[k] = static_cast<RadarIndex>(in->GetInt(0, n_ - 1));
      in->GetFinite(sl.lrb.v[k]);
      if (toff_ > 0) {
        sl.lrb.t[k] = in->Get();
        if (!std::isfinite(sl.lrb.t[k])) in->Fail();
      }
    }
  }
  const auto n_free = static_cast<std::size_t>(in->GetInt(0, static_cast<std::int64_t>(n_slots)));
  std::vector<int> free(n_free);
  for (auto& f : free) {
    f = static_cast<int>(in->GetInt(0, static_cast<std::int64_t>(n_slots) - 1));
    if (in->ok() && slots[f].used) in->Fail();  // a free slot is unused
  }
  if (!in->ok()) return false;
  x_ = std::move(x);
  Lrr_ = std::move(L);
  S_ = std::move(S);
  P_ = std::move(P);
  slots_ = std::move(slots);
  slot_prior_ = std::move(prior);
  free_ = std::move(free);
  nu_b_.assign(slots_.size(), 0.0);  // zero between blocks
  updates_ = updates;
  return true;
}

}  // namespace ssrbias
