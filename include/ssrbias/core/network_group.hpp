// An aircraft's open plot group in the network filter bank
// (network_filter_bank.hpp): its plots, each extrapolated to the first
// plot's time, and their fusion (plot_group.hpp). The rule of who may join
// — at most one plot per radar, on the group's delay slot, within the
// pairing gap of the first plot (radar_pairs.hpp) — and the bookkeeping of
// joining and starting; the gate and the estimate-dependent linearisation
// stay with the bank, which owns the filter they read.
#pragma once

#include "ssrbias/core/measurement_model.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "ssrbias/core/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ssrbias {

/// L with its noise inflated by 1/w (w: the robust loss's weight, ≤ 1).
inline Linearised WeightedNoise(Linearised L, double w) {
  if (w < 1.0) L.Rn /= w;
  return L;
}

/// A plot of a group, with its extrapolation to the group's first time.
struct GroupMember {
  StoredPlot plot;
  Vec2 shift = Vec2::Zero();  ///< v·(t₀ − t)
  double q = 0.0;             ///< extrapolation variance to t₀ (per axis)
  double w = 1.0;             ///< robust-loss weight of its innovation (noise × 1/w)
  Vec2 v = Vec2::Zero();      ///< time_bias: the velocity it is extrapolated with (member 0: the first join's)
};

/// A plot group's information as flushed during the network's first block
/// (cold start, network_cold_start.hpp): its members, and how many entries
/// (members and reference) were counted before.
struct BootGroup {
  int slot = -1;
  int counted = 0;
  std::vector<GroupMember> members;
  int ref_at = -1;
  Vec2 ref_y = Vec2::Zero();
  double ref_var = 0.0;
};

/// The aircraft's open plot group: its plots and, once the ADS-B stage gives
/// one, its ADS-B position at the first plot's time (a reference member,
/// plot_group.hpp), at position ref_at of `fused`.
struct NetworkGroup {
  static constexpr int kNoReference = -1;       ///< not tried yet
  static constexpr int kReferenceRefused = -2;  ///< tried: gated out, or the address not usable

  int n = 0;        ///< plots
  int counted = 0;  ///< members (plots and reference) whose information is already in a block
  int slot = -1;    ///< delay slot of the group's information
  int ref_at = kNoReference;
  Vec2 ref_y = Vec2::Zero();  ///< the reference position and its per-axis variance
  double ref_var = 0.0;
  std::array<GroupMember, kMaxGroupRadars> m{};
  PlotGroup fused;          ///< the members, linearised at epoch
  std::uint64_t epoch = 0;  ///< linearisation epoch of `fused`

  [[nodiscard]] int size() const { return n + (ref_at >= 0 ? 1 : 0); }
  /// A plot of radar r at time t on delay slot `slot` may join: the group is
  /// open and not full, has no plot of r, is on that slot, and its first plot
  /// is within the pair's gap (PairMaxGapS).
  [[nodiscard]] bool CanJoin(RadarIndex r, int slot, double t, const PipelineContext& ctx) const;
  /// A new group of one plot, linearised as L, with radar r's gate terms
  /// (P, d) at linearisation epoch `epoch`.
  void Start(const StoredPlot& plot, int slot, const Linearised& L, const Mat3& P, const Vec3& d,
             std::uint64_t epoch);
  /// time_bias: member 0 takes the first joining plot's velocity (its
  /// extrapolation from the corrected time, TimeBiasShift). True when it did.
  bool TakeFirstVelocity(const Vec2& v);
  /// time_bias, an ADS-B reference joining: member 0's time column and the
  /// reference's shift take the reference's own velocity v (ADS-B: not
  /// estimated from member 0's plot, whose noise the column would otherwise
  /// correlate with), in place of the first join's. A later join keeps it.
  void TakeReferenceVelocity(const Vec2& v);
  /// The member joins, weighted (Lw, member.w) and shifted by
  /// member.shift + tshift (tshift: the time-bias shift, zero without).
  void Join(const GroupMember& member, const Linearised& Lw, const Vec2& tshift, const Mat3& P, const Vec3& d,
            bool time_bias);
  /// What the cold start keeps of the group when it flushes.
  [[nodiscard]] BootGroup Record() const;
};

}  // namespace ssrbias
