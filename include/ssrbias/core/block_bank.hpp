// The block bank: the estimation path between plots and published estimates.
// Plots of traffic aircraft come in one at a time (AddPlot); every T seconds
// of data time the bank fires a block (Fire) and hands the publication stage
// one candidate estimate per radar. Two implementations (paper §6):
//  - PairFilterBank (pair_filter_bank.hpp): schemes 1–3, and scheme 4 with
//    coupling pair — measurement pairs per radar pair, block estimators
//    LSE/MSE/EKF (eqs 27, 34, 37–39), time filters, per-radar combination;
//  - NetworkFilterBank (network_filter_bank.hpp): scheme 4 with coupling
//    network — plot groups into one joint filter over all radars' biases and
//    every aircraft's delay.
#pragma once

#include "ssrbias/core/aircraft_table.hpp"
#include "ssrbias/core/correction_table.hpp"
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/pipeline_context.hpp"
#include "ssrbias/core/radar_pairs.hpp"
#include "ssrbias/core/transponder_delays.hpp"
#include "ssrbias/core/types.hpp"

#include <vector>

namespace ssrbias {

class AdsbStage;

struct BlockReport;
class StateOut;
class StateIn;

/// What the current block has seen so far, per radar and in all.
struct BlockTally {
  explicit BlockTally(int n_radars) : radar_samples(n_radars, 0), radar_ft_plots(n_radars, 0) {}
  std::vector<int> radar_samples;   ///< measurements of each radar (pairs, group innovations, fixed-transponder plots)
  std::vector<int> radar_ft_plots;  ///< fixed-transponder plots of each radar
  int pairs = 0;                    ///< measurement pairs (network: group innovations)
  int ft_samples = 0;               ///< fixed-transponder samples
  void Clear() {
    std::fill(radar_samples.begin(), radar_samples.end(), 0);
    std::fill(radar_ft_plots.begin(), radar_ft_plots.end(), 0);
    pairs = 0;
    ft_samples = 0;
  }
};

/// A radar's candidate estimate for publication.
struct Candidate {
  bool have = false;
  Vec3 x = Vec3::Zero();
  Mat3 P = Mat3::Zero();
  Mat3 info = Mat3::Zero();  ///< data information (for the observability guard)
  /// Time-stamp bias (estimation.time_bias): Δt (s), its marginal variance,
  /// the variance of Δt − mean over the radars (observable from pairs) and
  /// of that network mean (prior only, without an absolute time reference).
  bool has_time = false;
  double time_bias_s = 0.0, time_var = 0.0, time_rel_var = 0.0, time_common_var = 0.0;
};

/// What a bank reads and writes besides its own state.
struct BankEnvironment {
  const PipelineContext& ctx;
  const RadarPairs& pairs;
  const CorrectionTable& table;  ///< read only
  const AircraftTable& aircraft;
  TransponderDelays& transponders;
  Counters& counters;
  BlockTally& tally;
  AdsbStage* adsb = nullptr;  ///< ADS-B reference positions (network filter), nullptr: none

  /// The velocity that extrapolates aircraft a's plot at t to its plot at
  /// t_other (the pair builder's and the plot group's rule): false, counted,
  /// when the aircraft has none, or when its own model judges the
  /// extrapolation between them untrustworthy (a manoeuvre: a biased
  /// extrapolation is kept out, not down-weighted).
  bool PairingVelocity(AircraftIndex a, TimeS t_other, TimeS t, Vec2* v, double* var_v) const {
    if (!aircraft.Velocity(a, 0.5 * (t + t_other), v, var_v)) {
      counters.pairs_no_velocity++;
      return false;
    }
    if (aircraft.Judge(a, t_other, t) != AircraftTable::Verdict::kTrusted) {
      counters.pairs_manoeuvre++;
      return false;
    }
    return true;
  }
};

class BlockBank {
 public:
  virtual ~BlockBank() = default;

  /// Room for aircraft indices < n.
  virtual void EnsureAircraft(std::size_t n) = 0;
  /// One plot of a traffic aircraft (identity known, not a fixed transponder).
  virtual void AddPlot(AircraftIndex a, const StoredPlot& p) = 0;
  /// Fire the block: dt = its length (time filters' prediction). Fills the
  /// report's pair reports, `updated[r]` (the radar passed the block's
  /// observability guard) and each radar's candidate.
  virtual void Fire(double dt, BlockReport* report, std::vector<char>* updated, std::vector<Candidate>* cand) = 0;
  /// After publication: transponder filters restart from the joint posteriors.
  virtual void RestartTransponders(TransponderDelays* t) = 0;
  /// The aircraft left: its delay slots are freed.
  virtual void Retire(AircraftIndex a) = 0;
  /// End of the block: the linearisation point changed.
  virtual void EndBlock() {}
  /// Covariance of a radar pair's six biases (transponder σ, gates).
  [[nodiscard]] virtual Mat6 PairCovariance(int pair) const = 0;
  /// Warm restart: radar r's filters start from (table.bias[r], info[r]) for
  /// every r with have[r]; the configured diffuse prior otherwise.
  virtual void Resume(const std::vector<char>& have, const std::vector<Mat3>& info) = 0;
  /// Checkpoint (state_stream.hpp), at a block boundary (after Fire and
  /// EndBlock, before the next plot): everything the bank carries to the
  /// next block — the time filters' full state, each aircraft's delay slots
  /// and the plots it keeps for pairing or grouping.
  virtual void Save(StateOut* out) const = 0;
  /// Restores what Save wrote into a bank of the same configuration before
  /// any data. False when it does not fit (the bank may then be partly
  /// loaded: the caller discards it).
  virtual bool Load(StateIn* in) = 0;

  // Fixed transponders, centralised (only the network bank takes them).
  /// A delay slot for a fixed transponder (prior: its calibration); -1 when
  /// this bank cannot take fixed transponders.
  virtual int AddFixedTransponderSlot(double /*info*/, double /*delay_m*/) { return -1; }
  [[nodiscard]] virtual double SlotBias(int /*slot*/) const { return 0.0; }
  /// One plot of a fixed transponder with its delay slot.
  virtual void AddFixedTransponderPlot(int /*slot*/, const StoredPlot& /*p*/, const FixedTransponderSite& /*site*/) {}
};

}  // namespace ssrbias
