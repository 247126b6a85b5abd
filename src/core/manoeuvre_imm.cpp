// Interacting multiple model of one aircraft's kinematics (manoeuvre_imm.hpp).
// Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation" (2001) §11.6: mixing, mode-matched Kalman filters, mode
// probabilities from the innovation likelihoods, combination.
#include "ssrbias/core/manoeuvre_imm.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstring>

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
// Per plot F is never built and F·P·Fᵀ never multiplied as 6×6 matrices
// (432 multiply-adds a mode, three modes, at every update and every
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
//
// F acts alike on the two axes, and the state interleaves them (x, y of each
// of p, v, a), so in Eigen's column-major storage every such sum is formed
// for two adjacent rows at once: the arithmetic below works on row pairs
// (Lanes: two doubles, one SSE2/NEON register), each lane the very
// operations, in the very order, of the scalar sum — the same bits, half the
// instructions. The mixing and the covariance update are done the same way.
namespace {
using Vec6d = ManoeuvreImm::Vec6d;
using Mat6d = ManoeuvreImm::Mat6d;

// Two doubles, lane-wise IEEE arithmetic (GCC/Clang vector extension).
using Lanes = double __attribute__((vector_size(16)));
inline Lanes LoadLanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void StoreLanes(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
inline Lanes Splat(double a) { return Lanes{a, a}; }
// Rows 2k, 2k+1 of column c of a 6×6 (column-major) matrix.
inline const double* At(const Mat6d& M, int k, int c) { return M.data() + 6 * c + 2 * k; }
inline double* At(Mat6d& M, int k, int c) { return M.data() + 6 * c + 2 * k; }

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

// T = F·P: block row k (rows 2k, 2k+1) of column c.
inline Lanes FRows(const Mat6d& P, int k, int c, Lanes dt, Lanes h) {
  switch (k) {
    case 0: return (LoadLanes(At(P, 0, c)) + dt * LoadLanes(At(P, 1, c))) + h * LoadLanes(At(P, 2, c));
    case 1: return LoadLanes(At(P, 1, c)) + dt * LoadLanes(At(P, 2, c));
    default: return LoadLanes(At(P, 2, c));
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
  const Lanes vdt = Splat(dt), vh = Splat(0.5 * dt * dt);
  Lanes T[6][3];  // T[c][k]: rows 2k, 2k+1 of column c of F·P
  for (int c = 0; c < 6; ++c)
    for (int k = 0; k < 3; ++k) T[c][k] = FRows(P, k, c, vdt, vh);
  // Q's entry of block (k, c/2) on lane c % 2 of column c (the other lane
  // gets + 0, exact).
  const double qb[3][3] = {{q.pp, q.pv, q.pa}, {q.pv, q.vv, q.va}, {q.pa, q.va, q.aa}};
  Mat6d& A = *out;
  for (int k = 0; k < 3; ++k) {
    const Lanes q0 = {qb[k][0], 0.0}, q1 = {0.0, qb[k][0]}, q2 = {qb[k][1], 0.0}, q3 = {0.0, qb[k][1]},
                q4 = {qb[k][2], 0.0}, q5 = {0.0, qb[k][2]};
    StoreLanes(At(A, k, 0), ((T[0][k] + T[2][k] * vdt) + T[4][k] * vh) + q0);
    StoreLanes(At(A, k, 1), (T[1][k] + (T[3][k] * vdt + T[5][k] * vh)) + q1);  // (sic: Eigen's order, see above)
    StoreLanes(At(A, k, 2), (T[2][k] + T[4][k] * vdt) + q2);
    StoreLanes(At(A, k, 3), (T[3][k] + T[5][k] * vdt) + q3);
    StoreLanes(At(A, k, 4), T[4][k] + q4);
    StoreLanes(At(A, k, 5), T[5][k] + q5);
  }
}

// The 2×2 block of F·P·Fᵀ + Q at (b, b): b = 0 position, b = 2 velocity.
inline Mat2 PredictBlock(const Mat6d& P, double dt, int b, double q_diag) {
  const Lanes vdt = Splat(dt), vh = Splat(0.5 * dt * dt);
  const int k = b / 2;
  Lanes c0, c1;  // the block's two columns
  if (b == 0) {
    Lanes T[6];
    for (int c = 0; c < 6; ++c) T[c] = FRows(P, k, c, vdt, vh);
    c0 = (T[0] + T[2] * vdt) + T[4] * vh;
    c1 = T[1] + (T[3] * vdt + T[5] * vh);
  } else {
    Lanes T[6];
    for (int c = 2; c < 6; ++c) T[c] = FRows(P, k, c, vdt, vh);
    c0 = T[2] + T[4] * vdt;
    c1 = T[3] + T[5] * vdt;
  }
  Mat2 A;
  A << c0[0] + q_diag, c1[0], c0[1], c1[1] + q_diag;
  return A;
}

// The steps of ManoeuvreImm::Update (BLK §11.6.6), each inlined into it.
constexpr int kModes = ManoeuvreImm::kModes;
template <class T>
using Modes = std::array<T, kModes>;

// (1) Mixing probabilities: c_j = Σ_i p_ij μ_i, w[j][i] = μ_i|j = p_ij μ_i / c_j,
// with p_jj = e^(−dt/τ) (τ the mean sojourn) and the rest shared evenly.
inline void MixingWeights(const Modes<double>& mu, double dt, Modes<double>* c, Modes<Modes<double>>* w) {
  const double stay = std::exp(-dt / kSojournS);
  const double move = (1.0 - stay) / (kModes - 1);
  *c = {};
  *w = {};
  for (int j = 0; j < kModes; ++j) {
    for (int i = 0; i < kModes; ++i) (*c)[j] += (i == j ? stay : move) * mu[i];
    for (int i = 0; i < kModes; ++i) (*w)[j][i] = (*c)[j] > 0.0 ? (i == j ? stay : move) * mu[i] / (*c)[j] : 0.0;
  }
}

// The 2×2 blocks above the diagonal from those below it: M(r, c) = M(c, r).
inline void MirrorUpperBlocks(Mat6d* M) {
#pragma GCC unroll 6
  for (int col = 2; col < 6; ++col)
#pragma GCC unroll 4
    for (int row = 0; row < 2 * (col / 2); ++row) (*M)(row, col) = (*M)(col, row);
}

// x0_j = Σ_i μ_i|j x_i.
inline void MixedMeans(const Modes<Modes<double>>& w, const Modes<Vec6d>& x, Modes<Vec6d>* x0) {
  for (int j = 0; j < kModes; ++j) {
    (*x0)[j].setZero();
    for (int i = 0; i < kModes; ++i) (*x0)[j] += w[j][i] * x[i];
  }
}

// P0_j = Σ_i μ_i|j (P_i + d dᵀ), d = x_i − x0_j, entry by entry as the
// matrix expression sums it (from 0, i = 0, 1, 2), two rows at a time,
// each P_i's rows loaded once for the three j. With every P_i exactly
// symmetric (`symmetric`: as each update leaves it) the upper 2×2 blocks are
// the lower ones' mirror, bit for bit (the same terms in the same order,
// products commuting), and are copied; otherwise (a seed's R may differ from
// its transpose in the last bit, a checkpoint's P is as read) every entry is
// formed.
inline void MixedCovariances(const Modes<Modes<double>>& w, const Modes<Vec6d>& x, const Modes<Vec6d>& x0,
                             const Modes<Mat6d>& P, bool symmetric, Modes<Mat6d>* P0) {
  Modes<Modes<Vec6d>> d;  // d[j][i]
  Lanes wl[kModes][kModes];
  for (int j = 0; j < kModes; ++j)
    for (int i = 0; i < kModes; ++i) {
      d[j][i] = x[i] - x0[j];
      wl[j][i] = Splat(w[j][i]);
    }
#pragma GCC unroll 6
  for (int col = 0; col < 6; ++col) {
#pragma GCC unroll 3
    for (int k = symmetric ? col / 2 : 0; k < 3; ++k) {
      const Lanes Pk[kModes] = {LoadLanes(At(P[0], k, col)), LoadLanes(At(P[1], k, col)),
                                LoadLanes(At(P[2], k, col))};
      for (int j = 0; j < kModes; ++j) {
        Lanes acc = Splat(0.0);
        for (int i = 0; i < kModes; ++i)
          acc = acc + wl[j][i] * (Pk[i] + LoadLanes(d[j][i].data() + 2 * k) * Splat(d[j][i](col)));
        StoreLanes(At((*P0)[j], k, col), acc);
      }
    }
  }
  if (symmetric)
    for (Mat6d& M : *P0) MirrorUpperBlocks(&M);
}

// The updated covariance: P − K·P(0:2, :) as Eigen's lazy product sums it
// (K(:,0)·P(0,c) + K(:,1)·P(1,c)), two rows at a time, in place; then
// ½(P + Pᵀ) into out, row pairs plus the matching pairs of the transpose
// (exactly symmetric: the sum commutes).
inline void UpdatedCovariance(const Eigen::Matrix<double, 6, 2>& K, Mat6d* P, Mat6d* out) {
  Mat6d& U = *P;
  const Lanes K0[3] = {LoadLanes(K.data()), LoadLanes(K.data() + 2), LoadLanes(K.data() + 4)};
  const Lanes K1[3] = {LoadLanes(K.data() + 6), LoadLanes(K.data() + 8), LoadLanes(K.data() + 10)};
  for (int col = 0; col < 6; ++col) {
    const Lanes b0 = Splat(U(0, col)), b1 = Splat(U(1, col));  // read before rows 0, 1 of this column change
    for (int k = 0; k < 3; ++k) StoreLanes(At(U, k, col), LoadLanes(At(U, k, col)) - (K0[k] * b0 + K1[k] * b1));
  }
  // ½(U(r, c) + U(c, r)) is ½(U(c, r) + U(r, c)) bit for bit: the blocks on
  // and below the diagonal, then their mirror.
  const Lanes half = Splat(0.5);
#pragma GCC unroll 6
  for (int col = 0; col < 6; ++col)
#pragma GCC unroll 3
    for (int k = col / 2; k < 3; ++k)
      StoreLanes(At(*out, k, col), half * (LoadLanes(At(U, k, col)) + Lanes{U(col, 2 * k), U(col, 2 * k + 1)}));
  MirrorUpperBlocks(out);
}

// (2) Mode j's Kalman filter from its mixed state (x0, P0) to (x, P), its
// likelihood Λ_j = N(ν_j; 0, S_j); returns the innovation's χ² ν_jᵀ S_j⁻¹ ν_j.
inline double ModeMatchedUpdate(int j, const Vec6d& x0, const Mat6d& P0, double dt, const Vec2& z, const Mat2& R,
                                Vec6d* x_out, Mat6d* P_out, double* lik) {
  Vec6d x = PredictMean(x0, dt);
  Mat6d P;
  PredictCovariance(P0, dt, NoiseOf(j, dt), &P);
  const Vec2 nu = z - x.head<2>();
  const Mat2 S = P.block<2, 2>(0, 0) + R;
  const Mat2 Si = S.inverse();
  const Eigen::Matrix<double, 6, 2> K = P.block<6, 2>(0, 0) * Si;
  x += K * nu;
  UpdatedCovariance(K, &P, P_out);
  *x_out = x;
  const double d2 = nu.dot(Si * nu);
  const double det = S.determinant();
  *lik = det > 0.0 ? std::exp(-0.5 * std::min(d2, 700.0)) / (2.0 * kPi * std::sqrt(det)) : 0.0;
  return d2;
}

// (3) Mode probabilities μ_j ∝ Λ_j c_j (kept away from 0 so that a mode can
// come back); unchanged when no mode explains the plot at all.
inline void UpdateModeProbabilities(const Modes<double>& lik, const Modes<double>& c, Modes<double>* mu) {
  double sum = 0.0;
  for (int j = 0; j < kModes; ++j) sum += lik[j] * c[j];
  if (sum > 0.0 && std::isfinite(sum)) {
    for (int j = 0; j < kModes; ++j) (*mu)[j] = std::max(lik[j] * c[j] / sum, 1e-6);
    const double s = (*mu)[0] + (*mu)[1] + (*mu)[2];
    for (double& m : *mu) m /= s;
  }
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
  symmetric_ = false;
}

void ManoeuvreImm::Update(TimeS t, const Vec2& z, const Mat2& R) {
  if (n_ == 0) {
    Seed(t, z, Vec2::Zero(), R, kInitVelSigma * kInitVelSigma * Mat2::Identity(), 1);
    return;
  }
  const double dt = t - t_;
  if (!(dt >= 0.0)) return;  // a late plot: the filter does not run backwards
  // (1) mixing.
  Modes<double> c;
  Modes<Modes<double>> w;
  MixingWeights(mu_, dt, &c, &w);
  Modes<Vec6d> x0;
  MixedMeans(w, x_, &x0);
  Modes<Mat6d> P0;
  MixedCovariances(w, x_, x0, P_, symmetric_, &P0);
  // (2) mode-matched filters, likelihoods Λ_j = N(ν_j; 0, S_j).
  Modes<double> lik{};
  double nis_mix = 0.0;
  for (int j = 0; j < kModes; ++j) {
    const double d2 = ModeMatchedUpdate(j, x0[j], P0[j], dt, z, R, &x_[j], &P_[j], &lik[j]);
    nis_mix += c[j] * d2;
  }
  // (3) mode probabilities.
  UpdateModeProbabilities(lik, c, &mu_);
  nis_ = nis_mix;
  t_ = t;
  ++n_;
  symmetric_ = true;  // UpdatedCovariance's ½(P + Pᵀ)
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
