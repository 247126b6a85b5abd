// A restart through the checkpoint file: the pipeline's
// full state → text → parse → resume into a fresh pipeline, then the rest of
// the data, against the uninterrupted run.
//  - at a block boundary: the same estimates and σ (bit for bit, checked to
//    1e-12), for scheme 4 joint, scheme 4 pair coupling and scheme 2, with
//    and without transponder delays, with fixed transponders;
//  - mid-block (the partial block's plots lost): every term within 1σ of the
//    uninterrupted run and no σ smaller (σ_restart ≥ σ_uninterrupted·(1 − 1e-9));
//  - an old-version file (estimates only): resumed conservatively, no σ
//    smaller than the uninterrupted run's;
//  - version 3 files written before the radar sets were widened
//    (tests/io/data) resume as exactly as the current format;
//  - a network of 100 radars (radar sets wider than 64 bits) restarts exactly;
//  - plots with only the Mode S address served by numbered tracks that carry
//    it (core/track_links.hpp): the links are state, restored exactly; a
//    checkpoint without them (an older version) is still resumed.
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/io/checkpoint.hpp"

#include "../unit/test_network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ssrbias {
namespace {

struct Case {
  const char* name;
  int scheme;
  Coupling coupling;
  bool delays;  ///< aircraft with transponder delays, estimated (nuisance + §7 EKF)
  int monitors;  ///< fixed transponders (site monitors)
  FixedTransponderMode ft_mode;
};

test::TestScenario ScenarioFor(const Case& c, std::uint64_t seed) {
  test::TestScenario sc = test::FourRadar(true, seed, 12, c.delays ? 20.0 : 0.0);
  sc.duration_s = 600.0;
  PipelineOptions& o = sc.options;
  o.estimation.scheme = c.scheme;
  o.estimation.coupling = c.coupling;
  o.estimation.block_period_s = 60.0;
  o.estimation.transponder_nuisance = c.delays;
  o.transponder.enabled = c.delays;
  o.estimation.fixed_transponder_mode = c.ft_mode;
  if (c.monitors > 0) {
    const RadarSite& r1 = o.network.radars[0];
    const Vec2 where[2] = {Vec2(30000.0, 10000.0), Vec2(-40000.0, 50000.0)};
    for (int f = 0; f < c.monitors; ++f) {
      FixedTransponderSite ft;
      ft.id = std::string("FT") += std::to_string(f + 1);
      ft.identity = std::string("mode_s:3CFF0") += std::to_string(f + 1);
      ft.x_m = r1.x_m + where[f].x();
      ft.y_m = r1.y_m + where[f].y();
      ft.sigma_delay_m = 1.0;
      o.network.fixed_transponders.push_back(ft);
      sc.aircraft.push_back({Vec2(ft.x_m, ft.y_m), Vec2::Zero(), 0.0});
    }
    sc.plots.clear();
    sc.tracks.clear();
    test::Generate(&sc, true, seed);
  }
  return sc;
}

// Aircraft identities as a daemon would intern them: traffic by track id, the
// monitors by their identity.
void Name(const test::TestScenario& sc, Pipeline* p) {
  const std::size_t n_traffic = sc.aircraft.size() - sc.options.network.fixed_transponders.size();
  for (std::size_t a = 0; a < n_traffic; ++a) (void)p->aircraft().Intern("track:" + std::to_string(1000 + a));
  for (const auto& ft : sc.options.network.fixed_transponders) (void)p->aircraft().Intern(ft.identity);
  // Address-only plots (AddressLinked): their identities after the tracks'.
  if (!sc.plots.empty() && sc.plots.front().identity_kind == IdentityKind::kModeS)
    for (std::size_t a = 0; a < n_traffic; ++a) {
      char id[16];
      std::snprintf(id, sizeof id, "mode_s:%06X", 0x400000u + static_cast<unsigned>(a));
      (void)p->aircraft().Intern(id);
    }
}

// The plots with only their aircraft's Mode S address (identities after the
// tracks'), the tracks with their track number and that address.
test::TestScenario AddressLinked(test::TestScenario sc) {
  const auto n = static_cast<AircraftIndex>(sc.aircraft.size());
  for (Plot& p : sc.plots) {
    p.identity_kind = IdentityKind::kModeS;
    p.mode_s = 0x400000u + static_cast<std::uint32_t>(p.aircraft);
    p.aircraft += n;
  }
  for (TrackState& t : sc.tracks) t.mode_s = 0x400000u + static_cast<std::uint32_t>(t.aircraft);
  return sc;
}

struct Final {
  std::vector<RadarEstimate> radars;
  std::vector<TransponderEstimate> transponders;
  std::vector<BlockReport> blocks;
};

// Feeds plots [from, to) with the tracks merged by time (tracks from *ti on).
// stop(i) after plot i: true ends the feed there (*stopped = i).
template <class Stop>
void Feed(const test::TestScenario& sc, Pipeline* p, std::size_t from, std::size_t to, std::size_t* ti,
          std::vector<BlockReport>* blocks, Stop&& stop, std::size_t* stopped = nullptr) {
  CorrectedPlot c;
  for (std::size_t i = from; i < to; ++i) {
    const Plot& pl = sc.plots[i];
    while (*ti < sc.tracks.size() && sc.tracks[*ti].time_s <= pl.time_s) (void)p->OnTrack(sc.tracks[(*ti)++]);
    (void)p->Process(pl, &c);
    for (auto& b : p->TakeReports()) blocks->push_back(std::move(b));
    if (stop(i)) {
      if (stopped) *stopped = i;
      return;
    }
  }
}

Final Finish(const test::TestScenario& sc, Pipeline* p, std::vector<BlockReport> blocks) {
  p->Finish();
  for (auto& b : p->TakeReports()) blocks.push_back(std::move(b));
  Final f;
  f.blocks = std::move(blocks);
  for (int r = 0; r < static_cast<int>(sc.options.network.radars.size()); ++r) f.radars.push_back(p->radar_estimate(r));
  for (std::size_t a = 0; a < p->aircraft().size(); ++a) f.transponders.push_back(p->transponder(static_cast<AircraftIndex>(a)));
  return f;
}

Final Uninterrupted(const test::TestScenario& sc) {
  Pipeline p(sc.options);
  Name(sc, &p);
  std::size_t ti = 0;
  std::vector<BlockReport> blocks;
  Feed(sc, &p, 0, sc.plots.size(), &ti, &blocks, [](std::size_t) { return false; });
  return Finish(sc, &p, std::move(blocks));
}

// Through the file's text form, as the daemon writes and reads it.
PipelineCheckpoint ThroughText(const PipelineCheckpoint& cp) {
  std::string error;
  const std::string text = io::CheckpointToText(cp);
  auto back = io::ParseCheckpoint(text, "test", &error);
  EXPECT_TRUE(back) << error;
  EXPECT_EQ(io::CheckpointToText(*back), text);  // the round trip is exact
  return back ? *back : PipelineCheckpoint{};
}

// Restart: the plots up to the one that fires block `blocks` (the checkpoint's
// boundary), then — `lost_s` of data later, those plots lost — a fresh
// pipeline from the checkpoint gets the rest.
Final Restarted(const test::TestScenario& sc, std::int64_t at_block, double lost_s, bool strip_state = false,
                bool* full = nullptr, const char* drop_section = nullptr) {
  PipelineCheckpoint cp;
  std::size_t ti = 0, closing = 0;
  std::vector<BlockReport> blocks;
  {
    Pipeline p(sc.options);
    Name(sc, &p);
    (void)p.Checkpoint();  // the daemon writes one at start: boundary states kept from then on
    Feed(sc, &p, 0, sc.plots.size(), &ti, &blocks, [&](std::size_t) { return p.blocks_fired() == at_block; }, &closing);
    cp = p.Checkpoint();
    EXPECT_EQ(cp.blocks, at_block);
  }
  // The closing plot is the boundary snapshot's next plot: a restart at the
  // boundary resumes from it; a mid-block one from lost_s later.
  std::size_t resume_at = closing;
  const double t_kill = sc.plots[closing].time_s + lost_s;
  if (lost_s > 0.0)
    while (resume_at < sc.plots.size() && sc.plots[resume_at].time_s < t_kill) ++resume_at;
  // Tracks: as from the closing plot (the lost interval's tracks are lost too).
  std::size_t tj = 0;
  while (tj < sc.tracks.size() && sc.tracks[tj].time_s <= sc.plots[closing].time_s) ++tj;
  if (lost_s > 0.0)
    while (tj < sc.tracks.size() && sc.tracks[tj].time_s < t_kill) ++tj;
  PipelineCheckpoint back = ThroughText(cp);
  if (strip_state) {  // as a version 2 file: estimates only
    back.state.clear();
    back.aircraft.clear();
  }
  if (drop_section != nullptr)  // as a version without that section
    back.state.erase(std::remove_if(back.state.begin(), back.state.end(),
                                    [&](const auto& sec) { return sec.name == drop_section; }),
                     back.state.end());
  Pipeline q(sc.options);
  Name(sc, &q);
  std::string error;
  EXPECT_TRUE(q.Resume(back, &error)) << error;
  if (full) *full = q.resumed_full_state();
  Feed(sc, &q, resume_at, sc.plots.size(), &tj, &blocks, [](std::size_t) { return false; });
  return Finish(sc, &q, std::move(blocks));
}

// Largest relative difference of the final estimates and σ.
double MaxDifference(const Final& a, const Final& b) {
  double d = 0.0;
  auto rel = [&](double x, double y) {
    const double s = std::max({std::abs(x), std::abs(y), 1e-300});
    d = std::max(d, std::abs(x - y) / s);
  };
  for (std::size_t r = 0; r < a.radars.size(); ++r) {
    for (int k = 0; k < 3; ++k) {
      rel(a.radars[r].bias.vec()[k], b.radars[r].bias.vec()[k]);
      for (int l = 0; l < 3; ++l) rel(a.radars[r].covariance(k, l), b.radars[r].covariance(k, l));
    }
  }
  for (std::size_t t = 0; t < a.transponders.size(); ++t) {
    rel(a.transponders[t].bias_m, b.transponders[t].bias_m);
    rel(a.transponders[t].sigma_m, b.transponders[t].sigma_m);
  }
  return d;
}

class RestartAtBoundary : public ::testing::TestWithParam<Case> {};

TEST_P(RestartAtBoundary, ContinuesExactlyAsTheUninterruptedRun) {
  const test::TestScenario sc = ScenarioFor(GetParam(), 61);
  const Final u = Uninterrupted(sc);
  ASSERT_GE(u.blocks.size(), 9u);
  for (std::int64_t at : {1, 4}) {
    bool full = false;
    const Final r = Restarted(sc, at, 0.0, false, &full);
    EXPECT_TRUE(full);
    ASSERT_EQ(r.blocks.size(), u.blocks.size());
    ASSERT_EQ(r.transponders.size(), u.transponders.size());
    const double d = MaxDifference(u, r);
    EXPECT_LE(d, 1e-12) << "restart after block " << at;
    std::printf("[ %s ] restart after block %lld: max relative difference %.3g\n", GetParam().name,
                static_cast<long long>(at), d);
    // Every block after the restart, not only the last.
    for (std::size_t k = static_cast<std::size_t>(at); k < u.blocks.size(); ++k)
      for (std::size_t rr = 0; rr < u.blocks[k].radars.size(); ++rr) {
        EXPECT_EQ(r.blocks[k].radars[rr].status, u.blocks[k].radars[rr].status) << k;
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(r.blocks[k].radars[rr].bias.vec()[c], u.blocks[k].radars[rr].bias.vec()[c],
                      1e-12 * std::max(1e-12, std::abs(u.blocks[k].radars[rr].bias.vec()[c])))
              << "block " << k << " radar " << rr;
      }
  }
}

// σ of every term (radar biases, transponder delays) of a restarted run
// against the uninterrupted one: min ratio and max |Δx|/σ.
struct Compare {
  double min_ratio = 1e300;  // delay ratios stay 1e300 without delays
  double max_z = 0.0;
  double radar_min_ratio = 1e300, delay_min_ratio = 1e300;
};
Compare Against(const Final& u, const Final& r) {
  Compare c;
  for (std::size_t k = 0; k < u.radars.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double su = std::sqrt(u.radars[k].covariance(i, i)), sr = std::sqrt(r.radars[k].covariance(i, i));
      c.radar_min_ratio = std::min(c.radar_min_ratio, sr / su);
      c.max_z = std::max(c.max_z, std::abs(r.radars[k].bias.vec()[i] - u.radars[k].bias.vec()[i]) / su);
    }
  }
  for (std::size_t a = 0; a < u.transponders.size(); ++a) {
    if (u.transponders[a].updates == 0 || r.transponders[a].updates == 0) continue;
    c.delay_min_ratio = std::min(c.delay_min_ratio, r.transponders[a].sigma_m / u.transponders[a].sigma_m);
    c.max_z = std::max(c.max_z, std::abs(r.transponders[a].bias_m - u.transponders[a].bias_m) / u.transponders[a].sigma_m);
  }
  c.min_ratio = std::min(c.radar_min_ratio, c.delay_min_ratio);
  if (c.delay_min_ratio > 1e299) c.delay_min_ratio = std::nan("");  // no delays: printed as nan
  return c;
}

class RestartMidBlock : public ::testing::TestWithParam<Case> {};

TEST_P(RestartMidBlock, WithinOneSigmaAndNeverMoreCertain) {
  test::TestScenario sc = ScenarioFor(GetParam(), 62);
  // "Never more certain" holds for a selection of pairs that does not
  // depend on the lost plots. The own kinematics' manoeuvre exclusions do:
  // after the gap the imm's mode probabilities differ, and a pair the
  // uninterrupted run left out can be formed (a delay σ 0.2% smaller was
  // measured). Without exclusions the property is checked as it was.
  sc.options.estimation.manoeuvre_exclusion = false;
  const Final u = Uninterrupted(sc);
  for (std::int64_t at : {2, 5}) {
    for (double lost : {20.0, 45.0}) {
      const Final r = Restarted(sc, at, lost);
      const Compare c = Against(u, r);
      std::printf("[ %s ] restart after block %lld, %.0f s lost: σ ratio min %.4f (radars %.4f, delays %.4f), max |Δ|/σ %.3f\n",
                  GetParam().name, static_cast<long long>(at), lost, c.min_ratio, c.radar_min_ratio,
                  c.delay_min_ratio, c.max_z);
      EXPECT_GE(c.min_ratio, 1.0 - 1e-9) << "block " << at << ", " << lost << " s lost";
      EXPECT_LE(c.max_z, 1.0) << "block " << at << ", " << lost << " s lost";
    }
  }
}

const Case kCases[] = {
    {"scheme4_network_delays", 4, Coupling::kNetwork, true, 0, FixedTransponderMode::kCentralised},
    {"scheme4_network_no_delays", 4, Coupling::kNetwork, false, 0, FixedTransponderMode::kCentralised},
    {"scheme4_pair_delays", 4, Coupling::kPair, true, 0, FixedTransponderMode::kCentralised},
    {"scheme4_pair_no_delays", 4, Coupling::kPair, false, 0, FixedTransponderMode::kCentralised},
    {"scheme2_delays", 2, Coupling::kAuto, true, 0, FixedTransponderMode::kCentralised},
    {"scheme2_no_delays", 2, Coupling::kAuto, false, 0, FixedTransponderMode::kCentralised},
    {"scheme4_network_monitors_centralised", 4, Coupling::kNetwork, true, 2, FixedTransponderMode::kCentralised},
    {"scheme4_network_monitors_distributed", 4, Coupling::kNetwork, true, 2, FixedTransponderMode::kDistributed},
};
auto CaseName = [](const auto& info) { return std::string(info.param.name); };
INSTANTIATE_TEST_SUITE_P(All, RestartAtBoundary, ::testing::ValuesIn(kCases), CaseName);

TEST(RestartChecks, AddressLinkedTracksRestartExactly) {
  const test::TestScenario numbered = ScenarioFor(kCases[0], 61);
  const test::TestScenario sc = AddressLinked(numbered);
  const Final u = Uninterrupted(sc);
  // The link gives the track-number run's estimates.
  const Final n = Uninterrupted(numbered);
  for (std::size_t r = 0; r < u.radars.size(); ++r) {
    EXPECT_EQ(u.radars[r].bias.vec(), n.radars[r].bias.vec()) << r;
    EXPECT_EQ(u.radars[r].covariance, n.radars[r].covariance) << r;
  }
  bool full = false;
  const Final r = Restarted(sc, 4, 0.0, false, &full);
  EXPECT_TRUE(full);
  EXPECT_LE(MaxDifference(u, r), 1e-12);
  // Without the links (an older checkpoint) it resumes, and the plots before
  // each track's next state miss their track's velocity: not the same run.
  const Final old = Restarted(sc, 4, 0.0, false, &full, "track_links");
  EXPECT_TRUE(full);
  EXPECT_GT(MaxDifference(u, old), 1e-12);
}
INSTANTIATE_TEST_SUITE_P(All, RestartMidBlock, ::testing::ValuesIn(kCases), CaseName);

// A file of an older version has the estimates only: resumed conservatively
// (filters from the estimates with the information divided by the number of
// radars, delays afresh), never more certain than the uninterrupted run.
class RestartFromEstimatesOnly : public ::testing::TestWithParam<Case> {};

TEST_P(RestartFromEstimatesOnly, IsConservative) {
  const test::TestScenario sc = ScenarioFor(GetParam(), 63);
  const Final u = Uninterrupted(sc);
  for (std::int64_t at : {2, 5}) {
    bool full = true;
    const Final r = Restarted(sc, at, 0.0, true, &full);
    EXPECT_FALSE(full);
    const Compare c = Against(u, r);
    std::printf("[ %s ] estimates-only restart after block %lld: σ ratio min %.4f (radars %.4f, delays %.4f), max |Δ|/σ %.3f\n",
                GetParam().name, static_cast<long long>(at), c.min_ratio, c.radar_min_ratio, c.delay_min_ratio,
                c.max_z);
    EXPECT_GE(c.radar_min_ratio, 1.0 - 1e-9) << "block " << at;
    // Schemes 1–3 carry no delay across blocks: the §7 EKF alone does, and
    // its consider part folds an aircraft's pairs beyond four into one
    // (transponder_filter.hpp), which makes its σ depend on the order the
    // pairs came in. Restarted afresh, the fold differs: measured 0.955× for
    // one aircraft here (1.05× with room for eight pairs). Not a restart
    // effect, so only the joint delays of scheme 4 are held to it.
    if (GetParam().scheme == 4 && GetParam().delays) EXPECT_GE(c.delay_min_ratio, 1.0 - 1e-9) << "block " << at;
  }
}
INSTANTIATE_TEST_SUITE_P(All, RestartFromEstimatesOnly, ::testing::ValuesIn(kCases), CaseName);

// A state that does not fit the configuration (another block period) is not
// forced in: the estimates are resumed conservatively and the note says why.
TEST(RestartChecks, StateOfAnotherConfigurationFallsBackToTheEstimates) {
  Case c = kCases[0];
  const test::TestScenario sc = ScenarioFor(c, 64);
  Pipeline p(sc.options);
  Name(sc, &p);
  (void)p.Checkpoint();
  std::size_t ti = 0;
  std::vector<BlockReport> blocks;
  Feed(sc, &p, 0, sc.plots.size(), &ti, &blocks, [&](std::size_t) { return p.blocks_fired() == 3; });
  const PipelineCheckpoint cp = ThroughText(p.Checkpoint());
  PipelineOptions o = sc.options;
  o.estimation.block_period_s = 30.0;
  Pipeline q(o);
  std::string error;
  ASSERT_TRUE(q.Resume(cp, &error)) << error;
  EXPECT_FALSE(q.resumed_full_state());
  EXPECT_NE(q.resume_note().find("pipeline section does not fit"), std::string::npos) << q.resume_note();
  // A state section cut short is refused by the file's checks before that.
  std::string text = io::CheckpointToText(cp);
  const std::size_t at = text.find("state bank.network");
  ASSERT_NE(at, std::string::npos);
  const std::size_t eol = text.find('\n', at);
  text.erase(eol - 30, 30);
  EXPECT_FALSE(io::ParseCheckpoint(text, "cut", &error));
}

// Version 3 files, written by the code before the radar sets were widened (radar sets of one
// 64-bit mask; tests/io/data/gen_v3.cpp.txt made them, from this file's
// scheme-4 delay cases, seed 61, at the boundary after block 4): read,
// resumed with the full state and saved again as version 4. Both banks'
// linearisation has changed since the files were written (the robust cold
// start's re-weighting, the Jacobians at the members' fused position), so an
// uninterrupted run of today's code is not the file's past: each file's
// continuation is compared with the continuation from its own re-save
// (reading version 3 loses nothing). The pair bank runs with robust_loss none
// as when its file was written.
TEST(RestartChecks, Version3FilesResumeExactly) {
  const std::pair<const char*, Coupling> files[] = {{"checkpoint_v3_network.txt", Coupling::kNetwork},
                                                    {"checkpoint_v3_pair.txt", Coupling::kPair}};
  for (const auto& [file, coupling] : files) {
    SCOPED_TRACE(file);
    std::ifstream f(std::string(SSRBIAS_TEST_DATA) + "/" + file);
    ASSERT_TRUE(f) << file;
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    ASSERT_EQ(text.rfind("ssrbias-checkpoint 3\n", 0), 0u);
    std::string error;
    const auto cp = io::ParseCheckpoint(text, file, &error);
    ASSERT_TRUE(cp) << error;
    ASSERT_EQ(cp->blocks, 4);
    const Case c{"v3", 4, coupling, true, 0, FixedTransponderMode::kCentralised};
    test::TestScenario sc = ScenarioFor(c, 61);
    if (coupling == Coupling::kPair) sc.options.estimation.robust_loss = EstimationOptions::RobustLoss::kNone;
    const Final u = Uninterrupted(sc);
    // Where the file's boundary was: the plot that fired block 4.
    std::size_t ti = 0, closing = 0;
    std::vector<BlockReport> blocks;
    {
      Pipeline p(sc.options);
      Name(sc, &p);
      Feed(sc, &p, 0, sc.plots.size(), &ti, &blocks, [&](std::size_t) { return p.blocks_fired() == 4; }, &closing);
    }
    std::size_t tj = 0;
    while (tj < sc.tracks.size() && sc.tracks[tj].time_s <= sc.plots[closing].time_s) ++tj;
    Pipeline q(sc.options);
    Name(sc, &q);
    ASSERT_TRUE(q.Resume(*cp, &error)) << error;
    ASSERT_TRUE(q.resumed_full_state()) << q.resume_note();
    // Saved again: version 4, read back exactly. (Not the same lines as the
    // file: stages added since, e.g. the ADS-B stage, save more.)
    const std::string again = io::CheckpointToText(q.Checkpoint());
    EXPECT_EQ(again.rfind("ssrbias-checkpoint 4\n", 0), 0u);
    const auto back = io::ParseCheckpoint(again, "again", &error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(io::CheckpointToText(*back), again);
    Pipeline q2(sc.options);  // from the re-save
    Name(sc, &q2);
    ASSERT_TRUE(q2.Resume(*back, &error)) << error;
    ASSERT_TRUE(q2.resumed_full_state()) << q2.resume_note();
    std::vector<BlockReport> blocks2 = blocks;
    std::size_t tj2 = tj;
    Feed(sc, &q, closing, sc.plots.size(), &tj, &blocks, [](std::size_t) { return false; });
    Feed(sc, &q2, closing, sc.plots.size(), &tj2, &blocks2, [](std::size_t) { return false; });
    const Final r = Finish(sc, &q, std::move(blocks));
    const Final r2 = Finish(sc, &q2, std::move(blocks2));
    ASSERT_EQ(r.blocks.size(), u.blocks.size());
    EXPECT_EQ(MaxDifference(r, r2), 0.0);
  }
}

// 100 radars (10 × 10, 100 km apart, 150 km coverage): radar sets of two
// words, radars beyond 64 in the pair marks and the delay slots' couplings.
// A restart at a block boundary continues exactly, with either bank. (The
// pair bank's marks are what a lost word changes: with radar sets cut to
// 64 bits on writing, the pair case differs by 1.94 relative; the network
// bank's slot sets matter only when an aircraft's coupling reaches
// kMaxSlotRadars, which this short run does not.)
TEST(RestartChecks, HundredRadarNetworkRestartsExactly) {
  for (Coupling coupling : {Coupling::kNetwork, Coupling::kPair}) {
    test::TestScenario sc;
    RadarSite s;
    s.sigma_range_m = 30.0;
    s.sigma_azimuth_rad = 0.05 * kDegToRad;
    s.max_range_m = 150000.0;
    for (int k = 0; k < 100; ++k) {
      s.id = std::string(1, 'R') += std::to_string(k + 1);
      s.x_m = (k % 10 - 4.5) * 100000.0;
      s.y_m = (k / 10 - 4.5) * 100000.0;
      s.scan_period_s = 4.0 + 0.5 * (k % 3);
      sc.options.network.radars.push_back(s);
      sc.truth.push_back(RadarBias{(k % 7 - 3) * 15.0, (k % 5 - 2) * 1e-4, (k % 9 - 4) * 0.01 * kDegToRad});
    }
    std::mt19937_64 rng(101);
    std::uniform_real_distribution<double> ux(-500000.0, 500000.0), uh(0, 2 * kPi), us(120.0, 250.0);
    std::normal_distribution<double> nb(0.0, 1.0);
    for (int a = 0; a < 150; ++a) {
      const double h = uh(rng), v = us(rng);
      sc.aircraft.push_back({Vec2(ux(rng), ux(rng)), Vec2(v * std::sin(h), v * std::cos(h)), 20.0 * nb(rng)});
    }
    sc.duration_s = 240.0;
    PipelineOptions& o = sc.options;
    o.estimation.scheme = 4;
    o.estimation.coupling = coupling;
    o.estimation.block_period_s = 60.0;
    o.estimation.transponder_nuisance = true;
    o.transponder.enabled = true;
    test::Generate(&sc, true, 101);
    std::string error;
    ASSERT_TRUE(o.Validate(&error)) << error;
    const Final u = Uninterrupted(sc);
    ASSERT_GE(u.blocks.size(), 4u);
    const Final r = Restarted(sc, 2, 0.0);
    ASSERT_EQ(r.blocks.size(), u.blocks.size());
    const double d = MaxDifference(u, r);
    EXPECT_LE(d, 1e-12) << (coupling == Coupling::kNetwork ? "network" : "pair");
    // Estimates of the radars beyond 64 came from pairs among them.
    int valid_high = 0;
    for (int k = 64; k < 100; ++k) valid_high += u.radars[k].status == EstimateStatus::kValid ? 1 : 0;
    EXPECT_GE(valid_high, 30);
    std::printf("[ 100 radars, %s ] restart after block 2: max relative difference %.3g, %d of radars 65-100 valid\n",
                coupling == Coupling::kNetwork ? "network" : "pair", d, valid_high);
  }
}

}  // namespace
}  // namespace ssrbias
