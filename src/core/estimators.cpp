// Block estimators, paper §4: LSE eq. (27), MSE eq. (34), EKF eqs (35)–(39).
#include "ssrbias/core/estimators.hpp"

#include "ssrbias/core/arrow_solver.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace ssrbias {

double ScaledConditionNumber(const Mat6& S) {
  Vec6 d = S.diagonal();
  for (int i = 0; i < 6; ++i) {
    if (!(d[i] > 0.0) || !std::isfinite(d[i])) return std::numeric_limits<double>::infinity();
    d[i] = 1.0 / std::sqrt(d[i]);
  }
  const Mat6 N = d.asDiagonal() * S * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Mat6> es(N, Eigen::EigenvaluesOnly);
  const double lo = es.eigenvalues()[0];
  const double hi = es.eigenvalues()[5];
  if (!(lo > 0.0)) return std::numeric_limits<double>::infinity();
  return hi / lo;
}

bool InvertSpd(const Mat6& S, Mat6* inverse) {
  Eigen::LDLT<Mat6> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  if ((ldlt.vectorD().array() <= 0.0).any()) return false;
  *inverse = ldlt.solve(Mat6::Identity());
  Symmetrise(*inverse);
  return inverse->allFinite();
}

bool InvertSpd3(const Mat3& S, Mat3* inverse) {
  Eigen::LDLT<Mat3> ldlt(S);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) return false;
  *inverse = ldlt.solve(Mat3::Identity());
  Symmetrise(*inverse);
  return inverse->allFinite();
}

Mat6 PairPriorInformation(const EstimationOptions& o) {
  Vec6 d;
  const double a = o.prior_sigma_range_bias_m, k = o.prior_sigma_range_gain,
               t = o.prior_sigma_azimuth_deg * kDegToRad;
  d << 1.0 / (a * a), 1.0 / (k * k), 1.0 / (t * t), 1.0 / (a * a), 1.0 / (k * k), 1.0 / (t * t);
  return d.asDiagonal();
}

Vec6 EkfPlantNoise(const EstimationOptions& o) {
  const double a = o.ekf_plant_noise_range_bias_m, k = o.ekf_plant_noise_range_gain,
               t = o.ekf_plant_noise_azimuth_deg * kDegToRad;
  Vec6 q;
  q << a * a, k * k, t * t, a * a, k * k, t * t;
  return q;
}

void CheckObservability(const Mat6& S, int pairs, const EstimationOptions& o, BlockEstimate* e) {
  e->pairs = pairs;
  e->condition = ScaledConditionNumber(S);
  if (pairs < o.min_pairs_per_block) {
    e->observable = false;
    e->reason = "too few measurement pairs";
  } else if (!(e->condition < o.max_condition_number)) {
    e->observable = false;
    e->reason = "ill-conditioned information (geometry or single aircraft)";
  } else {
    e->observable = true;
    e->reason = "";
  }
}

namespace {

// Schur complement of the arrow system over the touched slots (see
// arrow_solver.hpp). slot_prior_info is added to each slot's diagonal.
void ReduceArrow(const ArrowInfo& a, double slot_prior_info, Mat6* S, Vec6* y) {
  *S = a.Lrr;
  *y = a.er;
  for (int s : a.touched) {
    const SlotInfo& si = a.slots[s];
    const double d = si.lbb + slot_prior_info;
    S->noalias() -= (si.lrb / d) * si.lrb.transpose();
    y->noalias() -= si.lrb * (si.eb / d);
  }
  Symmetrise(*S);
}

}  // namespace

BlockEstimate SolveMse(const BlockAccumulator& acc, const Mat6& prior_rr, double slot_prior_info,
                       const EstimationOptions& o) {
  BlockEstimate e;
  e.use_arrow = true;
  Mat6 S;
  Vec6 y;
  ReduceArrow(acc.info(), slot_prior_info, &S, &y);
  S += prior_rr;
  CheckObservability(S, acc.count(), o, &e);
  if (!e.observable) return e;
  if (!InvertSpd(S, &e.cov)) {
    e.observable = false;
    e.reason = "information not positive definite";
    return e;
  }
  e.delta = e.cov * y;  // eq. (34)
  e.info = S - prior_rr;
  e.info_vec = y;
  return e;
}

BlockEstimate SolveLse(const BlockAccumulator& acc, double slot_prior_info,
                       const EstimationOptions& o) {
  BlockEstimate e;
  e.use_arrow = false;
  const int n = acc.count();
  if (n == 0) {
    e.reason = "no data";
    return e;
  }
  // W = I/σ̄²: the estimate is eq. (27) whatever σ̄, the scale only gives the
  // delay prior (information 1/σ_b²) its weight relative to the data.
  const double w = n / acc.sum_half_trace_R();
  const ArrowInfo& A = acc.info();
  const ArrowInfo& M = acc.meat();
  Mat6 S = w * A.Lrr;
  Vec6 y = w * A.er;
  // T M Tᵀ with T = [I, −a_s/d_s]: covariance of the reduced normal equations.
  Mat6 TMT = (w * w) * M.Lrr;
  for (int s : A.touched) {
    const SlotInfo& as = A.slots[s];
    const SlotInfo& ms = M.slots[s];
    const Vec6 a = w * as.lrb;
    const double d = w * as.lbb + slot_prior_info;
    const Vec6 m = (w * w) * ms.lrb;
    const double eb = (w * w) * ms.lbb + slot_prior_info;  // prior acts as a pseudo-measurement
    S.noalias() -= (a / d) * a.transpose();
    y.noalias() -= a * (w * as.eb / d);
    TMT.noalias() -= (a * m.transpose() + m * a.transpose()) / d;
    TMT.noalias() += a * a.transpose() * (eb / (d * d));
  }
  Symmetrise(S);
  CheckObservability(S, n, o, &e);
  if (!e.observable) return e;
  Mat6 Sinv;
  if (!InvertSpd(S, &Sinv)) {
    e.observable = false;
    e.reason = "information not positive definite";
    return e;
  }
  e.delta = Sinv * y;  // eq. (27)
  e.cov = Sinv * TMT * Sinv;
  Symmetrise(e.cov);
  if (!InvertSpd(e.cov, &e.info)) {
    e.observable = false;
    e.reason = "LSE covariance not positive definite";
    return e;
  }
  e.info_vec = e.info * e.delta;
  return e;
}

void SequentialEkf::Reset(const Mat6& P0r, double sigma_b2, const Vec6& plant) {
  P0r_ = P0r;
  sigma_b2_ = sigma_b2;
  plant_ = plant;
  for (int s : slots_in_state_) index_of_slot_[s] = -1;
  slots_in_state_.clear();
  n_ = 6;
  if (x_.size() < 6) {
    x_.resize(16);
    P_.resize(16, 16);
  }
  x_.head(6).setZero();
  P_.topLeftCorner(6, 6) = P0r;
  count_ = 0;
}

void SequentialEkf::EnsureSlots(std::size_t n) {
  if (index_of_slot_.size() < n) index_of_slot_.resize(n, -1);
}

void SequentialEkf::Add(const PairSample& s) {
  ++count_;
  int k = -1;
  if (s.slot >= 0) {
    k = index_of_slot_[s.slot];
    if (k < 0) {  // a new aircraft in this block: augment the state with its delay
      k = n_++;
      if (x_.size() < n_) {
        const int cap = 2 * n_;
        Eigen::VectorXd x2(cap);
        x2.head(n_ - 1) = x_.head(n_ - 1);
        Eigen::MatrixXd P2(cap, cap);
        P2.topLeftCorner(n_ - 1, n_ - 1) = P_.topLeftCorner(n_ - 1, n_ - 1);
        x_.swap(x2);
        P_.swap(P2);
      }
      x_[k] = 0.0;
      P_.row(k).head(n_).setZero();
      P_.col(k).head(n_).setZero();
      P_(k, k) = sigma_b2_;
      index_of_slot_[s.slot] = k;
      slots_in_state_.push_back(s.slot);
    }
  }
  const int n = n_;
  auto P = P_.topLeftCorner(n, n);
  auto x = x_.head(n);
  // (0) plant noise, eq. (35): r_k = r_{k−1} + ν_k.
  P.topLeftCorner(6, 6).diagonal() += plant_;
  // (1) P Hᵀ with H = [H_r, h e_k] (sparse).
  Eigen::Matrix<double, Eigen::Dynamic, 2> PHt = P.leftCols(6) * s.H.transpose();
  if (k >= 0) PHt.noalias() += P.col(k) * s.h.transpose();
  // (2) innovation covariance H P Hᵀ + R.
  Mat2 Sinn = s.H * PHt.topRows(6) + s.R;
  if (k >= 0) Sinn.noalias() += s.h * PHt.row(k);
  Sinn = 0.5 * (Sinn + Sinn.transpose()).eval();
  // (3) gain, eq. (37).
  const Eigen::Matrix<double, Eigen::Dynamic, 2> G = PHt * Sinn.inverse();
  // (4) state, eq. (39) as corrected in docs/design.md: r̂_k = r̂_{k−1} + G (x_k − H r̂_{k−1}).
  Vec2 pred = s.H * x.head(6);
  if (k >= 0) pred += s.h * x[k];
  x.noalias() += G * (s.z - pred);
  // (5) covariance, eq. (38): P = (I − G H) P = P − G (P Hᵀ)ᵀ.
  P.noalias() -= G * PHt.transpose();
}

BlockEstimate SequentialEkf::Result(const EstimationOptions& o) {
  BlockEstimate e;
  e.use_arrow = true;
  e.pairs = count_;
  arrow_.Clear();
  if (count_ == 0) {
    e.reason = "no data";
    return e;
  }
  const int n = n_;
  // Posterior information of the whole state [δr; δb…].
  Eigen::MatrixXd Pn = P_.topLeftCorner(n, n);
  Pn = 0.5 * (Pn + Pn.transpose()).eval();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(Pn);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) {
    e.reason = "EKF covariance not positive definite";
    return e;
  }
  Eigen::MatrixXd Y = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::VectorXd eta = Y * x_.head(n);  // prior mean is 0
  // Data information = posterior − prior (the prior is block-diagonal).
  Mat6 P0inv;
  InvertSpd(P0r_, &P0inv);
  Y.topLeftCorner(6, 6) -= P0inv;
  for (int k = 6; k < n; ++k) Y(k, k) -= 1.0 / sigma_b2_;
  // Into the arrow layout (delay–delay cross terms are zero without plant noise).
  arrow_.EnsureSlots(index_of_slot_.size());
  arrow_.Lrr = Y.topLeftCorner(6, 6);
  Symmetrise(arrow_.Lrr);
  arrow_.er = eta.head(6);
  for (int s : slots_in_state_) {
    const int k = index_of_slot_[s];
    SlotInfo& si = arrow_.slots[s];
    si.lrb = Y.block(0, k, 6, 1);
    si.lbb = Y(k, k);
    si.eb = eta[k];
    arrow_.is_touched[s] = 1;
    arrow_.touched.push_back(s);
  }
  // Block estimate of δr and its covariance (prior included, as eqs 37–39 give it).
  e.cov = P_.topLeftCorner(6, 6);
  Symmetrise(e.cov);
  e.delta = x_.head(6);
  // Observability on the block's marginal data information of δr.
  Mat6 S = arrow_.Lrr;
  for (int s : arrow_.touched) {
    const SlotInfo& si = arrow_.slots[s];
    const double d = si.lbb + 1.0 / sigma_b2_;
    S.noalias() -= (si.lrb / d) * si.lrb.transpose();
  }
  Symmetrise(S);
  CheckObservability(S, count_, o, &e);
  return e;
}

}  // namespace ssrbias
