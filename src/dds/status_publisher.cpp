// ServiceStatus and the status line (status_publisher.hpp).
#include "ssrbias/dds/status_publisher.hpp"

#include "ssrbias/core/adsb_stage.hpp"
#include "ssrbias/dds/mapping.hpp"
#include "ssrbias/dds/status_counters.hpp"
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

void StatusPublisher::Publish(const ServiceSide& side, const Pipeline& pipeline, const ops::Metrics& metrics,
                              bool end_of_stream) {
  msg::ServiceStatus s;
  s.end_of_stream(end_of_stream);
  FillCounters(side, pipeline, metrics, &s);
  if (end_of_stream) FillEstimates(side, pipeline, &s);
  writer_->Write(status_, &s, cfg_.dds.status_topic.c_str());
}

void StatusPublisher::FillCounters(const ServiceSide& side, const Pipeline& pipeline, const ops::Metrics& metrics,
                                   msg::ServiceStatus* s) {
  s->stream(side.stream);
  s->last_seq(side.last_seq);
  s->stream_plots_out(side.stream_plots_out);
  s->stream_gaps(side.stream_gaps);
  s->replay_mode(side.replay_mode);
  FillStatusCounters(pipeline, metrics, s);
  for (const RadarHealth& h : pipeline.radar_health()) {
    s->radar_consistency().push_back(h.consistency);
    s->radar_bias_jumps().push_back(h.jumps);
    s->radar_last_bias_jump_s().push_back(h.last_jump_s);
    s->radar_plots_served_by_track().push_back(h.plots_served_by_track);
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

void StatusPublisher::LogLine(const Pipeline& pipeline, const ops::Metrics& metrics,
                              std::chrono::steady_clock::time_point now) {
  const Counters& n = pipeline.counters();
  const double dt = std::chrono::duration<double>(now - last_line_at_).count();
  const double rate = dt > 0 ? static_cast<double>(n.plots_in - last_line_plots_) / dt : 0.0;
  last_line_at_ = now;
  last_line_plots_ = n.plots_in;
  // The counters of both tables, the zeros left out (dds.security's among them).
  std::string line = fmt::format("status: plots in {} out {} ({:.0f}/s) | {} | max process {:.3f} ms write {:.3f} ms",
                                 n.plots_in, metrics.plots_out_total(), rate,
                                 ops::CountersLine(n, metrics.service_counters().Read()),
                                 std::chrono::duration<double, std::milli>(process_max_).count(),
                                 std::chrono::duration<double, std::milli>(write_max_).count());
  process_max_ = write_max_ = std::chrono::steady_clock::duration::zero();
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
