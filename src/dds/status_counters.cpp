// The counters part of ServiceStatus from the counter tables (status_counters.hpp).
#include "ssrbias/dds/status_counters.hpp"

#include <algorithm>
#include <cstddef>

namespace ssrbias::dds {

void FillCounters(const Counters& c, msg::ServiceStatus* s) {
#define SSRBIAS_FILL(member, key, metric, unit, help) s->member(c.member);
  SSRBIAS_PIPELINE_COUNTERS(SSRBIAS_FILL)
#undef SSRBIAS_FILL
  s->plots_rejected(c.plots_rejected());
  s->rejected().assign(c.rejected.begin(), c.rejected.end());
}

Counters CountersFromStatus(const msg::ServiceStatus& s) {
  Counters c;
#define SSRBIAS_READ(member, key, metric, unit, help) c.member = s.member();
  SSRBIAS_PIPELINE_COUNTERS(SSRBIAS_READ)
#undef SSRBIAS_READ
  const std::size_t n = std::min(c.rejected.size(), s.rejected().size());
  std::copy_n(s.rejected().begin(), n, c.rejected.begin());
  return c;
}

void FillServiceCounters(const ops::ServiceCounterValues& v, msg::ServiceStatus* s) {
#define SSRBIAS_FILL(name, metric, unit, help) s->name(v[static_cast<std::size_t>(ops::ServiceCounter::name)]);
  SSRBIAS_SERVICE_COUNTERS(SSRBIAS_FILL)
#undef SSRBIAS_FILL
}

ops::ServiceCounterValues ServiceCountersFromStatus(const msg::ServiceStatus& s) {
  ops::ServiceCounterValues v{};
#define SSRBIAS_READ(name, metric, unit, help) v[static_cast<std::size_t>(ops::ServiceCounter::name)] = s.name();
  SSRBIAS_SERVICE_COUNTERS(SSRBIAS_READ)
#undef SSRBIAS_READ
  return v;
}

AdsbStatusCounters AdsbStatusCountersOf(const AdsbStage& adsb) {
  return {adsb.counters(), adsb.reference().stats(), adsb.enabled_in_filter()};
}

void FillAdsbCounters(const AdsbStatusCounters& a, msg::ServiceStatus* s) {
  s->adsb_reports(a.filter.reports);
  s->adsb_reports_refused(a.filter.reports_refused);
  s->adsb_plots_matched(a.stats.plots_matched);
  s->adsb_plots_unmatched(a.stats.plots_unmatched);
  s->adsb_aircraft_excluded(a.stats.aircraft_excluded);
  s->adsb_plots_excluded(a.stats.plots_excluded);
  s->adsb_in_filter(a.in_filter);
  s->adsb_members(a.filter.members);
  s->adsb_members_gated(a.filter.members_gated);
  s->adsb_probation(a.filter.probation);
  s->adsb_excluded(a.filter.excluded);
}

AdsbStatusCounters AdsbCountersFromStatus(const msg::ServiceStatus& s) {
  AdsbStatusCounters a;
  a.filter.reports = s.adsb_reports();
  a.filter.reports_refused = s.adsb_reports_refused();
  a.filter.members = s.adsb_members();
  a.filter.members_gated = s.adsb_members_gated();
  a.filter.probation = s.adsb_probation();
  a.filter.excluded = s.adsb_excluded();
  a.filter.aircraft_excluded = s.adsb_aircraft_excluded();
  a.stats.plots_matched = s.adsb_plots_matched();
  a.stats.plots_unmatched = s.adsb_plots_unmatched();
  a.stats.aircraft_excluded = s.adsb_aircraft_excluded();
  a.stats.plots_excluded = s.adsb_plots_excluded();
  a.in_filter = s.adsb_in_filter();
  return a;
}

void FillStatusCounters(const Pipeline& pipeline, const ops::Metrics& metrics, msg::ServiceStatus* s) {
  FillCounters(pipeline.counters(), s);
  FillAdsbCounters(AdsbStatusCountersOf(pipeline.adsb()), s);
  FillServiceCounters(metrics.service_counters().Read(), s);
  s->plots_out(metrics.plots_out_total());
}

}  // namespace ssrbias::dds
