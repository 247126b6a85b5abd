// The identity check (identity_check.hpp).
#include "ssrbias/core/identity_check.hpp"

#include <cmath>
#include <limits>

namespace ssrbias {

void IdentityCheck::Ensure(std::size_t n_aircraft) {
  if (tracks_.size() >= n_aircraft) return;
  tracks_.resize(n_aircraft);
  hypotheses_.resize(n_aircraft);
  ambiguous_until_.resize(n_aircraft, -std::numeric_limits<double>::infinity());
}

IdentityCheck::Verdict IdentityCheck::Judge(const Plot& plot, const Vec2& p) {
  const double t = plot.time_s;
  SweepOne(t);
  SweepOne(t);
  Slot* s = plot.mode_s != 0 ? FindOrInsert(plot.mode_s) : nullptr;
  Verdict v = Verdict::kConsistent;
  if (plot.identity_kind == IdentityKind::kTrack && s != nullptr) {
    v = JudgeTrack(plot, s);
  } else if (plot.identity_kind == IdentityKind::kMode3A) {
    v = JudgeMode3A(plot, p);
  }
  // The address and code a plot carries are its own whatever its identity
  // claims (a swapped plot keeps its transponder's replies).
  if (s != nullptr) {
    NoteCode(plot.mode_s, plot.mode_3a, t, s);
    s->t = t;
  }
  return v;
}

// Rules 1 and 2.
IdentityCheck::Verdict IdentityCheck::JudgeTrack(const Plot& plot, Slot* s) {
  const double t = plot.time_s;
  const std::uint32_t m = plot.mode_s;
  Track& k = tracks_[static_cast<std::size_t>(plot.aircraft)];
  if (k.address != 0 && !Live(k.address_t, t)) {  // forgotten: learnt again
    k.address = 0;
    k.candidate_n = 0;
  }
  if (k.address != 0) {
    if (m != k.address) return Verdict::kSwap;
    k.address_t = t;
    return Verdict::kConsistent;
  }
  if (s->owner != kNoAircraft && s->owner != plot.aircraft) {
    const Track& o = tracks_[static_cast<std::size_t>(s->owner)];
    if (o.address == m && Live(o.address_t, t)) return Verdict::kAddressTwoTracks;
  }
  if (m == k.candidate) {
    ++k.candidate_n;
  } else {
    k.candidate = m;
    k.candidate_n = 1;
  }
  if (k.candidate_n >= kEstablish) {
    k.address = m;
    k.address_t = t;
    s->owner = plot.aircraft;
  }
  return Verdict::kConsistent;
}

// Rules 3 and 4.
IdentityCheck::Verdict IdentityCheck::JudgeMode3A(const Plot& plot, const Vec2& p) {
  const double t = plot.time_s;
  const auto a = static_cast<std::size_t>(plot.aircraft);
  std::array<Hypothesis, 2>& h = hypotheses_[a];
  const auto fits = [&](const Hypothesis& x) {
    if (!Live(x.t, t)) return false;
    const double dx = p.x() - x.x, dy = p.y() - x.y;
    const double reach = kMaxSpeedMps * std::abs(t - x.t) + kSeparationM;
    return dx * dx + dy * dy <= reach * reach;  // NaN: does not fit
  };
  const auto update = [&](Hypothesis* x) {
    x->t = t;
    x->x = p.x();
    x->y = p.y();
    ++x->n;
  };
  if (fits(h[0])) {
    update(&h[0]);
  } else if (fits(h[1])) {
    update(&h[1]);
    if (!Live(h[0].t, t)) {  // the first aircraft has gone: the second is the only one
      h[0] = h[1];
      h[1] = Hypothesis{};
    } else if (h[1].n >= kConfirmSecond) {
      ambiguous_until_[a] = t + window_s_;
    }
  } else if (!Live(h[0].t, t)) {
    h[0] = Hypothesis{t, p.x(), p.y(), 1};
  } else {
    h[1] = Hypothesis{t, p.x(), p.y(), 1};
  }
  if (ambiguous_until_[a] >= t) return Verdict::kAmbiguousCode;
  if (plot.mode_3a != kNoMode3A && CodeAmbiguous(plot.mode_3a, t)) return Verdict::kAmbiguousCode;
  return Verdict::kConsistent;
}

void IdentityCheck::NoteCode(std::uint32_t address, std::uint16_t code, double t, Slot* s) {
  if (code == kNoMode3A) return;
  if (s->code != kNoMode3A && s->code != code) {  // a squawk change: the old code's claim goes
    Code& old = codes_[s->code];
    for (int k = 0; k < 2; ++k) {
      if (old.address[k] == address) {
        old.address[k] = 0;
        old.t[k] = kNaN;
      }
    }
  }
  s->code = code;
  Code& c = codes_[code];
  for (int k = 0; k < 2; ++k) {
    if (c.address[k] == address) {
      c.t[k] = t;
      return;
    }
  }
  // A new claim takes a free or forgotten slot, else the older one.
  int k = 0;
  if (c.address[0] != 0 && Live(c.t[0], t)) k = (c.address[1] == 0 || !Live(c.t[1], t) || c.t[1] < c.t[0]) ? 1 : 0;
  c.address[k] = address;
  c.t[k] = t;
}

bool IdentityCheck::CodeUnambiguous(AircraftIndex a, std::uint16_t code, double t) const {
  if (a >= 0 && static_cast<std::size_t>(a) < ambiguous_until_.size() && ambiguous_until_[a] >= t) return false;
  return code == kNoMode3A || !CodeAmbiguous(code, t);
}

bool IdentityCheck::CodeAmbiguous(std::uint16_t code, double t) const {
  const Code& c = codes_[code];
  return c.address[0] != 0 && c.address[1] != 0 && c.address[0] != c.address[1] && Live(c.t[0], t) &&
         Live(c.t[1], t);
}

// ------------------------------------------------------------ address table

IdentityCheck::Slot* IdentityCheck::FindOrInsert(std::uint32_t address) {
  std::size_t mask = slots_.size() - 1;
  std::size_t i = Home(address);
  while (slots_[i].address != 0 && slots_[i].address != address) i = (i + 1) & mask;
  if (slots_[i].address == address) return &slots_[i];
  if (2 * (used_ + 1) > slots_.size()) {
    Grow();
    mask = slots_.size() - 1;
    i = Home(address);
    while (slots_[i].address != 0) i = (i + 1) & mask;
  }
  slots_[i] = Slot{};
  slots_[i].address = address;
  ++used_;
  return &slots_[i];
}

void IdentityCheck::Grow() {
  std::vector<Slot> old(slots_.size() * 2);
  old.swap(slots_);
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (s.address == 0) continue;
    std::size_t i = Home(s.address);
    while (slots_[i].address != 0) i = (i + 1) & mask;
    slots_[i] = s;
  }
  sweep_ = 0;
}

// Backward-shift deletion: the entries after i that may move into the hole do.
void IdentityCheck::Erase(std::size_t i) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t j = i;
  for (;;) {
    j = (j + 1) & mask;
    if (slots_[j].address == 0) break;
    const std::size_t k = Home(slots_[j].address);
    const bool move = i <= j ? (k <= i || k > j) : (k <= i && k > j);
    if (move) {
      slots_[i] = slots_[j];
      i = j;
    }
  }
  slots_[i] = Slot{};
  --used_;
}

void IdentityCheck::SweepOne(double now) {
  const Slot& s = slots_[sweep_];
  if (s.address != 0 && !Live(s.t, now)) Erase(sweep_);
  sweep_ = (sweep_ + 1) & (slots_.size() - 1);
}

}  // namespace ssrbias
