// The open plot group of the network filter bank (network_group.hpp).
#include "ssrbias/core/network_group.hpp"

#include "ssrbias/core/radar_pairs.hpp"

#include <cmath>

namespace ssrbias {

bool NetworkGroup::CanJoin(RadarIndex r, int plot_slot, double t, const PipelineContext& ctx) const {
  return n > 0 && size() < kMaxGroupRadars && !fused.Has(r) && slot == plot_slot &&
         std::abs(t - m[0].plot.t) <= PairMaxGapS(ctx.estimation(), ctx.site(m[0].plot.radar), ctx.site(r));
}

void NetworkGroup::Start(const StoredPlot& plot, int plot_slot, const Linearised& L, const Mat3& P, const Vec3& d,
                         std::uint64_t lin_epoch) {
  n = 1;
  counted = 0;
  slot = plot_slot;
  ref_at = kNoReference;
  m[0] = GroupMember{plot, Vec2::Zero(), 0.0};
  fused.Clear();
  fused.Add(plot.radar, L, Vec2::Zero(), 0.0, P, d);
  epoch = lin_epoch;
}

bool NetworkGroup::TakeFirstVelocity(const Vec2& v) {
  if (n != 1 || !m[0].v.isZero(0.0)) return false;
  m[0].v = v;
  fused.SetTimeColumn(0, -v);  // member 0 is the fused group's first (a reference comes after it)
  return true;
}

void NetworkGroup::TakeReferenceVelocity(const Vec2& v) {
  m[0].v = v;
  fused.SetTimeColumn(0, -v);  // member 0 is the fused group's first (the reference comes after it)
}

void NetworkGroup::Join(const GroupMember& member, const Linearised& Lw, const Vec2& tshift, const Mat3& P,
                        const Vec3& d, bool time_bias) {
  fused.Add(member.plot.radar, Lw, member.shift + tshift, member.q / member.w, P, d);
  if (time_bias) fused.SetTimeColumn(fused.size() - 1, -member.v);
  m[n++] = member;
}

BootGroup NetworkGroup::Record() const {
  return BootGroup{slot, counted, std::vector<GroupMember>(m.begin(), m.begin() + n), ref_at, ref_y, ref_var};
}

}  // namespace ssrbias
