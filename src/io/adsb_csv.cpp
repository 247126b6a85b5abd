#include "ssrbias/io/adsb_csv.hpp"

#include "ssrbias/io/text.hpp"

#include <cmath>
#include <limits>

namespace ssrbias::io {

AdsbCsvReader::AdsbCsvReader(CsvLineSource source, GeodeticToPlane to_plane)
    : source_(std::move(source)), to_plane_(std::move(to_plane)) {
  const CsvHeader header = ReadCsvHeader(&source_, "ADS-B");
  header.Require("time_s", source_.name());
  header.Require("mode_s", source_.name());
  time_ = header.Find("time_s");
  mode_s_ = header.Find("mode_s");
  x_ = header.Find("x_m");
  y_ = header.Find("y_m");
  lat_ = header.Find("lat_deg");
  lon_ = header.Find("lon_deg");
  nacp_ = header.Find("nacp");
  nic_ = header.Find("nic");
  const bool plane = x_ >= 0 && y_ >= 0;
  const bool geodetic = lat_ >= 0 && lon_ >= 0;
  if (!plane && !geodetic)
    throw IoError(source_.name() + ": the ADS-B file needs a position: columns x_m,y_m or lat_deg,lon_deg");
  if (!plane && !to_plane_)
    throw IoError(source_.name() + ": lat_deg,lon_deg positions need system.projection: wgs84, or flat with system.origin (flat mode reads x_m,y_m)");
  if (plane) lat_ = lon_ = -1;  // the plane position wins when both are given
  field_count_ = header.size();
  fields_.resize(field_count_);
}

void AdsbCsvReader::Skip(LineError reason, const std::string& what) {
  SkipCsvLine(source_, &stats_, on_issue_, reason, what);
}

bool AdsbCsvReader::Next(AdsbRecord* out) {
  std::string_view line;
  while (NextCsvDataLine(&source_, &stats_, on_issue_, &line)) {
    if (ParseLine(line, out)) {
      stats_.records++;
      return true;
    }
  }
  return false;
}

bool AdsbCsvReader::ParseLine(std::string_view line, AdsbRecord* out) {
  const std::size_t n = SplitCsvLine(line, &fields_);
  if (n != field_count_) {
    Skip(LineError::kMalformed, "expected " + std::to_string(field_count_) + " fields, found " + std::to_string(n));
    return false;
  }
  auto number = [&](int col, const char* name, double* v) {
    switch (ParseDouble(fields_[col], v)) {
      case NumberParse::kOk: return true;
      case NumberParse::kNotFinite:
        Skip(LineError::kNotFinite, std::string(name) + " " + QuoteForMessage(fields_[col]) + " is not finite");
        return false;
      case NumberParse::kNotANumber: break;
    }
    Skip(LineError::kMalformed, std::string(name) + " " + QuoteForMessage(fields_[col]) + " is not a number");
    return false;
  };
  auto level = [&](int col, const char* name, int* v) {
    *v = -1;
    if (col < 0 || fields_[col].empty()) return true;
    std::int64_t k = 0;
    if (!ParseInt64(fields_[col], &k) || k < 0 || k > 11) {
      Skip(LineError::kMalformed, std::string(name) + " " + QuoteForMessage(fields_[col]) + " is not an integer in [0, 11]");
      return false;
    }
    *v = static_cast<int>(k);
    return true;
  };
  AdsbReport& r = out->report;
  out->line = source_.line_number();
  out->lat_deg = out->lon_deg = std::numeric_limits<double>::quiet_NaN();
  if (!number(time_, "time_s", &r.time_s)) return false;
  const std::string_view ms = fields_[mode_s_];
  if (!ParseModeSAddress(ms, &r.address)) {
    Skip(LineError::kBadModeS, "mode_s " + QuoteForMessage(ms) + " is not 6 hex digits");
    return false;
  }
  if (x_ >= 0) {
    if (!number(x_, "x_m", &r.p.x()) || !number(y_, "y_m", &r.p.y())) return false;
  } else {
    double lat = 0.0, lon = 0.0;
    if (!number(lat_, "lat_deg", &lat) || !number(lon_, "lon_deg", &lon)) return false;
    if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0) || !to_plane_(lat, lon, &r.p) || !r.p.allFinite()) {
      Skip(LineError::kMalformed, "lat_deg/lon_deg " + FormatDouble(lat) + "/" + FormatDouble(lon) + " cannot be placed");
      return false;
    }
    out->lat_deg = lat;
    out->lon_deg = lon;
  }
  return level(nacp_, "nacp", &r.nacp) && level(nic_, "nic", &r.nic);
}

}  // namespace ssrbias::io
