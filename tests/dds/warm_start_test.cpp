// The service's state.checkpoint (warm_start.hpp): first save, resume, a bad
// file moved aside, an unwritable directory refused at start, save failures
// counted.
#include "ssrbias/dds/warm_start.hpp"

#include "ssrbias/io/checkpoint.hpp"
#include "ssrbias/io/config.hpp"

#include "../unit/test_scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ssrbias::dds {
namespace {

namespace fs = std::filesystem;

class WarmStartTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ssrbias_warm_start_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "state.ckpt").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A pipeline fed the first five minutes of the test scenario (four blocks).
  void Feed(Pipeline* p) const {
    std::size_t ti = 0;
    for (const auto& pl : sc_.plots) {
      if (pl.time_s >= 300.0) break;
      while (ti < sc_.tracks.size() && sc_.tracks[ti].time_s <= pl.time_s) p->OnTrack(sc_.tracks[ti++]);
      (void)p->Process(pl, nullptr);
    }
  }
  // The test scenario's aircraft are not named: name them in index order.
  void Name(Pipeline* p) const {
    for (std::size_t a = 0; a < sc_.aircraft.size(); ++a) p->aircraft().Intern(std::to_string(a));
  }

  test::TestScenario sc_ = test::PaperLike(true, 51, 50.0);
  fs::path dir_;
  std::string path_;
};

TEST_F(WarmStartTest, OffWithoutAPath) {
  WarmStart w("");
  Pipeline p(sc_.options);
  EXPECT_EQ(w.Start(&p), WarmStart::Outcome::kOff);
  w.Save(p);
  EXPECT_FALSE(w.enabled());
  EXPECT_EQ(w.failures(), 0);
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(WarmStartTest, NoFileStartsFromNoEstimateAndWritesOneAtOnce) {
  WarmStart w(path_);
  Pipeline p(sc_.options);
  Name(&p);
  EXPECT_EQ(w.Start(&p), WarmStart::Outcome::kNone);
  std::string error;
  const auto cp = io::LoadCheckpoint(path_, &error);
  ASSERT_TRUE(cp) << error;
  EXPECT_EQ(cp->blocks, 0);
}

TEST_F(WarmStartTest, ResumesTheSavedStateInFull) {
  Pipeline before(sc_.options);
  Name(&before);
  {
    WarmStart w(path_);
    ASSERT_EQ(w.Start(&before), WarmStart::Outcome::kNone);
    Feed(&before);
    ASSERT_EQ(before.blocks_fired(), 4);
    w.Save(before);
    EXPECT_EQ(w.failures(), 0);
  }
  Pipeline after(sc_.options);
  Name(&after);
  WarmStart w(path_);
  EXPECT_EQ(w.Start(&after), WarmStart::Outcome::kResumedFull);
  EXPECT_TRUE(after.resumed_full_state());
  for (RadarIndex r = 0; r < 2; ++r) {
    EXPECT_EQ(after.radar_estimate(r).bias.vec(), before.radar_estimate(r).bias.vec());
    EXPECT_EQ(after.radar_estimate(r).covariance, before.radar_estimate(r).covariance);
  }
}

TEST_F(WarmStartTest, AnUnusableFileIsMovedAsideAndTheServiceStartsFromNoEstimate) {
  { std::ofstream(path_) << "not a checkpoint\n"; }
  WarmStart w(path_);
  Pipeline p(sc_.options);
  Name(&p);
  EXPECT_EQ(w.Start(&p), WarmStart::Outcome::kMovedAside);
  EXPECT_EQ(p.blocks_fired(), 0);
  EXPECT_FALSE(p.resumed_full_state());
  const fs::path aside = path_ + ".rejected-1";
  ASSERT_TRUE(fs::exists(aside));
  std::ifstream in(aside);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "not a checkpoint");  // kept as it was, for inspection
  std::string error;
  EXPECT_TRUE(io::LoadCheckpoint(path_, &error)) << error;  // a fresh one written in its place
}

TEST_F(WarmStartTest, AnUnwritableStateDirectoryIsAStartUpError) {
  WarmStart w((dir_ / "missing" / "state.ckpt").string());
  Pipeline p(sc_.options);
  Name(&p);
  EXPECT_THROW(w.Start(&p), io::ConfigError);
}

TEST_F(WarmStartTest, ASaveThatFailsIsCountedNotThrown) {
  WarmStart w(path_);
  Pipeline p(sc_.options);
  Name(&p);
  ASSERT_EQ(w.Start(&p), WarmStart::Outcome::kNone);
  fs::remove_all(dir_);
  w.Save(p);
  w.Save(p);
  EXPECT_EQ(w.failures(), 2);
}

}  // namespace
}  // namespace ssrbias::dds
