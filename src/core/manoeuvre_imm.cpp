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
void ManoeuvreImm::Transition(int mode, double dt, Mat6d* F, Mat6d* Q) {
  const Mat2 I = Mat2::Identity();
  const double d = std::abs(dt);
  F->setIdentity();
  Q->setZero();
  F->block<2, 2>(0, 2) = dt * I;
  F->block<2, 2>(0, 4) = 0.5 * dt * dt * I;
  F->block<2, 2>(2, 4) = dt * I;
  const double q = kSigmaJerk[mode] * kSigmaJerk[mode];
  const double d2 = d * d, d3 = d2 * d, d4 = d3 * d, d5 = d4 * d;
  Q->block<2, 2>(0, 0) = q * d5 / 20 * I;
  Q->block<2, 2>(0, 2) = q * d4 / 8 * I;
  Q->block<2, 2>(0, 4) = q * d3 / 6 * I;
  Q->block<2, 2>(2, 2) = q * d3 / 3 * I;
  Q->block<2, 2>(2, 4) = q * d2 / 2 * I;
  Q->block<2, 2>(4, 4) = q * d * I;
  Q->block<2, 2>(2, 0) = Q->block<2, 2>(0, 2);
  Q->block<2, 2>(4, 0) = Q->block<2, 2>(0, 4);
  Q->block<2, 2>(4, 2) = Q->block<2, 2>(2, 4);
}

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
  for (int j = 0; j < kModes; ++j) {
    x0[j].setZero();
    for (int i = 0; i < kModes; ++i) x0[j] += w[j][i] * x_[i];
    P0[j].setZero();
    for (int i = 0; i < kModes; ++i) {
      const Vec6d d = x_[i] - x0[j];
      P0[j] += w[j][i] * (P_[i] + d * d.transpose());
    }
  }
  // (2) mode-matched filters, likelihoods Λ_j = N(ν_j; 0, S_j).
  std::array<double, kModes> lik{};
  double nis_mix = 0.0;
  for (int j = 0; j < kModes; ++j) {
    Mat6d F, Q;
    Transition(j, dt, &F, &Q);
    Vec6d x = F * x0[j];
    Mat6d P = F * P0[j] * F.transpose() + Q;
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
    Mat6d F, Q;
    Transition(j, t_mid - t_, &F, &Q);
    vj[j] = (F * x_[j]).segment<2>(2);
    Pj[j] = (F * P_[j] * F.transpose() + Q).block<2, 2>(2, 2);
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
    Mat6d F, Q;
    Transition(j, t - t_, &F, &Q);
    pj[j] = (F * x_[j]).head<2>();
    Pj[j] = (F * P_[j] * F.transpose() + Q).block<2, 2>(0, 0);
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
