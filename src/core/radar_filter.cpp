// Schemes 1–3 time filter (paper §6); see header.
#include "ssrbias/core/radar_filter.hpp"

#include "ssrbias/core/arrow_solver.hpp"
#include "ssrbias/core/state_stream.hpp"

#include <Eigen/Dense>

namespace ssrbias {

namespace {
// 3×3 SPD inverse after diagonal scaling (m, –, rad differ by 10 orders).
bool InvertScaled3(const Mat3& S, Mat3* inv) {
  Vec3 d = S.diagonal();
  if (!((d.array() > 0.0).all()) || !d.allFinite()) return false;
  d = d.cwiseSqrt().cwiseInverse();
  const Mat3 N = d.asDiagonal() * S * d.asDiagonal();
  Mat3 Ni;
  if (!InvertSpd3(N, &Ni)) return false;
  *inv = d.asDiagonal() * Ni * d.asDiagonal();
  Symmetrise(*inv);
  return true;
}
}  // namespace

RadarFilter::RadarFilter(const Vec3& prior_info) : Y_(prior_info.asDiagonal()) {
  P_ = prior_info.cwiseInverse().asDiagonal();
}

void RadarFilter::Predict(const Vec3& q_per_s, double dt) {
  if (!(dt > 0.0) || q_per_s.isZero(0.0)) return;
  Mat3 P = P_;
  P.diagonal() += q_per_s * dt;
  Mat3 Y;
  if (!InvertScaled3(P, &Y)) return;
  P_ = P;
  Y_ = Y;
}

bool RadarFilter::Update(const Vec3& m, const Mat3& C) {
  Mat3 Ci;
  if (!InvertScaled3(C, &Ci)) return false;
  const Mat3 Y = Y_ + Ci;
  Mat3 P;
  if (!InvertScaled3(Y, &P)) return false;
  x_ = P * (Y_ * x_ + Ci * m);
  Y_ = Y;
  Symmetrise(Y_);
  P_ = P;
  ++updates_;
  return true;
}

void RadarFilter::Resume(const Vec3& x, const Mat3& P) {
  Mat3 Y;
  if (!InvertSpd3(P, &Y)) return;
  x_ = x;
  Y_ = Y;
  P_ = P;
  updates_ = std::max(updates_, 1);
}

void RadarFilter::Save(StateOut* out) const {
  out->PutInt(updates_);
  out->PutMatrix(x_);
  out->PutMatrix(Y_);
  out->PutMatrix(P_);
}

bool RadarFilter::Load(StateIn* in) {
  const int updates = static_cast<int>(in->GetInt(0, 1ll << 31));
  Vec3 x;
  Mat3 Y, P;
  in->GetFinite(x);
  in->GetFinite(Y);
  in->GetFinite(P);
  if (!in->ok()) return false;
  updates_ = updates;
  x_ = x;
  Y_ = Y;
  P_ = P;
  return true;
}

}  // namespace ssrbias
