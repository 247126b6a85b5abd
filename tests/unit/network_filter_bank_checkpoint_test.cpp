// The network bank's checkpoint (network_filter_bank_checkpoint.cpp): a bank
// loaded from what another saved at a block boundary saves the same numbers
// and continues exactly as the bank it came from; a cut state is refused.
#include "ssrbias/core/network_filter_bank.hpp"

#include "ssrbias/core/state_stream.hpp"
#include "test_network.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace ssrbias {
namespace {

// Test double: one feed into two banks (the harness updates the aircraft
// table once per plot, both banks see the same plots).
class Tee final : public BlockBank {
 public:
  Tee(BlockBank& a, BlockBank& b) : a_(a), b_(b) {}
  void EnsureAircraft(std::size_t n) override {
    a_.EnsureAircraft(n);
    b_.EnsureAircraft(n);
  }
  void AddPlot(AircraftIndex a, const StoredPlot& p) override {
    a_.AddPlot(a, p);
    b_.AddPlot(a, p);
  }
  void Fire(double, BlockReport*, std::vector<char>*, std::vector<Candidate>*) override {}
  void RestartTransponders(TransponderDelays*) override {}
  void Retire(AircraftIndex) override {}
  [[nodiscard]] Mat6 PairCovariance(int) const override { return Mat6::Zero(); }
  void Resume(const std::vector<char>&, const std::vector<Mat3>&) override {}
  void Save(StateOut*) const override {}
  bool Load(StateIn*) override { return false; }

 private:
  BlockBank& a_;
  BlockBank& b_;
};

std::vector<double> Saved(const BlockBank& bank, int n_radars) {
  std::vector<double> v;
  StateOut out(&v, n_radars);
  bank.Save(&out);
  return v;
}

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(NetworkBankCheckpoint, ALoadedBankContinuesExactly) {
  const test::TestScenario sc = test::FourRadar(true, 73, 12, 20.0);
  test::BankHarness h(sc.options);
  NetworkFilterBank a(h.env);
  for (int b = 0; b < 2; ++b) {
    h.Feed(a, sc, sc.plots, 60.0 * b, 60.0 * (b + 1));
    (void)h.Fire(a, 60.0);
    a.EndBlock();
  }
  const std::vector<double> state = Saved(a, 4);
  NetworkFilterBank b(h.env);
  StateIn in(state, 4);
  ASSERT_TRUE(b.Load(&in));
  EXPECT_TRUE(in.done());
  EXPECT_TRUE(SameBits(Saved(b, 4), state));  // a plot without height saves NaN
  Tee both(a, b);
  h.Feed(both, sc, sc.plots, 120.0, 180.0);
  const auto fa = h.Fire(a, 60.0), fb = h.Fire(b, 60.0);
  EXPECT_EQ(fa.updated, fb.updated);
  ASSERT_EQ(fa.report.pair_reports.size(), fb.report.pair_reports.size());
  for (std::size_t k = 0; k < fa.report.pair_reports.size(); ++k)
    EXPECT_EQ(fa.report.pair_reports[k].pairs, fb.report.pair_reports[k].pairs) << k;
  for (int r = 0; r < 4; ++r) {
    ASSERT_TRUE(fa.cand[r].have) << r;
    EXPECT_EQ(fa.cand[r].x, fb.cand[r].x) << r;
    EXPECT_EQ(fa.cand[r].P, fb.cand[r].P) << r;
  }
}

TEST(NetworkBankCheckpoint, ACutOrForeignStateIsRefused) {
  const test::TestScenario sc = test::FourRadar(true, 74, 8, 20.0);
  test::BankHarness h(sc.options);
  NetworkFilterBank a(h.env);
  h.Feed(a, sc, sc.plots, 0.0, 60.0);
  (void)h.Fire(a, 60.0);
  a.EndBlock();
  const std::vector<double> state = Saved(a, 4);
  // Cut inside the aircraft's groups (the last value, the count of ADS-B
  // references, is optional: a checkpoint from before them ends without it).
  for (std::size_t keep : {state.size() / 3, state.size() / 2, 2 * state.size() / 3}) {
    const std::vector<double> cut(state.begin(), state.begin() + static_cast<std::ptrdiff_t>(keep));
    NetworkFilterBank b(h.env);
    StateIn in(cut, 4);
    EXPECT_FALSE(b.Load(&in) && in.done()) << keep;
  }
  // A two-radar network's bank does not take a four-radar state.
  const test::TestScenario two = test::PaperLike(true, 75);
  PipelineOptions o = two.options;
  o.estimation.coupling = Coupling::kNetwork;
  test::BankHarness h2(o);
  NetworkFilterBank c(h2.env);
  StateIn in(state, 2);
  EXPECT_FALSE(c.Load(&in) && in.done());
}

}  // namespace
}  // namespace ssrbias
