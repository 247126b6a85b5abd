// Recorded trajectories from CAT062 recordings and position lists, and aircraft to YAML
// (sim/recorded_track_io.hpp).
#include "ssrbias/sim/recorded_track_io.hpp"

#include "ssrbias/io/asterix_reader.hpp"
#include "ssrbias/io/csv_reader.hpp"
#include "ssrbias/io/text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <string_view>
#include <utility>
#include <ostream>

namespace ssrbias::sim {

namespace {

// What both readers do with a position: the mean of the geodetic ones (the
// default origin), the samples grouped by track under the first address and
// code the track carries, and scenario time 0 at the earliest sample.
class TrackCollector {
 public:
  TrackCollector(TrackPosition position, const GeodeticProjection& project)
      : geodetic_(position == TrackPosition::kGeodetic), project_(project) {}

  // One position of a track (lat/lon in degrees, or plane x/y in metres);
  // false when the projection refuses it.
  bool Add(const std::string& key, const std::string& track_id, double time_s, double a, double b,
           double flight_level, const std::string& mode_s, const std::string& mode_3a) {
    if (geodetic_) {
      lat_sum_ += a;
      lon_sum_ += b;
    }
    ++positions_;
    first_time_s_ = std::min(first_time_s_, time_s);
    if (geodetic_ && !project_) return true;  // the first pass: only the mean
    TrackSample s;
    s.time_s = time_s;
    if (!geodetic_) {
      s.position_m = Vec2(a, b);
    } else if (!project_(a, b, &s.position_m)) {
      return false;
    }
    s.flight_level = flight_level;
    auto [it, fresh] = index_.emplace(key, out_.tracks.size());
    if (fresh) {
      out_.tracks.emplace_back();
      out_.tracks.back().track_id = track_id;
    }
    RecordedTrack& t = out_.tracks[it->second];
    if (t.mode_s.empty()) t.mode_s = mode_s;
    if (t.mode_3a.empty()) t.mode_3a = mode_3a;
    t.samples.push_back(s);
    return true;
  }

  RecordingTracks Finish(std::uint64_t records, std::uint64_t without_position) {
    out_.records = records;
    out_.records_without_position = without_position;
    out_.first_time_s = positions_ > 0 ? first_time_s_ : 0.0;
    for (RecordedTrack& t : out_.tracks)
      for (TrackSample& s : t.samples) s.time_s -= out_.first_time_s;
    if (geodetic_ && positions_ > 0) {
      out_.mean_lat_deg = lat_sum_ / static_cast<double>(positions_);
      out_.mean_lon_deg = lon_sum_ / static_cast<double>(positions_);
    }
    return std::move(out_);
  }

 private:
  bool geodetic_;
  const GeodeticProjection& project_;
  RecordingTracks out_;
  std::map<std::string, std::size_t> index_;
  double lat_sum_ = 0.0, lon_sum_ = 0.0;
  double first_time_s_ = std::numeric_limits<double>::infinity();
  std::uint64_t positions_ = 0;
};

}  // namespace

RecordingTracks ReadCat062Tracks(const std::string& path, TrackPosition position,
                                 const GeodeticProjection& project) {
  const bool geodetic = position == TrackPosition::kGeodetic;
  io::asterix::Reader reader(path);
  io::asterix::Record rec;
  TrackCollector tracks(position, project);
  std::uint64_t records = 0, without_position = 0;
  while (reader.Next(&rec)) {
    if (rec.category != io::asterix::Category::kCat062) continue;
    ++records;
    const io::asterix::Cat062Track& c = rec.cat062;
    const bool has_position = geodetic ? (c.lat_deg && c.lon_deg) : (c.x_m && c.y_m);
    if (!c.track_number || !has_position || !std::isfinite(rec.time_s)) {
      ++without_position;
      continue;
    }
    const io::asterix::DataSource src = c.source.value_or(io::asterix::DataSource{});
    const std::string key = std::to_string(src.sac) + "/" + std::to_string(src.sic) + "/" +
                            std::to_string(*c.track_number);
    const bool added = tracks.Add(key, std::to_string(*c.track_number), rec.time_s,
                                  geodetic ? *c.lat_deg : *c.x_m, geodetic ? *c.lon_deg : *c.y_m,
                                  c.flight_level.value_or(kNaN), c.aircraft_address ? io::FormatModeSAddress(*c.aircraft_address) : "",
                                  c.mode_3a && c.mode_3a->usable() ? io::FormatMode3ACode(c.mode_3a->code) : "");
    if (!added) ++without_position;
  }
  return tracks.Finish(records, without_position);
}

namespace {

// The columns of a position list, found in its header.
struct PositionColumns {
  int time = -1, track = -1, a = -1, b = -1, flight_level = -1, mode_s = -1, mode_3a = -1;
};

PositionColumns FindPositionColumns(const io::CsvHeader& h, bool geodetic, const std::string& file) {
  PositionColumns c;
  const char* a = geodetic ? "lat_deg" : "x_m";
  const char* b = geodetic ? "lon_deg" : "y_m";
  for (const char* name : {"time_s", "track_id", a, b}) {
    if (h.Find(name) < 0)
      throw io::IoError(file + ": missing required column \"" + name + "\" (a position list has time_s, track_id, " +
                        (geodetic ? "lat_deg, lon_deg (x_m, y_m with --cartesian)" : "x_m, y_m") +
                        " and optionally flight_level, mode_s, mode_3a)");
  }
  c.time = h.Find("time_s");
  c.track = h.Find("track_id");
  c.a = h.Find(a);
  c.b = h.Find(b);
  c.flight_level = h.Find("flight_level");
  c.mode_s = h.Find("mode_s");
  c.mode_3a = h.Find("mode_3a");
  return c;
}

// A field of the line, empty when the column is absent.
std::string_view Field(const std::vector<std::string_view>& f, int column) {
  return column >= 0 ? f[static_cast<std::size_t>(column)] : std::string_view{};
}

}  // namespace

RecordingTracks ReadPositionCsv(const std::string& path, TrackPosition position, const GeodeticProjection& project,
                                const io::IssueCallback& on_issue) {
  const bool geodetic = position == TrackPosition::kGeodetic;
  io::CsvLineSource source = io::CsvLineSource::OpenFile(path);
  const io::CsvHeader header = io::ReadCsvHeader(&source, "position list");
  const PositionColumns c = FindPositionColumns(header, geodetic, source.name());
  std::vector<std::string_view> f(header.size());
  io::ReadStats stats;
  TrackCollector tracks(position, project);
  std::string_view line;
  while (io::NextCsvDataLine(&source, &stats, on_issue, &line)) {
    if (io::SplitCsvLine(line, &f) != header.size()) {
      io::SkipCsvLine(source, &stats, on_issue, io::LineError::kMalformed,
                      "expected " + std::to_string(header.size()) + " fields");
      continue;
    }
    double t = 0.0, a = 0.0, b = 0.0, fl = kNaN;
    std::uint32_t address = 0;
    std::uint16_t code = 0;
    const std::string_view fl_text = Field(f, c.flight_level), s_text = Field(f, c.mode_s),
                           a_text = Field(f, c.mode_3a);
    if (io::ParseDouble(f[c.time], &t) != io::NumberParse::kOk || io::ParseDouble(f[c.a], &a) != io::NumberParse::kOk ||
        io::ParseDouble(f[c.b], &b) != io::NumberParse::kOk ||
        (!fl_text.empty() && io::ParseDouble(fl_text, &fl) != io::NumberParse::kOk) ||
        (!s_text.empty() && !io::ParseModeSAddress(s_text, &address)) ||
        (!a_text.empty() && !io::ParseMode3ACode(a_text, &code)) || f[c.track].empty()) {
      io::SkipCsvLine(source, &stats, on_issue, io::LineError::kMalformed,
                      "not a position (time_s, track_id and the position must be numbers; mode_s 6 hex digits, "
                      "mode_3a 4 octal digits)");
      continue;
    }
    const std::string id(f[c.track]);
    if (tracks.Add(id, id, t, a, b, fl, s_text.empty() ? "" : io::FormatModeSAddress(address),
                   a_text.empty() ? "" : io::FormatMode3ACode(code))) {
      ++stats.records;
    } else {
      io::SkipCsvLine(source, &stats, on_issue, io::LineError::kMalformed, "position outside the system plane");
    }
  }
  if (!source.error().empty()) throw io::IoError(source.error());
  return tracks.Finish(stats.data_lines, stats.total_skipped());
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
