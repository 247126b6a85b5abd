// ADS-B inside the pipeline: the store of recent reports, the
// judge of every aircraft's avionics, and the positions the joint network
// filter takes into its plot groups as reference members (plot_group.hpp,
// network_filter_bank.cpp) — radar-vs-ADS-B information in the same joint
// filter as the radar pairs, each aircraft's delay still the nuisance shared
// by all its radars.
//
// Bad avionics cannot pull a radar: an address's positions join the filter
// only after the judge (AdsbReference::Solve, run at every block, its
// bad-avionics exclusion across all aircraft) has seen bad_min_plots of its
// plots and found them consistent with their stated quality; an address it
// excludes stops being used at once (counted, and reported by the service).
// Until then the address is on probation: its matches feed the judge only.
// Each reference member is also χ²-gated against its group's radar fusion.
#pragma once

#include "ssrbias/core/adsb.hpp"
#include "ssrbias/core/fifo_ring.hpp"
#include "ssrbias/core/options.hpp"
#include "ssrbias/core/projection.hpp"
#include "ssrbias/core/types.hpp"

#include <cstdint>
#include <vector>

namespace ssrbias {

struct AdsbCounters {
  std::int64_t reports = 0;          ///< reports accepted into the store
  std::int64_t reports_refused = 0;  ///< refused (quality, order, not finite)
  std::int64_t members = 0;          ///< ADS-B positions that joined a plot group (the filter)
  std::int64_t members_gated = 0;    ///< refused by the reference member's χ² gate
  std::int64_t probation = 0;        ///< matches of addresses not judged yet (judge only)
  std::int64_t excluded = 0;         ///< matches of addresses judged bad avionics (not used)
  std::int64_t aircraft_excluded = 0;  ///< addresses judged bad at the last block
};

class AdsbStage {
 public:
  AdsbStage(const PipelineOptions& options, const PlaneProjection& projection);

  AdsbTracks::Add OnReport(const AdsbReport& r);
  /// A plot of a traffic aircraft accepted for estimation: its address
  /// (plot.mode_s) noted for the aircraft, and its match given to the judge.
  void OnPlot(const Plot& plot, double height_m);
  /// The aircraft's ADS-B position at t with its per-axis variance: kUse
  /// when the judge has found its avionics good; kRefused when there is a
  /// position but the address is on probation or excluded (counted); kNone
  /// when there is none (no address, no report bracketing t, or ADS-B not
  /// in the filter).
  enum class Match { kNone, kRefused, kUse };
  Match ReferenceAt(AircraftIndex a, TimeS t, Vec2* p, double* var);
  /// The aircraft's velocity at t from its reports (AdsbTracks::Velocity),
  /// for a reference ReferenceAt gave: false when there is none.
  bool VelocityAt(AircraftIndex a, TimeS t, Vec2* v) const;
  void CountMember(bool gated) { ++(gated ? counters_.members_gated : counters_.members); }
  /// At every block: the judge.
  void Judge();
  /// At the end of data: the plots still waiting for a later report are
  /// matched with what there is.
  void DrainAll();

  /// Checkpoint: store, judge and counters (a resumed service judges on).
  void Save(StateOut* out) const;
  bool Load(StateIn* in);

  /// The stage runs (AdsbOptions::enabled): the pipeline gives it its plots.
  [[nodiscard]] bool enabled() const { return enabled_; }
  [[nodiscard]] bool enabled_in_filter() const { return in_filter_; }
  [[nodiscard]] bool any() const { return counters_.reports + counters_.reports_refused > 0; }
  [[nodiscard]] const AdsbReference& reference() const { return reference_; }
  [[nodiscard]] const AdsbCounters& counters() const { return counters_; }

 private:
  AdsbOptions options_;
  bool enabled_;
  bool in_filter_;
  AdsbTracks tracks_;
  AdsbReference reference_;
  std::vector<std::uint32_t> address_of_;  ///< per AircraftIndex (0: none seen)
  /// Plots newer than their address's newest report (live: the report after
  /// a plot arrives after it), matched for the judge once the stream is
  /// adsb.max_gap_s past them. Offline the reports come ahead: never used.
  struct Pending {
    Plot plot;
    double height_m;
  };
  FifoRing<Pending> pending_;  ///< no allocation per plot once grown
  void Drain(TimeS upto);
  bool judged_since_data_ = true;
  AdsbCounters counters_;
};

}  // namespace ssrbias
