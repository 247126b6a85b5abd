// A stage's state as a flat sequence of numbers, for the checkpoint
// (PipelineCheckpoint::Section): each stage writes what it carries between
// blocks with StateOut and reads it back, in the same order, with StateIn.
// Doubles are kept exactly (the text form prints 17 significant digits);
// integers are doubles with an exact integer value (|v| < 2^53), 64-bit
// masks two 32-bit halves, a radar set (radar_set.hpp) two halves per 64
// radars of the network, at least two (so a network of at most 64 radars
// has the layout of checkpoint version 3). StateIn never reads past the end: a short or
// malformed section sets ok() false and yields zeros, and the loader refuses
// it (a checkpoint is resumed whole or not at all).
#pragma once

#include "ssrbias/core/radar_set.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ssrbias {

class StateOut {
 public:
  /// `radars`: the network's size, which sets the width of a radar set.
  explicit StateOut(std::vector<double>* v, int radars = 64) : v_(v), words_(RadarSetWords(radars)) {}
  void Put(double x) { v_->push_back(x); }
  void PutInt(std::int64_t x) { v_->push_back(static_cast<double>(x)); }
  void PutMask(std::uint64_t m) {
    PutInt(static_cast<std::int64_t>(m >> 32));
    PutInt(static_cast<std::int64_t>(m & 0xffffffffull));
  }
  /// Highest word first, each as PutMask.
  void PutRadarSet(const RadarSet& s) {
    for (int k = words_ - 1; k >= 0; --k) PutMask(s.word(k));
  }
  template <class Derived>
  void PutMatrix(const Eigen::MatrixBase<Derived>& m) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) v_->push_back(m(i, j));
  }
  /// 64-bit words of a radar set in a network of `radars`.
  static int RadarSetWords(int radars) { return radars <= 64 ? 1 : (std::min(radars, kMaxRadars) + 63) / 64; }

 private:
  std::vector<double>* v_;
  int words_;
};

class StateIn {
 public:
  explicit StateIn(const std::vector<double>& v, int radars = 64)
      : v_(v), radars_(radars), words_(StateOut::RadarSetWords(radars)) {}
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
  /// As PutRadarSet wrote it; a radar beyond the network fails the stream.
  RadarSet GetRadarSet() {
    RadarSet s;
    for (int k = words_ - 1; k >= 0; --k) s.set_word(k, GetMask());
    for (int k = 0; k < words_; ++k) {
      const int in_word = std::clamp(radars_ - 64 * k, 0, 64);  // radars of the network in word k
      const std::uint64_t valid = in_word == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << in_word) - 1;
      if ((s.word(k) & ~valid) != 0) ok_ = false;
    }
    return s;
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
  int radars_;
  int words_;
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
  out->PutRadarSet(p.used);
}
template <class Plot>
void GetPlot(StateIn* in, int n_radars, Plot* p) {
  p->radar = static_cast<decltype(p->radar)>(in->GetInt(0, n_radars - 1));
  p->t = in->Get();
  p->range_m = in->Get();
  p->azimuth_rad = in->Get();
  p->height_m = in->Get();
  p->used = in->GetRadarSet();
  if (!std::isfinite(p->t) || !std::isfinite(p->range_m) || !std::isfinite(p->azimuth_rad)) in->Fail();
}

}  // namespace ssrbias
