// The network filter bank's checkpoint (network_filter_bank.hpp, Save and
// Load; the format of state_stream.hpp).
#include "ssrbias/core/network_filter_bank.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <algorithm>
#include <cmath>

namespace ssrbias {

// At a block boundary the blocks are empty and every group's information is
// in the filter (Fire flushed it): what carries over is the joint filter
// (radar biases with all their correlations, every delay slot with its
// coupling), and per aircraft its slot and its open plot group — the group's
// members, which the next plots may join (linearised again on first use, as
// after any block).
void NetworkFilterBank::Save(StateOut* out) const {
  net_->Save(out);
  out->PutInt(static_cast<std::int64_t>(aircraft_.size()));
  for (const Aircraft& ac : aircraft_) {
    out->PutInt(ac.net_slot);
    out->PutRadarSet(ac.slot_radars);
    out->PutInt(ac.reslot ? 1 : 0);
    const Group& G = ac.group;
    out->PutInt(G.n);
    out->PutInt(G.counted);
    out->PutInt(G.slot);
    for (int k = 0; k < G.n; ++k) {
      PutPlot(out, G.m[k].plot);
      out->PutMatrix(G.m[k].shift);
      out->Put(G.m[k].q);
      out->Put(G.m[k].w);
      if (e_.time_bias) out->PutMatrix(G.m[k].v);
    }
  }
  jumps_.Save(out);
  // The open groups' ADS-B reference members: optional at the
  // end, so that a checkpoint written before them still loads.
  std::int64_t refs = 0;
  for (const Aircraft& ac : aircraft_) refs += ac.group.ref_at != Group::kNoReference;
  out->PutInt(refs);
  for (std::size_t a = 0; a < aircraft_.size(); ++a) {
    const Group& G = aircraft_[a].group;
    if (G.ref_at == Group::kNoReference) continue;
    out->PutInt(static_cast<std::int64_t>(a));
    out->PutInt(G.ref_at);
    out->PutMatrix(G.ref_y);
    out->Put(G.ref_var);
  }
  // Each aircraft's last reference time (ADS-B error correlation), optional after them.
  for (const Aircraft& ac : aircraft_) out->Put(ac.ref_t);
}

bool NetworkFilterBank::Load(StateIn* in) {
  const int n = env_.ctx.n_radars;
  if (!net_->Load(in)) return false;
  EnsureBlockSlots();
  const auto cap = static_cast<std::int64_t>(net_->slot_capacity());
  auto slot_ok = [&](std::int64_t s) { return s == -1 || net_->slot_used(static_cast<int>(s)); };
  const auto n_aircraft = static_cast<std::size_t>(in->GetInt(0, 1 << 26));
  if (!in->ok()) return false;
  aircraft_.assign(n_aircraft, Aircraft{});
  for (Aircraft& ac : aircraft_) {
    ac.net_slot = static_cast<int>(in->GetInt(-1, cap - 1));
    ac.slot_radars = in->GetRadarSet();
    ac.reslot = in->GetBool();
    Group& G = ac.group;
    G.n = static_cast<int>(in->GetInt(0, kMaxGroupRadars));
    G.counted = static_cast<int>(in->GetInt(0, G.n + 1));  // ≤ size(): checked with the references
    G.slot = static_cast<int>(in->GetInt(-1, cap - 1));
    for (int k = 0; k < G.n; ++k) {
      GetPlot(in, n, &G.m[k].plot);
      in->GetFinite(G.m[k].shift);
      G.m[k].q = in->Get();
      G.m[k].w = in->Get();
      if (e_.time_bias) in->GetFinite(G.m[k].v);
      if (!(G.m[k].w > 0.0 && G.m[k].w <= 1.0)) return false;
    }
    if (!in->ok() || !slot_ok(ac.net_slot) || !slot_ok(G.slot)) return false;
    ac.slot_var_epoch = 0;
  }
  if (!jumps_.Load(in, n)) return false;
  if (!in->done()) {
    const auto refs = in->GetInt(0, static_cast<std::int64_t>(aircraft_.size()));
    for (std::int64_t k = 0; k < refs && in->ok(); ++k) {
      Group& G = aircraft_[static_cast<std::size_t>(in->GetInt(0, static_cast<std::int64_t>(aircraft_.size()) - 1))].group;
      G.ref_at = static_cast<int>(in->GetInt(Group::kReferenceRefused, G.n));
      in->GetFinite(G.ref_y);
      G.ref_var = in->Get();
      if (G.ref_at >= 0 && !(G.ref_var > 0.0 && std::isfinite(G.ref_var))) return false;
    }
  }
  if (!in->done())
    for (Aircraft& ac : aircraft_) {
      ac.ref_t = in->Get();
      if (std::isnan(ac.ref_t)) return false;
    }
  if (!in->ok()) return false;
  for (const Aircraft& ac : aircraft_)
    if (ac.group.counted > ac.group.size() || ac.group.size() > kMaxGroupRadars) return false;
  // The open groups linearised at the restored corrections and delays, as
  // their first use after the block would (the publication is loaded first).
  for (Aircraft& ac : aircraft_)
    if (ac.group.n > 0) Relinearise(ac.group);
  block_.Clear();
  ft_block_.Clear();
  cold_.Clear(false);
  std::fill(pair_block_pairs_.begin(), pair_block_pairs_.end(), 0);
  return in->ok();
}

}  // namespace ssrbias
