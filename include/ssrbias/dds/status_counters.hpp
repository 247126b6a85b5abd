// The counters part of ServiceStatus (idl/ssrbias_msgs.idl), generated from
// the two counter tables (core/counters.hpp, ops/service_counters.hpp): each
// entry travels in the named field of its name, so a counter added to a table
// without its IDL field does not compile. The daemon fills them; the replay
// reads them back into the offline run's Summary.
#pragma once

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/core/counters.hpp"
#include "ssrbias/core/pipeline.hpp"
#include "ssrbias/ops/metrics.hpp"
#include "ssrbias/ops/service_counters.hpp"

#include "ssrbias_msgs.h"

namespace ssrbias::dds {

/// Every pipeline counter, plots_rejected (their sum) and rejected (by reason).
void FillCounters(const Counters& c, msg::ServiceStatus* s);
/// The reverse of FillCounters.
[[nodiscard]] Counters CountersFromStatus(const msg::ServiceStatus& s);

/// Every service counter.
void FillServiceCounters(const ops::ServiceCounterValues& v, msg::ServiceStatus* s);
/// The reverse of FillServiceCounters.
[[nodiscard]] ops::ServiceCounterValues ServiceCountersFromStatus(const msg::ServiceStatus& s);

/// The ADS-B estimation counters (the stage's and its reference's): what the
/// offline summary's "adsb" block carries.
struct AdsbStatusCounters {
  AdsbCounters filter;  ///< the stage's (filter.aircraft_excluded = stats.aircraft_excluded)
  AdsbStats stats;      ///< the reference's judge
  bool in_filter = false;
};
[[nodiscard]] AdsbStatusCounters AdsbStatusCountersOf(const AdsbStage& adsb);
void FillAdsbCounters(const AdsbStatusCounters& a, msg::ServiceStatus* s);
/// The reverse of FillAdsbCounters.
[[nodiscard]] AdsbStatusCounters AdsbCountersFromStatus(const msg::ServiceStatus& s);

/// The whole counters part of a ServiceStatus: the pipeline's (FillCounters),
/// its ADS-B stage's (FillAdsbCounters), the service's table as metrics holds
/// it (FillServiceCounters) and the corrected plots published (metrics'
/// per-radar sum).
void FillStatusCounters(const Pipeline& pipeline, const ops::Metrics& metrics, msg::ServiceStatus* s);

}  // namespace ssrbias::dds
