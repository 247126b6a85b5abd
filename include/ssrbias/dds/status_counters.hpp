// The counters part of ServiceStatus (idl/ssrbias_msgs.idl), generated from
// the two counter tables (core/counters.hpp, ops/service_counters.hpp): each
// entry travels in the named field of its name, so a counter added to a table
// without its IDL field does not compile. The daemon fills them; the replay
// reads them back into the offline run's Summary.
#pragma once

#include "ssrbias/core/counters.hpp"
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

/// The whole counters part of a ServiceStatus: the pipeline's (FillCounters),
/// the service's table as metrics holds it (FillServiceCounters) and the
/// corrected plots published (metrics' per-radar sum).
void FillStatusCounters(const Counters& pipeline, const ops::Metrics& metrics, msg::ServiceStatus* s);

}  // namespace ssrbias::dds
