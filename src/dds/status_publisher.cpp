// ServiceStatus and the status line (status_publisher.hpp).
#include "ssrbias/dds/status_publisher.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/topics.hpp"

#include "ssrbias_msgsPubSubTypes.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace ssrbias::dds {

StatusPublisher::StatusPublisher(const io::ServiceConfig& cfg, CheckedWriter* writer)
    : cfg_(cfg), writer_(writer), listener_(cfg.dds.status_topic) {}

void StatusPublisher::Open(Participant& p) {
  status_ = p.CreateOutputWriter(p.Topic<msg::ServiceStatusPubSubType>(cfg_.dds.status_topic), kStatusWriterProfile,
                                 &listener_, fdds::StatusMask::publication_matched());
}

void StatusPublisher::Publish(const ServiceSide& side, const Pipeline& pipeline, bool end_of_stream) {
  msg::ServiceStatus s;
  s.end_of_stream(end_of_stream);
  FillCounters(side, pipeline, &s);
  if (end_of_stream) FillEstimates(side, pipeline, &s);
  writer_->Write(status_, &s, cfg_.dds.status_topic.c_str());
}

void StatusPublisher::FillCounters(const ServiceSide& side, const Pipeline& pipeline, msg::ServiceStatus* out) {
  msg::ServiceStatus& s = *out;
  const Counters& n = pipeline.counters();
  s.stream(side.stream);
  s.last_seq(side.last_seq);
  s.stream_plots_out(side.stream_plots_out);
  s.stream_gaps(side.stream_gaps);
  s.plots_in(n.plots_in);
  s.plots_accepted(n.plots_accepted);
  s.plots_rejected(n.plots_rejected());
  s.tracks_in(n.tracks_in);
  s.tracks_rejected(n.tracks_rejected);
  s.pairs(n.pairs);
  s.pairs_gated(n.pairs_gated);
  s.pairs_no_velocity(n.pairs_no_velocity);
  s.blocks(n.blocks);
  s.blocks_unobservable(n.blocks_unobservable);
  s.plots_out(side.plots_out);
  s.dropped_queue_full(side.dropped_queue_full);
  s.invalid_samples(side.invalid_samples);
  s.replay_mode(side.replay_mode);
  s.plots_shed(n.plots_shed);
  s.replay_refused(side.replay_refused);
  s.adsb_in(side.adsb_in);
  s.adsb_invalid(side.adsb_invalid);
  // The ADS-B estimation counters: the offline summary's "adsb" block.
  const AdsbStage& adsb = pipeline.adsb();
  s.adsb_reports(adsb.counters().reports);
  s.adsb_reports_refused(adsb.counters().reports_refused);
  s.adsb_plots_matched(adsb.reference().stats().plots_matched);
  s.adsb_plots_unmatched(adsb.reference().stats().plots_unmatched);
  s.adsb_aircraft_excluded(adsb.reference().stats().aircraft_excluded);
  s.adsb_plots_excluded(adsb.reference().stats().plots_excluded);
  s.adsb_in_filter(adsb.enabled_in_filter());
  s.adsb_members(adsb.counters().members);
  s.adsb_members_gated(adsb.counters().members_gated);
  s.adsb_probation(adsb.counters().probation);
  s.adsb_excluded(adsb.counters().excluded);
  const SecurityCounts sec = SecurityCountsNow();
  s.participants_rejected(sec.participants_rejected);
  s.security_denied(sec.denied);
  s.rejected().assign(n.rejected.begin(), n.rejected.end());
  s.plots_kinematic_outlier(n.plots_kinematic_outlier);
  s.plots_same_scan(n.plots_same_scan);
  s.plots_identity_conflict(n.plots_identity_conflict);
  s.pairs_downweighted(n.pairs_downweighted);
  s.bias_jumps(n.bias_jumps);
  for (const RadarHealth& h : pipeline.radar_health()) {
    s.radar_consistency().push_back(h.consistency);
    s.radar_bias_jumps().push_back(h.jumps);
  }
}

void StatusPublisher::FillEstimates(const ServiceSide& side, const Pipeline& pipeline, msg::ServiceStatus* s) const {
  const auto& radars = cfg_.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    msg::BiasEstimate e;
    ToMsg(pipeline.radar_estimate(static_cast<RadarIndex>(r)), radars[r].id, pipeline.blocks_fired() - 1,
          side.last_block_time, &e);
    s->radars().push_back(e);
  }
  const AircraftRegistry& reg = pipeline.aircraft();
  for (AircraftIndex a = 0; a < static_cast<AircraftIndex>(reg.size()); ++a) {
    const TransponderEstimate t = pipeline.transponder(a);
    msg::TransponderEntry entry;
    entry.aircraft(reg.Name(a).substr(0, 40));
    entry.bias_m(t.bias_m);
    entry.sigma_m(t.sigma_m);
    entry.plots(t.plots);
    entry.updates(t.updates);
    s->transponders().push_back(entry);
  }
  for (const AdsbRadarEstimate& a : pipeline.adsb().reference().estimates()) {
    msg::AdsbRadarStatus m;
    ToMsg(a, &m);
    s->adsb_radars().push_back(m);
  }
}

void StatusPublisher::LogLine(const ServiceSide& side, const Pipeline& pipeline,
                              std::chrono::steady_clock::time_point now) {
  const Counters& n = pipeline.counters();
  const double dt = std::chrono::duration<double>(now - last_line_at_).count();
  const double rate = dt > 0 ? static_cast<double>(n.plots_in - last_line_plots_) / dt : 0.0;
  last_line_at_ = now;
  last_line_plots_ = n.plots_in;
  std::string line = fmt::format(
      "status: plots in {} out {} ({:.0f}/s) rejected {} pairs {} blocks {} tracks {} adsb {} (refused {}) | dropped {} "
      "invalid {} gaps {} | max process {:.3f} ms write {:.3f} ms",
      n.plots_in, side.plots_out, rate, n.plots_rejected(), n.pairs, n.blocks, n.tracks_in, side.adsb_in,
      side.adsb_invalid, side.dropped_queue_full, side.invalid_samples, side.sequence_gaps,
      std::chrono::duration<double, std::milli>(process_max_).count(),
      std::chrono::duration<double, std::milli>(write_max_).count());
  process_max_ = write_max_ = std::chrono::steady_clock::duration::zero();
  if (cfg_.dds.security.enabled) {
    const SecurityCounts sec = SecurityCountsNow();
    line += fmt::format(" | security: participants authenticated {} rejected {}, denied {}",
                        sec.participants_authenticated, sec.participants_rejected, sec.denied);
  }
  const auto& radars = cfg_.pipeline.network.radars;
  for (std::size_t r = 0; r < radars.size(); ++r) {
    const RadarEstimate& e = pipeline.radar_estimate(static_cast<RadarIndex>(r));
    const auto sd = [&](int i) { return std::sqrt(std::max(0.0, e.covariance(i, i))); };
    line += fmt::format(" | {} dR {:.2f}±{:.2f} m K {:.3e}±{:.1e} dAz {:.4f}±{:.4f} deg ({})", radars[r].id,
                        e.bias.range_bias_m, sd(kRangeBias), e.bias.range_gain, sd(kRangeGain),
                        e.bias.azimuth_bias_rad * kRadToDeg, sd(kAzimuthBias) * kRadToDeg, ToString(e.status));
  }
  spdlog::info("{}", line);
}

}  // namespace ssrbias::dds
