// The per-plot path allocates nothing in steady state (docs/design.md), also on a
// radar network with the joint filter: counted with a replaced global
// operator new, armed only around the Process() calls that do not close a
// block (the block path may allocate). Its own executable: the replacement
// must not count in the other tests.
#include "ssrbias/core/pipeline.hpp"
#include "test_scenario.hpp"

#include <gtest/gtest.h>

// The shared replacement: every form of operator new and delete. A partial
// one (only new(size_t) and two deletes, as this file had) lets the nothrow
// new of std::stable_sort's buffer come from the runtime and go back through
// our free(): AddressSanitizer's alloc-dealloc-mismatch.
#include "../common/counting_new.hpp"

namespace ssrbias {
namespace {

class SteadyState : public ::testing::TestWithParam<int> {};

TEST_P(SteadyState, PerPlotPathAllocatesNothing) {
  test::TestScenario sc;
  RadarSite s;
  const double xy[4][2] = {{-100000, -100000}, {100000, -100000}, {100000, 100000}, {-100000, 100000}};
  for (int r = 0; r < 4; ++r) {
    s.id = std::string(1, 'R') += std::to_string(r + 1);
    s.x_m = xy[r][0];
    s.y_m = xy[r][1];
    s.scan_period_s = 4.0 + 0.5 * r;
    sc.options.network.radars.push_back(s);
  }
  sc.truth.assign(4, RadarBias{50.0, 1e-4, 5e-4});
  for (int k = 0; k < 30; ++k)
    sc.aircraft.push_back({Vec2(-200000.0 + 13000.0 * k, 150000.0 - 9000.0 * k), Vec2(120.0 + k, -80.0 + 3 * k), 0.0});
  sc.duration_s = 600.0;
  test::Generate(&sc, true, 9);
  PipelineOptions o = sc.options;
  const int variant = GetParam();
  // 3, 4: the identity check judging every plot (track number with Mode S
  // address and Mode 3/A code; Mode 3/A code alone).
  for (Plot& pl : sc.plots) {
    if (variant == 3) {
      pl.identity_kind = IdentityKind::kTrack;
      pl.mode_s = 0x400000u + static_cast<std::uint32_t>(pl.aircraft);
      pl.mode_3a = static_cast<std::uint16_t>(01000 + pl.aircraft);
    } else if (variant == 4) {
      pl.identity_kind = IdentityKind::kMode3A;
      pl.mode_3a = static_cast<std::uint16_t>(01000 + pl.aircraft);
    } else if (variant == 5) {
      // 5: plots with the address only, linked to the tracks (track numbers
      // 0…29) that carry it (core/track_links.hpp).
      pl.identity_kind = IdentityKind::kModeS;
      pl.mode_s = 0x400000u + static_cast<std::uint32_t>(pl.aircraft);
      pl.aircraft += 30;
    }
  }
  if (variant == 5)
    for (TrackState& t : sc.tracks) t.mode_s = 0x400000u + static_cast<std::uint32_t>(t.aircraft);
  o.estimation.scheme = variant == 2 ? 2 : 4;
  o.estimation.coupling = variant == 1 ? Coupling::kPair : Coupling::kAuto;
  // Allocations on the per-plot path in steady state, block path excluded.
  const auto count = [&sc, variant](const PipelineOptions& options, long* steady_plots) {
    Pipeline p(options);
    std::size_t ti = 0;
    CorrectedPlot c;
    long plots = 0;
    g_allocations = 0;
    for (const auto& pl : sc.plots) {
      while (ti < sc.tracks.size() && sc.tracks[ti].time_s <= pl.time_s) p.OnTrack(sc.tracks[ti++]);
      const bool steady = pl.time_s > 150.0;  // every aircraft seen, first blocks done
      const std::int64_t before = p.blocks_fired();
      g_counting = steady;
      const long a0 = g_allocations.load();
      (void)p.Process(pl, &c);
      g_counting = false;
      if (p.blocks_fired() != before) g_allocations = a0;  // this plot ran the block path
      if (steady) ++plots;
    }
    p.Finish();
    EXPECT_EQ(p.radar_estimate(0).status, EstimateStatus::kValid);
    if (variant == 5) {
      EXPECT_GT(p.radar_health()[0].plots_served_by_track, 1000);
    }
    *steady_plots = plots;
    return g_allocations.load();
  };
  long plots = 0;
  const long allocations = count(o, &plots);
  EXPECT_GT(plots, 5000);
  // Variant 3's plots carry a Mode S address, so they also go through the
  // ADS-B stage (adsb.enabled, no reports: every plot waits in its queue for
  // a report, max_gap_s): its ring does not allocate either.
  EXPECT_TRUE(o.adsb.enabled);
  EXPECT_EQ(allocations, 0) << "variant " << variant;
}

std::string VariantName(const ::testing::TestParamInfo<int>& i) {
  static const char* const kNames[] = {"network", "pair", "scheme2", "network_identity_track",
                                       "network_identity_mode_3a", "network_address_linked_track"};
  return kNames[i.param];
}
INSTANTIATE_TEST_SUITE_P(Couplings, SteadyState, ::testing::Values(0, 1, 2, 3, 4, 5), VariantName);

}  // namespace
}  // namespace ssrbias
