// The track-linking rule (core/track_links.hpp) on the ASTERIX path end to
// end (the rule itself: tests/unit/track_links_test.cpp): CAT048 plots that
// carry only the Mode S address and CAT062 tracks that carry the track number
// and the address give the estimates of a run whose plots carry the track
// number, and the served-plot counter equals the plot count. Data: the shipped
// time_bias_4radar scenario, simulated.
#include "ssrbias/core/track_links.hpp"

#include "../common/track_link_feed.hpp"
#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/io/asterix_feed.hpp"

#include <gtest/gtest.h>

#include <charconv>

namespace ssrbias {
namespace {

std::uint32_t Parse(const std::string& text, int base) {
  std::uint32_t v = 0;
  (void)std::from_chars(text.data(), text.data() + text.size(), v, base);
  return v;
}

TEST(TrackLinkAsterix, AddressOnlyPlotsAndNumberedTracksGiveTheTrackNumberRun) {
  const sim::SimOutput out = test::SimulateShipped("time_bias_4radar");
  const NetworkOptions& network = out.options.network;
  // The CAT048 plots and CAT062 tracks of the run, through the feed.
  AircraftRegistry registry;
  io::AsterixFeed feed("sim", network, &registry);
  test::Feed asterix;
  std::vector<AircraftIndex> track_of_plot;  // the interned track of each plot's aircraft (reference run)
  std::vector<AircraftIndex> track_index(out.aircraft.size(), kNoAircraft);
  test::ForEachMerged(
      out,
      [&](std::size_t k) {
        const TrackState& t = out.tracks[k];
        const auto& spec = out.aircraft[static_cast<std::size_t>(t.aircraft)].spec;
        io::asterix::Record r;
        r.category = io::asterix::Category::kCat062;
        r.time_s = t.time_s;
        r.cat062.time_of_day_s = t.time_s;
        r.cat062.vx_mps = t.vx_mps;
        r.cat062.vy_mps = t.vy_mps;
        r.cat062.track_number = static_cast<std::uint16_t>(Parse(spec.track_id, 10));
        r.cat062.aircraft_address = Parse(spec.mode_s, 16);
        ASSERT_EQ(feed.Take(r), io::AsterixFeed::Kind::kTrack);
        const TrackState& got = feed.track().record.track;
        EXPECT_EQ(registry.Name(got.aircraft), "track:" + spec.track_id);
        EXPECT_EQ(got.mode_s, Parse(spec.mode_s, 16));
        track_index[static_cast<std::size_t>(t.aircraft)] = got.aircraft;
        asterix.Add(got);
      },
      [&](std::size_t i) {
        const Plot& p = out.plots[i];
        const RadarSite& site = network.radars[static_cast<std::size_t>(p.radar)];
        io::asterix::Record r;
        r.category = io::asterix::Category::kCat048;
        r.time_s = p.time_s;
        r.cat048.source = io::asterix::DataSource{static_cast<std::uint8_t>(site.sac), static_cast<std::uint8_t>(site.sic)};
        r.cat048.time_of_day_s = p.time_s;
        r.cat048.range_m = p.range_m;
        r.cat048.azimuth_deg = p.azimuth_rad * kRadToDeg;
        if (std::isfinite(p.flight_level)) r.cat048.flight_level = p.flight_level;
        r.cat048.aircraft_address = Parse(out.aircraft[static_cast<std::size_t>(p.aircraft)].spec.mode_s, 16);
        r.cat048.track_number = static_cast<std::uint16_t>(100 + p.aircraft);  // the radar's own: never a link
        ASSERT_EQ(feed.Take(r), io::AsterixFeed::Kind::kPlot);
        const Plot& got = feed.plot().record.plot;
        EXPECT_EQ(got.identity_kind, IdentityKind::kModeS);
        asterix.Add(got);
        track_of_plot.push_back(track_index[static_cast<std::size_t>(p.aircraft)]);
      });
  // The reference: the same decoded plots under the track number of their
  // aircraft's track (as a plot carrying the tracker's number interns).
  test::Feed numbered = asterix;
  std::size_t i = 0;
  for (test::Feed::Item& it : numbered.items) {
    if (it.is_track) continue;
    ASSERT_GE(track_of_plot[i], 0) << "a plot before its aircraft's first track";
    it.plot.aircraft = track_of_plot[i++];
    it.plot.identity_kind = IdentityKind::kTrack;
  }
  auto pipeline = [&] {
    auto p = std::make_unique<Pipeline>(out.options);
    for (std::size_t a = 0; a < registry.size(); ++a) (void)p->aircraft().Intern(registry.Name(static_cast<AircraftIndex>(a)));
    return p;
  };
  auto pa = pipeline(), pn = pipeline();
  const test::LinkedRun by_address = test::Run(asterix, pa.get());
  const test::LinkedRun by_number = test::Run(numbered, pn.get());
  test::ExpectSameRun(by_address, by_number);
  for (std::size_t r = 0; r < by_address.served.size(); ++r) EXPECT_EQ(by_address.served[r], by_address.plots[r]) << r;
  EXPECT_EQ(by_address.tracks_rejected, 0);
  // Without the tracks the estimates differ: the feed reached the estimate.
  test::Feed no_tracks;
  for (const test::Feed::Item& it : asterix.items)
    if (!it.is_track) no_tracks.Add(it.plot);
  auto p0 = pipeline();
  const test::LinkedRun untracked = test::Run(no_tracks, p0.get());
  EXPECT_NE(untracked.estimates[0].bias.range_bias_m, by_address.estimates[0].bias.range_bias_m);
  for (const std::int64_t s : untracked.served) EXPECT_EQ(s, 0);
}

}  // namespace
}  // namespace ssrbias
