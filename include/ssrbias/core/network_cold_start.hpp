// The network filter's cold start (docs/design.md "Cold start"): the first
// block is linearised at zero biases, where the second-order terms of the
// measurement model are largest, and a filter would keep that error for
// ever. So the plot groups flushed during the network's first block are
// recorded, and that block is solved by Gauss–Newton iterations over them,
// relinearised at each iterate, as the pair bank's Bootstrap does for a pair
// (pair_filter_bank.hpp). With a robust loss the iterations are IRLS: each
// member is weighted again at the iterate against the fusion of the members
// before it, Huber inside the gate and left out beyond it — the redescending
// end the first block needs (its groups joined against the wide prior,
// before the plot screen had a kinematic state, so a garbled range of a few
// km could join one).
#pragma once

#include "ssrbias/core/network_filter.hpp"
#include "ssrbias/core/network_group.hpp"
#include "ssrbias/core/pipeline_context.hpp"

#include <cstddef>
#include <vector>

namespace ssrbias {

class NetworkColdStart {
 public:
  explicit NetworkColdStart(const PipelineContext& ctx);

  /// Room for the filter's delay slots (the block it refills).
  void EnsureSlots(std::size_t capacity) { scratch_.EnsureSlots(capacity); }
  /// A group flushed during the first block.
  void Record(BootGroup g) { groups_.push_back(std::move(g)); }
  [[nodiscard]] bool empty() const { return groups_.empty(); }
  [[nodiscard]] std::size_t size() const { return groups_.size(); }

  /// The recorded groups' information at biases x (3N, + N time biases) and
  /// delay 0 into *block (cleared first, completed after). Returns the
  /// members left out by the robust loss's gate.
  int Replay(const Eigen::VectorXd& x, NetworkBlock* block) const;
  /// Gauss–Newton from *lin over the first block *block (its information at
  /// *lin), with the delays' priors and the radars' diffuse prior. When an
  /// iterate was taken: *block holds the information at the final point
  /// *lin, *regated the members the final point left out, and true. An
  /// iterate that diverged (an ill-posed first block) stops at the last good
  /// one; none good: false, nothing changed.
  bool Solve(const std::vector<double>& slot_prior_info, const Eigen::VectorXd& radar_prior_info,
             NetworkBlock* block, Eigen::VectorXd* lin, int* regated);
  /// After a block: the groups are dropped (released for good once the
  /// filter is initialised).
  void Clear(bool release);

 private:
  int ReplayGroup(const BootGroup& bg, const Eigen::VectorXd& x, NetworkBlock* block) const;

  const PipelineContext& ctx_;
  const EstimationOptions& e_;
  NetworkBlock scratch_;
  std::vector<BootGroup> groups_;
};

}  // namespace ssrbias
