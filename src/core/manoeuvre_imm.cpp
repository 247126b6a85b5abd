// Interacting multiple model of one aircraft's kinematics (manoeuvre_imm.hpp).
// Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation" (2001) §11.6: mixing, mode-matched Kalman filters, mode
// probabilities from the innovation likelihoods, combination.
#include "ssrbias/core/manoeuvre_imm.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace ssrbias {

namespace {
constexpr double kSigmaJerk[3] = {0.1, 0.5, 4.0};  // m/s³, white jerk of the CA modes
constexpr double kSojournS = 20.0;       // mean time in a mode
constexpr double kInitVelSigma = 300.0;  // m/s, before two plots
constexpr double kInitAccSigma = 2.0;    // m/s²
}  // namespace

// Per axis, state [p, v, a], every mode:
//   F = [1 dt dt²/2; 0 1 dt; 0 0 1], Q = q·[dt⁵/20 dt⁴/8 dt³/6; dt⁴/8 dt³/3 dt²/2; dt³/6 dt²/2 dt]
// (Wiener-process acceleration, BLK §6.3), q = the mode's jerk σ²;
// laid out as x = [p(2); v(2); a(2)]. Backwards (dt < 0) the mean runs back,
// the noise is that of |dt| (conservative).
//
// Per plot (issue 12) F is never built and F·P·Fᵀ never multiplied as 6×6
// matrices (432 multiply-adds a mode, three modes, at every update and every
// prediction): each entry is the sum Eigen's products formed for
// `F * P * F.transpose() + Q`, in the order they summed it, with the terms
// that are products with F's exact zeros left out and its ones not
// multiplied — the same rounding, bit for bit (up to the sign of an exact
// zero), at a tenth of the cost. That order is F·P's k = 0…5, and for F·P·Fᵀ
// in that expression k = 0…5 in every column but the second, which Eigen
// sums as (p0 + (p1 + p2)) + (p3 + (p4 + p5)): T(r,1) + (T(r,3)·dt +
// T(r,5)·dt²/2). tests/unit/manoeuvre_imm_test.cpp keeps the generic
// products and checks the two agree bit for bit. A prediction needs only
// its 2×2 block.
namespace {
using Vec6d = ManoeuvreImm::Vec6d;
using Mat6d = ManoeuvreImm::Mat6d;

// The mode's noise entries: Q's six distinct values (each on a 2×2 identity).
struct Noise {
  double pp, pv, pa, vv, va, aa;
};
Noise NoiseOf(int mode, double dt) {
  const double d = std::abs(dt);
  const double q = kSigmaJerk[mode] * kSigmaJerk[mode];
  const double d2 = d * d, d3 = d2 * d, d4 = d3 * d, d5 = d4 * d;
  return {q * d5 / 20, q * d4 / 8, q * d3 / 6, q * d3 / 3, q * d2 / 2, q * d};
}

bool ExactlySymmetric(const Mat6d& P) {
  for (int c = 0; c < 6; ++c)
    for (int r = c + 1; r < 6; ++r)
      if (!(P(r, c) == P(c, r))) return false;
  return true;
}

// T = F·P, row r of the result (the rows F mixes), column c.
inline double FRow(const Mat6d& P, int r, int c, double dt, double h) {
  switch (r) {
    case 0: return (P(0, c) + dt * P(2, c)) + h * P(4, c);
    case 1: return (P(1, c) + dt * P(3, c)) + h * P(5, c);
    case 2: return P(2, c) + dt * P(4, c);
    case 3: return P(3, c) + dt * P(5, c);
    default: return P(r, c);
  }
}

// F·x.
inline Vec6d PredictMean(const Vec6d& x, double dt) {
  const double h = 0.5 * dt * dt;
  Vec6d y;
  y(0) = (x(0) + dt * x(2)) + h * x(4);
  y(1) = (x(1) + dt * x(3)) + h * x(5);
  y(2) = x(2) + dt * x(4);
  y(3) = x(3) + dt * x(5);
  y(4) = x(4);
  y(5) = x(5);
  return y;
}

// F·P·Fᵀ + Q, whole.
inline void PredictCovariance(const Mat6d& P, double dt, const Noise& q, Mat6d* out) {
  const double h = 0.5 * dt * dt;
  Mat6d T;
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) T(r, c) = FRow(P, r, c, dt, h);
  Mat6d& A = *out;
  for (int r = 0; r < 6; ++r) {
    A(r, 0) = (T(r, 0) + T(r, 2) * dt) + T(r, 4) * h;
    A(r, 1) = T(r, 1) + (T(r, 3) * dt + T(r, 5) * h);  // (sic: Eigen's order for this column, see above)
    A(r, 2) = T(r, 2) + T(r, 4) * dt;
    A(r, 3) = T(r, 3) + T(r, 5) * dt;
    A(r, 4) = T(r, 4);
    A(r, 5) = T(r, 5);
  }
  for (int k = 0; k < 2; ++k) {
    A(k, k) += q.pp;
    A(k, 2 + k) += q.pv;
    A(2 + k, k) += q.pv;
    A(k, 4 + k) += q.pa;
    A(4 + k, k) += q.pa;
    A(2 + k, 2 + k) += q.vv;
    A(2 + k, 4 + k) += q.va;
    A(4 + k, 2 + k) += q.va;
    A(4 + k, 4 + k) += q.aa;
  }
}

// The 2×2 block of F·P·Fᵀ + Q at (b, b): b = 0 position, b = 2 velocity.
inline Mat2 PredictBlock(const Mat6d& P, double dt, int b, double q_diag) {
  const double h = 0.5 * dt * dt;
  double T[2][6];
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 6; ++c) T[r][c] = FRow(P, b + r, c, dt, h);
  Mat2 A;
  for (int r = 0; r < 2; ++r) {
    if (b == 0) {
      A(r, 0) = (T[r][0] + T[r][2] * dt) + T[r][4] * h;
      A(r, 1) = T[r][1] + (T[r][3] * dt + T[r][5] * h);
    } else {
      A(r, 0) = T[r][2] + T[r][4] * dt;
      A(r, 1) = T[r][3] + T[r][5] * dt;
    }
  }
  A(0, 0) += q_diag;
  A(1, 1) += q_diag;
  return A;
}
}  // namespace

void ManoeuvreImm::Seed(TimeS t, const Vec2& p, const Vec2& v, const Mat2& var_p, const Mat2& var_v, int n) {
  n_ = n;
  t_ = t;
  for (int m = 0; m < kModes; ++m) {
    x_[m].setZero();
    x_[m].head<2>() = p;
    x_[m].segment<2>(2) = v;
    P_[m].setZero();
    P_[m].block<2, 2>(0, 0) = var_p;
    P_[m].block<2, 2>(2, 2) = var_v;
    P_[m].block<2, 2>(4, 4) = kInitAccSigma * kInitAccSigma * Mat2::Identity();
  }
  mu_ = {0.8, 0.15, 0.05};
  nis_ = 0.0;
}

void ManoeuvreImm::Update(TimeS t, const Vec2& z, const Mat2& R) {
  if (n_ == 0) {
    Seed(t, z, Vec2::Zero(), R, kInitVelSigma * kInitVelSigma * Mat2::Identity(), 1);
    return;
  }
  const double dt = t - t_;
  if (!(dt >= 0.0)) return;  // a late plot: the filter does not run backwards
  // (1) mixing: c_j = Σ_i p_ij μ_i, μ_i|j = p_ij μ_i / c_j.
  const double stay = std::exp(-dt / kSojournS);
  const double move = (1.0 - stay) / (kModes - 1);
  std::array<double, kModes> c{};
  std::array<std::array<double, kModes>, kModes> w{};  // w[j][i] = μ_i|j
  for (int j = 0; j < kModes; ++j) {
    for (int i = 0; i < kModes; ++i) c[j] += (i == j ? stay : move) * mu_[i];
    for (int i = 0; i < kModes; ++i) w[j][i] = c[j] > 0.0 ? (i == j ? stay : move) * mu_[i] / c[j] : 0.0;
  }
  std::array<Vec6d, kModes> x0;
  std::array<Mat6d, kModes> P0;
  const bool symmetric = ExactlySymmetric(P_[0]) && ExactlySymmetric(P_[1]) && ExactlySymmetric(P_[2]);
  for (int j = 0; j < kModes; ++j) {
    x0[j].setZero();
    for (int i = 0; i < kModes; ++i) x0[j] += w[j][i] * x_[i];
    // P0_j = Σ_i μ_i|j (P_i + d dᵀ), entry by entry as the matrix
    // expression sums it. When every P_i is exactly symmetric (each update
    // leaves ½(P + Pᵀ); a seed's R may differ from its transpose in the last
    // bit) the lower triangle, mirrored.
    Mat6d& M = P0[j];
    M.setZero();
    for (int i = 0; i < kModes; ++i) {
      const Vec6d d = x_[i] - x0[j];
      const double wi = w[j][i];
      const Mat6d& Pi = P_[i];
      for (int col = 0; col < 6; ++col)
        for (int r = symmetric ? col : 0; r < 6; ++r) M(r, col) += wi * (Pi(r, col) + d(r) * d(col));
    }
    if (symmetric) {
      for (int col = 0; col < 6; ++col)
        for (int r = col + 1; r < 6; ++r) M(col, r) = M(r, col);
    }
  }
  // (2) mode-matched filters, likelihoods Λ_j = N(ν_j; 0, S_j).
  std::array<double, kModes> lik{};
  double nis_mix = 0.0;
  for (int j = 0; j < kModes; ++j) {
    Vec6d x = PredictMean(x0[j], dt);
    Mat6d P;
    PredictCovariance(P0[j], dt, NoiseOf(j, dt), &P);
    const Vec2 nu = z - x.head<2>();
    const Mat2 S = P.block<2, 2>(0, 0) + R;
    const Mat2 Si = S.inverse();
    const Eigen::Matrix<double, 6, 2> K = P.block<6, 2>(0, 0) * Si;
    x += K * nu;
    P -= K * P.block<2, 6>(0, 0);
    P = 0.5 * (P + P.transpose()).eval();
    x_[j] = x;
    P_[j] = P;
    const double d2 = nu.dot(Si * nu);
    const double det = S.determinant();
    lik[j] = det > 0.0 ? std::exp(-0.5 * std::min(d2, 700.0)) / (2.0 * kPi * std::sqrt(det)) : 0.0;
    nis_mix += c[j] * d2;
  }
  // (3) mode probabilities μ_j ∝ Λ_j c_j (kept away from 0 so that a mode
  // can come back).
  double sum = 0.0;
  for (int j = 0; j < kModes; ++j) sum += lik[j] * c[j];
  if (sum > 0.0 && std::isfinite(sum)) {
    for (int j = 0; j < kModes; ++j) mu_[j] = std::max(lik[j] * c[j] / sum, 1e-6);
    const double s = mu_[0] + mu_[1] + mu_[2];
    for (double& m : mu_) m /= s;
  }
  nis_ = nis_mix;
  t_ = t;
  ++n_;
}

void ManoeuvreImm::Combined(Vec6d* x, Mat6d* P) const {
  x->setZero();
  for (int j = 0; j < kModes; ++j) *x += mu_[j] * x_[j];
  P->setZero();
  for (int j = 0; j < kModes; ++j) {
    const Vec6d d = x_[j] - *x;
    *P += mu_[j] * (P_[j] + d * d.transpose());
  }
}

void ManoeuvreImm::MeanVelocity(TimeS t_mid, Vec2* v, Mat2* cov) const {
  // Each mode predicted to t_mid, then the mixture's mean and covariance.
  std::array<Vec2, kModes> vj;
  std::array<Mat2, kModes> Pj;
  v->setZero();
  for (int j = 0; j < kModes; ++j) {
    const double dt = t_mid - t_;
    vj[j] = PredictMean(x_[j], dt).segment<2>(2);
    Pj[j] = PredictBlock(P_[j], dt, 2, NoiseOf(j, dt).vv);
    *v += mu_[j] * vj[j];
  }
  cov->setZero();
  for (int j = 0; j < kModes; ++j) {
    const Vec2 d = vj[j] - *v;
    *cov += mu_[j] * (Pj[j] + d * d.transpose());
  }
}

void ManoeuvreImm::Predict(TimeS t, Vec2* pos, Mat2* cov) const {
  std::array<Vec2, kModes> pj;
  std::array<Mat2, kModes> Pj;
  pos->setZero();
  for (int j = 0; j < kModes; ++j) {
    const double dt = t - t_;
    pj[j] = PredictMean(x_[j], dt).head<2>();
    Pj[j] = PredictBlock(P_[j], dt, 0, NoiseOf(j, dt).pp);
    *pos += mu_[j] * pj[j];
  }
  cov->setZero();
  for (int j = 0; j < kModes; ++j) {
    const Vec2 d = pj[j] - *pos;
    *cov += mu_[j] * (Pj[j] + d * d.transpose());
  }
}

void ManoeuvreImm::Save(StateOut* out) const {
  out->PutInt(n_);
  out->Put(t_);
  for (int j = 0; j < kModes; ++j) {
    out->Put(mu_[j]);
    out->PutMatrix(x_[j]);
    out->PutMatrix(P_[j]);
  }
  out->Put(nis_);
}

bool ManoeuvreImm::Load(StateIn* in) {
  ManoeuvreImm m;
  m.n_ = static_cast<int>(in->GetInt(0, 1ll << 31));
  m.t_ = in->Get();
  double s = 0.0;
  for (int j = 0; j < kModes; ++j) {
    m.mu_[j] = in->Get();
    in->GetFinite(m.x_[j]);
    in->GetFinite(m.P_[j]);
    if (!(m.mu_[j] >= 0.0 && m.mu_[j] <= 1.0)) in->Fail();
    s += m.mu_[j];
  }
  m.nis_ = in->Get();
  if (!std::isfinite(m.t_) || !(std::abs(s - 1.0) < 1e-6)) in->Fail();
  if (!in->ok()) return false;
  *this = m;
  return true;
}

}  // namespace ssrbias
