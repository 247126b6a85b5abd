// The identity check (core/identity_check.hpp): each rule, what it allows,
// and forgetting.
#include "ssrbias/core/identity_check.hpp"

#include <gtest/gtest.h>

namespace ssrbias {
namespace {

using V = IdentityCheck::Verdict;

constexpr double kWindow = 60.0;

Plot TrackPlot(AircraftIndex track, double t, std::uint32_t address, std::uint16_t code = kNoMode3A) {
  Plot p;
  p.time_s = t;
  p.radar = 0;
  p.aircraft = track;
  p.identity_kind = IdentityKind::kTrack;
  p.mode_s = address;
  p.mode_3a = code;
  return p;
}

Plot CodePlot(AircraftIndex a, double t, std::uint16_t code) {
  Plot p;
  p.time_s = t;
  p.aircraft = a;
  p.identity_kind = IdentityKind::kMode3A;
  p.mode_3a = code;
  return p;
}

Plot AddressPlot(AircraftIndex a, double t, std::uint32_t address, std::uint16_t code) {
  Plot p = TrackPlot(a, t, address, code);
  p.identity_kind = IdentityKind::kModeS;
  return p;
}

// Feeds `n` consistent plots of a track every 4 s from t0; returns the next time.
double Establish(IdentityCheck* c, AircraftIndex track, std::uint32_t address, double t0, int n,
                 std::uint16_t code = kNoMode3A) {
  double t = t0;
  for (int k = 0; k < n; ++k, t += 4.0) EXPECT_EQ(c->Judge(TrackPlot(track, t, address, code), Vec2::Zero()), V::kConsistent);
  return t;
}

TEST(IdentityCheck, SwapIsRefusedOnceTheAddressIsEstablished) {
  IdentityCheck c(kWindow);
  c.Ensure(4);
  double t = Establish(&c, 0, 0xABC001, 0.0, IdentityCheck::kEstablish);
  // Aircraft 0xABC002's plot carrying track 0's number: a tracker swap.
  EXPECT_EQ(c.Judge(TrackPlot(0, t, 0xABC002), Vec2::Zero()), V::kSwap);
  // The track's own plots stay consistent, before and after.
  EXPECT_EQ(c.Judge(TrackPlot(0, t + 1.0, 0xABC001), Vec2::Zero()), V::kConsistent);
  EXPECT_EQ(c.Judge(TrackPlot(0, t + 2.0, 0xABC002), Vec2::Zero()), V::kSwap);
}

TEST(IdentityCheck, NotEstablishedBeforeEnoughConsecutivePlots) {
  IdentityCheck c(kWindow);
  c.Ensure(2);
  // A mis-associated first plot cannot establish the wrong address: the
  // candidate needs kEstablish consecutive plots.
  EXPECT_EQ(c.Judge(TrackPlot(0, 0.0, 0xBAD000), Vec2::Zero()), V::kConsistent);
  double t = Establish(&c, 0, 0xABC001, 4.0, IdentityCheck::kEstablish - 1);
  EXPECT_EQ(c.Judge(TrackPlot(0, t, 0xBAD000), Vec2::Zero()), V::kConsistent);  // not established yet: used
  t = Establish(&c, 0, 0xABC001, t + 4.0, IdentityCheck::kEstablish);
  EXPECT_EQ(c.Judge(TrackPlot(0, t, 0xBAD000), Vec2::Zero()), V::kSwap);
}

TEST(IdentityCheck, AddressUnderTwoLiveTracks) {
  IdentityCheck c(kWindow);
  c.Ensure(3);
  const double t = Establish(&c, 0, 0xABC001, 0.0, IdentityCheck::kEstablish);
  // Track 1 is new (nothing established) and carries track 0's live address.
  EXPECT_EQ(c.Judge(TrackPlot(1, t, 0xABC001), Vec2::Zero()), V::kAddressTwoTracks);
  // Track 1 cannot learn it while track 0 keeps it live.
  for (int k = 1; k <= 5; ++k) {
    EXPECT_EQ(c.Judge(TrackPlot(0, t + 4.0 * k, 0xABC001), Vec2::Zero()), V::kConsistent);
    EXPECT_EQ(c.Judge(TrackPlot(1, t + 4.0 * k + 1.0, 0xABC001), Vec2::Zero()), V::kAddressTwoTracks);
  }
  // Once track 0 has stopped for the window (the tracker dropped it), the
  // new track number takes the address over.
  const double later = t + 24.0 + kWindow + 1.0;
  Establish(&c, 1, 0xABC001, later, IdentityCheck::kEstablish);
  EXPECT_EQ(c.Judge(TrackPlot(1, later + 20.0, 0xABC002), Vec2::Zero()), V::kSwap);
}

TEST(IdentityCheck, PersistentSwapIsForgottenAfterTheWindow) {
  IdentityCheck c(kWindow);
  c.Ensure(2);
  double t = Establish(&c, 0, 0xABC001, 0.0, IdentityCheck::kEstablish);
  // From now on track 0 follows another aircraft: refused while the old
  // binding is live, learnt again once it has been forgotten.
  const double swap_t = t;
  int refused = 0;
  for (; t < swap_t + kWindow + 20.0; t += 4.0) {
    if (c.Judge(TrackPlot(0, t, 0xABC002), Vec2::Zero()) != V::kConsistent) ++refused;
  }
  EXPECT_EQ(refused, static_cast<int>(kWindow / 4.0));  // within the window after the last confirmation
  EXPECT_EQ(c.Judge(TrackPlot(0, t, 0xABC001), Vec2::Zero()), V::kSwap);  // the new binding is established
}

TEST(IdentityCheck, DuplicateSquawkByAddressMakesTheCodeAmbiguous) {
  IdentityCheck c(kWindow);
  c.Ensure(4);
  const std::uint16_t code = 01234;
  // A Mode A/C-only identity with that code (aircraft 3) is fine while one address carries it.
  EXPECT_EQ(c.Judge(AddressPlot(0, 0.0, 0xABC001, code), Vec2::Zero()), V::kConsistent);
  EXPECT_EQ(c.Judge(CodePlot(3, 1.0, code), Vec2::Zero()), V::kConsistent);
  // A second address squawks it too: the Mode 3/A-only identity is ambiguous.
  EXPECT_EQ(c.Judge(AddressPlot(1, 2.0, 0xABC002, code), Vec2::Zero()), V::kConsistent);  // its own identity is its address
  EXPECT_EQ(c.Judge(CodePlot(3, 3.0, code), Vec2::Zero()), V::kAmbiguousCode);
  // ... for as long as both carry it: once one has been silent for the window, no more.
  double t = 4.0;
  for (; t < 4.0 + kWindow + 8.0; t += 4.0) (void)c.Judge(AddressPlot(0, t, 0xABC001, code), Vec2::Zero());
  EXPECT_EQ(c.Judge(CodePlot(3, t, code), Vec2::Zero()), V::kConsistent);
}

TEST(IdentityCheck, SquawkChangeIsNoConflict) {
  IdentityCheck c(kWindow);
  c.Ensure(4);
  double t = Establish(&c, 0, 0xABC001, 0.0, IdentityCheck::kEstablish, 01234);
  // The controller gives track 0's aircraft a new code: no conflict on its plots...
  t = Establish(&c, 0, 0xABC001, t, 3, 04321);
  // ... and its old code is free at once: another address taking it does not
  // make a Mode 3/A-only identity with it ambiguous.
  EXPECT_EQ(c.Judge(AddressPlot(1, t, 0xABC002, 01234), Vec2::Zero()), V::kConsistent);
  EXPECT_EQ(c.Judge(CodePlot(3, t + 1.0, 01234), Vec2::Zero()), V::kConsistent);
  // Whereas the new code now has one address, and a third plot with it another: ambiguous.
  EXPECT_EQ(c.Judge(AddressPlot(2, t + 2.0, 0xABC003, 04321), Vec2::Zero()), V::kConsistent);
  EXPECT_EQ(c.Judge(CodePlot(3, t + 3.0, 04321), Vec2::Zero()), V::kAmbiguousCode);
}

TEST(IdentityCheck, TwoModeACAircraftUnderOneCode) {
  IdentityCheck c(kWindow);
  c.Ensure(2);
  const std::uint16_t code = 02000;
  const Vec2 a(10000.0, 20000.0), b(-80000.0, 50000.0);
  double t = 0.0;
  // One aircraft, moving 200 m/s: consistent.
  for (int k = 0; k < 5; ++k, t += 4.0) EXPECT_EQ(c.Judge(CodePlot(0, t, code), a + Vec2(800.0 * k, 0.0)), V::kConsistent);
  // A single plot far away (one mis-associated plot) confirms nothing.
  EXPECT_EQ(c.Judge(CodePlot(0, t, code), b), V::kConsistent);
  t += 4.0;
  EXPECT_EQ(c.Judge(CodePlot(0, t, code), a + Vec2(4000.0, 0.0)), V::kConsistent);
  // A second aircraft squawking the code, scan after scan: ambiguous once
  // its plots have confirmed it kConfirmSecond times.
  V last = V::kConsistent;
  for (int k = 0; k < IdentityCheck::kConfirmSecond; ++k) {
    t += 2.0;
    last = c.Judge(CodePlot(0, t, code), b + Vec2(0.0, 800.0 * k));
    t += 2.0;
    (void)c.Judge(CodePlot(0, t, code), a + Vec2(4800.0 + 800.0 * k, 0.0));
  }
  EXPECT_EQ(last, V::kAmbiguousCode);
  EXPECT_EQ(c.Judge(CodePlot(0, t + 1.0, code), a + Vec2(8000.0, 0.0)), V::kAmbiguousCode);  // both aircraft's plots
  // The second aircraft lands: ambiguous until the window has passed since its last plot.
  const double last_b = t - 2.0;
  for (t += 4.0; t < last_b + kWindow + 8.0; t += 4.0) {
    const V v = c.Judge(CodePlot(0, t, code), a + Vec2(8000.0 + 200.0 * (t - last_b), 0.0));
    EXPECT_EQ(v, t <= last_b + kWindow ? V::kAmbiguousCode : V::kConsistent) << t;
  }
}

TEST(IdentityCheck, ModeSIdentitiesAndPlotsWithoutKindPass) {
  IdentityCheck c(kWindow);
  c.Ensure(2);
  // An identity that is the address itself cannot contradict it; a plot that
  // does not say where its identity came from is not judged.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(c.Judge(AddressPlot(0, 4.0 * k, 0xABC001, 01234), Vec2::Zero()), V::kConsistent);
  Plot p = TrackPlot(1, 30.0, 0xABC001);
  p.identity_kind = IdentityKind::kNone;
  EXPECT_EQ(c.Judge(p, Vec2::Zero()), V::kConsistent);
}

TEST(IdentityCheck, MemoryIsBoundedByTheLiveAddresses) {
  IdentityCheck c(kWindow);
  c.Ensure(1);
  // 20,000 addresses, each seen in two plots, a new one every 0.1 s (far
  // more new aircraft per plot than any traffic): 600 are live at a time,
  // and the table stays bounded by them plus what the sweep has not reached.
  double t = 0.0;
  std::size_t most = 0;
  for (std::uint32_t a = 1; a <= 20000; ++a, t += 0.1) {
    (void)c.Judge(AddressPlot(0, t, a, kNoMode3A), Vec2::Zero());
    (void)c.Judge(AddressPlot(0, t + 0.05, a, kNoMode3A), Vec2::Zero());
    most = std::max(most, c.addresses());
  }
  EXPECT_LE(most, 2048u);
  // Only the live ones once the sweep has gone round.
  t -= 0.1;
  for (int k = 0; k < 8192; ++k) (void)c.Judge(CodePlot(0, t, 0), Vec2::Zero());
  EXPECT_LE(c.addresses(), 602u);
  EXPECT_GE(c.addresses(), 598u);
}

}  // namespace
}  // namespace ssrbias
