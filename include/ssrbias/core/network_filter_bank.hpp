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
#pragma once

#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/plot_group.hpp"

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
  /// A plot of a group, with its extrapolation to the group's first time.
  struct GroupMember {
    StoredPlot plot;
    Vec2 shift = Vec2::Zero();  ///< v·(t₀ − t)
    double q = 0.0;             ///< extrapolation variance to t₀ (per axis)
    double w = 1.0;             ///< robust-loss weight of its innovation (noise × 1/w)
    Vec2 v = Vec2::Zero();      ///< time_bias: the velocity it is extrapolated with (member 0: the first join's)
  };
  /// The aircraft's open plot group: its plots and, once the ADS-B stage
  /// gives one, its ADS-B position at the first plot's time (a reference
  /// member, plot_group.hpp), at position ref_at of `fused`.
  struct Group {
    int n = 0;        ///< plots
    int counted = 0;  ///< members (plots and reference) whose information is already in a block
    int slot = -1;    ///< delay slot of the group's information
    int ref_at = kNoReference;
    Vec2 ref_y = Vec2::Zero();  ///< the reference position and its per-axis variance
    double ref_var = 0.0;
    std::array<GroupMember, kMaxGroupRadars> m{};
    PlotGroup fused;          ///< the members, linearised at epoch
    std::uint64_t epoch = 0;  ///< linearisation epoch of `fused`
    [[nodiscard]] int size() const { return n + (ref_at >= 0 ? 1 : 0); }
  };
  static constexpr int kNoReference = -1;       ///< not tried yet
  static constexpr int kReferenceRefused = -2;  ///< tried: gated out, or the address not usable
  struct Aircraft {
    Group group;
    int net_slot = -1;
    RadarSet slot_radars;           ///< radars coupled with net_slot (filter + block)
    bool reslot = false;            ///< coupling full: fresh slot at the next block
    double slot_var = 0.0;          ///< cached net->slot_variance(net_slot)
    std::uint64_t slot_var_epoch = 0;
  };
  /// A plot group's information as flushed during the network's first block
  /// (cold start): its members, and how many were counted before.
  struct BootGroup {
    int slot = -1;
    int counted = 0;
    std::vector<GroupMember> members;
    int ref_at = kNoReference;
    Vec2 ref_y = Vec2::Zero();
    double ref_var = 0.0;
  };

  /// Weight of an innovation with this χ² under the robust loss (1: none).
  [[nodiscard]] double RobustWeight(double chi2) const;
  /// L with its noise inflated by 1/w.
  static Linearised Weighted(Linearised L, double w);
  void FlushGroup(AircraftIndex a, Group& G);
  /// The group's ADS-B reference member, if the ADS-B stage has one for it.
  void TryReference(AircraftIndex a, Group& G);

  /// time_bias: member k's extrapolation from its corrected time,
  /// v_k·(Δt̂_k − Δt̂_0), at the filter's time biases (x: at these instead).
  [[nodiscard]] Vec2 TimeShift(const Group& G, int k, const Eigen::VectorXd* x = nullptr) const;
  /// time_bias: the ADS-B reference moved from member 0's stamp to its corrected time.
  [[nodiscard]] Vec2 RefShift(const Group& G) const;
  double SlotVariance(Aircraft& ac, int slot) const;
  void Relinearise(Group& G) const;
  int ReplayBoot(const BootGroup& bg, const Eigen::VectorXd& x, NetworkBlock* block) const;
  [[nodiscard]] bool GateNetwork(const NetSample& s, double delay_var) const;
  void GateTerms(RadarIndex r, Mat3* P, Vec3* d) const;
  void TransponderUpdateFromGroup(AircraftIndex a, const Group& G, RadarIndex r, const Linearised& L,
                                  const GroupPrediction& pred, double b_lin);
  [[nodiscard]] Eigen::VectorXd LinNetwork() const;
  int NetSlotOf(Aircraft& ac);
  void EnsureBlockSlots();
  void BootstrapNetwork(Eigen::VectorXd* lin);

  /// Bias-jump detection and the consistency figure.
  /// A detected jump: the radar and what its covariance's diagonal gets.
  struct Jump {
    RadarIndex radar = -1;
    Vec3 add = Vec3::Zero();
  };
  void CheckConsistency(const Eigen::VectorXd& lin, const std::vector<char>& updated, BlockReport* report,
                        std::vector<Jump>* jumped);
  /// jump_sized: before the alarm block's update, the aircraft coupled with
  /// a jumped radar get fresh delay slots (the old ones marginalised out,
  /// exactly; the block's sums move with them) without a second prior, and
  /// the radars' covariances are inflated by the sized amounts.
  void TakeJumps(const std::vector<Jump>& jumps);
  static Jump SizeJump(RadarIndex r, const Vec3& nu, const Mat3& S);
  /// Delay variance for the gate and the robust weight: a fresh slot without
  /// prior (TakeJumps) is bounded by the prior σ of any delay.
  [[nodiscard]] double GateDelayVariance(Aircraft& ac, int slot) const;
  struct Health {
    double cusum = 0.0;
    std::vector<double> recent;  ///< last consistency_blocks NIS values, oldest first
  };
  std::vector<Health> health_;

  BankEnvironment env_;
  const EstimationOptions& e_;
  std::unique_ptr<NetworkFilter> net_;
  NetworkBlock block_, ft_block_, scratch_;
  Eigen::VectorXd diffuse_diag_;
  std::vector<BootGroup> boot_;
  std::uint64_t lin_epoch_ = 1;
  std::vector<Aircraft> aircraft_;
  std::vector<int> pair_block_pairs_;  ///< group innovations of each radar pair in the block (reports)
  /// time_bias: each radar's Δt variance for the gate (the configured prior
  /// before the first block, then that of Δt minus the network mean).
  std::vector<double> time_gate_var_;
};

}  // namespace ssrbias
