// Plot group information in closed form (see header); paper eqs (7)–(8),
// (29)–(34), (44).
#include "ssrbias/core/plot_group.hpp"

#include <Eigen/LU>
#include <limits>

namespace ssrbias {

namespace {
Mat2 Inverse2(const Mat2& A) {
  Mat2 W;
  W << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
  return W / (A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0));
}
// False for NaN/inf too.
bool PositiveDefinite2(const Mat2& A) { return A(0, 0) > 0.0 && A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0) > 0.0; }
}  // namespace

void PlotGroup::Add(RadarIndex radar, const Linearised& L, const Vec2& shift, double q, const Mat3& P,
                    const Vec3& d) {
  if (m_ == 0) {
    Wsum_.setZero();
    Wy_.setZero();
    Wjb_.setZero();
    M_.setZero();
    Wjd_.setZero();
  }
  const int k = m_++;
  radar_[k] = radar;
  jt_[k].setZero();
  J_[k] = L.J;
  jb_[k] = L.jb;
  y_[k] = L.g + shift;
  at_[k] = y_[k];
  q_[k] = q;
  Mat2 C = L.Rn;
  C.diagonal().array() += q;
  W_[k] = Inverse2(C);
  Wsum_ += W_[k];
  U_ = Inverse2(Wsum_);
  Wy_.noalias() += W_[k] * y_[k];
  Wjb_.noalias() += W_[k] * jb_[k];
  const Mat23 WJ = W_[k] * J_[k];
  M_.noalias() += WJ * P * WJ.transpose();
  Wjd_.noalias() += WJ * d;
}

void PlotGroup::AddReference(const Vec2& y, double var) {
  Linearised L;
  L.g = y;
  L.J.setZero();
  L.jb.setZero();
  L.Rn = Mat2::Identity() * var;
  L.range_corrected_m = L.azimuth_corrected_rad = 0.0;
  Add(kReferenceMember, L, Vec2::Zero(), 0.0);
}

void PlotGroup::MoveDerivativesTo(const Vec2& x) {
  Wsum_.setZero();
  Wy_.setZero();
  Wjb_.setZero();
  for (int k = 0; k < m_; ++k) {
    if (radar_[k] != kReferenceMember) {
      const DerivativeMove mv = MoveOf(J_[k], jb_[k], x - at_[k]);
      MoveDerivatives(mv, &J_[k], &jb_[k]);
      Mat2 R = Inverse2(W_[k]);
      R.diagonal().array() -= q_[k];
      R = mv.T * R * mv.T.transpose();
      R.diagonal().array() += q_[k];
      W_[k] = Inverse2(R);
      at_[k] = x;
    }
    Wsum_ += W_[k];
    Wy_.noalias() += W_[k] * y_[k];
    Wjb_.noalias() += W_[k] * jb_[k];
  }
  U_ = Inverse2(Wsum_);
}

GroupPrediction PlotGroup::PredictReference(const Vec2& y, double var) const {
  GroupPrediction p;
  p.z = y - U_ * Wy_;
  p.h = -U_ * Wjb_;
  p.R = Mat2::Identity() * var + U_;
  return p;
}

double PlotGroup::Gate(const GroupPrediction& p, const Mat23& J, const Mat3& P, const Vec3& d,
                       double delay_var) const {
  // ν = z − J d + U Σ W_k J_k d_k;  S = R + J P Jᵀ + U M U + h hᵀ σ_b².
  if (!PositiveDefinite2(U_)) return std::numeric_limits<double>::infinity();  // a degenerate member (Flush)
  const Vec2 nu = p.z - J * d + U_ * Wjd_;
  Mat2 S = p.R + J * P * J.transpose() + U_ * M_ * U_ + p.h * p.h.transpose() * delay_var;
  const double det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (!(det > 0.0 && S(0, 0) > 0.0)) return std::numeric_limits<double>::infinity();  // positive definite
  return (S(1, 1) * nu.x() * nu.x() - 2.0 * S(0, 1) * nu.x() * nu.y() + S(0, 0) * nu.y() * nu.y()) / det;
}

GroupPrediction PlotGroup::Predict(const Linearised& L, const Vec2& shift, double q) const {
  GroupPrediction p;
  p.z = L.g + shift - U_ * Wy_;  // y − x̂
  p.h = L.jb - U_ * Wjb_;
  p.R = L.Rn + U_;
  p.R.diagonal().array() += q;
  return p;
}

// The time-bias rows of Flush (see header): with A_k = [J_k  j_t,k] the same
// F(n) − F(c), e(n) − e(c) as the 3-term code, restricted to the rows of the
// members' time biases (the block mirrors them into the columns).
void PlotGroup::FlushTime(int c, const Fusion& fc, NetworkBlock::Slot* sl, NetworkBlock* block) const {
  const int n = m_;
  const int toff = block->time_offset();
  Eigen::MatrixXd& L = block->Lrr;
  Eigen::VectorXd& er = block->er;
  for (int k = 0; k < n; ++k) {
    // A reference member (ADS-B: GNSS time, no time bias) has A_k = 0, its
    // time column too (Add zeroes it): no row of its own; it enters the
    // others' rows through the fusion U, which is what makes the network-
    // common Δt observable with ADS-B.
    if (radar_[k] == kReferenceMember) continue;
    const bool in_c = k < c;
    const Eigen::RowVector2d wt = (W_[k] * jt_[k]).transpose();  // (W_k j_t,k)ᵀ
    const Eigen::RowVector2d tn = wt * U_;
    const Eigen::RowVector2d tc = in_c ? Eigen::RowVector2d(wt * fc.U) : Eigen::RowVector2d::Zero();
    const int row = toff + radar_[k];
    for (int l = 0; l < n; ++l) {
      if (radar_[l] == kReferenceMember) continue;
      const bool both_c = in_c && l < c;
      const Eigen::RowVector2d t = both_c ? Eigen::RowVector2d(tc - tn) : Eigen::RowVector2d(-tn);
      const Mat2 WlJ = W_[l];
      Eigen::RowVector3d fr = t * (WlJ * J_[l]);
      double ft = t.dot(W_[l] * jt_[l]);
      if (l == k && !in_c) {
        fr += jt_[k].transpose() * W_[k] * J_[k];
        ft += jt_[k].dot(W_[k] * jt_[k]);
      }
      L.block<1, 3>(row, 3 * radar_[l]) += fr;
      L(row, toff + radar_[l]) += ft;
    }
    double ek = -tn.dot(Wy_);
    if (in_c) ek += tc.dot(fc.Wy);
    else ek += wt.dot(y_[k]);
    er[row] += ek;
    if (sl != nullptr) {
      double lk = -tn.dot(Wjb_);
      if (in_c) lk += tc.dot(fc.Wjb);
      else lk += wt.dot(jb_[k]);
      const int idx = sl->lrb.Insert(radar_[k]);
      if (idx >= 0) sl->lrb.t[idx] += lk;
    }
  }
}

// A member linearised where its noise is singular (a Jacobian that
// degenerates far from the data, e.g. at a diverged bootstrap iterate) has
// no information to give: the group says nothing rather than inf/NaN
// (fuzz: tests/fuzz/corpus/pipeline/regression_bootstrap_diverges.bin).
bool PlotGroup::Degenerate() const {
  for (int k = 0; k < m_; ++k)
    if (!PositiveDefinite2(W_[k])) return true;
  return !PositiveDefinite2(U_);
}

PlotGroup::Fusion PlotGroup::FusionOfFirst(int c) const {
  Fusion f;
  if (c >= 2) {
    Mat2 Wc = Mat2::Zero();
    for (int k = 0; k < c; ++k) {
      Wc += W_[k];
      f.Wy.noalias() += W_[k] * y_[k];
      f.Wjb.noalias() += W_[k] * jb_[k];
    }
    f.U = Inverse2(Wc);
  }
  return f;
}

// The delay's own terms, l_bb and e_b, of F(n) − F(c), e(n) − e(c).
void PlotGroup::FlushDelay(int c, const Fusion& fc, NetworkBlock::Slot* sl) const {
  double lbb = -Wjb_.dot(U_ * Wjb_), eb = -Wjb_.dot(U_ * Wy_);
  if (c >= 2) {
    lbb += fc.Wjb.dot(fc.U * fc.Wjb);
    eb += fc.Wjb.dot(fc.U * fc.Wy);
  }
  for (int k = c; k < m_; ++k) {
    lbb += jb_[k].dot(W_[k] * jb_[k]);
    eb += jb_[k].dot(W_[k] * y_[k]);
  }
  sl->lbb += lbb;
  sl->eb += eb;
}

// Innovations in this flush (members max(c, 1)..n−1): each touches every member so far.
void PlotGroup::CountInnovations(int c, NetworkBlock* block) const {
  const int n = m_;
  const int first = c < 1 ? 1 : c;
  for (int k = 0; k < n; ++k)
    if (radar_[k] != kReferenceMember) block->AddCount(radar_[k], n - std::max(first, k));
  block->AddSamples(n - first);
}

void PlotGroup::Flush(int counted, int slot, NetworkBlock* block) const {
  const int n = m_;
  if (n < 2 || counted >= n || Degenerate()) return;
  const int c = counted < 1 ? 0 : counted;  // F(0) = F(1) = 0: one plot alone says nothing
  // Members' terms: Σ_{c≤k<n} A_kᵀ W_k A_k and A_kᵀ W_k y_k (only member k's blocks).
  // Fusion terms: − Bᵀ U B over all n members, + the same over the first c.
  std::array<Eigen::Matrix<double, 3, 2>, kMaxGroupRadars> WJt;  // (W_k J_k)ᵀ
  for (int k = 0; k < n; ++k) WJt[k].noalias() = (W_[k] * J_[k]).transpose();
  const Fusion fc = FusionOfFirst(c);
  Eigen::MatrixXd& L = block->Lrr;
  Eigen::VectorXd& er = block->er;
  NetworkBlock::Slot* sl = slot >= 0 ? &block->TouchSlot(slot) : nullptr;
  // T_k = (W_k J_k)ᵀ U (fusion of all n) and, for k < c, minus the fusion of
  // the first c; block (k, l) of −BᵀUB + B_cᵀU_cB_c is then T_k (W_l J_l)ᵀ
  // with the two parts merged for k, l < c.
  using M32 = Eigen::Matrix<double, 3, 2>;
  std::array<M32, kMaxGroupRadars> Tn, Td;  // Td = T_c − T_n for k < c
  for (int k = 0; k < n; ++k) {
    Tn[k].noalias() = WJt[k] * U_;
    if (k < c) Td[k].noalias() = WJt[k] * fc.U - Tn[k];
  }
  const Eigen::Index ld = L.outerStride();
  double* base = L.data();
  for (int k = 0; k < n; ++k) {
    if (radar_[k] == kReferenceMember) continue;  // A_k = 0: no blocks of its own
    const int a = 3 * radar_[k];
    const bool in_c = k < c;
    for (int l = 0; l < n; ++l) {
      if (radar_[l] == kReferenceMember) continue;
      const int b = 3 * radar_[l];
      if (a > b) continue;  // upper block triangle (NetworkBlock::Complete)
      Eigen::Map<Mat3, 0, Eigen::OuterStride<>> blk(base + a + b * ld, Eigen::OuterStride<>(ld));
      if (in_c && l < c) {
        blk.noalias() += Td[k] * WJt[l].transpose();
      } else {
        blk.noalias() -= Tn[k] * WJt[l].transpose();
      }
      if (l == k && !in_c) blk.noalias() += WJt[k] * J_[k];
    }
    Vec3 ek = -(Tn[k] * Wy_);
    if (in_c) ek.noalias() += (Td[k] + Tn[k]) * fc.Wy;
    else ek.noalias() += WJt[k] * y_[k];
    er.segment<3>(a) += ek;
    if (sl != nullptr) {
      Vec3 lk = -(Tn[k] * Wjb_);
      if (in_c) lk.noalias() += (Td[k] + Tn[k]) * fc.Wjb;
      else lk.noalias() += WJt[k] * jb_[k];
      const int idx = sl->lrb.Insert(radar_[k]);
      if (idx >= 0) sl->lrb.v[idx] += lk;
    }
  }
  if (sl != nullptr) FlushDelay(c, fc, sl);
  if (has_time_ && block->time_offset() > 0) FlushTime(c, fc, sl, block);
  CountInnovations(c, block);
}

}  // namespace ssrbias
