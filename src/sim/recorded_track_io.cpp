// Recorded trajectories from CAT062 recordings, and aircraft to YAML
// (sim/recorded_track_io.hpp).
#include "ssrbias/sim/recorded_track_io.hpp"

#include "ssrbias/io/asterix_reader.hpp"
#include "ssrbias/io/text.hpp"

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <utility>
#include <map>
#include <ostream>

namespace ssrbias::sim {

RecordingTracks ReadCat062Tracks(const std::string& path, TrackPosition position,
                                 const GeodeticProjection& project) {
  const bool geodetic = position == TrackPosition::kGeodetic;
  io::asterix::Reader reader(path);
  io::asterix::Record rec;
  RecordingTracks out;
  std::map<std::uint32_t, std::size_t> index;  // (SAC, SIC, track number) → track
  double lat_sum = 0.0, lon_sum = 0.0;
  std::uint64_t positions = 0;
  bool started = false;
  while (reader.Next(&rec)) {
    if (rec.category != io::asterix::Category::kCat062) continue;
    ++out.records;
    const io::asterix::Cat062Track& c = rec.cat062;
    const bool has_position = geodetic ? (c.lat_deg && c.lon_deg) : (c.x_m && c.y_m);
    if (!c.track_number || !has_position || !std::isfinite(rec.time_s)) {
      ++out.records_without_position;
      continue;
    }
    if (geodetic) {
      lat_sum += *c.lat_deg;
      lon_sum += *c.lon_deg;
    }
    ++positions;
    if (!started) out.first_time_s = rec.time_s;
    started = true;
    if (geodetic && !project) continue;
    TrackSample s;
    s.time_s = rec.time_s - out.first_time_s;
    if (!geodetic) {
      s.position_m = Vec2(*c.x_m, *c.y_m);
    } else if (!project(*c.lat_deg, *c.lon_deg, &s.position_m)) {
      ++out.records_without_position;
      continue;
    }
    s.flight_level = c.flight_level.value_or(kNaN);
    const io::asterix::DataSource src = c.source.value_or(io::asterix::DataSource{});
    const std::uint32_t key = (std::uint32_t{src.sac} << 24) | (std::uint32_t{src.sic} << 16) | *c.track_number;
    auto [it, fresh] = index.emplace(key, out.tracks.size());
    if (fresh) {
      out.tracks.emplace_back();
      out.tracks.back().track_id = std::to_string(*c.track_number);
    }
    RecordedTrack& t = out.tracks[it->second];
    char buf[16];
    if (c.aircraft_address && t.mode_s.empty()) {
      std::snprintf(buf, sizeof buf, "%06X", static_cast<unsigned>(*c.aircraft_address & 0xFFFFFFu));
      t.mode_s = buf;
    }
    if (c.mode_3a && c.mode_3a->usable() && t.mode_3a.empty()) {
      std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(c.mode_3a->code & 07777u));
      t.mode_3a = buf;
    }
    t.samples.push_back(s);
  }
  if (positions > 0) {
    out.mean_lat_deg = lat_sum / static_cast<double>(positions);
    out.mean_lon_deg = lon_sum / static_cast<double>(positions);
  }
  return out;
}

namespace {

// "key: value, key: value" with every number in its shortest round-trip
// form (null when not finite) and every text quoted.
void Numbers(std::string* b, std::initializer_list<std::pair<const char*, double>> fields) {
  const char* sep = "";
  for (const auto& [key, v] : fields) {
    *b += sep;
    *b += key;
    *b += ": ";
    if (std::isfinite(v)) {
      io::AppendDouble(b, v);
    } else {
      *b += "null";
    }
    sep = ", ";
  }
}

void Texts(std::string* b, std::initializer_list<std::pair<const char*, const std::string*>> fields) {
  for (const auto& [key, v] : fields) {
    *b += key;
    *b += ": \"";
    *b += *v;  // track numbers, hex addresses, octal codes: nothing to escape
    *b += "\", ";
  }
}

}  // namespace

void WriteAircraftYaml(std::ostream& out, const std::vector<AircraftSpec>& aircraft) {
  out << "aircraft:\n";
  std::string b;
  for (const AircraftSpec& a : aircraft) {
    b = "  - {";
    Texts(&b, {{"track_id", &a.track_id}, {"mode_s", &a.mode_s}, {"mode_3a", &a.mode_3a}});
    Numbers(&b, {{"flight_level", a.flight_level}});
    b += ",\n     start: {";
    Numbers(&b, {{"x_m", a.start_m.x()}, {"y_m", a.start_m.y()}});
    b += "}, ";
    Numbers(&b, {{"heading_deg", a.heading_rad * kRadToDeg},
                 {"speed_mps", a.speed_mps},
                 {"transponder_bias_m", a.transponder_bias_m},
                 {"start_s", a.start_s},
                 {"end_s", a.end_s}});
    b += ",\n     legs: [";
    for (std::size_t k = 0; k < a.legs.size(); ++k) {
      const Leg& l = a.legs[k];
      b += k == 0 ? "{" : ",\n            {";
      Numbers(&b, {{"duration_s", l.duration_s},
                   {"turn_rate_deg_s", l.turn_rate_rad_s * kRadToDeg},
                   {"acceleration_mps2", l.acceleration_mps2},
                   {"climb_rate_mps", l.climb_rate_mps}});
      b += '}';
    }
    b += "]}\n";
    out << b;
  }
}

}  // namespace ssrbias::sim
