// The fixed-transponder stage: recognises the plots of the configured site
// monitors by identity and turns them into absolute measurements of their
// radar's biases (fixed_transponder.hpp for the model):
//  - centralised: samples into the network bank's information, one delay
//    slot per fixed transponder (BlockBank::AddFixedTransponderPlot);
//  - distributed: a one-radar NetworkFilter per radar, fused with the
//    traffic estimate at publication (its Candidate).
#pragma once

#include "ssrbias/core/aircraft_registry.hpp"
#include "ssrbias/core/block_bank.hpp"
#include "ssrbias/core/network_filter.hpp"

#include <memory>
#include <vector>

namespace ssrbias {

class FixedTransponderStage {
 public:
  /// Adds the centralised delay slots to `bank` (network bank only).
  FixedTransponderStage(const BankEnvironment& env, const AircraftRegistry& registry, BlockBank* bank);

  void Ensure(std::size_t n);
  /// Index of the fixed transponder an aircraft is, -1 when it is traffic.
  int Of(AircraftIndex a);
  /// The delay applied to a plot of fixed transponder ft seen by radar r.
  [[nodiscard]] double Delay(int ft, RadarIndex r) const;
  /// One plot of fixed transponder ft (height: the site's when no Mode C).
  void AddPlot(int ft, const StoredPlot& cur);
  /// Distributed mode, at a block: each radar's own estimator; fills
  /// cand[r] and may set updated[r].
  void Fire(double dt, std::vector<char>* updated, std::vector<Candidate>* cand);
  /// Fixed-transponder plots radar r has seen since the start.
  [[nodiscard]] std::int64_t plots(RadarIndex r) const { return radar_plots_[r]; }
  /// Checkpoint (state_stream.hpp), at a block boundary: the plot counts and,
  /// distributed, each radar's filter (centralised slots are the bank's).
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

 private:
  static constexpr int kUnresolved = -2;  // identity lookup not done yet
  struct State {
    int net_slot = -1;            ///< centralised: delay slot in the network filter
    std::vector<int> radar_slot;  ///< distributed: delay slot in filter_[radar]
  };

  BankEnvironment env_;
  const AircraftRegistry& registry_;
  BlockBank* bank_;
  std::vector<State> state_;
  std::vector<int> of_aircraft_;
  std::vector<std::unique_ptr<NetworkFilter>> filter_;  ///< distributed, per radar
  std::vector<NetworkBlock> block_;
  std::vector<std::int64_t> radar_plots_;
};

}  // namespace ssrbias
