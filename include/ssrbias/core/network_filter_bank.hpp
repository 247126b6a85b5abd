// Block bank of the joint network filter: scheme 4 with coupling network
// (network_filter.hpp, plot_group.hpp), the default.
//
// Per plot: the plot joins its aircraft's open plot group or starts a new
// one. A group holds at most one plot per radar, all within the pairing gap
// of its first plot; each new member is extrapolated to the first plot's
// time and gated against the group's fused prediction with the current
// estimate's covariance. Every plot is used once, so no measurement is
// counted twice however many radars see the aircraft (with two radars the
// groups are the pair builder's measurement pairs).
//
// Per block: the groups' information (3N radar biases + one delay slot per
// aircraft) updates one joint filter; the first block is Gauss–Newton
// iterated over its own groups (cold start). Fixed transponders, centralised,
// add their samples to the same information with their own delay slots.
//
// The bank wires its parts, each in its own file: the open plot group
// (network_group.hpp), the cold start (network_cold_start.hpp), the
// observability guard (observability_guard.hpp), the jump detector
// (jump_detector.hpp) and the time-bias shift (time_bias_shift.hpp); it keeps
// the joint filter, the gate's terms, and save/load.
#pragma once

#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/jump_detector.hpp"
#include "ssrbias/core/network_cold_start.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/network_group.hpp"
#include "ssrbias/core/observability_guard.hpp"
#include "ssrbias/core/plot_group.hpp"
#include "ssrbias/core/time_bias_shift.hpp"

#include <array>
#include <memory>
#include <vector>

namespace ssrbias {

class NetworkFilterBank final : public BlockBank {
 public:
  explicit NetworkFilterBank(const BankEnvironment& env);

  void EnsureAircraft(std::size_t n) override;
  void AddPlot(AircraftIndex a, const StoredPlot& p) override;
  void Fire(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) override;
  void RestartTransponders(TransponderDelays* t) override;
  void Retire(AircraftIndex a) override;
  void EndBlock() override { ++lin_epoch_; }
  [[nodiscard]] Mat6 PairCovariance(int pair) const override;
  void Resume(const std::vector<char>& have, const std::vector<Mat3>& info) override;
  void Save(StateOut* out) const override;
  bool Load(StateIn* in) override;

  int AddFixedTransponderSlot(double info, double delay_m) override;
  [[nodiscard]] double SlotBias(int slot) const override { return net_->slot_bias(slot); }
  void AddFixedTransponderPlot(int slot, const StoredPlot& p, const FixedTransponderSite& site) override;

 private:
  using Group = NetworkGroup;
  using Jump = JumpDetector::Jump;
  struct Aircraft {
    Group group;
    int net_slot = -1;
    RadarSet slot_radars;           ///< radars coupled with net_slot (filter + block)
    bool reslot = false;            ///< coupling full: fresh slot at the next block
    double slot_var = 0.0;          ///< cached net->slot_variance(net_slot)
    std::uint64_t slot_var_epoch = 0;
    TimeS ref_t = -1e300;  ///< time of its last ADS-B reference member (the correlation's interval)
  };

  // Per plot.
  /// The plot joins the open group if the gate passes (true), counted.
  bool Join(AircraftIndex a, Aircraft& ac, const Linearised& L, GroupMember member, double b_lin);
  /// The plot starts a new group (the open one flushed before).
  void StartGroup(Aircraft& ac, const StoredPlot& plot, int slot, const Linearised& L);
  /// The counts of a plot that joined a group (one innovation = one measurement pair's worth).
  void CountJoin(const Group& G, RadarIndex r);
  void FlushGroup(AircraftIndex a, Group& G);
  /// The group's ADS-B reference member, if the ADS-B stage has one for it.
  void TryReference(AircraftIndex a, Group& G);
  /// time_bias: member k's extrapolation from its corrected time at the
  /// filter's time biases (TimeBiasShift::Member).
  [[nodiscard]] Vec2 TimeShift(const Group& G, int k) const;
  /// time_bias: the ADS-B reference moved from member 0's stamp to its corrected time.
  [[nodiscard]] Vec2 RefShift(const Group& G) const;
  double SlotVariance(Aircraft& ac, int slot) const;
  void Relinearise(Group& G) const;
  [[nodiscard]] bool GateNetwork(const NetSample& s, double delay_var) const;
  void GateTerms(RadarIndex r, Mat3* P, Vec3* d) const;
  void TransponderUpdateFromGroup(AircraftIndex a, const Group& G, RadarIndex r, const Linearised& L,
                                  const GroupPrediction& pred, double b_lin);
  int NetSlotOf(Aircraft& ac);
  /// Delay variance for the gate and the robust weight: a fresh slot without
  /// prior (TakeJumps) is bounded by the prior σ of any delay.
  [[nodiscard]] double GateDelayVariance(Aircraft& ac, int slot) const;

  // Per block.
  [[nodiscard]] Eigen::VectorXd LinNetwork() const;
  void EnsureBlockSlots();
  /// The open groups' information so far, and the blocks completed.
  void FlushAll();
  /// Cold start (network_cold_start.hpp) over the first block.
  void ColdStart(Eigen::VectorXd* lin);
  /// The block alone against the prediction, per radar (jump_detector.hpp).
  void CheckConsistency(const Eigen::VectorXd& lin, const std::vector<char>& updated, BlockReport* report,
                        std::vector<Jump>* jumped);
  /// jump_sized: before the alarm block's update, the aircraft coupled with
  /// a jumped radar get fresh delay slots (the old ones marginalised out,
  /// exactly; the block's sums move with them) without a second prior, and
  /// the radars' covariances are inflated by the sized amounts.
  void TakeJumps(const std::vector<Jump>& jumps);
  void ReportPairs(const std::vector<char>& updated, BlockReport* report);
  void SetCandidates(std::vector<Candidate>* cand);
  /// After the update: aircraft whose slot's coupling filled up (or, without
  /// jump_sized, coupled with a jumped radar) get fresh slots; unsized jumps
  /// inflate their radars.
  void FreshSlots(const std::vector<Jump>& jumped);

  BankEnvironment env_;
  const EstimationOptions& e_;
  std::unique_ptr<NetworkFilter> net_;
  NetworkBlock block_, ft_block_;
  Eigen::VectorXd diffuse_diag_;
  NetworkColdStart cold_;
  ObservabilityGuard guard_;
  JumpDetector jumps_;
  TimeBiasShift time_;  ///< time_bias on: the shifts' gate terms
  std::uint64_t lin_epoch_ = 1;
  std::vector<Aircraft> aircraft_;
  std::vector<int> pair_block_pairs_;  ///< group innovations of each radar pair in the block (reports)
};

}  // namespace ssrbias
