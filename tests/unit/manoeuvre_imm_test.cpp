// The IMM's structured arithmetic (manoeuvre_imm.cpp) against the generic
// Eigen products it replaced: the old implementation is kept here
// verbatim as the reference, and the two must agree bit for bit — state,
// mode probabilities, NIS, Predict and MeanVelocity — over long random
// sequences of plots (irregular intervals, manoeuvres, full 2×2 noise,
// predictions backwards and forwards), and from seeds whose covariances are
// or are not exactly symmetric. The implementation forms its sums two rows at
// a time (two-lane vectors), each lane the scalar sum in the same order. The structure only leaves out the
// terms of F·P·Fᵀ that are products with F's exact zeros and ones, so each
// remaining sum has Eigen's order (k = 0…5 of the lazy product).
#include "ssrbias/core/manoeuvre_imm.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace ssrbias {
namespace {

// ---- the reference: the implementation before its structured-product optimisation ----
class ReferenceImm {
 public:
  static constexpr int kModes = 3;
  using Vec6d = Eigen::Matrix<double, 6, 1>;
  using Mat6d = Eigen::Matrix<double, 6, 6>;

  static void Transition(int mode, double dt, Mat6d* F, Mat6d* Q) {
    constexpr double kSigmaJerk[3] = {0.1, 0.5, 4.0};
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

  void Seed(TimeS t, const Vec2& p, const Vec2& v, const Mat2& var_p, const Mat2& var_v, int n) {
    n_ = n;
    t_ = t;
    for (int m = 0; m < kModes; ++m) {
      x_[m].setZero();
      x_[m].head<2>() = p;
      x_[m].segment<2>(2) = v;
      P_[m].setZero();
      P_[m].block<2, 2>(0, 0) = var_p;
      P_[m].block<2, 2>(2, 2) = var_v;
      P_[m].block<2, 2>(4, 4) = 2.0 * 2.0 * Mat2::Identity();
    }
    mu_ = {0.8, 0.15, 0.05};
    nis_ = 0.0;
  }

  void Update(TimeS t, const Vec2& z, const Mat2& R) {
    if (n_ == 0) {
      Seed(t, z, Vec2::Zero(), R, 300.0 * 300.0 * Mat2::Identity(), 1);
      return;
    }
    const double dt = t - t_;
    if (!(dt >= 0.0)) return;
    const double stay = std::exp(-dt / 20.0);
    const double move = (1.0 - stay) / (kModes - 1);
    std::array<double, kModes> c{};
    std::array<std::array<double, kModes>, kModes> w{};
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

  void MeanVelocity(TimeS t_mid, Vec2* v, Mat2* cov) const {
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

  void Predict(TimeS t, Vec2* pos, Mat2* cov) const {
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

  void Save(StateOut* out) const {
    out->PutInt(n_);
    out->Put(t_);
    for (int j = 0; j < kModes; ++j) {
      out->Put(mu_[j]);
      out->PutMatrix(x_[j]);
      out->PutMatrix(P_[j]);
    }
    out->Put(nis_);
  }

 private:
  int n_ = 0;
  TimeS t_ = 0.0;
  std::array<Vec6d, kModes> x_{};
  std::array<Mat6d, kModes> P_{};
  std::array<double, kModes> mu_{0.8, 0.15, 0.05};
  double nis_ = 0.0;
};

// Bit for bit (−0 and +0 are one value here: the structure may turn the sign
// of an exact zero, never a non-zero number).
bool SameBits(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

template <class M>
void ExpectSame(const M& a, const M& b, const char* what, int step) {
  for (Eigen::Index k = 0; k < a.size(); ++k)
    ASSERT_TRUE(SameBits(a.data()[k], b.data()[k]))
        << what << " element " << k << " at step " << step << ": " << a.data()[k] << " vs " << b.data()[k]
        << " (difference " << a.data()[k] - b.data()[k] << ")";
}

// The two filters' whole state (as checkpointed) bit for bit.
void ExpectSameState(const ManoeuvreImm& fast, const ReferenceImm& ref, int step) {
  std::vector<double> a, b;
  StateOut oa(&a), ob(&b);
  fast.Save(&oa);
  ref.Save(&ob);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_TRUE(SameBits(a[i], b[i])) << "state value " << i << " at step " << step << ": " << a[i] << " vs " << b[i];
}

// Predict and MeanVelocity at t, bit for bit.
void ExpectSamePredictions(const ManoeuvreImm& fast, const ReferenceImm& ref, double t, int step) {
  Vec2 pf, pr, vf, vr;
  Mat2 cf, cr, wf, wr;
  fast.Predict(t, &pf, &cf);
  ref.Predict(t, &pr, &cr);
  ExpectSame(pf, pr, "Predict position", step);
  ExpectSame(cf, cr, "Predict covariance", step);
  fast.MeanVelocity(t, &vf, &wf);
  ref.MeanVelocity(t, &vr, &wr);
  ExpectSame(vf, vr, "MeanVelocity", step);
  ExpectSame(wf, wr, "MeanVelocity covariance", step);
}

// One aircraft seen by radars at (0,0) and (120 km, −40 km): straight legs,
// turns at 1.5–3°/s and accelerations, irregular plot times (two radars'
// scans interleaved, some missing), full 2×2 noise along and across the line
// of sight; after each plot Predict and MeanVelocity at times behind and ahead.
void RunSequence(std::uint64_t seed, int plots) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  ManoeuvreImm fast;
  ReferenceImm ref;
  Vec2 p(60000.0 * u01(rng) - 30000.0, 200000.0 * u01(rng) - 100000.0);
  double heading = 2.0 * kPi * u01(rng), speed = 120.0 + 150.0 * u01(rng), turn = 0.0, accel = 0.0;
  double t = 1000.0 * u01(rng);
  const Vec2 radars[2] = {Vec2(0.0, 0.0), Vec2(120000.0, -40000.0)};
  for (int k = 0; k < plots; ++k) {
    const double dt = u01(rng) < 0.05 ? 0.0 : (u01(rng) < 0.1 ? 8.0 + 10.0 * u01(rng) : 0.2 + 4.5 * u01(rng));
    if (u01(rng) < 0.02) turn = (u01(rng) < 0.4 ? 0.0 : (u01(rng) < 0.5 ? 1.0 : -1.0) * (1.5 + 1.5 * u01(rng))) * kDegToRad;
    if (u01(rng) < 0.02) accel = u01(rng) < 0.6 ? 0.0 : 3.0 * n01(rng);
    heading += turn * dt;
    speed = std::clamp(speed + accel * dt, 60.0, 300.0);
    p += dt * speed * Vec2(std::sin(heading), std::cos(heading));
    t += dt;
    const Vec2& site = radars[k % 2];
    const Vec2 los = p - site;
    const double range = los.norm();
    const Vec2 u = los / range, w(u.y(), -u.x());
    const double sr = 30.0 + 40.0 * u01(rng), sa = range * (0.05 + 0.1 * u01(rng)) * kDegToRad;
    const Mat2 R = sr * sr * u * u.transpose() + sa * sa * w * w.transpose();
    const Vec2 z = p + sr * n01(rng) * u + sa * n01(rng) * w + (u01(rng) < 0.01 ? Vec2(3000.0, -2000.0) : Vec2::Zero());
    // Now and then a plot older than the last update (ignored by both).
    const double tz = u01(rng) < 0.03 ? t - 2.0 : t;
    fast.Update(tz, z, R);
    ref.Update(tz, z, R);
    ExpectSameState(fast, ref, k);
    for (const double ahead : {-7.5, -0.3, 0.0, 0.4, 2.2, 6.0, 31.0}) ExpectSamePredictions(fast, ref, t + ahead, k);
    if (::testing::Test::HasFatalFailure()) return;  // the first difference says it
  }
}

TEST(ManoeuvreImm, StructuredArithmeticIsBitIdenticalToGenericProducts) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) RunSequence(seed, 1500);
}

// And from a seeded constant-velocity state (an older checkpoint's cv filter).
TEST(ManoeuvreImm, StructuredArithmeticFromSeedIsBitIdentical) {
  ManoeuvreImm fast;
  ReferenceImm ref;
  Mat2 var_p, var_v;
  var_p << 2500.0, 300.0, 300.0, 1600.0;
  var_v << 40.0, -3.0, -3.0, 55.0;
  fast.Seed(100.0, Vec2(1000.0, -2000.0), Vec2(150.0, 80.0), var_p, var_v, 5);
  ref.Seed(100.0, Vec2(1000.0, -2000.0), Vec2(150.0, 80.0), var_p, var_v, 5);
  Mat2 R;
  R << 900.0, 120.0, 120.0, 4000.0;
  for (int k = 1; k <= 50; ++k) {
    const Vec2 z(1000.0 + 150.0 * 4.0 * k + 20.0 * std::sin(k), -2000.0 + 80.0 * 4.0 * k - 30.0 * std::cos(k));
    fast.Update(100.0 + 4.0 * k, z, R);
    ref.Update(100.0 + 4.0 * k, z, R);
    Vec2 pf, pr;
    Mat2 cf, cr;
    fast.Predict(100.0 + 4.0 * k + 1.7, &pf, &cf);
    ref.Predict(100.0 + 4.0 * k + 1.7, &pr, &cr);
    ExpectSame(pf, pr, "Predict position", k);
    ExpectSame(cf, cr, "Predict covariance", k);
  }
}

// A seed whose covariances are not exactly symmetric (a plot noise R formed
// from a rotation may differ from its transpose in the last bit): the mixing
// forms every entry of every mode's P0, as the reference's matrix
// expression does, and the first update leaves P exactly symmetric.
TEST(ManoeuvreImm, StructuredArithmeticFromAsymmetricSeedIsBitIdentical) {
  ManoeuvreImm fast;
  ReferenceImm ref;
  Mat2 var_p, var_v;
  var_p << 2500.0, 300.0, std::nextafter(300.0, 1e9), 1600.0;
  var_v << 40.0, -3.0, std::nextafter(-3.0, -1e9), 55.0;
  fast.Seed(100.0, Vec2(1000.0, -2000.0), Vec2(150.0, 80.0), var_p, var_v, 5);
  ref.Seed(100.0, Vec2(1000.0, -2000.0), Vec2(150.0, 80.0), var_p, var_v, 5);
  Mat2 R;
  R << 900.0, 120.0, std::nextafter(120.0, 1e9), 4000.0;
  for (int k = 1; k <= 30; ++k) {
    const Vec2 z(1000.0 + 150.0 * 3.0 * k + 25.0 * std::cos(k), -2000.0 + 80.0 * 3.0 * k + 15.0 * std::sin(k));
    fast.Update(100.0 + 3.0 * k, z, R);
    ref.Update(100.0 + 3.0 * k, z, R);
    ExpectSameState(fast, ref, k);
    ExpectSamePredictions(fast, ref, 100.0 + 3.0 * k + 2.1, k);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace ssrbias
