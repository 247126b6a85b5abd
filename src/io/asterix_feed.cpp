// ASTERIX records → pipeline inputs (see ssrbias/io/asterix_feed.hpp).
#include "ssrbias/io/asterix_feed.hpp"
#include "ssrbias/io/text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace ssrbias::io {

const char* ToString(AsterixSkip s) {
  switch (s) {
    case AsterixSkip::kNoPosition: return "asterix_no_position";
    case AsterixSkip::kNoTime: return "asterix_no_time";
    case AsterixSkip::kNoSource: return "asterix_no_source";
    case AsterixSkip::kUnconfiguredSource: return "asterix_unconfigured_source";
    case AsterixSkip::kPrimaryOnly: return "asterix_primary_only";
    case AsterixSkip::kNoVelocity: return "asterix_no_velocity";
    case AsterixSkip::kNoTrackIdentity: return "asterix_no_track_identity";
    case AsterixSkip::kAdsbNoPosition: return "asterix_adsb_no_position";
    case AsterixSkip::kAdsbNoAddress: return "asterix_adsb_no_address";
    case AsterixSkip::kAdsbSimulated: return "asterix_adsb_simulated_or_test";
    case AsterixSkip::kAdsbNotPlaced: return "asterix_adsb_not_placed";
    case AsterixSkip::kCount: break;
  }
  return "unknown";
}

namespace {

// DO-260 (MOPS version 0) NUCp → the NACp whose 95 % accuracy bound is equal
// to or wider than the NUCp's (μ), and the NIC whose containment radius is
// equal to or wider than its HPL (asterix_feed.hpp).
constexpr int kNucpToNacp[16] = {-1, 1, 1, 4, 5, 6, 7, 8, 10, 11, -1, -1, -1, -1, -1, -1};
constexpr int kNucpToNic[16] = {-1, 1, 1, 4, 5, 6, 7, 8, 10, 11, -1, -1, -1, -1, -1, -1};

}  // namespace

int Cat021Nacp(const asterix::Cat021Report& r) {
  if (!r.quality) return -1;
  const asterix::Cat021Quality& q = *r.quality;
  if (r.mops && r.mops->vn == 0) return kNucpToNacp[q.nucp_nic & 0x0FU];
  if (!q.has_second_octet) return -1;  // version ≥ 1 without NACp, or no version: ambiguous
  return q.nacp <= 11 ? q.nacp : -1;
}

int Cat021Nic(const asterix::Cat021Report& r) {
  if (!r.quality) return -1;
  const asterix::Cat021Quality& q = *r.quality;
  if (r.mops && r.mops->vn == 0) return kNucpToNic[q.nucp_nic & 0x0FU];
  if (!r.mops && !q.has_second_octet) return -1;
  return q.nucp_nic <= 11 ? q.nucp_nic : -1;
}

bool Cat021ToAdsb(const asterix::Record& record, const GeodeticToPlane& to_plane, AdsbRecord* out, AsterixSkip* why) {
  const asterix::Cat021Report& r = record.cat021;
  if (r.simulated_or_test()) {
    *why = AsterixSkip::kAdsbSimulated;
    return false;
  }
  if (!r.target_address || (r.descriptor && r.descriptor->atp != 0)) {
    *why = AsterixSkip::kAdsbNoAddress;
    return false;
  }
  if (!r.lat_deg || !r.lon_deg) {
    *why = AsterixSkip::kAdsbNoPosition;
    return false;
  }
  if (!r.position_time_s() || !std::isfinite(record.time_s)) {
    *why = AsterixSkip::kNoTime;
    return false;
  }
  const double lat = *r.lat_deg, lon = *r.lon_deg;
  if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0)) {
    *why = AsterixSkip::kAdsbNotPlaced;
    return false;
  }
  AdsbReport& a = out->report;
  a.time_s = record.time_s;
  a.address = *r.target_address;
  a.nacp = Cat021Nacp(r);
  a.nic = Cat021Nic(r);
  a.p = Vec2::Constant(kNaN);
  if (to_plane && (!to_plane(lat, lon, &a.p) || !a.p.allFinite())) {
    *why = AsterixSkip::kAdsbNotPlaced;
    return false;
  }
  out->line = 0;
  out->lat_deg = lat;
  out->lon_deg = lon;
  out->geo_alt_m = r.geometric_height_m ? *r.geometric_height_m : kNaN;
  out->east_mps = out->north_mps = kNaN;
  if (r.ground_speed_mps && r.track_angle_deg && !r.ground_speed_range_exceeded) {
    const double ta = *r.track_angle_deg * kDegToRad;
    out->east_mps = *r.ground_speed_mps * std::sin(ta);
    out->north_mps = *r.ground_speed_mps * std::cos(ta);
  }
  return true;
}

bool AsterixFeed::MakeAdsb() {
  ++stats_.cat021;
  AsterixSkip why = AsterixSkip::kCount;
  if (!to_plane_ && !adsb_geodetic_only_) {
    Skip(AsterixSkip::kAdsbNotPlaced);
    if (!adsb_not_placed_reported_ && on_issue_) {
      adsb_not_placed_reported_ = true;
      LineIssue issue;
      issue.file = name_;
      issue.reason = ToString(AsterixSkip::kAdsbNotPlaced);
      issue.message = name_ + ": byte " + std::to_string(record_.offset) +
                      ": CAT021 positions are geodetic and cannot be placed on the system plane" +
                      (adsb_not_placed_reason_.empty() ? std::string() : " (" + adsb_not_placed_reason_ + ")") +
                      "; CAT021 reports are skipped (reported once)";
      on_issue_(issue);
    }
    return false;
  }
  if (!Cat021ToAdsb(record_, to_plane_, &adsb_, &why)) {
    Skip(why);
    return false;
  }
  ++stats_.adsb;
  return true;
}

AsterixFeed::AsterixFeed(asterix::Reader* reader, const NetworkOptions& network, AircraftRegistry* aircraft)
    : AsterixFeed(reader->name(), network, aircraft) {
  reader_ = reader;
}

AsterixFeed::AsterixFeed(std::string name, const NetworkOptions& network, AircraftRegistry* aircraft)
    : reader_(nullptr), name_(std::move(name)), aircraft_(aircraft), radar_of_source_(65536, -1) {
  for (std::size_t i = 0; i < network.radars.size(); ++i) {
    const RadarSite& r = network.radars[i];
    radar_ids_.push_back(r.id);
    if (r.sac >= 0 && r.sac < 256 && r.sic >= 0 && r.sic < 256) {
      radar_of_source_[static_cast<std::size_t>(r.sac * 256 + r.sic)] = static_cast<RadarIndex>(i);
    }
  }
}

AsterixFeed::Kind AsterixFeed::Skip(AsterixSkip reason) {
  ++stats_.skipped[static_cast<int>(reason)];
  forward_reason_ = reason;
  return Kind::kEnd;
}

AircraftIndex AsterixFeed::Identity(int kind, std::uint32_t value) {
  auto& cache = identities_[static_cast<std::size_t>(kind)];
  if (const auto it = cache.find(value); it != cache.end()) return it->second;
  char buf[16];
  std::string id;
  if (kind == 0) {
    std::snprintf(buf, sizeof buf, "%u", value);
    id = AircraftIdentity(buf, {}, {});
  } else if (kind == 1) {
    id = AircraftIdentity({}, FormatModeSAddress(value), {});
  } else {
    id = AircraftIdentity({}, {}, FormatMode3ACode(static_cast<std::uint16_t>(value)));
  }
  const AircraftIndex a = aircraft_->Intern(id);
  cache.emplace(value, a);
  return a;
}

AsterixFeed::Kind AsterixFeed::Next() {
  if (reader_ == nullptr) return Kind::kEnd;
  while (reader_->Next(&record_)) {
    if (const Kind k = Classify(); k != Kind::kEnd) return k;
  }
  return Kind::kEnd;
}

AsterixFeed::Kind AsterixFeed::Take(const asterix::Record& record) {
  record_ = record;
  return Classify();
}

AsterixFeed::Kind AsterixFeed::Classify() {
  if (record_.whole_block) return Kind::kPassBlock;
  switch (record_.category) {
    case asterix::Category::kCat048: {
      const Kind k = MakePlot();
      if (k == Kind::kPlot) return k;
      if (forward_unusable_) return Kind::kForward;
      break;
    }
    case asterix::Category::kCat062:
      if (MakeTrack()) return Kind::kTrack;
      break;
    case asterix::Category::kCat021:
      if (MakeAdsb()) return Kind::kAdsb;
      break;
    case asterix::Category::kCat034:
      ++stats_.service_messages;
      break;
    case asterix::Category::kCat063:
      ++stats_.sensor_status;
      break;
    case asterix::Category::kCat001:  // decoded, not yet a plot here: its block passes through whole
      break;
  }
  return Kind::kEnd;
}

namespace {

[[gnu::cold]] void ReportUnconfiguredSource(const std::string& name, std::uint64_t offset,
                                            const asterix::DataSource& source, const IssueCallback& on_issue) {
  LineIssue issue;
  issue.file = name;
  issue.reason = ToString(AsterixSkip::kUnconfiguredSource);
  issue.message = name + ": byte " + std::to_string(offset) + ": CAT048 from SAC " + std::to_string(source.sac) +
                  " SIC " + std::to_string(source.sic) +
                  " matches no configured radar (sac/sic); its plots are skipped (reported once per source)";
  on_issue(issue);
}

/// Text of each column of a CAT048 plot: the decoded values, as a CSV of the
/// same plots reads (the numbers only with number_text), written into `text`.
void WritePlotText(const asterix::Cat048Report& r, const Plot& p, std::string_view radar_id, bool number_text,
                   bool mode_3a_usable, std::array<char, 128>* text,
                   std::array<std::string_view, kPlotColumnCount>* columns) {
  auto& t = *columns;
  t.fill(std::string_view());
  char* out = text->data();
  char* const end = text->data() + text->size();
  auto put = [&out, end](PlotColumn c, auto&& write, std::array<std::string_view, kPlotColumnCount>* texts) {
    char* const begin = out;
    out = write(out, end);
    (*texts)[static_cast<int>(c)] = std::string_view(begin, static_cast<std::size_t>(out - begin));
  };
  auto number = [](double v) {
    return [v](char* b, char* e) { return std::isfinite(v) && e - b >= 32 ? ToCharsShortest(b, v) : std::to_chars(b, e, v).ptr; };
  };
  t[static_cast<int>(PlotColumn::kRadar)] = radar_id;
  if (number_text) {
    put(PlotColumn::kTime, number(p.time_s), &t);
    put(PlotColumn::kRange, number(p.range_m), &t);
    put(PlotColumn::kAzimuth, number(*r.azimuth_deg), &t);
  }
  if (r.aircraft_address) {
    const std::uint32_t a = *r.aircraft_address;
    put(PlotColumn::kModeS, [a](char* b, char*) {
      static constexpr char kHex[] = "0123456789ABCDEF";
      for (int i = 0; i < 6; ++i) b[i] = kHex[(a >> (20 - 4 * i)) & 0xFU];
      return b + 6;
    }, &t);
  }
  if (mode_3a_usable) {
    const std::uint32_t code = r.mode_3a->code;
    put(PlotColumn::kMode3A, [code](char* b, char*) {
      for (int i = 0; i < 4; ++i) b[i] = static_cast<char>('0' + ((code >> (9 - 3 * i)) & 7U));
      return b + 4;
    }, &t);
  }
  if (number_text && std::isfinite(p.flight_level)) put(PlotColumn::kFlightLevel, number(p.flight_level), &t);
}

}  // namespace

AsterixFeed::Kind AsterixFeed::MakePlot() {
  const asterix::Cat048Report& r = record_.cat048;
  if (!r.source) {
    return Skip(AsterixSkip::kNoSource);
  }
  const int source = r.source->sac * 256 + r.source->sic;
  const RadarIndex radar = radar_of_source_[static_cast<std::size_t>(source)];
  if (radar < 0) {
    Skip(AsterixSkip::kUnconfiguredSource);
    if (stats_.unconfigured_sources[source]++ == 0 && on_issue_) {
      ReportUnconfiguredSource(name_, record_.offset, *r.source, on_issue_);
    }
    return Kind::kEnd;
  }
  if (!r.range_m) {
    return Skip(AsterixSkip::kNoPosition);
  }
  if (!r.time_of_day_s || !std::isfinite(record_.time_s)) {
    return Skip(AsterixSkip::kNoTime);
  }
  if (r.descriptor && !r.descriptor->secondary()) {
    return Skip(AsterixSkip::kPrimaryOnly);
  }
  Plot& p = plot_.record.plot;
  p.time_s = record_.time_s;
  p.radar = radar;
  p.range_m = *r.range_m;
  p.azimuth_rad = *r.azimuth_deg * kDegToRad;
  if (p.azimuth_rad >= 2.0 * kPi) p.azimuth_rad = std::nextafter(2.0 * kPi, 0.0);
  p.flight_level = kNaN;
  if (r.flight_level) {
    if (!r.flight_level_not_validated && !r.flight_level_garbled) {
      p.flight_level = *r.flight_level;
    } else {
      ++stats_.flight_level_not_used;
    }
  }
  const bool mode_3a_usable = r.mode_3a && r.mode_3a->usable();
  if (r.mode_3a && !mode_3a_usable) ++stats_.mode_3a_not_used;
  if (!r.aircraft_address) ++stats_.without_address;
  p.mode_s = r.aircraft_address ? static_cast<std::uint32_t>(*r.aircraft_address) & 0xFFFFFFu : 0u;
  p.mode_3a = mode_3a_usable ? static_cast<std::uint16_t>(r.mode_3a->code & 07777U) : kNoMode3A;
  // I048/161 is the radar's own track number, one numbering per radar: not
  // an identity across radars (docs/design.md: the address is the usual link).
  if (r.aircraft_address) {
    p.aircraft = Identity(1, *r.aircraft_address);
    p.identity_kind = IdentityKind::kModeS;
  } else if (mode_3a_usable) {
    p.aircraft = Identity(2, r.mode_3a->code);
    p.identity_kind = IdentityKind::kMode3A;
  } else {
    p.aircraft = kNoAircraft;
    p.identity_kind = IdentityKind::kNone;
  }
  p.seq = stats_.plots++;
  plot_.offset = record_.offset;
  plot_.record.line = 0;
  plot_.use_for_estimation = !r.simulated_or_test();
  plot_.field_monitor = r.field_monitor();
  if (!plot_.use_for_estimation) ++stats_.simulated_or_test;
  if (plot_.field_monitor) ++stats_.field_monitor;

  WritePlotText(r, p, radar_ids_[static_cast<std::size_t>(radar)], number_text_, mode_3a_usable, &text_,
                &plot_.record.text);
  return Kind::kPlot;
}

bool AsterixFeed::MakeTrack() {
  const asterix::Cat062Track& r = record_.cat062;
  if (!r.time_of_day_s || !std::isfinite(record_.time_s)) {
    Skip(AsterixSkip::kNoTime);
    return false;
  }
  if (!r.vx_mps) {
    Skip(AsterixSkip::kNoVelocity);
    return false;
  }
  // The track's identity as every path interns it (AircraftIdentity: its
  // I062/040 track number first), with the address and code that link it to
  // the CAT048 plots (core/track_links.hpp).
  const bool mode_3a_usable = r.mode_3a && r.mode_3a->usable();
  AircraftIndex a = kNoAircraft;
  if (r.track_number) {
    a = Identity(0, *r.track_number);
  } else if (r.aircraft_address) {
    a = Identity(1, *r.aircraft_address);
  } else if (mode_3a_usable) {
    a = Identity(2, r.mode_3a->code);
  } else {
    Skip(AsterixSkip::kNoTrackIdentity);
    return false;
  }
  TrackState& s = track_.record.track;
  s.time_s = record_.time_s;
  s.aircraft = a;
  s.mode_s = r.aircraft_address ? static_cast<std::uint32_t>(*r.aircraft_address) & 0xFFFFFFu : 0u;
  s.mode_3a = mode_3a_usable ? static_cast<std::uint16_t>(r.mode_3a->code & 07777U) : kNoMode3A;
  s.vx_mps = *r.vx_mps;
  s.vy_mps = *r.vy_mps;
  track_.record.line = 0;
  track_.offset = record_.offset;
  ++stats_.tracks;
  return true;
}

}  // namespace ssrbias::io
