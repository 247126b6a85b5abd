// The track ↔ plot linking rule (track_links.hpp), rule by rule: the
// tracker's number, a Mode S address, a Mode 3/A code only while usable and
// unambiguous (and the ambiguity's expiry), re-linking when the tracker
// moves an address or code, and the checkpoint with its refusals. (The
// ASTERIX path end to end: tests/integration/track_link_test.cpp.)
#include "ssrbias/core/track_links.hpp"

#include "ssrbias/core/state_stream.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ssrbias {
namespace {

Plot PlotOf(AircraftIndex a, IdentityKind kind, std::uint32_t address, std::uint16_t code, TimeS t) {
  Plot p;
  p.aircraft = a;
  p.identity_kind = kind;
  p.mode_s = address;
  p.mode_3a = code;
  p.time_s = t;
  return p;
}

Plot ByAddress(AircraftIndex a, std::uint32_t address, TimeS t) {
  return PlotOf(a, IdentityKind::kModeS, address, kNoMode3A, t);
}
Plot ByCode(AircraftIndex a, std::uint16_t code, TimeS t) { return PlotOf(a, IdentityKind::kMode3A, 0, code, t); }

TEST(TrackLinks, TrackNumberThenAddressThenUnambiguousCode) {
  TrackLinks links(60.0);
  // Track 0 (a track number) carries address A and code 1234; plot
  // identities: 1 = address A, 2 = code 1234, 3 = the track number of track 0.
  links.OnTrack(0, 0x4CA2F1, 01234, 10.0);
  EXPECT_EQ(links.Serving(ByAddress(1, 0x4CA2F1, 11.0), true), 0);
  EXPECT_EQ(links.Serving(ByCode(2, 01234, 11.0), true), 0);
  // The code only while the identity check holds it unambiguous.
  EXPECT_EQ(links.Serving(ByCode(2, 01234, 11.0), false), 2);
  // A plot with the tracker's number is its own track's, whatever its address.
  EXPECT_EQ(links.Serving(PlotOf(3, IdentityKind::kTrack, 0x111111, 01234, 11.0), true), 3);
  // Nothing links: the plot's own identity.
  EXPECT_EQ(links.Serving(ByAddress(4, 0x222222, 11.0), true), 4);
  EXPECT_EQ(links.Serving(PlotOf(5, IdentityKind::kNone, 0x4CA2F1, kNoMode3A, 11.0), true), 5);
  EXPECT_EQ(links.relinks(), 0);
}

TEST(TrackLinks, APlotWithOnlyAnAddressIsServedByTheTrackCarryingIt) {
  TrackLinks links(60.0);
  links.OnTrack(4, 0x3C0F01, kNoMode3A, 10.0);
  links.OnTrack(9, 0x3C0F02, kNoMode3A, 10.0);
  // Plot identities far beyond the tracks' (the table grows for them).
  EXPECT_EQ(links.Serving(ByAddress(200, 0x3C0F01, 11.0), true), 4);
  EXPECT_EQ(links.Serving(ByAddress(201, 0x3C0F02, 11.0), true), 9);
  // Again (the cached link), and with the identity check's verdict against
  // it: an address needs no check.
  EXPECT_EQ(links.Serving(ByAddress(200, 0x3C0F01, 12.0), false), 4);
  // Only the 24 bits of an address are the tracker's.
  links.OnTrack(11, 0xFF3C0F03, kNoMode3A, 12.0);
  EXPECT_EQ(links.Serving(ByAddress(202, 0x3C0F03, 13.0), true), 11);
  // A track with no address (0) links no plot of address 0.
  links.OnTrack(12, 0, kNoMode3A, 12.0);
  EXPECT_EQ(links.Serving(ByAddress(203, 0, 13.0), true), 203);
  // A negative track index is ignored.
  links.OnTrack(-1, 0x3C0F01, kNoMode3A, 14.0);
  EXPECT_EQ(links.Serving(ByAddress(200, 0x3C0F01, 15.0), true), 4);
  EXPECT_EQ(links.relinks(), 0);
}

TEST(TrackLinks, ACodeLinksOnlyWhileUsableAndUnambiguousAndTheAmbiguityExpires) {
  TrackLinks links(60.0);
  links.OnTrack(0, 0, 04321, 10.0);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 11.0), true), 0);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 11.0), false), 5);  // the identity check holds it ambiguous
  EXPECT_EQ(links.Serving(ByCode(5, kNoMode3A, 11.0), true), 5);
  // A second track claims the code within the window (50 s after the first's
  // last claim): no link until the window after that claim has passed.
  links.OnTrack(1, 0, 04321, 60.0);
  EXPECT_EQ(links.relinks(), 1);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 61.0), true), 5);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 120.0), true), 5);  // the window's last instant
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 120.5), true), 1);  // expired: the latest claimant's
  // A claim after the window of the previous owner's last is a hand-over,
  // not an ambiguity.
  links.OnTrack(2, 0, 04321, 200.0);
  EXPECT_EQ(links.relinks(), 2);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 201.0), true), 2);
  // The owner's own repeated claims never make it ambiguous.
  for (double t = 202.0; t < 230.0; t += 4.0) links.OnTrack(2, 0, 04321, t);
  EXPECT_EQ(links.Serving(ByCode(5, 04321, 231.0), true), 2);
  EXPECT_EQ(links.relinks(), 2);
}

TEST(TrackLinks, RelinksWhenTheTrackerMovesAnAddressOrCode) {
  TrackLinks links(60.0);
  links.OnTrack(0, 0x4CA2F1, 01234, 10.0);
  const Plot by_address = ByAddress(7, 0x4CA2F1, 11.0);
  EXPECT_EQ(links.Serving(by_address, true), 0);
  // The tracker gives the address to track 1: it serves the plot from now on.
  links.OnTrack(1, 0x4CA2F1, 01235, 12.0);
  EXPECT_EQ(links.Serving(by_address, true), 1);
  EXPECT_EQ(links.relinks(), 1);
  // Track 0 coming back with the address takes it back (the tracker's latest word).
  links.OnTrack(0, 0x4CA2F1, 01234, 13.0);
  EXPECT_EQ(links.Serving(by_address, true), 0);
  // Track 0 changes address: the old address links to no track.
  links.OnTrack(0, 0x4CA2F2, 01234, 14.0);
  EXPECT_EQ(links.Serving(by_address, true), 7);
  EXPECT_EQ(links.Serving(ByAddress(7, 0x4CA2F2, 15.0), true), 0);
  // Two tracks claiming one code within the window: ambiguous for the window.
  links.OnTrack(2, 0, 01234, 20.0);
  const Plot by_code = ByCode(8, 01234, 21.0);
  EXPECT_EQ(links.Serving(by_code, true), 8);
  Plot later = by_code;
  later.time_s = 81.0;  // the window after the second claim
  EXPECT_EQ(links.Serving(later, true), 2);
  // A squawk change leaves the old code at once.
  links.OnTrack(2, 0, 01236, 82.0);
  later.time_s = 83.0;
  EXPECT_EQ(links.Serving(later, true), 8);
  EXPECT_EQ(links.Serving(ByCode(8, 01236, 83.0), true), 2);
}

TEST(TrackLinks, CheckpointRoundTripKeepsEveryLink) {
  TrackLinks links(60.0);
  links.OnTrack(0, 0x4CA2F1, 01234, 10.0);
  links.OnTrack(3, 0x400000, kNoMode3A, 10.0);
  links.OnTrack(5, 0, 07000, 10.0);
  links.OnTrack(6, 0x4CA2F1, 07000, 11.0);  // moves the address and makes 7000 ambiguous
  std::vector<double> v;
  StateOut out(&v);
  links.Save(&out);
  TrackLinks back(60.0);
  StateIn in(v);
  ASSERT_TRUE(back.Load(&in));
  EXPECT_TRUE(in.done());
  EXPECT_EQ(back.relinks(), links.relinks());
  for (const Plot& p : {ByAddress(9, 0x4CA2F1, 12.0), ByAddress(9, 0x400000, 12.0), ByCode(9, 07000, 12.0),
                        ByCode(9, 07000, 80.0), ByCode(9, 01234, 12.0)})
    EXPECT_EQ(back.Serving(p, true), links.Serving(p, true));
  EXPECT_EQ(back.Serving(ByAddress(9, 0x4CA2F1, 12.0), true), 6);
  // A damaged section is refused whole, and leaves the links as they were.
  std::vector<double> bad = v;
  bad[0] = 99.0;  // format
  StateIn in_bad(bad);
  EXPECT_FALSE(back.Load(&in_bad));
  EXPECT_EQ(back.Serving(ByAddress(9, 0x4CA2F1, 12.0), true), 6);
}

// Checkpoints no TrackLinks writes: two tracks owning one address, a code
// owned by a track that claims none, a code beyond 7777 (octal), a cut stream.
TEST(TrackLinks, ACheckpointThatBreaksTheRulesIsRefused) {
  auto section = [](std::vector<std::vector<double>> tracks, std::vector<std::vector<double>> codes) {
    std::vector<double> v = {1.0, 0.0, static_cast<double>(tracks.size())};
    for (const auto& t : tracks) v.insert(v.end(), t.begin(), t.end());
    v.push_back(static_cast<double>(codes.size()));
    for (const auto& c : codes) v.insert(v.end(), c.begin(), c.end());
    return v;
  };
  auto loads = [](const std::vector<double>& v) {
    TrackLinks l(60.0);
    StateIn in(v);
    return l.Load(&in);
  };
  const double none = kNoMode3A;
  EXPECT_TRUE(loads(section({{0, 0x4CA2F1, 01234}, {1, 0x4CA2F2, none}}, {{01234, 0, 10.0, kNaN}})));
  EXPECT_FALSE(loads(section({{0, 0x4CA2F1, none}, {1, 0x4CA2F1, none}}, {})));
  EXPECT_FALSE(loads(section({{0, 0x4CA2F1, none}}, {{01234, 0, 10.0, kNaN}})));
  EXPECT_FALSE(loads(section({{0, 0x4CA2F1, 010000}}, {})));
  std::vector<double> cut = section({{0, 0x4CA2F1, 01234}}, {{01234, 0, 10.0, kNaN}});
  cut.pop_back();
  EXPECT_FALSE(loads(cut));
}

}  // namespace
}  // namespace ssrbias
