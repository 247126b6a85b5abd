// A stage's state as a flat sequence of numbers, for the checkpoint
// (PipelineCheckpoint::Section): each stage writes what it carries between
// blocks with StateOut and reads it back, in the same order, with StateIn.
// Doubles are kept exactly (the text form prints 17 significant digits);
// integers are doubles with an exact integer value (|v| < 2^53), 64-bit
// masks two 32-bit halves. StateIn never reads past the end: a short or
// malformed section sets ok() false and yields zeros, and the loader refuses
// it (a checkpoint is resumed whole or not at all).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace ssrbias {

class StateOut {
 public:
  explicit StateOut(std::vector<double>* v) : v_(v) {}
  void Put(double x) { v_->push_back(x); }
  void PutInt(std::int64_t x) { v_->push_back(static_cast<double>(x)); }
  void PutMask(std::uint64_t m) {
    PutInt(static_cast<std::int64_t>(m >> 32));
    PutInt(static_cast<std::int64_t>(m & 0xffffffffull));
  }
  template <class Derived>
  void PutMatrix(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) v_->push_back(m(i, j));
  }

 private:
  std::vector<double>* v_;
};

class StateIn {
 public:
  explicit StateIn(const std::vector<double>& v) : v_(v) {}
  double Get() {
    if (pos_ >= v_.size()) {
      ok_ = false;
      return 0.0;
    }
    return v_[pos_++];
  }
  /// An integer in [lo, hi]; anything else fails the stream.
  std::int64_t GetInt(std::int64_t lo, std::int64_t hi) {
    const double x = Get();
    if (!(x >= static_cast<double>(lo) && x <= static_cast<double>(hi)) || x != std::floor(x)) {
      ok_ = false;
      return lo < 0 && hi > 0 ? 0 : lo;
    }
    return static_cast<std::int64_t>(x);
  }
  bool GetBool() { return GetInt(0, 1) != 0; }
  std::uint64_t GetMask() {
    const auto hi = static_cast<std::uint64_t>(GetInt(0, 0xffffffffll));
    const auto lo = static_cast<std::uint64_t>(GetInt(0, 0xffffffffll));
    return (hi << 32) | lo;
  }
  /// Fills a matrix of the size it already has (column-major, as PutMatrix).
  template <class Derived>
  void GetMatrix(Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = Get();
  }
  /// A finite matrix (bias vectors, information, covariances).
  template <class Derived>
  void GetFinite(Eigen::MatrixBase<Derived>& m) {
    GetMatrix(m);
    if (!m.allFinite()) ok_ = false;
  }
  void Fail() { ok_ = false; }
  [[nodiscard]] bool ok() const { return ok_; }
  /// Everything read, nothing left over.
  [[nodiscard]] bool done() const { return ok_ && pos_ == v_.size(); }

 private:
  const std::vector<double>& v_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace ssrbias

namespace ssrbias {

/// A kept plot (StoredPlot, pipeline_context.hpp) as six numbers.
template <class Plot>
void PutPlot(StateOut* out, const Plot& p) {
  out->PutInt(p.radar);
  out->Put(p.t);
  out->Put(p.range_m);
  out->Put(p.azimuth_rad);
  out->Put(p.height_m);  // NaN: no height known
  out->PutMask(p.used);
}
template <class Plot>
void GetPlot(StateIn* in, int n_radars, Plot* p) {
  p->radar = static_cast<decltype(p->radar)>(in->GetInt(0, n_radars - 1));
  p->t = in->Get();
  p->range_m = in->Get();
  p->azimuth_rad = in->Get();
  p->height_m = in->Get();
  p->used = in->GetMask();
  if (!std::isfinite(p->t) || !std::isfinite(p->range_m) || !std::isfinite(p->azimuth_rad)) in->Fail();
}

}  // namespace ssrbias
