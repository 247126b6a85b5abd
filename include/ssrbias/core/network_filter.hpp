// Joint time filter of a whole radar network (scheme 4, coupling "network"):
// the paper's coupled filter (§6, Fig. 5) extended from the six biases of one
// radar pair to the 3N biases of all radars, with one transponder-delay
// nuisance per aircraft (docs/design.md: delays as nuisance parameters) and one per
// fixed transponder.
//
// Reference ("the paper"): A. Soto Jaramillo et al., "On-line Bias Estimation
// of Secondary Radar Networks for ATC", §4–§6.
//
// Why one joint filter. The same plot serves every radar pair that sees its
// aircraft (§6: "the same measure will be used to calculate biases in all
// radars pairs"), so N−1 pair estimates of a radar are correlated and their
// combination is either suboptimal or inconsistent. Here the measurements are
// formed so that no plot is used twice (plot groups, below), and all of them
// enter one information matrix: the per-radar result is the exact marginal.
//
// Plot groups (the rule that replaces "each plot once per radar pair"). The
// plots of one aircraft are cut into consecutive groups holding at most one
// plot per radar, all within the pair gap of the group's first plot, each
// extrapolated to that plot's time with the track velocity (extrapolation
// error modelled). A group's information about its radars' biases and the
// aircraft's delay, with the unknown position eliminated, is computed in
// closed form (plot_group.hpp) — equivalently the sum of the innovations of
// each plot against the fusion of the earlier ones, which are independent by
// the chain rule of a Gaussian likelihood. Different groups share no plot, so
// the information of all groups simply adds: no plot is counted twice,
// however many radars see it. With two radars a group is a measurement pair
// and its information is that of eqs (7)–(8) and (34): the network filter is
// then the paper's pair filter (tested).
//
// Memory: Λ_rr is 3N×3N (O(radar pairs)); each delay slot keeps a sparse
// coupling with at most kMaxSlotRadars radars (O(aircraft)).
//
// Time-stamp bias (estimation.time_bias, docs/design.md "Time-stamp bias"): the
// radar state is then [3N biases; N time biases Δt_r] — the time block
// appended after the 3N (index 3N + r), so that every 3-term index is the
// same as without it and the off path is the unchanged 3N code. A delay
// slot's coupling carries one more number per radar (SparseCoupling::t).
// Information-form filter, as PairFilter:
//   prediction  Λ_rr ← Λ_rr − S + (S⁻¹ + Q·dt)⁻¹      (random-walk drift;
//               the delays keep their conditional on r: exact for Q = 0)
//   update      Λ ← Λ + Λ_k,  x ← x + Λ⁻¹ (η_k − Λ_k (x − x_lin))
#pragma once

#include "ssrbias/core/types.hpp"

#include <Eigen/Core>
#include <array>
#include <vector>

namespace ssrbias {

/// Most radars a delay slot couples with; an aircraft seen by more is given a
/// fresh slot (its old one is marginalised, exactly).
constexpr int kMaxSlotRadars = 16;
/// Most plots (radars) in one plot group (a sample spans the new plot's
/// radar and the members': kMaxGroupRadars + 1).
constexpr int kMaxGroupRadars = 8;
class PlotGroup;
class StateOut;
class StateIn;

/// Sparse 3N-vector: a few radar blocks of three.
struct SparseCoupling {
  int n = 0;
  std::array<RadarIndex, kMaxSlotRadars> radar{};
  std::array<Vec3, kMaxSlotRadars> v{};
  std::array<double, kMaxSlotRadars> t{};  ///< time-bias column (time_bias on; else 0)
  [[nodiscard]] int Find(RadarIndex r) const {
    for (int k = 0; k < n; ++k)
      if (radar[k] == r) return k;
    return -1;
  }
  /// Index of r's block, added (zero) if absent; -1 when full.
  int Insert(RadarIndex r);
  void Clear() { n = 0; }
  /// Σ over blocks of v_kᵀ x_{radar_k} (+ t_k x_{toff + radar_k} when toff > 0).
  [[nodiscard]] double Dot(const Eigen::VectorXd& x, int toff = 0) const;
};

/// One linearised measurement over a few radars (an innovation of a plot
/// group, or a fixed-transponder plot):
///   z ≈ Σ_k H_k δr_{radar_k} + h δb_slot + ε,   Cov(ε) = R.
struct NetSample {
  int m = 0;
  std::array<RadarIndex, kMaxGroupRadars + 1> radar{};
  std::array<Mat23, kMaxGroupRadars + 1> H{};
  Vec2 z = Vec2::Zero();
  Vec2 h = Vec2::Zero();
  Mat2 R = Mat2::Identity();
  int slot = -1;  ///< delay slot (-1: none)
};

/// Block information of the network, arrow layout (the sums of eq. 34 over
/// the 3N biases and the delay slots touched in the block).
class NetworkBlock {
 public:
  struct Slot {
    SparseCoupling lrb;  ///< Σ Hᵀ W h
    double lbb = 0.0;    ///< Σ hᵀ W h
    double eb = 0.0;     ///< Σ hᵀ W z
  };
  /// time_bias: N time-bias columns after the 3N (index 3N + r).
  explicit NetworkBlock(int n_radars = 0, bool time_bias = false);
  void EnsureSlots(std::size_t n);
  void Clear();
  /// Adds one sample with W = R⁻¹. Returns false if it could not be added
  /// (R not positive definite, or its slot's coupling is full).
  bool Add(const NetSample& s);
  /// Adds another block (same size).
  void AddBlock(const NetworkBlock& o);
  /// For PlotGroup::Flush: a slot's sums (marked touched), and the counters.
  Slot& TouchSlot(int slot) {
    Touch(slot);
    return slots[slot];
  }
  void AddCount(RadarIndex r, int n) { count_[r] += n; }
  void AddSamples(int n) {
    samples_ += n;
    complete_ = false;
  }
  /// The block's sums of slot `from` become slot `to`'s (a delay given a
  /// fresh slot mid-block; `to` untouched in this block).
  void MoveSlot(int from, int to);
  /// Moves the linearisation point by d (3N; delays unchanged): η −= Λ d.
  void Shift(const Eigen::VectorXd& d);
  /// Add() fills the upper block triangle of Lrr only (half the per-plot
  /// work); this mirrors it. Needed before Lrr is read (Shift, AddBlock,
  /// SolveNetworkBlock, NetworkFilter::Update).
  void Complete();
  [[nodiscard]] bool complete() const { return complete_; }
  /// Every sum finite (radars' and touched slots'): a linearisation point far
  /// from the data can make a group's noise singular (PlotGroup's W infinite).
  [[nodiscard]] bool AllFinite() const;

  [[nodiscard]] int radars() const { return n_; }
  /// Index of radar 0's time bias (3N), 0 without time biases.
  [[nodiscard]] int time_offset() const { return toff_; }
  [[nodiscard]] int samples() const { return samples_; }
  /// Samples that touched radar r in this block.
  [[nodiscard]] int count(RadarIndex r) const { return count_[r]; }
  /// 3N×3N (+N time rows/columns). Add() and PlotGroup::Flush fill the upper
  /// block triangle of the 3N part and the time rows in full; Complete()
  /// mirrors both.
  Eigen::MatrixXd Lrr;
  Eigen::VectorXd er;   ///< 3N (+N)
  std::vector<Slot> slots;
  std::vector<int> touched;  ///< slots with data, in first-touch order
  std::vector<char> is_touched;

 private:
  void Touch(int slot);
  int n_;
  int toff_ = 0;
  int samples_ = 0;
  std::vector<int> count_;
  bool complete_ = true;
};

/// Block alone (no time filter): δr = S⁻¹ y with the slots' priors and a
/// weak prior on the radars; for the cold-start iterations and diagnostics.
/// Returns false when S is not positive definite. reduced (optional): S
/// without the radar prior (the block's information with delays eliminated).
bool SolveNetworkBlock(const NetworkBlock& b, const std::vector<double>& slot_prior_info,
                       const Eigen::VectorXd& radar_prior_info, Eigen::VectorXd* delta, Eigen::MatrixXd* cov,
                       Eigen::MatrixXd* reduced = nullptr);

class NetworkFilter {
 public:

  /// prior_info: diagonal prior information of each radar's three biases.
  /// time_prior_info > 0: each radar also has a time-stamp bias Δt (state
  /// index 3N + r) with the diagonal prior information time_prior_info
  /// (diffuse), and the network-common Δt (the mean over the radars, which
  /// radar pairs do not observe) the prior information time_common_info:
  /// Λ_tt = time_prior_info·I + time_common_info·11ᵀ/N².
  NetworkFilter(int n_radars, const Vec3& prior_info, double time_prior_info = 0.0, double time_common_info = 0.0);
  /// The prior information of the time biases (N×N; empty without them).
  [[nodiscard]] Eigen::MatrixXd TimePriorInformation() const;

  [[nodiscard]] int radars() const { return n_; }
  /// A delay slot with prior N(prior_mean, 1/prior_info). Returns its index.
  int AddSlot(double prior_info, double prior_mean = 0.0);
  /// Marginalises a slot out (exact) and frees it.
  void RemoveSlot(int slot);
  [[nodiscard]] std::size_t slot_capacity() const { return slots_.size(); }
  [[nodiscard]] bool slot_used(int slot) const { return slots_[slot].used; }
  /// Prior information of each slot (index = slot; 0 for free slots).
  [[nodiscard]] const std::vector<double>& slot_prior_info() const { return slot_prior_; }
  /// Radars a slot is coupled with (its information column is full when
  /// this reaches kMaxSlotRadars).
  [[nodiscard]] int slot_radars(int slot) const { return slots_[slot].lrb.n; }
  [[nodiscard]] bool slot_couples(int slot, RadarIndex r) const { return slots_[slot].lrb.Find(r) >= 0; }

  /// Random-walk process noise: adds q_per_s·dt to every radar's marginal covariance.
  void Predict(const Vec3& q_per_s, double dt);
  /// Adds `add` (≥ 0) to the diagonal of radar r's marginal covariance (a
  /// detected bias jump: the radar's estimate loosens so that the next
  /// blocks move it; as Predict).
  void Inflate(RadarIndex r, const Vec3& add);
  /// Update with a block's information, linearised at radar biases lin (3N)
  /// and at the slots' current delays.
  void Update(const NetworkBlock& block, const Eigen::VectorXd& lin);

  [[nodiscard]] const Eigen::VectorXd& x() const { return x_; }
  /// Marginal covariance of the 3N biases (delays marginalised).
  [[nodiscard]] const Eigen::MatrixXd& P() const { return P_; }
  [[nodiscard]] Vec3 RadarMean(RadarIndex r) const { return x_.segment<3>(3 * r); }
  /// Time-stamp biases (time_prior_info > 0): index 3N + r of x() and P().
  [[nodiscard]] bool time_bias() const { return toff_ > 0; }
  [[nodiscard]] int time_offset() const { return toff_; }
  [[nodiscard]] double TimeMean(RadarIndex r) const { return toff_ > 0 ? x_[toff_ + r] : 0.0; }
  [[nodiscard]] double TimeVariance(RadarIndex r) const { return toff_ > 0 ? P_(toff_ + r, toff_ + r) : 0.0; }
  [[nodiscard]] Mat3 RadarCovariance(RadarIndex r) const { return P_.block<3, 3>(3 * r, 3 * r); }
  /// Marginal covariance of two radars' biases, [r_i; r_j].
  [[nodiscard]] Mat6 PairCovariance(RadarIndex i, RadarIndex j) const;
  [[nodiscard]] double slot_bias(int slot) const { return slots_[slot].b; }
  /// Marginal σ² of a delay, radar-bias uncertainty included.
  [[nodiscard]] double slot_variance(int slot) const;
  [[nodiscard]] bool initialised() const { return updates_ > 0; }
  [[nodiscard]] int updates() const { return updates_; }
  /// Information about the radar biases carried by the data (posterior
  /// information of radar r minus its prior): for the observability guard.
  [[nodiscard]] Mat3 RadarDataInformation(RadarIndex r) const;
  /// Warm restart (checkpoint): the biases x (3N, +N time biases) with
  /// information `info` become the prior of the radar biases (before any data).
  void Resume(const Eigen::VectorXd& x, const Eigen::MatrixXd& info);
  /// Checkpoint (state_stream.hpp): the whole joint state as it stands
  /// between blocks — x, Λ_rr with every cross-radar block, S and P as they
  /// are (no recomputation: a restart continues bit for bit), every delay
  /// slot with its coupling to the radars, the free list in its order.
  void Save(StateOut* out) const;
  /// False (the filter unchanged) when the state does not fit this filter.
  bool Load(StateIn* in);

 private:
  struct Slot {
    bool used = false;
    double b = 0.0;
    SparseCoupling lrb;
    double lbb = 0.0;
  };
  void Refresh();  ///< S and P from the information

  int n_;
  int toff_ = 0;  ///< 3N with time biases, else 0
  Vec3 prior_info_;
  double time_prior_info_ = 0.0;
  double time_common_info_ = 0.0;
  Eigen::VectorXd x_;
  Eigen::MatrixXd Lrr_, S_, P_;
  std::vector<Slot> slots_;
  std::vector<double> slot_prior_;
  std::vector<int> free_;
  std::vector<double> nu_b_;
  int updates_ = 0;
};

/// Inverse of a symmetric positive definite matrix after symmetric diagonal
/// scaling (mixed units: m, –, rad); false if not SPD.
bool InvertSpdScaled(const Eigen::MatrixXd& S, Eigen::MatrixXd* inverse);

}  // namespace ssrbias
