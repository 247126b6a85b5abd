// The track-linking rule on the DDS path (dds/mapping.hpp → the core):
// Plot samples that carry only the Mode S address, as a CAT048-fed front-end
// publishes them, and TrackState samples with the track number and the
// address, as the tracker publishes them, give the estimates of a run whose
// plots carry the track number; the served-plot counter equals the plot
// count. Every sample goes through CDR as on the wire. Data: the shipped
// time_bias_4radar scenario, simulated.
#include "ssrbias/dds/mapping.hpp"

#include "../common/track_link_feed.hpp"
#include "cdr_round_trip.hpp"

#include <gtest/gtest.h>

namespace ssrbias::dds {
namespace {


// The run's samples mapped into *p's registry; plots_with_number: the plots
// carry their aircraft's track number too.
test::Feed Samples(const sim::SimOutput& out, bool plots_with_number, Pipeline* p) {
  const NetworkOptions& network = out.options.network;
  test::Feed feed;
  test::ForEachMerged(
      out,
      [&](std::size_t k) {
        const TrackState& t = out.tracks[k];
        const auto& spec = out.aircraft[static_cast<std::size_t>(t.aircraft)].spec;
        msg::TrackState m;
        ASSERT_EQ(ToMsg(t, Identity{spec.track_id, spec.mode_s, {}}, &m), EdgeError::kNone);
        TrackState got;
        FromMsg(CdrRoundTrip<msg::TrackStatePubSubType>(m), &p->aircraft(), &got);
        EXPECT_EQ(p->aircraft().Name(got.aircraft), "track:" + spec.track_id);
        feed.Add(got);
      },
      [&](std::size_t i) {
        const Plot& pl = out.plots[i];
        const auto& spec = out.aircraft[static_cast<std::size_t>(pl.aircraft)].spec;
        msg::Plot m;
        const Identity id{plots_with_number ? spec.track_id : std::string(), spec.mode_s, {}};
        ASSERT_EQ(ToMsg(pl, network.radars[static_cast<std::size_t>(pl.radar)].id, id, &m), EdgeError::kNone);
        Plot got;
        ASSERT_EQ(FromMsg(CdrRoundTrip<msg::PlotPubSubType>(m), -1, network, &p->aircraft(), &got), EdgeError::kNone);
        EXPECT_EQ(got.identity_kind, plots_with_number ? IdentityKind::kTrack : IdentityKind::kModeS);
        feed.Add(got);
      });
  return feed;
}

TEST(TrackLinkDds, AddressOnlyPlotsAndNumberedTracksGiveTheTrackNumberRun) {
  const sim::SimOutput out = test::SimulateShipped("time_bias_4radar");
  Pipeline by_address_p(out.options), by_number_p(out.options);
  const test::Feed by_address_feed = Samples(out, false, &by_address_p);
  const test::Feed by_number_feed = Samples(out, true, &by_number_p);
  const test::LinkedRun by_address = test::Run(by_address_feed, &by_address_p);
  const test::LinkedRun by_number = test::Run(by_number_feed, &by_number_p);
  test::ExpectSameRun(by_address, by_number);
  for (std::size_t r = 0; r < by_address.served.size(); ++r) EXPECT_EQ(by_address.served[r], by_address.plots[r]) << r;
  EXPECT_EQ(by_address.tracks_rejected, 0);
}

}  // namespace
}  // namespace ssrbias::dds
