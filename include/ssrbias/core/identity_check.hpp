// Identity consistency between Mode S address, Mode 3/A code and track
// number: a plot is checked against its own aircraft's identity
// before it is paired. Plot::aircraft is one interned identity (docs/design.md
// precedence track_id > mode_s > mode_3a); the plot also carries its
// address and code (Plot::mode_s, Plot::mode_3a) and which of the three
// its identity came from (Plot::identity_kind). The rules:
//
//  1. Swap. A track number's aircraft establishes its Mode S address from
//     kEstablish consecutive plots carrying the same address (and no
//     conflict). A plot of that track with another address while the
//     established one is live (confirmed within the window) is a tracker
//     identity swap or a mis-association: kSwap.
//  2. Address under two tracks. A plot of track a carrying the address
//     that another track b has established and confirmed within the window
//     (b ≠ a): kAddressTwoTracks. Without it a new track that took another
//     aircraft's plots would learn that aircraft's address.
//  3. Duplicate squawk by address. A Mode 3/A code carried within the
//     window by two different Mode S addresses is ambiguous for as long as
//     both keep carrying it (plus the window); a plot whose identity is that
//     code alone (identity_kind kMode3A) is kAmbiguousCode. A squawk change
//     (the same address, a new code) is not a conflict: the address leaves
//     its old code's claims at once.
//  4. Duplicate squawk among Mode A/C-only aircraft (no address to tell them
//     apart). The plots of a Mode 3/A-only identity are followed as two
//     position hypotheses: a plot farther from every live hypothesis than
//     the aircraft could have flown (kMaxSpeedMps·Δt + kSeparationM) starts
//     the second one; when that second hypothesis has been confirmed
//     kConfirmSecond times while the first is live, two aircraft share the
//     code and it is ambiguous for the window from the last confirmation
//     (a single mis-associated plot confirms nothing).
//
// What is learnt is forgotten when not confirmed for the window
// (identity_window_s): the address table is swept two slots per plot, the
// per-aircraft and per-code state is overwritten on reuse. Per plot: O(1),
// no allocation in steady state (the address table grows by doubling when
// half full, and shrinks never; the per-aircraft arrays grow with the
// registry like the other stages'). Not checkpointed: everything here is
// re-learnt from the first kEstablish plots of each aircraft after a
// restart (one scan or two), and a plot judged without it is only used as
// before the check existed.
#pragma once

#include "ssrbias/core/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ssrbias {

class IdentityCheck {
 public:
  enum class Verdict { kConsistent, kSwap, kAddressTwoTracks, kAmbiguousCode };
  static constexpr int kEstablish = 3;        ///< consecutive plots that establish a track's address
  static constexpr int kConfirmSecond = 3;    ///< plots that confirm a second aircraft under one code
  static constexpr double kMaxSpeedMps = 500.0;
  static constexpr double kSeparationM = 5000.0;  ///< beyond the flown distance: uncorrected biases, noise

  explicit IdentityCheck(double window_s) : window_s_(window_s) {}

  void Ensure(std::size_t n_aircraft);
  /// The plot (its corrected position p) of aircraft plot.aircraft ≥ 0.
  [[nodiscard]] Verdict Judge(const Plot& plot, const Vec2& p);

  /// Whether a plot of aircraft a whose identity is Mode 3/A `code` would be
  /// judged unambiguous at t as things stand (rules 3 and 4), without
  /// judging it: the track link's question (track_links.hpp).
  [[nodiscard]] bool CodeUnambiguous(AircraftIndex a, std::uint16_t code, double t) const;

  /// Mode S addresses remembered now (bounded by the live ones + the sweep's lag).
  [[nodiscard]] std::size_t addresses() const { return used_; }

 private:
  struct Track {  // per aircraft, for track identities
    std::uint32_t address = 0;  ///< established (0: none)
    double address_t = kNaN;    ///< last confirmed
    std::uint32_t candidate = 0;
    int candidate_n = 0;
  };
  struct Hypothesis {  // per aircraft, for Mode 3/A-only identities
    double t = kNaN, x = 0.0, y = 0.0;
    int n = 0;
  };
  struct Code {  // per Mode 3/A code: the last two addresses that carried it
    std::array<std::uint32_t, 2> address{0, 0};
    std::array<double, 2> t{kNaN, kNaN};
  };
  struct Slot {  // the address table (open addressing, linear probing)
    std::uint32_t address = 0;  ///< 0: empty
    AircraftIndex owner = kNoAircraft;  ///< the track that established it (or none)
    std::uint16_t code = kNoMode3A;     ///< the code it carried last
    double t = kNaN;                    ///< last seen
  };

  [[nodiscard]] bool Live(double t_seen, double now) const { return now - t_seen <= window_s_; }
  Verdict JudgeTrack(const Plot& plot, Slot* s);
  Verdict JudgeMode3A(const Plot& plot, const Vec2& p);
  void NoteCode(std::uint32_t address, std::uint16_t code, double t, Slot* s);
  [[nodiscard]] bool CodeAmbiguous(std::uint16_t code, double t) const;

  Slot* FindOrInsert(std::uint32_t address);
  void Grow();
  void Erase(std::size_t i);
  void SweepOne(double now);
  [[nodiscard]] std::size_t Home(std::uint32_t address) const {
    return static_cast<std::size_t>((address * 2654435761u) >> 8) & (slots_.size() - 1);
  }

  double window_s_;
  std::vector<Track> tracks_;
  std::vector<std::array<Hypothesis, 2>> hypotheses_;
  std::vector<double> ambiguous_until_;  ///< per aircraft (rule 4)
  std::vector<Code> codes_ = std::vector<Code>(4096);
  std::vector<Slot> slots_ = std::vector<Slot>(1024);
  std::size_t used_ = 0;
  std::size_t sweep_ = 0;
};

}  // namespace ssrbias
