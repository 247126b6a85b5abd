// DDS ↔ core conversions (see mapping.hpp).
#include "ssrbias/dds/mapping.hpp"

#include "ssrbias/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ssrbias::dds {
namespace {

template <std::size_t N>
bool Assign(eprosima::fastrtps::fixed_string<N>* out, std::string_view text) {
  if (text.size() > N) return false;
  *out = std::string(text);
  return true;
}

template <std::size_t N>
std::string_view View(const eprosima::fastrtps::fixed_string<N>& s) {
  return {s.c_str(), s.size()};
}

}  // namespace

const char* ToString(EdgeError e) {
  switch (e) {
    case EdgeError::kNone: return "none";
    case EdgeError::kUnknownRadar: return "unknown_radar";
    case EdgeError::kRadarMismatch: return "radar_topic_mismatch";
    case EdgeError::kFieldTooLong: return "field_too_long";
    case EdgeError::kCount: break;
  }
  return "?";
}

std::string IdentityString(const Identity& id) {
  return AircraftIdentity(id.track_id, id.mode_s, id.mode_3a);
}

Identity IdentityOf(const msg::Plot& in) {
  return {in.track_id().to_string(), in.mode_s().to_string(), in.mode_3a().to_string()};
}

Identity IdentityOf(const msg::TrackState& in) {
  return {in.track_id().to_string(), in.mode_s().to_string(), in.mode_3a().to_string()};
}

Identity TrackIdentity(const AircraftRegistry& aircraft, const TrackState& track) {
  Identity id;
  const std::string& name = aircraft.Name(track.aircraft);
  if (name.rfind("mode_s:", 0) == 0) {
    id.mode_s = name.substr(7);
  } else if (name.rfind("mode_3a:", 0) == 0) {
    id.mode_3a = name.substr(8);
  } else {
    id.track_id = name.rfind("track:", 0) == 0 ? name.substr(6) : name;
  }
  if (id.mode_s.empty() && track.mode_s != 0) id.mode_s = io::FormatModeSAddress(track.mode_s);
  if (id.mode_3a.empty() && track.mode_3a != kNoMode3A) id.mode_3a = io::FormatMode3ACode(track.mode_3a);
  return id;
}

namespace {
AircraftIndex Intern(AircraftRegistry* aircraft, std::string_view track_id, std::string_view mode_s,
                     std::string_view mode_3a) {
  if (track_id.empty() && mode_s.empty() && mode_3a.empty()) return kNoAircraft;
  return aircraft->Intern(AircraftIdentity(track_id, mode_s, mode_3a));
}
std::uint32_t Address(std::string_view mode_s) {
  std::uint32_t address = 0;
  return io::ParseModeSAddress(mode_s, &address) ? address : 0;
}
std::uint16_t Code(std::string_view mode_3a) {
  std::uint16_t code = kNoMode3A;
  return io::ParseMode3ACode(mode_3a, &code) ? code : kNoMode3A;
}
}  // namespace

// ---- Plot ------------------------------------------------------------------

EdgeError ToMsg(const Plot& plot, std::string_view radar_id, const Identity& identity,
                msg::Plot* out, double azimuth_deg) {
  out->stream(0);
  out->seq(plot.seq);
  out->time_s(plot.time_s);
  out->range_m(plot.range_m);
  out->azimuth_deg(std::isnan(azimuth_deg) ? plot.azimuth_rad * kRadToDeg : azimuth_deg);
  out->flight_level(plot.flight_level);
  if (!Assign(&out->radar(), radar_id) || !Assign(&out->track_id(), identity.track_id) ||
      !Assign(&out->mode_s(), identity.mode_s) || !Assign(&out->mode_3a(), identity.mode_3a)) {
    return EdgeError::kFieldTooLong;
  }
  return EdgeError::kNone;
}

EdgeError FromMsg(const msg::Plot& in, RadarIndex topic_radar, const NetworkOptions& network,
                  AircraftRegistry* aircraft, Plot* out) {
  RadarIndex radar = topic_radar;
  const std::string_view id = View(in.radar());
  if (topic_radar < 0) {
    radar = network.Find(std::string(id));
    if (radar < 0) return EdgeError::kUnknownRadar;
  } else if (!id.empty() && id != network.radars[static_cast<std::size_t>(topic_radar)].id) {
    return EdgeError::kRadarMismatch;
  }
  out->time_s = in.time_s();
  out->radar = radar;
  out->range_m = in.range_m();
  out->azimuth_rad = in.azimuth_deg() * kDegToRad;
  out->flight_level = in.flight_level();
  out->seq = in.seq();
  out->aircraft = Intern(aircraft, View(in.track_id()), View(in.mode_s()), View(in.mode_3a()));
  out->mode_s = Address(View(in.mode_s()));  // ADS-B matching, the track link
  out->mode_3a = Code(View(in.mode_3a()));   // identity check, the track link
  out->identity_kind = !View(in.track_id()).empty() ? IdentityKind::kTrack
                       : !View(in.mode_s()).empty()   ? IdentityKind::kModeS
                       : !View(in.mode_3a()).empty()  ? IdentityKind::kMode3A
                                               : IdentityKind::kNone;
  return EdgeError::kNone;
}

// ---- TrackState ------------------------------------------------------------

EdgeError ToMsg(const TrackState& track, const Identity& identity, msg::TrackState* out,
                double x_m, double y_m) {
  out->stream(0);
  out->seq(0);
  out->time_s(track.time_s);
  out->vx_mps(track.vx_mps);
  out->vy_mps(track.vy_mps);
  out->x_m(x_m);
  out->y_m(y_m);
  if (!Assign(&out->track_id(), identity.track_id) || !Assign(&out->mode_s(), identity.mode_s) ||
      !Assign(&out->mode_3a(), identity.mode_3a)) {
    return EdgeError::kFieldTooLong;
  }
  return EdgeError::kNone;
}

void FromMsg(const msg::TrackState& in, AircraftRegistry* aircraft, TrackState* out) {
  out->time_s = in.time_s();
  out->vx_mps = in.vx_mps();
  out->vy_mps = in.vy_mps();
  out->aircraft = Intern(aircraft, View(in.track_id()), View(in.mode_s()), View(in.mode_3a()));
  // What links the track to plots that carry only these (core/track_links.hpp).
  out->mode_s = Address(View(in.mode_s()));
  out->mode_3a = Code(View(in.mode_3a()));
}

// ---- AdsbReport ---------------------------------------------------------------

const char* ToString(AdsbEdgeError e) {
  switch (e) {
    case AdsbEdgeError::kNone: return "none";
    case AdsbEdgeError::kNotFinite: return "adsb_not_finite";
    case AdsbEdgeError::kLatLonRange: return "adsb_lat_lon_out_of_range";
    case AdsbEdgeError::kAddress: return "adsb_bad_address";
    case AdsbEdgeError::kQualityRange: return "adsb_quality_out_of_range";
    case AdsbEdgeError::kExtraNotFinite: return "adsb_extra_not_finite";
    case AdsbEdgeError::kNotPlaced: return "adsb_not_placed";
    case AdsbEdgeError::kCount: break;
  }
  return "?";
}

namespace {
bool NanOrFinite(double v) { return std::isnan(v) || std::isfinite(v); }
}  // namespace

AdsbEdgeError ToMsg(const io::AdsbRecord& r, msg::AdsbReport* out) {
  out->stream(0);
  out->seq(0);
  out->time_s(r.report.time_s);
  out->address(r.report.address);
  out->lat_deg(r.lat_deg);
  out->lon_deg(r.lon_deg);
  out->geo_alt_m(r.geo_alt_m);
  out->east_mps(r.east_mps);
  out->north_mps(r.north_mps);
  out->nacp(static_cast<std::int16_t>(std::clamp(r.report.nacp, -32768, 32767)));
  out->nic(static_cast<std::int16_t>(std::clamp(r.report.nic, -32768, 32767)));
  if (!(std::abs(r.lat_deg) <= 90.0 && std::abs(r.lon_deg) <= 180.0)) return AdsbEdgeError::kLatLonRange;
  return AdsbEdgeError::kNone;
}

AdsbEdgeError FromMsg(const msg::AdsbReport& in, const io::GeodeticToPlane& to_plane, AdsbReport* out,
                      io::AdsbRecord* extras) {
  const double lat = in.lat_deg(), lon = in.lon_deg();
  if (!std::isfinite(in.time_s()) || !std::isfinite(lat) || !std::isfinite(lon)) return AdsbEdgeError::kNotFinite;
  if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0)) return AdsbEdgeError::kLatLonRange;
  if (in.address() == 0 || in.address() > 0xFFFFFFU) return AdsbEdgeError::kAddress;
  if (in.nacp() < -1 || in.nacp() > 11 || in.nic() < -1 || in.nic() > 11) return AdsbEdgeError::kQualityRange;
  if (!NanOrFinite(in.geo_alt_m()) || !NanOrFinite(in.east_mps()) || !NanOrFinite(in.north_mps())) {
    return AdsbEdgeError::kExtraNotFinite;
  }
  Vec2 p;
  if (!to_plane || !to_plane(lat, lon, &p) || !p.allFinite()) return AdsbEdgeError::kNotPlaced;
  out->time_s = in.time_s();
  out->address = in.address();
  out->p = p;
  out->nacp = in.nacp();
  out->nic = in.nic();
  if (extras != nullptr) {
    extras->report = *out;
    extras->line = 0;
    extras->lat_deg = lat;
    extras->lon_deg = lon;
    extras->geo_alt_m = in.geo_alt_m();
    extras->east_mps = in.east_mps();
    extras->north_mps = in.north_mps();
  }
  return AdsbEdgeError::kNone;
}

// ---- AdsbRadarStatus ---------------------------------------------------------

void ToMsg(const AdsbRadarEstimate& e, msg::AdsbRadarStatus* out) {
  out->observable(e.observable);
  out->plots(e.plots);
  out->aircraft(e.aircraft);
  out->range_bias_m(e.bias.range_bias_m);
  out->range_gain(e.bias.range_gain);
  out->azimuth_bias_deg(e.bias.azimuth_bias_rad * kRadToDeg);
  CovarianceToWire(e.covariance, &out->covariance());
}

AdsbRadarEstimate FromMsg(const msg::AdsbRadarStatus& in) {
  AdsbRadarEstimate e;
  e.observable = in.observable();
  e.plots = in.plots();
  e.aircraft = in.aircraft();
  e.bias = RadarBias{in.range_bias_m(), in.range_gain(), in.azimuth_bias_deg() * kDegToRad};
  e.covariance = CovarianceFromWire(in.covariance());
  return e;
}

// ---- CorrectedPlot -----------------------------------------------------------

void ToMsg(const CorrectedPlot& corrected, const msg::Plot& input, msg::CorrectedPlot* out) {
  out->input(input);
  out->range_corrected_m(corrected.range_corrected_m);
  out->azimuth_corrected_deg(corrected.azimuth_corrected_rad * kRadToDeg);
  out->transponder_bias_m(corrected.transponder_bias_m);
  out->x_m(corrected.x_m);
  out->y_m(corrected.y_m);
  out->height_source(static_cast<std::uint8_t>(corrected.height_source));
  out->status(static_cast<std::uint8_t>(corrected.status));
  out->time_corrected_s(corrected.time_corrected_s);
}

EdgeError FromMsg(const msg::CorrectedPlot& in, const NetworkOptions& network,
                  AircraftRegistry* aircraft, CorrectedPlot* out) {
  const EdgeError e = FromMsg(in.input(), -1, network, aircraft, &out->plot);
  if (e != EdgeError::kNone) return e;
  out->range_corrected_m = in.range_corrected_m();
  out->azimuth_corrected_rad = in.azimuth_corrected_deg() * kDegToRad;
  out->transponder_bias_m = in.transponder_bias_m();
  out->x_m = in.x_m();
  out->y_m = in.y_m();
  out->time_corrected_s = in.time_corrected_s();
  // An unknown code (a newer sender) reads as "default height".
  out->height_source = in.height_source() <= static_cast<std::uint8_t>(HeightSource::kDefault)
                           ? static_cast<HeightSource>(in.height_source())
                           : HeightSource::kDefault;
  // An unknown status code (a newer sender) reads as "forwarded as measured".
  out->status = in.status() < static_cast<std::uint8_t>(PlotStatus::kCount) ? static_cast<PlotStatus>(in.status())
                                                                             : PlotStatus::kNotFinite;
  return EdgeError::kNone;
}

// ---- BiasEstimate ------------------------------------------------------------

void CovarianceToWire(const Mat3& internal, std::array<double, 9>* wire) {
  // C_wire = S·C·S, S = diag(1, 1, 180/π): the azimuth row and column in degrees.
  const Vec3 s{1.0, 1.0, kRadToDeg};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) (*wire)[static_cast<std::size_t>(3 * i + j)] = internal(i, j) * s[i] * s[j];
  }
}

Mat3 CovarianceFromWire(const std::array<double, 9>& wire) {
  const Vec3 s{1.0, 1.0, kDegToRad};
  Mat3 c;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) c(i, j) = wire[static_cast<std::size_t>(3 * i + j)] * s[i] * s[j];
  }
  return c;
}

msg::EstimateStatus ToMsg(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kNoEstimate: return msg::ESTIMATE_NONE;
    case EstimateStatus::kValid: return msg::ESTIMATE_VALID;
    case EstimateStatus::kUnobservable: return msg::ESTIMATE_UNOBSERVABLE;
    case EstimateStatus::kStale: return msg::ESTIMATE_STALE;
  }
  return msg::ESTIMATE_NONE;
}

EstimateStatus FromMsg(msg::EstimateStatus s) {
  switch (s) {
    case msg::ESTIMATE_NONE: return EstimateStatus::kNoEstimate;
    case msg::ESTIMATE_VALID: return EstimateStatus::kValid;
    case msg::ESTIMATE_UNOBSERVABLE: return EstimateStatus::kUnobservable;
    case msg::ESTIMATE_STALE: return EstimateStatus::kStale;
  }
  return EstimateStatus::kNoEstimate;
}

void ToMsg(const RadarEstimate& estimate, std::string_view radar_id, std::int64_t block,
           TimeS time_s, msg::BiasEstimate* out) {
  out->radar(std::string(radar_id.substr(0, 32)));
  out->block(block);
  out->time_s(time_s);
  out->range_bias_m(estimate.bias.range_bias_m);
  out->range_gain(estimate.bias.range_gain);
  out->azimuth_bias_deg(estimate.bias.azimuth_bias_rad * kRadToDeg);
  CovarianceToWire(estimate.covariance, &out->covariance());
  out->status(ToMsg(estimate.status));
  out->valid(estimate.observable());
  out->pairs_in_block(estimate.pairs_in_block);
  out->blocks_without_data(estimate.blocks_without_data);
  out->time_bias_estimated(estimate.has_time_bias);
  out->time_bias_s(estimate.has_time_bias ? estimate.time_bias_s : 0.0);
  out->sigma_time_bias_s(estimate.has_time_bias ? std::sqrt(std::max(estimate.time_bias_var, 0.0)) : 0.0);
  out->sigma_relative_time_bias_s(
      estimate.has_time_bias ? std::sqrt(std::max(estimate.relative_time_bias_var, 0.0)) : 0.0);
  out->sigma_common_time_bias_s(
      estimate.has_time_bias ? std::sqrt(std::max(estimate.common_time_bias_var, 0.0)) : 0.0);
}

RadarEstimate FromMsg(const msg::BiasEstimate& in, std::int64_t* block, TimeS* time_s) {
  RadarEstimate e;
  e.bias.range_bias_m = in.range_bias_m();
  e.bias.range_gain = in.range_gain();
  e.bias.azimuth_bias_rad = in.azimuth_bias_deg() * kDegToRad;
  e.covariance = CovarianceFromWire(in.covariance());
  e.status = FromMsg(in.status());
  e.pairs_in_block = in.pairs_in_block();
  e.blocks_without_data = in.blocks_without_data();
  if (in.time_bias_estimated()) {
    e.has_time_bias = true;
    e.time_bias_s = in.time_bias_s();
    e.time_bias_var = in.sigma_time_bias_s() * in.sigma_time_bias_s();
    e.relative_time_bias_var = in.sigma_relative_time_bias_s() * in.sigma_relative_time_bias_s();
    e.common_time_bias_var = in.sigma_common_time_bias_s() * in.sigma_common_time_bias_s();
  }
  if (block != nullptr) *block = in.block();
  if (time_s != nullptr) *time_s = in.time_s();
  return e;
}

}  // namespace ssrbias::dds
