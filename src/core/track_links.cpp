// The track ↔ plot linking rule (track_links.hpp).
#include "ssrbias/core/track_links.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <cmath>

namespace ssrbias {

namespace {
constexpr int kLinksFormat = 1;  // track_links section format
}  // namespace

void TrackLinks::Ensure(std::size_t n) {
  if (n > tracks_.size()) {
    const std::size_t m = std::max(n, tracks_.size() * 2);
    tracks_.resize(m);
    cache_.resize(m, kNoAircraft);
  }
}

AircraftIndex TrackLinks::AddressOwner(std::uint32_t address) const {
  const auto it = by_address_.find(address);
  return it == by_address_.end() ? kNoAircraft : it->second;
}

void TrackLinks::ClaimAddress(AircraftIndex track, std::uint32_t address) {
  Track& tr = tracks_[static_cast<std::size_t>(track)];
  if (tr.address == address) return;
  if (tr.address != 0) by_address_.erase(tr.address);  // the track leaves its old address
  tr.address = address;
  if (address == 0) return;
  auto [it, inserted] = by_address_.try_emplace(address, track);
  if (!inserted) {  // the tracker moved the address from another track to this one
    tracks_[static_cast<std::size_t>(it->second)].address = 0;
    it->second = track;
    ++relinks_;
  }
}

void TrackLinks::ClaimCode(AircraftIndex track, std::uint16_t code, TimeS t) {
  Track& tr = tracks_[static_cast<std::size_t>(track)];
  if (tr.code != code && tr.code != kNoMode3A) {  // a squawk change: the old code is left at once
    Code& old = codes_[tr.code];
    if (old.owner == track) old.owner = kNoAircraft;
  }
  tr.code = code;
  if (code == kNoMode3A) return;
  Code& c = codes_[code & 07777U];
  if (c.owner != track && c.owner != kNoAircraft) {
    // Another track claims it: two tracks within the window is ambiguous.
    if (t - c.t <= window_s_) c.ambiguous_until = t + window_s_;
    tracks_[static_cast<std::size_t>(c.owner)].code = kNoMode3A;
    ++relinks_;
  }
  c.owner = track;
  c.t = t;
}

void TrackLinks::OnTrack(AircraftIndex track, std::uint32_t address, std::uint16_t code, TimeS t) {
  if (track < 0) return;
  Ensure(static_cast<std::size_t>(track) + 1);
  ClaimAddress(track, address & 0xFFFFFFu);
  ClaimCode(track, code == kNoMode3A ? code : static_cast<std::uint16_t>(code & 07777U), t);
}

AircraftIndex TrackLinks::Serving(const Plot& p, bool code_usable) {
  const AircraftIndex a = p.aircraft;
  if (static_cast<std::size_t>(a) >= cache_.size()) Ensure(static_cast<std::size_t>(a) + 1);
  switch (p.identity_kind) {
    case IdentityKind::kModeS: {
      if (p.mode_s == 0) break;
      AircraftIndex& c = cache_[static_cast<std::size_t>(a)];
      // An address is recorded on a track exactly while the track owns it.
      if (c >= 0 && tracks_[static_cast<std::size_t>(c)].address == p.mode_s) return c;
      c = AddressOwner(p.mode_s);
      if (c >= 0) return c;
      break;
    }
    case IdentityKind::kMode3A: {
      if (!code_usable || p.mode_3a == kNoMode3A) break;
      const Code& c = codes_[p.mode_3a & 07777U];
      if (c.owner >= 0 && !(p.time_s <= c.ambiguous_until)) return c.owner;
      break;
    }
    case IdentityKind::kTrack:  // the tracker's number: the plot's identity is the track's
    case IdentityKind::kNone:
      break;
  }
  return a;
}

void TrackLinks::Save(StateOut* out) const {
  out->PutInt(kLinksFormat);
  out->PutInt(relinks_);
  std::int64_t n = 0;
  for (const Track& t : tracks_) n += (t.address != 0 || t.code != kNoMode3A);
  out->PutInt(n);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    if (t.address == 0 && t.code == kNoMode3A) continue;
    out->PutInt(static_cast<std::int64_t>(i));
    out->PutInt(t.address);
    out->PutInt(t.code);
  }
  n = 0;
  for (const Code& c : codes_) n += (c.owner != kNoAircraft || !std::isnan(c.ambiguous_until));
  out->PutInt(n);
  for (std::size_t k = 0; k < codes_.size(); ++k) {
    const Code& c = codes_[k];
    if (c.owner == kNoAircraft && std::isnan(c.ambiguous_until)) continue;
    out->PutInt(static_cast<std::int64_t>(k));
    out->PutInt(c.owner);
    out->Put(c.t);
    out->Put(c.ambiguous_until);
  }
}

bool TrackLinks::Load(StateIn* in) {
  if (in->GetInt(1, kLinksFormat) != kLinksFormat) return false;
  TrackLinks l(window_s_);
  l.relinks_ = in->GetInt(0, 1ll << 52);
  const auto n = in->GetInt(0, 1 << 26);
  for (std::int64_t k = 0; k < n && in->ok(); ++k) {
    const auto i = static_cast<AircraftIndex>(in->GetInt(0, (1 << 26) - 1));
    const auto address = static_cast<std::uint32_t>(in->GetInt(0, 0xFFFFFF));
    const auto code = static_cast<std::uint16_t>(in->GetInt(0, kNoMode3A));
    if (!in->ok() || (code != kNoMode3A && code > 07777U)) return false;
    l.Ensure(static_cast<std::size_t>(i) + 1);
    Track& t = l.tracks_[static_cast<std::size_t>(i)];
    t.code = code;
    if (address != 0) {
      if (!l.by_address_.try_emplace(address, i).second) return false;  // one owner per address
      t.address = address;
    }
  }
  const auto m = in->GetInt(0, 4096);
  for (std::int64_t k = 0; k < m && in->ok(); ++k) {
    Code& c = l.codes_[static_cast<std::size_t>(in->GetInt(0, 07777))];
    c.owner = static_cast<AircraftIndex>(in->GetInt(-1, (1 << 26) - 1));
    c.t = in->Get();
    c.ambiguous_until = in->Get();
    if (c.owner >= 0 && (static_cast<std::size_t>(c.owner) >= l.tracks_.size() ||
                         l.tracks_[static_cast<std::size_t>(c.owner)].code == kNoMode3A))
      return false;
  }
  if (!in->ok()) return false;
  l.Ensure(tracks_.size());
  *this = std::move(l);
  return true;
}

}  // namespace ssrbias
