// Paper eqs (27), (31), (34): per-pair information sums; see header.
#include "ssrbias/core/block_accumulator.hpp"

namespace ssrbias {

void ArrowInfo::EnsureSlots(std::size_t n) {
  if (slots.size() < n) {
    slots.resize(n);
    is_touched.resize(n, 0);
  }
}

void ArrowInfo::Clear() {
  Lrr.setZero();
  er.setZero();
  for (int s : touched) {
    slots[s].Clear();
    is_touched[s] = 0;
  }
  touched.clear();
}

void ArrowInfo::Add(const PairSample& s, const Mat2& W) {
  const Eigen::Matrix<double, 6, 2> HtW = s.H.transpose() * W;
  Lrr.noalias() += HtW * s.H;
  er.noalias() += HtW * s.z;
  if (s.slot >= 0) {
    SlotInfo& a = slots[s.slot];
    if (!is_touched[s.slot]) {
      is_touched[s.slot] = 1;
      touched.push_back(s.slot);
    }
    const Vec2 Wh = W * s.h;
    a.lrb.noalias() += s.H.transpose() * Wh;
    a.lbb += s.h.dot(Wh);
    a.eb += Wh.dot(s.z);
  }
}

void BlockAccumulator::EnsureSlots(std::size_t n) {
  info_.EnsureSlots(n);
  if (mode_ == Mode::kUnweighted) meat_.EnsureSlots(n);
}

void BlockAccumulator::Add(const PairSample& s) {
  ++count_;
  sum_half_trace_R_ += 0.5 * s.R.trace();
  if (mode_ == Mode::kWeighted) {
    // W = R⁻¹ of a 2×2 SPD matrix, closed form.
    const double det = s.R(0, 0) * s.R(1, 1) - s.R(0, 1) * s.R(1, 0);
    Mat2 W;
    W << s.R(1, 1), -s.R(0, 1), -s.R(1, 0), s.R(0, 0);
    W /= det;
    info_.Add(s, W);
  } else {
    info_.Add(s, Mat2::Identity());
    // meat: Hᵀ R H etc.; ArrowInfo::Add with W = R gives exactly those sums
    // (its z-terms are unused).
    meat_.Add(s, s.R);
  }
}

void BlockAccumulator::Clear() {
  info_.Clear();
  if (mode_ == Mode::kUnweighted) meat_.Clear();
  count_ = 0;
  sum_half_trace_R_ = 0.0;
}

}  // namespace ssrbias
